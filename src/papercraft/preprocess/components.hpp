#pragma once
/// Meaningful components (paper §2 "Pre-processing"): the mesh split into semantic pieces
/// (limbs, ears, body) by the shape-diameter function (CGAL's Surface_mesh_segmentation), whose
/// boundaries the segmentation then keeps as fixed cuts.

#include <string>
#include <vector>

#include "papercraft/core/mesh.hpp"

namespace papercraft {

struct ComponentsOptions {
    /// Components wanted: −1 = auto (the SDF segmentation with pieces smaller than min_area
    /// merged into a neighbour), N ≥ 1 = the smallest pieces merged until N remain (fewer if the
    /// SDF segmentation finds fewer, or if the mesh has more connected pieces).
    int count = -1;
    /// SDF clusters of the segmentation. Range [2, 15]. (CGAL's default is 5.)
    int clusters = 4;
    /// Graph-cut smoothing λ of the segmentation. Range [0, 1]. CGAL's default 0.26 leaves
    /// spot_low_resolution.obj as one piece; 0.1 separates legs, ears and horns on it and the
    /// fingers of hand_closed.obj.
    double smoothing = 0.1;
    /// In auto mode, pieces below this fraction of the total area are merged into the
    /// neighbour they share the longest boundary with. Range [0, 0.5].
    double min_area = 0.02;

    /// Throws InvalidOptionError when a field is out of range.
    void validate() const;
};

struct ComponentsResult {
    std::vector<int> face_component;  ///< #F component of every face, 0..num_components−1,
                                      ///< numbered by smallest face id; each edge-connected
    int num_components = 0;
    int sdf_segments = 0;             ///< pieces the SDF segmentation returned
    std::vector<double> area_fraction;  ///< per component, of the total area
    std::vector<double> mean_sdf;       ///< per component, area-weighted normalised SDF
    std::string message;               ///< one line: what was found and decided
    double seconds = 0.0;
};

/// Splits an oriented 2-manifold mesh (what repair returns) into meaningful components.
/// Deterministic. Throws InvalidOptionError; InvalidInputError if the mesh has no faces.
ComponentsResult find_components(const TriMesh& mesh, const ComponentsOptions& options = {});

}  // namespace papercraft
