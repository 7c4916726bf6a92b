#pragma once

#include <vector>
/// Geometric helpers on triangles and meshes.

#include "papercraft/core/mesh.hpp"

namespace papercraft {

/// Unnormalised normal (a−b)×(c−b) convention: (b−a)×(c−a); its norm is twice the area.
Vec3 face_cross(const TriMesh& mesh, int f);
/// Unit normal of face f; zero for a degenerate face.
Vec3 face_normal(const TriMesh& mesh, int f);
/// Area of face f.
double face_area(const TriMesh& mesh, int f);
/// Centroid of face f.
Vec3 face_centroid(const TriMesh& mesh, int f);
/// Bounding box of the vertices referenced by faces (all vertices if there are no faces).
BoundingBox bounding_box(const TriMesh& mesh);
/// Total surface area.
double surface_area(const TriMesh& mesh);
/// Points of a surface for distance measures (Metro's sampling): every vertex that a face uses,
/// plus about `target` points spread uniformly by area (each face gets its area's share,
/// fractions carried to the next face, placed on the R2 low-discrepancy sequence folded into
/// the triangle). Deterministic.
std::vector<Vec3> sample_surface(const TriMesh& mesh, long long target);

}  // namespace papercraft
