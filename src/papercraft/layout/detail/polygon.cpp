// Polygon helpers on Clipper's 1 µm grid. Inputs are normalised by an even-odd union of
// themselves, so orientation does not matter and the outputs are oriented (outer loops
// positive, holes negative) for non-zero unions.
#include "papercraft/layout/detail/polygon.hpp"

#include <algorithm>
#include <clipper.hpp>
#include <cmath>
#include <queue>

namespace papercraft::layout_detail {

namespace cl = ClipperLib;

namespace {

cl::IntPoint to_int(const Vec2& p) {
    return {static_cast<cl::cInt>(std::llround(p.x() * kGridPerMm)),
            static_cast<cl::cInt>(std::llround(p.y() * kGridPerMm))};
}

cl::Paths to_paths(const Loops& loops) {
    cl::Paths paths;
    paths.reserve(loops.size());
    for (const Loop& l : loops) {
        if (l.size() < 3) continue;
        cl::Path path;
        path.reserve(l.size());
        for (const Vec2& p : l) path.push_back(to_int(p));
        paths.push_back(std::move(path));
    }
    return paths;
}

Loops to_loops(const cl::Paths& paths) {
    Loops loops;
    loops.reserve(paths.size());
    for (const cl::Path& path : paths) {
        Loop l;
        l.reserve(path.size());
        for (const cl::IntPoint& p : path)
            l.emplace_back(static_cast<double>(p.X) / kGridPerMm,
                           static_cast<double>(p.Y) / kGridPerMm);
        loops.push_back(std::move(l));
    }
    return loops;
}

cl::Paths normalized(const cl::Paths& paths) {
    cl::Paths out;
    if (paths.empty()) return out;
    cl::Clipper c;
    c.AddPaths(paths, cl::ptSubject, true);
    c.Execute(cl::ctUnion, out, cl::pftEvenOdd, cl::pftEvenOdd);
    return out;
}

double paths_area_mm2(const cl::Paths& paths) {
    double a = 0.0;
    for (const cl::Path& p : paths) a += cl::Area(p);
    return a / (kGridPerMm * kGridPerMm);
}

// Boolean of two normalised (oriented) path sets.
cl::Paths boolean(const cl::Paths& a, const cl::Paths& b, cl::ClipType type) {
    cl::Paths out;
    if (a.empty()) return out;
    cl::Clipper c;
    c.AddPaths(a, cl::ptSubject, true);
    if (!b.empty()) c.AddPaths(b, cl::ptClip, true);
    c.Execute(type, out, cl::pftNonZero, cl::pftNonZero);
    return out;
}

double segment_distance(const Vec2& p, const Vec2& a, const Vec2& b) {
    const Vec2 ab = b - a;
    const double len2 = ab.squaredNorm();
    double t = len2 > 0.0 ? (p - a).dot(ab) / len2 : 0.0;
    t = std::clamp(t, 0.0, 1.0);
    return (a + t * ab - p).norm();
}

double cross(const Vec2& a, const Vec2& b) { return a.x() * b.y() - a.y() * b.x(); }

void douglas_peucker(const Loop& pts, size_t i, size_t j, double tol, std::vector<char>& keep) {
    if (j <= i + 1) return;
    double worst = -1.0;
    size_t k = i;
    for (size_t m = i + 1; m < j; ++m) {
        const double d = segment_distance(pts[m], pts[i], pts[j]);
        if (d > worst) {
            worst = d;
            k = m;
        }
    }
    if (worst > tol) {
        keep[k] = 1;
        douglas_peucker(pts, i, k, tol, keep);
        douglas_peucker(pts, k, j, tol, keep);
    }
}

}  // namespace

void Box::add(const Vec2& p) {
    x0 = std::min(x0, p.x());
    y0 = std::min(y0, p.y());
    x1 = std::max(x1, p.x());
    y1 = std::max(y1, p.y());
}
void Box::add(const Loop& loop) {
    for (const Vec2& p : loop) add(p);
}
void Box::add(const Loops& loops) {
    for (const Loop& l : loops) add(l);
}
bool Box::touches(const Box& o) const {
    return !empty() && !o.empty() && x0 <= o.x1 && o.x0 <= x1 && y0 <= o.y1 && o.y0 <= y1;
}

Box bounds(const Loops& loops) {
    Box b;
    b.add(loops);
    return b;
}

double signed_area(const Loop& p) {
    double a = 0.0;
    for (size_t i = 0; i < p.size(); ++i) a += cross(p[i], p[(i + 1) % p.size()]);
    return 0.5 * a;
}

double region_area(const Loops& region) { return paths_area_mm2(normalized(to_paths(region))); }

double intersection_area(const Loops& a, const Loops& b) {
    if (!bounds(a).touches(bounds(b))) return 0.0;
    return paths_area_mm2(
        boolean(normalized(to_paths(a)), normalized(to_paths(b)), cl::ctIntersection));
}

double difference_area(const Loops& a, const Loops& b) {
    return paths_area_mm2(
        boolean(normalized(to_paths(a)), normalized(to_paths(b)), cl::ctDifference));
}

Loops unite(const std::vector<Loops>& regions) {
    cl::Paths all;
    for (const Loops& r : regions) {
        cl::Paths n = normalized(to_paths(r));
        all.insert(all.end(), n.begin(), n.end());
    }
    cl::Paths out;
    cl::Clipper c;
    c.AddPaths(all, cl::ptSubject, true);
    c.Execute(cl::ctUnion, out, cl::pftNonZero, cl::pftNonZero);
    return to_loops(out);
}

Loops offset(const Loops& region, double delta_mm) {
    cl::ClipperOffset off(2.0, 0.25 * kGridPerMm * 0.01);
    off.AddPaths(normalized(to_paths(region)), cl::jtMiter, cl::etClosedPolygon);
    cl::Paths out;
    off.Execute(out, delta_mm * kGridPerMm);
    return to_loops(out);
}

Loops simplify(const Loops& region, double tol) {
    Loops out;
    for (const Loop& l : region) {
        if (l.size() <= 3) {
            out.push_back(l);
            continue;
        }
        // Split the closed loop at its first point and the point farthest from it.
        size_t far = 0;
        double best = -1.0;
        for (size_t k = 1; k < l.size(); ++k)
            if ((l[k] - l[0]).squaredNorm() > best) {
                best = (l[k] - l[0]).squaredNorm();
                far = k;
            }
        Loop closed = l;
        closed.push_back(l[0]);
        std::vector<char> keep(closed.size(), 0);
        keep[0] = keep[far] = keep.back() = 1;
        douglas_peucker(closed, 0, far, tol, keep);
        douglas_peucker(closed, far, closed.size() - 1, tol, keep);
        Loop s;
        for (size_t k = 0; k + 1 < closed.size(); ++k)
            if (keep[k]) s.push_back(closed[k]);
        if (s.size() >= 3) out.push_back(std::move(s));
    }
    return out;
}

bool contains(const Loops& region, const Vec2& p) {
    bool inside = false;
    for (const Loop& l : region) {
        for (size_t i = 0, j = l.size() - 1; i < l.size(); j = i++) {
            const Vec2& a = l[i];
            const Vec2& b = l[j];
            if ((a.y() > p.y()) != (b.y() > p.y()) &&
                p.x() < (b.x() - a.x()) * (p.y() - a.y()) / (b.y() - a.y()) + a.x())
                inside = !inside;
        }
    }
    return inside;
}

double boundary_distance(const Loops& region, const Vec2& p) {
    double d = std::numeric_limits<double>::infinity();
    for (const Loop& l : region)
        for (size_t i = 0, j = l.size() - 1; i < l.size(); j = i++)
            d = std::min(d, segment_distance(p, l[j], l[i]));
    return d;
}

Pole pole_of_inaccessibility(const Loops& region, double precision) {
    // Mapbox's polylabel: cells ordered by the best distance any point in them could reach.
    const Box box = bounds(region);
    Pole best;
    if (box.empty()) return best;
    struct Cell {
        Vec2 c;
        double h;  // half size
        double d;  // signed distance of the centre (negative outside)
        double max;
    };
    auto make = [&](const Vec2& c, double h) {
        const double dist = boundary_distance(region, c);
        const double d = contains(region, c) ? dist : -dist;
        return Cell{c, h, d, d + h * std::sqrt(2.0)};
    };
    auto less = [](const Cell& a, const Cell& b) {
        if (a.max != b.max) return a.max < b.max;
        if (a.c.x() != b.c.x()) return a.c.x() > b.c.x();
        return a.c.y() > b.c.y();
    };
    std::priority_queue<Cell, std::vector<Cell>, decltype(less)> queue(less);
    const double size = std::min(box.width(), box.height());
    if (size <= 0.0) return {Vec2(box.x0, box.y0), 0.0};
    const double h = size / 2.0;
    for (double x = box.x0; x < box.x1; x += size)
        for (double y = box.y0; y < box.y1; y += size) queue.push(make(Vec2(x + h, y + h), h));

    // Start from the area centroid of the outer loops, and the box centre.
    Vec2 centroid = Vec2::Zero();
    double area = 0.0;
    for (const Loop& l : region)
        for (size_t i = 0, j = l.size() - 1; i < l.size(); j = i++) {
            const double f = cross(l[j], l[i]);
            centroid += (l[j] + l[i]) * f;
            area += 3.0 * f;
        }
    Cell top = make(Vec2((box.x0 + box.x1) / 2, (box.y0 + box.y1) / 2), 0.0);
    if (area != 0.0) {
        const Cell c = make(centroid / area, 0.0);
        if (c.d > top.d) top = c;
    }
    int guard = 0;
    while (!queue.empty() && ++guard < 200000) {
        const Cell cell = queue.top();
        queue.pop();
        if (cell.d > top.d) top = cell;
        if (cell.max - top.d <= precision) continue;
        const double hh = cell.h / 2.0;
        queue.push(make(cell.c + Vec2(-hh, -hh), hh));
        queue.push(make(cell.c + Vec2(hh, -hh), hh));
        queue.push(make(cell.c + Vec2(-hh, hh), hh));
        queue.push(make(cell.c + Vec2(hh, hh), hh));
    }
    best.center = top.c;
    best.radius = std::max(0.0, top.d);
    return best;
}

Loop convex_hull(std::vector<Vec2> pts) {
    std::sort(pts.begin(), pts.end(), [](const Vec2& a, const Vec2& b) {
        return a.x() != b.x() ? a.x() < b.x() : a.y() < b.y();
    });
    pts.erase(std::unique(pts.begin(), pts.end()), pts.end());
    if (pts.size() < 3) return pts;
    Loop hull(2 * pts.size());
    size_t k = 0;
    for (size_t i = 0; i < pts.size(); ++i) {
        while (k >= 2 && cross(hull[k - 1] - hull[k - 2], pts[i] - hull[k - 2]) <= 0) --k;
        hull[k++] = pts[i];
    }
    for (size_t i = pts.size() - 1, t = k + 1; i > 0; --i) {
        while (k >= t && cross(hull[k - 1] - hull[k - 2], pts[i - 1] - hull[k - 2]) <= 0) --k;
        hull[k++] = pts[i - 1];
    }
    hull.resize(k - 1);
    return hull;
}

std::vector<double> hull_edge_rotations(const Loop& hull) {
    std::vector<std::pair<double, double>> cand;  // (area, angle)
    for (size_t i = 0; i < hull.size(); ++i) {
        const Vec2 e = hull[(i + 1) % hull.size()] - hull[i];
        if (e.squaredNorm() == 0.0) continue;
        const double angle = -std::atan2(e.y(), e.x());
        Box b;
        for (const Vec2& p : hull) b.add(rotate(p, angle));
        cand.emplace_back(b.width() * b.height(), angle);
    }
    std::sort(cand.begin(), cand.end());
    std::vector<double> out;
    for (const auto& c : cand) out.push_back(c.second);
    return out;
}

Vec2 rotate(const Vec2& p, double angle) {
    const double c = std::cos(angle), s = std::sin(angle);
    return {c * p.x() - s * p.y(), s * p.x() + c * p.y()};
}

// ---------------------------------------------------------------------------------------------

struct Region::Impl {
    cl::Paths paths;  // normalised
};

Region::Region() : impl_(std::make_unique<Impl>()) {}
Region::Region(const Loops& region) : Region() { add(region); }
Region::~Region() = default;
Region::Region(const Region& o) : impl_(std::make_unique<Impl>(*o.impl_)), box_(o.box_) {}
Region& Region::operator=(const Region& o) {
    if (this != &o) {
        *impl_ = *o.impl_;
        box_ = o.box_;
    }
    return *this;
}

void Region::add(const Loops& region) {
    const cl::Paths n = normalized(to_paths(region));
    if (n.empty()) return;
    box_.add(region);
    if (impl_->paths.empty()) {
        impl_->paths = n;
        return;
    }
    cl::Paths out;
    cl::Clipper c;
    c.AddPaths(impl_->paths, cl::ptSubject, true);
    c.AddPaths(n, cl::ptClip, true);
    c.Execute(cl::ctUnion, out, cl::pftNonZero, cl::pftNonZero);
    impl_->paths = std::move(out);
}

double Region::intersection_area(const Loops& other) const {
    if (!box_.touches(bounds(other))) return 0.0;
    return paths_area_mm2(boolean(impl_->paths, normalized(to_paths(other)), cl::ctIntersection));
}

double Region::area_outside(const Loops& other) const {
    const cl::Paths o = normalized(to_paths(other));
    if (!box_.touches(bounds(other))) return paths_area_mm2(o);
    return paths_area_mm2(boolean(o, impl_->paths, cl::ctDifference));
}

}  // namespace papercraft::layout_detail
