// Ear clipping of one polygon face.
//
// The polygon is projected onto the plane through its centroid orthogonal to its Newell normal
// (the area-weighted best-fit normal, well defined for concave and slightly non-planar
// polygons). The projection basis (u, v, n) is right-handed, so the projected polygon runs
// counter-clockwise and a corner is convex when its 2D cross product is positive. An ear is a
// convex corner whose triangle contains no other corner of the remaining polygon; clipping ears
// in order keeps the input winding. When a whole pass finds no ear (self-touching or
// numerically degenerate input) the current corner is clipped anyway, and the work is
// budgeted: a polygon that would take more than ~8·n² point tests is finished as a fan. Zero
// area triangles that come out of degenerate input are left for repair() to drop.
#include <cmath>

#include "papercraft/io/detail/parse.hpp"

namespace papercraft::io_detail {

namespace {

double cross2(const Vec2& a, const Vec2& b, const Vec2& c) {
    return (b.x() - a.x()) * (c.y() - a.y()) - (b.y() - a.y()) * (c.x() - a.x());
}

/// True if p is inside or on the boundary of the counter-clockwise triangle abc.
bool in_triangle(const Vec2& p, const Vec2& a, const Vec2& b, const Vec2& c) {
    return cross2(a, b, p) >= 0.0 && cross2(b, c, p) >= 0.0 && cross2(c, a, p) >= 0.0;
}

void fan(std::span<const int> corners, std::vector<Face>& out) {
    for (size_t i = 1; i + 1 < corners.size(); ++i)
        out.push_back({corners[0], corners[i], corners[i + 1]});
}

}  // namespace

void triangulate_polygon(const std::vector<Vec3>& V, std::span<const int> corners,
                         std::vector<Face>& out) {
    const int n = static_cast<int>(corners.size());
    if (n < 3) return;
    if (n == 3) {
        out.push_back({corners[0], corners[1], corners[2]});
        return;
    }
    if (n > kMaxEarClippingCorners) {
        fan(corners, out);
        return;
    }

    Vec3 centroid = Vec3::Zero();
    for (int c : corners) centroid += V[c];
    centroid /= n;
    Vec3 normal = Vec3::Zero();  // Newell
    for (int i = 0; i < n; ++i) {
        const Vec3 a = V[corners[i]] - centroid;
        const Vec3 b = V[corners[(i + 1) % n]] - centroid;
        normal += a.cross(b);
    }
    const double len = normal.norm();
    if (!(len > 0.0) || !std::isfinite(len)) {
        fan(corners, out);
        return;
    }
    normal /= len;
    const Vec3 helper = std::abs(normal.x()) < 0.9 ? Vec3::UnitX() : Vec3::UnitY();
    const Vec3 u = normal.cross(helper).normalized();
    const Vec3 v = normal.cross(u);
    std::vector<Vec2> q(n);
    for (int i = 0; i < n; ++i) {
        const Vec3 d = V[corners[i]] - centroid;
        q[i] = Vec2(d.dot(u), d.dot(v));
    }

    std::vector<int> prev(n), next(n);
    for (int i = 0; i < n; ++i) {
        prev[i] = (i + n - 1) % n;
        next[i] = (i + 1) % n;
    }
    auto is_ear = [&](int i, long long& budget) {
        const int a = prev[i], c = next[i];
        if (cross2(q[a], q[i], q[c]) <= 0.0) return false;
        for (int j = next[c]; j != a; j = next[j]) {
            --budget;
            const Vec2& p = q[j];
            if (p == q[a] || p == q[i] || p == q[c]) continue;
            if (in_triangle(p, q[a], q[i], q[c])) return false;
        }
        return true;
    };

    long long budget = 8LL * n * n;
    int remaining = n;
    int cur = 0;
    int misses = 0;
    while (remaining > 3) {
        if (budget < 0) {
            std::vector<int> rest;
            for (int k = 0, j = cur; k < remaining; ++k, j = next[j]) rest.push_back(corners[j]);
            fan(rest, out);
            return;
        }
        if (is_ear(cur, budget) || misses >= remaining) {
            out.push_back({corners[prev[cur]], corners[cur], corners[next[cur]]});
            next[prev[cur]] = next[cur];
            prev[next[cur]] = prev[cur];
            cur = prev[cur];  // the corner before the ear may have become an ear
            --remaining;
            misses = 0;
        } else {
            cur = next[cur];
            ++misses;
        }
    }
    out.push_back({corners[prev[cur]], corners[cur], corners[next[cur]]});
}

}  // namespace papercraft::io_detail
