// Pairing is geometric: the mirror of a branch point joins the mirrored parts and lies nearest
// the reflected position; the mirror of a seam joins the mirrored parts and best matches the
// reflected end points and middle point (closed rings: centroid and length). The pairing must be
// an involution, or nothing is changed.
//
// Direction: part_a walks its seams with the part on the left, seen from outside; a reflection
// swaps left and right. So if the mirror seam's part_a is the mirror of this seam's part_a, it
// runs against the reflected points, otherwise along them.
#include "papercraft/seams/mirror.hpp"

#include <algorithm>
#include <limits>

namespace papercraft {

namespace {

int mapped(const std::vector<int>& part_mirror, int p) { return p < 0 ? -1 : part_mirror[p]; }

Vec3 middle(const std::vector<Vec3>& p) { return p[p.size() / 2]; }

Vec3 centroid(const std::vector<Vec3>& p) {
    Vec3 c = Vec3::Zero();
    for (const Vec3& x : p) c += x;
    return c / static_cast<double>(std::max<size_t>(1, p.size()));
}

}  // namespace

bool mirror_reverses(const SeamGraph& graph, const std::vector<int>& part_mirror,
                     const std::vector<int>& seam_mirror, int seam) {
    return graph.seams[seam_mirror[seam]].part_a == mapped(part_mirror, graph.seams[seam].part_a);
}

std::vector<int> mirror_seams(SeamGraph& graph, const SymmetryPlane& plane,
                              const std::vector<int>& part_mirror) {
    const int nb = static_cast<int>(graph.branches.size());
    const int ns = static_cast<int>(graph.seams.size());
    constexpr double kInf = std::numeric_limits<double>::infinity();

    std::vector<int> bm(nb, -1);
    for (int b = 0; b < nb; ++b) {
        std::vector<int> parts;
        for (int q : graph.branches[b].parts) parts.push_back(mapped(part_mirror, q));
        std::sort(parts.begin(), parts.end());
        const Vec3 x = plane.reflect(graph.branches[b].position);
        double best = kInf;
        for (int c = 0; c < nb; ++c) {
            if (graph.branches[c].parts != parts) continue;
            // On a tie a branch point is its own image: two at one place on the plane (where a
            // hole's border crosses it, beetle.obj) would otherwise both take the first.
            const double d = (graph.branches[c].position - x).norm();
            if (d < best || (c == b && d <= best)) best = d, bm[b] = c;
        }
        if (bm[b] < 0) return {};
    }
    std::vector<int> sm(ns, -1);
    for (int s = 0; s < ns; ++s) {
        const Seam& a = graph.seams[s];
        const int pa = mapped(part_mirror, a.part_a), pb = mapped(part_mirror, a.part_b);
        std::vector<Vec3> r(a.points.size());
        for (size_t k = 0; k < r.size(); ++k) r[k] = plane.reflect(a.points[k]);
        double best = kInf;
        for (int t = 0; t < ns; ++t) {
            const Seam& c = graph.seams[t];
            if (c.closed != a.closed || c.points.empty() || r.empty()) continue;
            if (!((c.part_a == pa && c.part_b == pb) || (c.part_a == pb && c.part_b == pa))) continue;
            double d;
            if (a.closed) {
                d = (centroid(r) - centroid(c.points)).norm() + std::abs(a.length - c.length);
            } else {
                d = std::min((r.front() - c.points.front()).norm() + (r.back() - c.points.back()).norm(),
                             (r.front() - c.points.back()).norm() + (r.back() - c.points.front()).norm()) +
                    (middle(r) - middle(c.points)).norm();
            }
            if (d < best) best = d, sm[s] = t;
        }
        if (sm[s] < 0) return {};
    }
    for (int b = 0; b < nb; ++b)
        if (bm[bm[b]] != b) return {};
    for (int s = 0; s < ns; ++s)
        if (sm[sm[s]] != s) return {};

    // Branch points: on the plane, or the reflection of their twin of lower index.
    for (int b = 0; b < nb; ++b) {
        BranchPoint& p = graph.branches[b];
        if (bm[b] == b) {
            p.position -= plane.signed_distance(p.position) * plane.normal;
        } else if (bm[b] > b) {
            BranchPoint& q = graph.branches[bm[b]];
            q.position = plane.reflect(p.position);
            q.residual = p.residual;
        }
    }
    // Seams: the twin of higher index becomes the reflection of the other.
    for (int s = 0; s < ns; ++s) {
        const int t = sm[s];
        if (t <= s) continue;
        const Seam& a = graph.seams[s];
        Seam& c = graph.seams[t];
        const bool reverse = mirror_reverses(graph, part_mirror, sm, s);
        auto reflected = [&](const std::vector<Vec3>& pts) {
            std::vector<Vec3> r(pts.size());
            for (size_t k = 0; k < r.size(); ++k) r[k] = plane.reflect(pts[k]);
            if (reverse) std::reverse(r.begin(), r.end());
            return r;
        };
        c.points = reflected(a.points);
        c.length = a.length;
        c.pulled_back = a.pulled_back;
        c.replaced = a.replaced;
        const bool same_a = c.part_a == mapped(part_mirror, a.part_a);
        c.residual_a = same_a ? a.residual_a : a.residual_b;
        c.residual_b = same_a ? a.residual_b : a.residual_a;
        c.prints[0] = reflected(a.prints[same_a ? 0 : 1]);
        c.prints[1] = reflected(a.prints[same_a ? 1 : 0]);
        c.print_moved = a.print_moved;
    }
    for (Seam& s : graph.seams) {
        if (s.closed || s.points.size() < 2) continue;
        for (std::vector<Vec3>* pts : {&s.points, &s.prints[0], &s.prints[1]}) {
            if (pts->empty()) continue;
            pts->front() = graph.branches[s.start].position;
            pts->back() = graph.branches[s.end].position;
        }
    }
    return sm;
}

}  // namespace papercraft
