#pragma once
/// Closest points on a triangle mesh: a bounding-volume hierarchy of its faces. One structure
/// for every closest-point query of the program (the distance measure, the symmetry search).

#include <array>
#include <vector>

#include "papercraft/core/mesh.hpp"

namespace papercraft {

/// Closest point of a triangle to p (Ericson, Real-Time Collision Detection 5.1.5: the Voronoi
/// region of p, then the closest point there).
Vec3 closest_point_on_triangle(const Vec3& p, const Vec3& a, const Vec3& b, const Vec3& c);

/// A bounding-volume hierarchy of a mesh's faces of positive area: boxes split at the median
/// centroid along their longest side, down to `leaf_size` triangles. A query visits the nearer
/// child first and skips a box farther than the best distance so far, so the answer is the
/// closest point over all faces whatever the visiting order: the least squared distance, and
/// on a tie (a point closest to a vertex or an edge that several faces share) the face of
/// lowest index. So a hit does not depend on the tree, the hint, the run or the threads. It
/// replaced CGAL's AABB tree: that tree visits children in a fixed order, and points far from
/// the surface cost it many boxes; this is 3–6× faster on the shared meshes.
class TriangleTree {
  public:
    /// Leaves of up to 2 triangles: bunny.obj's distance measure (a paper model of 66 000
    /// triangles) 119 → 103 ms on one thread against 4 (session 14, bench_segment BM_Metric).
    static constexpr int kDefaultLeafSize = 2;
    /// Throws InvalidInputError if no face has positive area or leaf_size < 1.
    explicit TriangleTree(const TriMesh& mesh, int leaf_size = kDefaultLeafSize);

    struct Hit {
        Vec3 point = Vec3::Zero();  ///< closest point of the surface
        int face = -1;              ///< mesh face it lies on
        double distance2 = 0.0;     ///< squared distance from the query
    };
    /// The closest point of the surface to p. `hint` (an index into the tree's triangles, 0 to
    /// start; updated to the closest) gives the first bound: consecutive queries near each
    /// other are faster with it. Thread-safe (const) with one hint per thread.
    Hit closest(const Vec3& p, int& hint) const;
    Hit closest(const Vec3& p) const {
        int hint = 0;
        return closest(p, hint);
    }
    /// True if some point of the surface lies within sqrt(distance2) of p (squared distances
    /// compared, as closest() computes them). Stops at the first triangle found, the hint's
    /// first (updated to it), so it is much cheaper than closest() when the answer is yes.
    bool within(const Vec3& p, double distance2, int& hint) const;

  private:
    int leaf_size_ = kDefaultLeafSize;
    struct Node {
        Vec3 lo, hi;
        int first = 0;  // leaf: first triangle; inner: left child (right = first + 1)
        int count = 0;  // triangles in a leaf, 0 for an inner node
    };
    static double box_distance2(const Node& n, const Vec3& p);
    void build(int id, const TriMesh& mesh, std::vector<int>& order,
               const std::vector<Vec3>& centroid, int begin, int end);

    std::vector<std::array<Vec3, 3>> tri_;
    std::vector<int> face_;  ///< mesh face of every triangle
    std::vector<Node> nodes_;
};

}  // namespace papercraft
