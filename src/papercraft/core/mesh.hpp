#pragma once
/// The indexed triangle mesh every stage reads, and the small geometric value types.

#include <Eigen/Core>
#include <Eigen/Geometry>  // Vec3::cross is defined here, not in Core
#include <array>
#include <cstdint>
#include <vector>

namespace papercraft {

using Vec2 = Eigen::Vector2d;
using Vec3 = Eigen::Vector3d;
using Mat3 = Eigen::Matrix3d;

/// Vertex indices of a triangle, counter-clockwise seen from outside.
using Face = std::array<int, 3>;

/// An indexed triangle mesh: V holds #V positions, F holds #F triangles indexing V.
struct TriMesh {
    std::vector<Vec3> V;
    std::vector<Face> F;

    int num_vertices() const { return static_cast<int>(V.size()); }
    int num_faces() const { return static_cast<int>(F.size()); }
};

/// Axis-aligned bounding box.
struct BoundingBox {
    Vec3 min = Vec3::Constant(0.0);
    Vec3 max = Vec3::Constant(0.0);

    Vec3 extent() const { return max - min; }
    /// Longest side: the model size L every relative length refers to (DESIGN §5).
    double longest_side() const { return extent().maxCoeff(); }
};

}  // namespace papercraft
