// Polygon helpers on Clipper's 1 µm grid. Inputs are normalised by an even-odd union of
// themselves, so orientation does not matter and the outputs are oriented (outer loops
// positive, holes negative) for non-zero unions.
#include "papercraft/layout/detail/polygon.hpp"

#include <algorithm>
#include <clipper.hpp>
#include <cmath>
#include <cstdlib>
#include <limits>
#include <queue>
#include <utility>

#include "papercraft/core/error.hpp"
#include "papercraft/core/geometry.hpp"

namespace papercraft::layout_detail {

namespace cl = ClipperLib;

namespace {

cl::IntPoint to_int(const Vec2& p, double grid = kGridPerMm) {
    return {static_cast<cl::cInt>(std::llround(p.x() * grid)),
            static_cast<cl::cInt>(std::llround(p.y() * grid))};
}

cl::Paths to_paths(const Loops& loops, double grid = kGridPerMm) {
    cl::Paths paths;
    paths.reserve(loops.size());
    for (const Loop& l : loops) {
        if (l.size() < 3) continue;
        cl::Path path;
        path.reserve(l.size());
        for (const Vec2& p : l) path.push_back(to_int(p, grid));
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

double paths_area_mm2(const cl::Paths& paths, double grid = kGridPerMm) {
    double a = 0.0;
    for (const cl::Path& p : paths) a += cl::Area(p);
    return a / (grid * grid);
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
    for (const Loop& l : region) out.push_back(simplify_polyline(l, tol, true));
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
    // Square cells of the shorter side, or longer for a sliver (at most 4096 along the longer
    // side: a 300 mm outline 1e-9 mm wide would otherwise ask for 3e11 cells).
    const double size =
        std::max(std::min(box.width(), box.height()), std::max(box.width(), box.height()) / 4096.0);
    if (!(size > 0.0)) return {Vec2(box.x0, box.y0), 0.0};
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
// Region: a union of normalised pieces, each tested only through its edges near the query.
//
// A test of a small polygon q against a region only depends on the region inside any window W
// holding q. A piece with many vertices keeps its edges in horizontal bands; `crop` returns
// paths with the same winding number as the piece at every point of W, built from the piece's
// own edges that come near W (whole, with their exact grid end points, so that Clipper sees the
// same edges near q as in the whole piece) joined outside W: each run of near edges leaves W
// along an axis to a rectangle W' round W, follows W' counter-clockwise to where the next run
// starts and comes back along an axis. The winding lost or gained outside W is the same at every
// point of W (the dropped and added chains never enter it), so it is counted once, by a ray
// from a point of W through the far edges and the joins, and made up with copies of W'.

namespace {

struct IBox {
    cl::cInt x0, y0, x1, y1;
    bool touches(const IBox& o) const {
        return x0 <= o.x1 && o.x0 <= x1 && y0 <= o.y1 && o.y0 <= y1;
    }
    bool holds(const IBox& o) const { return x0 <= o.x0 && o.x1 <= x1 && y0 <= o.y0 && o.y1 <= y1; }
    IBox grown(cl::cInt d) const { return {x0 - d, y0 - d, x1 + d, y1 + d}; }
};

IBox grid_bounds(const cl::Paths& paths) {
    IBox b{std::numeric_limits<cl::cInt>::max(), std::numeric_limits<cl::cInt>::max(),
           std::numeric_limits<cl::cInt>::min(), std::numeric_limits<cl::cInt>::min()};
    for (const cl::Path& path : paths)
        for (const cl::IntPoint& p : path) {
            b.x0 = std::min(b.x0, p.X);
            b.y0 = std::min(b.y0, p.Y);
            b.x1 = std::max(b.x1, p.X);
            b.y1 = std::max(b.y1, p.Y);
        }
    return b;
}

IBox edge_box(const cl::IntPoint& a, const cl::IntPoint& b) {
    return {std::min(a.X, b.X), std::min(a.Y, b.Y), std::max(a.X, b.X), std::max(a.Y, b.Y)};
}

// Winding contribution of the edge a → b to the point c = (cx2 / 2, cy2 / 2) (cx2, cy2 odd,
// so no grid point is on the ray), counted on the ray from c towards −x. The edge must not pass
// through c.
__extension__ using Wide = __int128;  // products of grid coordinates, exactly

int ray_winding(const cl::IntPoint& a, const cl::IntPoint& b, cl::cInt cx2, cl::cInt cy2) {
    const cl::cInt ay = 2 * a.Y, by = 2 * b.Y;
    if ((ay < cy2) == (by < cy2)) return 0;
    const Wide dy = by - ay;
    const Wide num =
        static_cast<Wide>(2 * a.X - cx2) * dy + static_cast<Wide>(cy2 - ay) * (2 * b.X - 2 * a.X);
    // The crossing is at x_c = cx + num / dy / 2: left of c when num / dy < 0.
    if ((num < 0) == (dy < 0)) return 0;
    return dy > 0 ? -1 : 1;
}

// Pieces with at most this many vertices are used whole.
constexpr size_t kWholePiece = 48;

}  // namespace

struct Region::Piece {
    cl::Paths paths;  // normalised: outer loops positive, holes negative; winding 0 or 1
    IBox box{};
    size_t vertices = 0;
    // Bands of height band_h from band_y0; each lists the edges (path, first point) whose y
    // range meets it.
    cl::cInt band_y0 = 0, band_h = 1;
    std::vector<std::vector<std::pair<int, int>>> bands;

    explicit Piece(cl::Paths p) : paths(std::move(p)) {
        box = grid_bounds(paths);
        for (const cl::Path& path : paths) vertices += path.size();
        if (vertices <= kWholePiece) return;
        const int nb = static_cast<int>(std::clamp<size_t>(vertices / 16, 1, 512));
        band_y0 = box.y0;
        band_h = std::max<cl::cInt>(1, (box.y1 - box.y0) / nb + 1);
        bands.resize(static_cast<size_t>((box.y1 - box.y0) / band_h + 1));
        for (int pi = 0; pi < static_cast<int>(paths.size()); ++pi) {
            const cl::Path& path = paths[pi];
            for (int i = 0; i < static_cast<int>(path.size()); ++i) {
                const cl::IntPoint& a = path[i];
                const cl::IntPoint& b = path[(i + 1) % path.size()];
                const int b0 = band_of(std::min(a.Y, b.Y)), b1 = band_of(std::max(a.Y, b.Y));
                for (int k = b0; k <= b1; ++k) bands[k].emplace_back(pi, i);
            }
        }
    }

    int band_of(cl::cInt y) const {
        const cl::cInt k = (y - band_y0) / band_h;
        return static_cast<int>(
            std::clamp<cl::cInt>(k, 0, static_cast<cl::cInt>(bands.size()) - 1));
    }

    // Appends to `out` paths with this piece's winding number at every point of `w`.
    void crop(const IBox& w, cl::Paths& out) const {
        if (!box.touches(w)) return;  // winding 0 all over w
        if (bands.empty() || w.holds(box)) {
            out.insert(out.end(), paths.begin(), paths.end());
            return;
        }
        // The edges near w, by path and index.
        std::vector<std::pair<int, int>> near;
        for (int k = band_of(w.y0); k <= band_of(w.y1); ++k)
            for (const auto& e : bands[k]) {
                const cl::Path& path = paths[e.first];
                if (edge_box(path[e.second], path[(e.second + 1) % path.size()]).touches(w))
                    near.push_back(e);
            }
        std::sort(near.begin(), near.end());
        near.erase(std::unique(near.begin(), near.end()), near.end());

        const IBox W = w.grown(2);  // the joins run along W's boundary
        const cl::cInt X0 = W.x0, Y0 = W.y0, X1 = W.x1, Y1 = W.y1;
        // Position along W's boundary, counter-clockwise from (X0, Y0).
        auto along = [&](const cl::IntPoint& p) -> cl::cInt {
            if (p.Y == Y0) return p.X - X0;
            if (p.X == X1) return (X1 - X0) + (p.Y - Y0);
            if (p.Y == Y1) return (X1 - X0) + (Y1 - Y0) + (X1 - p.X);
            return 2 * (X1 - X0) + (Y1 - Y0) + (Y1 - p.Y);
        };
        const cl::cInt perimeter = 2 * (X1 - X0) + 2 * (Y1 - Y0);
        const cl::IntPoint corners[4] = {{X1, Y0}, {X1, Y1}, {X0, Y1}, {X0, Y0}};
        const cl::cInt corner_at[4] = {X1 - X0, (X1 - X0) + (Y1 - Y0), 2 * (X1 - X0) + (Y1 - Y0),
                                       perimeter};
        // From a point outside w to W's boundary without entering w.
        auto leave = [&](const cl::IntPoint& q) -> cl::IntPoint {
            if (q.X <= X0 || q.X >= X1 || q.Y <= Y0 || q.Y >= Y1)
                return {std::clamp(q.X, X0, X1), std::clamp(q.Y, Y0, Y1)};
            if (q.X < w.x0) return {X0, q.Y};
            if (q.X > w.x1) return {X1, q.Y};
            if (q.Y < w.y0) return {q.X, Y0};
            return {q.X, Y1};
        };
        // The ray point: odd doubled coordinates inside w.
        const cl::cInt cx2 = 2 * w.x0 + 1, cy2 = 2 * w.y0 + 1;
        int joins_winding = 0;  // of the join segments only (the near edges are kept)
        auto join_to = [&](cl::Path& path, const cl::IntPoint& p) {
            joins_winding += ray_winding(path.back(), p, cx2, cy2);
            path.push_back(p);
        };
        // path ends at q (outside w); walk round W towards r (outside w), which comes next.
        auto join = [&](cl::Path& path, const cl::IntPoint& r) {
            const cl::IntPoint qe = leave(path.back()), re = leave(r);
            join_to(path, qe);
            const cl::cInt tq = along(qe);
            cl::cInt tr = along(re);
            if (tr < tq) tr += perimeter;
            for (int lap = 0; lap < 2; ++lap)
                for (int c = 0; c < 4; ++c) {
                    const cl::cInt t = corner_at[c] + lap * perimeter;
                    if (t > tq && t < tr) join_to(path, corners[c]);
                }
            join_to(path, re);
        };

        std::vector<char> is_near;
        size_t k = 0;
        for (int pi = 0; pi < static_cast<int>(paths.size()); ++pi) {
            const cl::Path& path = paths[pi];
            const int n = static_cast<int>(path.size());
            const size_t first = k;
            while (k < near.size() && near[k].first == pi) ++k;
            if (k == first) continue;  // no edge near: counted by the ray below
            if (static_cast<int>(k - first) == n) {
                out.push_back(path);
                continue;
            }
            is_near.assign(n, 0);
            for (size_t m = first; m < k; ++m) is_near[near[m].second] = 1;
            // Start at a near edge whose predecessor is not near.
            int start = -1;
            for (int i = 0; i < n && start < 0; ++i)
                if (is_near[i] && !is_near[(i + n - 1) % n]) start = i;
            cl::Path cropped = {path[start]};
            int i = start;
            do {
                // A run of near edges from point i, to the point ending it.
                while (is_near[i]) {
                    i = (i + 1) % n;
                    cropped.push_back(path[i]);
                }
                // The next run starts at the next near edge.
                int j = i;
                while (!is_near[j]) j = (j + 1) % n;
                join(cropped, path[j]);
                i = j;
                if (i != start) join_to(cropped, path[i]);
            } while (i != start);
            joins_winding += ray_winding(cropped.back(), cropped.front(), cx2, cy2);
            out.push_back(std::move(cropped));
        }
        // The winding the far edges gave at the ray point, less what the joins give.
        int far_winding = 0;
        const cl::cInt cy = w.y0;  // the ray's y is w.y0 + 1/2
        if (cy >= box.y0 && cy < box.y1)
            for (const auto& e : bands[band_of(cy)]) {
                const cl::Path& path = paths[e.first];
                const cl::IntPoint& a = path[e.second];
                const cl::IntPoint& b = path[(e.second + 1) % path.size()];
                if (edge_box(a, b).touches(w)) continue;
                far_winding += ray_winding(a, b, cx2, cy2);
            }
        const int missing = far_winding - joins_winding;
        for (int m = 0; m < std::abs(missing); ++m) {
            cl::Path rect = {{X0, Y0}, {X1, Y0}, {X1, Y1}, {X0, Y1}};  // counter-clockwise: +1
            if (missing < 0) std::reverse(rect.begin(), rect.end());
            out.push_back(std::move(rect));
        }
    }
};

struct Region::Impl {
    double grid = kGridPerMm;  // units per mm
    std::vector<std::shared_ptr<const Piece>> pieces;

    // Paths with the region's winding (≥ 1 inside, 0 outside) everywhere in the window round
    // `q`'s grid bounds; false if no piece reaches it.
    bool near(const IBox& w, cl::Paths& out) const {
        for (const auto& piece : pieces) piece->crop(w, out);
        return !out.empty();
    }
};

namespace {
// A strict order on path sets (sizes, then points), to order the operands of a symmetric test.
bool paths_less(const cl::Paths& a, const cl::Paths& b) {
    if (a.size() != b.size()) return a.size() < b.size();
    for (size_t i = 0; i < a.size(); ++i) {
        if (a[i].size() != b[i].size()) return a[i].size() < b[i].size();
        for (size_t k = 0; k < a[i].size(); ++k) {
            if (a[i][k].X != b[i][k].X) return a[i][k].X < b[i][k].X;
            if (a[i][k].Y != b[i][k].Y) return a[i][k].Y < b[i][k].Y;
        }
    }
    return false;
}

// The window of a query: its grid bounds and a margin of a few grid units.
IBox window_of(const cl::Paths& q) { return grid_bounds(q).grown(4); }
}  // namespace

Region::Region(double grid_per_mm) : impl_(std::make_unique<Impl>()) {
    PAPERCRAFT_ASSERT(grid_per_mm > 0.0, "Region: the grid must be positive");
    impl_->grid = grid_per_mm;
}
Region::Region(const Loops& region, double grid_per_mm) : Region(grid_per_mm) { add(region); }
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
    cl::Paths n = normalized(to_paths(region, impl_->grid));
    if (n.empty()) return;
    box_.add(region);
    impl_->pieces.push_back(std::make_shared<const Piece>(std::move(n)));
}

double Region::intersection_area(const Loops& other) const {
    if (!box_.touches(bounds(other))) return 0.0;
    const double grid = impl_->grid;
    const cl::Paths o = normalized(to_paths(other, grid));
    if (o.empty()) return 0.0;
    cl::Paths mine;
    if (!impl_->near(window_of(o), mine)) return 0.0;
    return paths_area_mm2(boolean(mine, o, cl::ctIntersection), grid);
}

double Region::intersection_area(const Region& other) const {
    PAPERCRAFT_ASSERT(impl_->grid == other.impl_->grid, "Region: tests need one grid");
    if (!box_.touches(other.box_)) return 0.0;
    IBox w{std::numeric_limits<cl::cInt>::max(), std::numeric_limits<cl::cInt>::max(),
           std::numeric_limits<cl::cInt>::min(), std::numeric_limits<cl::cInt>::min()};
    auto extent = [](const Impl& r) {
        IBox b{std::numeric_limits<cl::cInt>::max(), std::numeric_limits<cl::cInt>::max(),
               std::numeric_limits<cl::cInt>::min(), std::numeric_limits<cl::cInt>::min()};
        for (const auto& p : r.pieces) {
            b.x0 = std::min(b.x0, p->box.x0);
            b.y0 = std::min(b.y0, p->box.y0);
            b.x1 = std::max(b.x1, p->box.x1);
            b.y1 = std::max(b.y1, p->box.y1);
        }
        return b;
    };
    const IBox a = extent(*impl_), b = extent(*other.impl_);
    w = {std::max(a.x0, b.x0), std::max(a.y0, b.y0), std::min(a.x1, b.x1), std::min(a.y1, b.y1)};
    if (w.x0 > w.x1 || w.y0 > w.y1) return 0.0;
    w = w.grown(4);
    cl::Paths mine, theirs;
    if (!impl_->near(w, mine) || !other.impl_->near(w, theirs)) return 0.0;
    // a.intersection_area(b) and b.intersection_area(a) run the same Clipper operation, so
    // that callers testing a pair in either order (the layout, check_layout) agree exactly.
    if (paths_less(theirs, mine)) std::swap(mine, theirs);
    return paths_area_mm2(boolean(mine, theirs, cl::ctIntersection), impl_->grid);
}

double Region::area_outside(const Loops& other) const {
    const double grid = impl_->grid;
    const cl::Paths o = normalized(to_paths(other, grid));
    if (o.empty()) return 0.0;
    if (!box_.touches(bounds(other))) return paths_area_mm2(o, grid);
    cl::Paths mine;
    if (!impl_->near(window_of(o), mine)) return paths_area_mm2(o, grid);
    return paths_area_mm2(boolean(o, mine, cl::ctDifference), grid);
}

}  // namespace papercraft::layout_detail
