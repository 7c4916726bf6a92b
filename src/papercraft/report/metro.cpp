// Metro-style sampling distance. Samples from sample_surface (core/geometry): every vertex,
// plus points uniform by area on a low-discrepancy sequence, deterministic. Closest points come
// from a small bounding-volume hierarchy (TriangleTree, below).
//
// The vertices count in the maximum only. RMS and mean estimate area integrals, and vertices
// are not spread by area: the paper model is dense where it is far from the input (rings of
// vertices round a cone's apex), so counting them made the model-to-input RMS of bunny.obj
// depend on the sample count (0.0165 with 200 000 samples, 0.0132 with 10⁶, heading for the
// area value 0.0120), where the area samples alone agree to 0.1 % from 20 000 samples on.
#include "papercraft/report/metro.hpp"

#include <tbb/parallel_for.h>

#include <algorithm>
#include <array>
#include <cmath>
#include <vector>

#include "papercraft/core/error.hpp"
#include "papercraft/core/geometry.hpp"

namespace papercraft {

void MetroOptions::validate() const {
    if (samples < 1000 || samples > 100'000'000)
        throw InvalidOptionError("metro samples must be in [1000, 1e8]");
}

namespace {

// Squared distance from p to the triangle abc (Ericson, Real-Time Collision Detection 5.1.5:
// the Voronoi region of p, then the closest point there).
double point_triangle_distance2(const Vec3& p, const Vec3& a, const Vec3& b, const Vec3& c) {
    const Vec3 ab = b - a, ac = c - a, ap = p - a;
    const double d1 = ab.dot(ap), d2 = ac.dot(ap);
    if (d1 <= 0 && d2 <= 0) return ap.squaredNorm();
    const Vec3 bp = p - b;
    const double d3 = ab.dot(bp), d4 = ac.dot(bp);
    if (d3 >= 0 && d4 <= d3) return bp.squaredNorm();
    const double vc = d1 * d4 - d3 * d2;
    if (vc <= 0 && d1 >= 0 && d3 <= 0) return (ap - d1 / (d1 - d3) * ab).squaredNorm();
    const Vec3 cp = p - c;
    const double d5 = ab.dot(cp), d6 = ac.dot(cp);
    if (d6 >= 0 && d5 <= d6) return cp.squaredNorm();
    const double vb = d5 * d2 - d1 * d6;
    if (vb <= 0 && d2 >= 0 && d6 <= 0) return (ap - d2 / (d2 - d6) * ac).squaredNorm();
    const double va = d3 * d6 - d5 * d4;
    if (va <= 0 && (d4 - d3) >= 0 && (d5 - d6) >= 0)
        return (bp - (d4 - d3) / ((d4 - d3) + (d5 - d6)) * (c - b)).squaredNorm();
    const double denom = 1.0 / (va + vb + vc);
    return (ap - ab * (vb * denom) - ac * (vc * denom)).squaredNorm();
}

// A bounding-volume hierarchy of triangles for closest-point distances: boxes split at the
// median centroid along their longest side, down to kLeaf triangles. A query visits the
// nearer child first and skips a box no nearer than the best distance so far, so the answer
// is the least squared distance over all triangles whatever the visiting order (the same bits
// on every run and thread count). It replaces CGAL's AABB tree here: that tree visits children
// in a fixed order, and points far from the other surface (an input the model does not cover)
// cost it many boxes; this is 3–6× faster on the shared meshes.
class TriangleTree {
  public:
    explicit TriangleTree(std::vector<std::array<Vec3, 3>> triangles)
        : tri_(std::move(triangles)) {
        std::vector<int> order(tri_.size());
        for (size_t i = 0; i < order.size(); ++i) order[i] = static_cast<int>(i);
        std::vector<Vec3> centroid(tri_.size());
        for (size_t i = 0; i < tri_.size(); ++i)
            centroid[i] = (tri_[i][0] + tri_[i][1] + tri_[i][2]) / 3.0;
        nodes_.reserve(4 * tri_.size() / kLeaf + 2);
        nodes_.emplace_back();
        build(0, order, centroid, 0, static_cast<int>(order.size()));
        std::vector<std::array<Vec3, 3>> sorted(tri_.size());
        for (size_t i = 0; i < order.size(); ++i) sorted[i] = tri_[order[i]];
        tri_ = std::move(sorted);
    }

    /// Least squared distance from p to a triangle; `hint` (a triangle index, updated to the
    /// closest) gives the first bound.
    double distance2(const Vec3& p, int& hint) const {
        double best = point_triangle_distance2(p, tri_[hint][0], tri_[hint][1], tri_[hint][2]);
        int stack[64];
        int top = 0;
        stack[top++] = 0;
        while (top > 0) {
            const Node& n = nodes_[stack[--top]];
            if (box_distance2(n, p) >= best) continue;
            if (n.count > 0) {
                for (int i = n.first; i < n.first + n.count; ++i) {
                    const double d = point_triangle_distance2(p, tri_[i][0], tri_[i][1], tri_[i][2]);
                    if (d < best) best = d, hint = i;
                }
                continue;
            }
            const int l = n.first, r = n.first + 1;
            const double dl = box_distance2(nodes_[l], p), dr = box_distance2(nodes_[r], p);
            // Push the farther first so the nearer is visited first.
            if (dl < dr) {
                if (dr < best) stack[top++] = r;
                if (dl < best) stack[top++] = l;
            } else {
                if (dl < best) stack[top++] = l;
                if (dr < best) stack[top++] = r;
            }
        }
        return best;
    }

  private:
    static constexpr int kLeaf = 4;
    struct Node {
        Vec3 lo, hi;
        int first = 0;  // leaf: first triangle; inner: left child (right = first + 1)
        int count = 0;  // triangles in a leaf, 0 for an inner node
    };

    static double box_distance2(const Node& n, const Vec3& p) {
        const Vec3 d = (n.lo - p).cwiseMax(p - n.hi).cwiseMax(0.0);
        return d.squaredNorm();
    }

    void build(int id, std::vector<int>& order, const std::vector<Vec3>& centroid, int begin,
               int end) {
        Vec3 lo = tri_[order[begin]][0], hi = lo, clo = centroid[order[begin]], chi = clo;
        for (int i = begin; i < end; ++i) {
            for (const Vec3& v : tri_[order[i]]) lo = lo.cwiseMin(v), hi = hi.cwiseMax(v);
            clo = clo.cwiseMin(centroid[order[i]]);
            chi = chi.cwiseMax(centroid[order[i]]);
        }
        nodes_[id].lo = lo;
        nodes_[id].hi = hi;
        if (end - begin <= kLeaf) {
            nodes_[id].first = begin;
            nodes_[id].count = end - begin;
            return;
        }
        // Median splits keep the depth below log2(n / kLeaf) + 2, far under the query's stack.
        int axis = 0;
        (chi - clo).maxCoeff(&axis);
        const int mid = begin + (end - begin) / 2;
        std::nth_element(order.begin() + begin, order.begin() + mid, order.begin() + end,
                         [&](int a, int b) {
                             const double ca = centroid[a][axis], cb = centroid[b][axis];
                             return ca < cb || (ca == cb && a < b);
                         });
        const int left = static_cast<int>(nodes_.size());
        nodes_.emplace_back();  // the children are adjacent: left, then right
        nodes_.emplace_back();
        nodes_[id].first = left;
        build(left, order, centroid, begin, mid);
        build(left + 1, order, centroid, mid, end);
    }

    std::vector<std::array<Vec3, 3>> tri_;
    std::vector<Node> nodes_;
};

}  // namespace

OneSidedDistance one_sided_distance(const TriMesh& from, const TriMesh& to,
                                    const MetroOptions& options) {
    options.validate();
    std::vector<std::array<Vec3, 3>> triangles;
    triangles.reserve(to.F.size());
    for (int f = 0; f < to.num_faces(); ++f) {
        if (!(face_area(to, f) > 0.0)) continue;
        const Face& t = to.F[f];
        triangles.push_back({to.V[t[0]], to.V[t[1]], to.V[t[2]]});
    }
    if (triangles.empty() || !(surface_area(from) > 0.0))
        throw InvalidInputError("distance measure: a surface has no face of positive area");
    const TriangleTree tree(std::move(triangles));

    const std::vector<Vec3> samples = sample_surface(from, options.samples);
    // sample_surface puts the vertices a face uses first, in order.
    std::vector<bool> used(from.V.size(), false);
    for (const Face& t : from.F)
        for (int v : t) used[v] = true;
    const size_t vertices = static_cast<size_t>(std::count(used.begin(), used.end(), true));
    PAPERCRAFT_ASSERT(samples.size() > vertices, "sample_surface gave no area sample");
    // Fixed blocks of consecutive samples (near each other: sample_surface goes face by face),
    // each query starting from the previous one's closest triangle.
    std::vector<double> d2(samples.size());
    constexpr size_t kBlock = 256;
    tbb::parallel_for(size_t{0}, (samples.size() + kBlock - 1) / kBlock, [&](size_t b) {
        int hint = 0;
        for (size_t i = b * kBlock; i < std::min(samples.size(), (b + 1) * kBlock); ++i)
            d2[i] = tree.distance2(samples[i], hint);
    });
    OneSidedDistance out;
    double sum = 0.0, sum2 = 0.0;
    for (size_t i = 0; i < d2.size(); ++i) {
        const double d = std::sqrt(d2[i]);
        out.max = std::max(out.max, d);
        if (i < vertices) continue;
        sum += d;
        sum2 += d2[i];
    }
    out.vertices = static_cast<long long>(vertices);
    out.samples = static_cast<long long>(samples.size() - vertices);
    out.mean = sum / static_cast<double>(out.samples);
    out.rms = std::sqrt(sum2 / static_cast<double>(out.samples));
    return out;
}

SurfaceDistance metro_distance(const TriMesh& a, const TriMesh& b, const MetroOptions& options) {
    SurfaceDistance d;
    d.a_to_b = one_sided_distance(a, b, options);
    d.b_to_a = one_sided_distance(b, a, options);
    d.rms = std::max(d.a_to_b.rms, d.b_to_a.rms);
    d.mean = std::max(d.a_to_b.mean, d.b_to_a.mean);
    d.hausdorff = std::max(d.a_to_b.max, d.b_to_a.max);
    return d;
}

}  // namespace papercraft
