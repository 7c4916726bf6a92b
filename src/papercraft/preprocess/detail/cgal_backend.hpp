#pragma once
/// The preprocessing's use of CGAL, behind a CGAL-free interface so that CGAL's headers are
/// compiled in one translation unit only (detail/cgal_backend.cpp): the shape-diameter-function
/// segmentation (Surface_mesh_segmentation).

#include <vector>

#include "papercraft/core/mesh.hpp"

namespace papercraft::detail {

/// What the SDF segmentation returns.
struct SdfSegmentation {
    std::vector<int> face_segment;  ///< #F segment id, segments edge-connected, numbered 0..n−1
    std::vector<double> sdf;        ///< #F normalised SDF value in [0, 1]
    int num_segments = 0;
};

/// CGAL::sdf_values (25 rays in a cone of 2π/3, post-processed) then
/// CGAL::segmentation_from_sdf_values with `clusters` SDF clusters and the graph-cut
/// `smoothing`. `mesh` must be an oriented 2-manifold (what repair returns). Deterministic.
SdfSegmentation sdf_segmentation(const TriMesh& mesh, int clusters, double smoothing);

}  // namespace papercraft::detail
