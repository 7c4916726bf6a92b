#include "papercraft/core/geometry.hpp"

#include <Eigen/Geometry>  // Vec3::cross is defined there, not in Eigen/Core
#include <algorithm>
#include <cmath>
#include <limits>
#include <tuple>

namespace papercraft {

Vec3 face_cross(const TriMesh& mesh, int f) {
    const Face& t = mesh.F[f];
    const Vec3& a = mesh.V[t[0]];
    return (mesh.V[t[1]] - a).cross(mesh.V[t[2]] - a);
}

Vec3 face_normal(const TriMesh& mesh, int f) {
    const Vec3 c = face_cross(mesh, f);
    const double n = c.norm();
    return n > 0.0 ? Vec3(c / n) : Vec3::Zero();
}

double face_area(const TriMesh& mesh, int f) { return 0.5 * face_cross(mesh, f).norm(); }

Vec3 face_centroid(const TriMesh& mesh, int f) {
    const Face& t = mesh.F[f];
    return (mesh.V[t[0]] + mesh.V[t[1]] + mesh.V[t[2]]) / 3.0;
}

BoundingBox bounding_box(const TriMesh& mesh) {
    BoundingBox box;
    box.min = Vec3::Constant(std::numeric_limits<double>::infinity());
    box.max = -box.min;
    auto add = [&](const Vec3& p) {
        box.min = box.min.cwiseMin(p);
        box.max = box.max.cwiseMax(p);
    };
    if (mesh.F.empty()) {
        for (const Vec3& p : mesh.V) add(p);
    } else {
        for (const Face& t : mesh.F)
            for (int v : t) add(mesh.V[v]);
    }
    if (!(box.min.array() <= box.max.array()).all()) box = BoundingBox{};
    return box;
}

double surface_area(const TriMesh& mesh) {
    double area = 0.0;
    for (int f = 0; f < mesh.num_faces(); ++f) area += face_area(mesh, f);
    return area;
}

std::vector<Vec3> sample_surface(const TriMesh& mesh, long long target,
                                 std::vector<int>* face_of) {
    std::vector<double> area(mesh.F.size());
    double total = 0.0;
    for (int f = 0; f < mesh.num_faces(); ++f) total += area[f] = face_area(mesh, f);
    std::vector<int> first_face(mesh.V.size(), -1);
    for (int f = 0; f < mesh.num_faces(); ++f)
        for (int v : mesh.F[f])
            if (first_face[v] < 0) first_face[v] = f;
    std::vector<Vec3> points;
    points.reserve(mesh.V.size() + static_cast<size_t>(std::max(0LL, target)) + 1);
    if (face_of) {
        face_of->clear();
        face_of->reserve(points.capacity());
    }
    for (size_t v = 0; v < mesh.V.size(); ++v)
        if (first_face[v] >= 0) {
            points.push_back(mesh.V[v]);
            if (face_of) face_of->push_back(first_face[v]);
        }
    if (!(total > 0.0)) return points;
    constexpr double g = 1.32471795724474602596;  // plastic number: the R2 sequence
    const double a1 = 1.0 / g, a2 = 1.0 / (g * g);
    double carry = 0.0;
    long long index = 0;
    for (int f = 0; f < mesh.num_faces(); ++f) {
        const double want = area[f] / total * static_cast<double>(target) + carry;
        const long long n = static_cast<long long>(std::floor(want));
        carry = want - static_cast<double>(n);
        const Face& t = mesh.F[f];
        const Vec3 &p0 = mesh.V[t[0]], e1 = mesh.V[t[1]] - p0, e2 = mesh.V[t[2]] - p0;
        for (long long k = 0; k < n; ++k, ++index) {
            // The fractional part (exact, as fmod's).
            const double x = 0.5 + a1 * static_cast<double>(index), y = 0.5 + a2 * static_cast<double>(index);
            double u = x - std::floor(x), v = y - std::floor(y);
            if (u + v > 1.0) u = 1.0 - u, v = 1.0 - v;
            points.push_back(p0 + u * e1 + v * e2);
            if (face_of) face_of->push_back(f);
        }
    }
    return points;
}

bool segments_cross(const Vec2& p1, const Vec2& p2, const Vec2& q1, const Vec2& q2) {
    const double d1 = cross2(p2 - p1, q1 - p1), d2 = cross2(p2 - p1, q2 - p1);
    const double d3 = cross2(q2 - q1, p1 - q1), d4 = cross2(q2 - q1, p2 - q1);
    return ((d1 > 0 && d2 < 0) || (d1 < 0 && d2 > 0)) && ((d3 > 0 && d4 < 0) || (d3 < 0 && d4 > 0));
}

namespace {

// find_crossing's sweep; `within`: crossings between edges of one line count too. `found` is
// told of each crossing, the sweep going on while it returns true. Returns the last crossing.
template <class Found>
std::optional<PolylineCrossing> sweep_crossing(const std::vector<std::vector<Vec2>>& lines,
                                               bool closed, bool within, Found&& found) {
    struct Seg {
        Vec2 a, b;
        int line, index, n;
    };
    std::vector<Seg> segs;
    for (size_t l = 0; l < lines.size(); ++l) {
        const int n = static_cast<int>(lines[l].size());
        const int edges = closed ? n : n - 1;
        for (int i = 0; i < edges; ++i)
            segs.push_back({lines[l][i], lines[l][(i + 1) % n], static_cast<int>(l), i, n});
    }
    std::vector<int> order(segs.size());
    for (size_t i = 0; i < order.size(); ++i) order[i] = static_cast<int>(i);
    std::sort(order.begin(), order.end(), [&](int x, int y) {
        return std::min(segs[x].a.x(), segs[x].b.x()) < std::min(segs[y].a.x(), segs[y].b.x());
    });
    std::vector<int> active;
    std::optional<PolylineCrossing> last;
    for (int i : order) {
        const Seg& s = segs[i];
        const double xmin = std::min(s.a.x(), s.b.x());
        active.erase(
            std::remove_if(active.begin(), active.end(),
                           [&](int j) { return std::max(segs[j].a.x(), segs[j].b.x()) < xmin; }),
            active.end());
        for (int j : active) {
            const Seg& t = segs[j];
            if (s.line == t.line) {
                if (!within) continue;
                const int d = std::abs(s.index - t.index);
                if (d <= 1 || (closed && d == s.n - 1)) continue;  // adjacent edges share a point
            }
            if (segments_cross(s.a, s.b, t.a, t.b)) {
                const bool first = std::tie(s.line, s.index) < std::tie(t.line, t.index);
                const Seg& u = first ? s : t;
                const Seg& v = first ? t : s;
                last = PolylineCrossing{u.line, u.index, v.line, v.index};
                if (!found()) return last;
            }
        }
        active.push_back(i);
    }
    return last;
}

}  // namespace

std::optional<PolylineCrossing> find_crossing(const std::vector<std::vector<Vec2>>& lines,
                                              bool closed) {
    return sweep_crossing(lines, closed, true, [] { return false; });
}

bool polylines_cross(const std::vector<Vec2>& a, const std::vector<Vec2>& b) {
    return sweep_crossing({a, b}, false, false, [] { return false; }).has_value();
}

int polyline_crossings(const std::vector<Vec2>& a, const std::vector<Vec2>& b) {
    int n = 0;
    sweep_crossing({a, b}, false, false, [&] { return ++n, true; });
    return n;
}

namespace {

double segment_distance(const Vec2& p, const Vec2& a, const Vec2& b) {
    const Vec2 ab = b - a;
    const double len2 = ab.squaredNorm();
    const double t = len2 > 0.0 ? std::clamp((p - a).dot(ab) / len2, 0.0, 1.0) : 0.0;
    return (a + t * ab - p).norm();
}

// Marks in `keep` the points of pts(i..j) Douglas–Peucker keeps, i and j being kept.
void douglas_peucker(const std::vector<Vec2>& pts, size_t i, size_t j, double tol,
                     std::vector<char>& keep) {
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

std::vector<Vec2> simplify_polyline(const std::vector<Vec2>& line, double tolerance, bool closed) {
    if (line.size() <= (closed ? 3u : 2u)) return line;
    std::vector<Vec2> chain = line;
    size_t far = chain.size() - 1;
    if (closed) {
        double best = -1.0;
        for (size_t k = 1; k < line.size(); ++k)
            if ((line[k] - line[0]).squaredNorm() > best) {
                best = (line[k] - line[0]).squaredNorm();
                far = k;
            }
        chain.push_back(line[0]);
    }
    std::vector<char> keep(chain.size(), 0);
    keep[0] = keep[far] = keep.back() = 1;
    douglas_peucker(chain, 0, far, tolerance, keep);
    douglas_peucker(chain, far, chain.size() - 1, tolerance, keep);
    std::vector<Vec2> out;
    for (size_t k = 0; k < line.size(); ++k)
        if (keep[k]) out.push_back(line[k]);
    return out;
}

double signed_area(const std::vector<Vec2>& p) {
    double a = 0.0;
    for (size_t i = 0; i < p.size(); ++i) a += cross2(p[i], p[(i + 1) % p.size()]);
    return 0.5 * a;
}

namespace {

int loop_winding(const std::vector<Vec2>& l, const Vec2& x) {
    int w = 0;
    for (size_t k = 0; k < l.size(); ++k) {
        const Vec2& a = l[k];
        const Vec2& b = l[(k + 1) % l.size()];
        if (a.y() <= x.y()) {
            if (b.y() > x.y() && cross2(b - a, x - a) > 0.0) ++w;
        } else if (b.y() <= x.y() && cross2(b - a, x - a) < 0.0) {
            --w;
        }
    }
    return w;
}

}  // namespace

int winding_number(const std::vector<std::vector<Vec2>>& loops, const Vec2& x) {
    int w = 0;
    for (const std::vector<Vec2>& l : loops) w += loop_winding(l, x);
    return w;
}

std::vector<std::vector<int>> paper_pieces(const std::vector<std::vector<Vec2>>& loops) {
    std::vector<double> area(loops.size());
    std::vector<int> outer, holes;
    for (size_t l = 0; l < loops.size(); ++l)
        ((area[l] = signed_area(loops[l])) > 0.0 ? outer : holes).push_back(static_cast<int>(l));
    std::stable_sort(outer.begin(), outer.end(), [&](int a, int b) { return area[a] > area[b]; });
    std::vector<std::vector<int>> pieces;
    for (int o : outer) pieces.push_back({o});
    if (pieces.empty()) return pieces;
    for (int h : holes) {
        const std::vector<Vec2>& hole = loops[h];
        const Vec2 probe = 0.5 * (hole[0] + hole[1 % hole.size()]);
        int best = -1;  // in `outer`
        for (size_t k = 0; k < outer.size(); ++k)
            if (loop_winding(loops[outer[k]], probe) != 0 &&
                (best < 0 || area[outer[k]] < area[outer[best]]))
                best = static_cast<int>(k);
        pieces[std::max(best, 0)].push_back(h);
    }
    return pieces;
}

bool paper_not_once(const std::vector<std::vector<Vec2>>& loops, double min_share) {
    // Up to kProbes edges per loop, spread along it; a loop is wrong when the probes beside more
    // than half of their length see another winding than 1 (a probe between the two edges of
    // a spike where the outline runs back along itself sees 0 or 2: a few such edges do not
    // count). Loops of under min_share of the loops' area, or of next to no area for their
    // length (a one-face sliver part), are not tested.
    constexpr size_t kProbes = 64;
    std::vector<double> area(loops.size());
    double all = 0.0;
    for (size_t k = 0; k < loops.size(); ++k) all += area[k] = std::abs(signed_area(loops[k]));
    for (size_t k = 0; k < loops.size(); ++k) {
        const std::vector<Vec2>& l = loops[k];
        const size_t n = l.size();
        double perimeter = 0.0;
        for (size_t i = 0; i < n; ++i) perimeter += (l[(i + 1) % n] - l[i]).norm();
        if (n < 3 || area[k] <= min_share * all || area[k] <= 1e-6 * perimeter * perimeter)
            continue;
        const size_t step = std::max<size_t>(1, n / kProbes);
        double bad = 0.0, tested = 0.0;
        for (size_t i = 0; i < n; i += step) {
            const Vec2 d = l[(i + 1) % n] - l[i];
            const double len = d.norm();
            if (len == 0.0) continue;
            const Vec2 probe = 0.5 * (l[i] + l[(i + 1) % n]) + 1e-4 * Vec2(-d.y(), d.x());
            tested += len;
            if (winding_number(loops, probe) != 1) bad += len;
        }
        if (bad > 0.5 * tested) return true;
    }
    return false;
}

std::vector<std::vector<int>> printed_pieces(const std::vector<std::vector<Vec2>>& loops) {
    std::vector<std::vector<int>> groups = paper_pieces(loops);
    if (groups.empty() ||
        (groups.size() > 1 && (find_crossing(loops, true) || paper_not_once(loops)))) {
        groups.assign(1, {});
        for (size_t l = 0; l < loops.size(); ++l) groups[0].push_back(static_cast<int>(l));
    }
    return groups;
}

double total_signed_area(const std::vector<std::vector<Vec2>>& loops) {
    double a = 0.0;
    for (const std::vector<Vec2>& l : loops) a += signed_area(l);
    return a;
}

}  // namespace papercraft
