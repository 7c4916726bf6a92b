#pragma once
/// Stage 3 (paper §4, DESIGN §6): boundary refinement. The segmentation is fixed; all surfaces
/// are refit jointly so that neighbouring surfaces meet near the mesh boundary between their
/// parts (paper eq. 7), with more weight on flat boundaries (eq. 8).

#include "papercraft/core/mesh.hpp"
#include "papercraft/core/progress.hpp"
#include "papercraft/core/topology.hpp"
#include "papercraft/preprocess/symmetry.hpp"
#include "papercraft/segment/segmentation.hpp"

namespace papercraft {

struct RefineOptions {
    double lambda = 5.0;     ///< normal weight λ of eq. 5, ≥ 0
    double beta_step = 0.1;  ///< β grows by this per round from 0 (paper: 0.1), (0, 10]
    int max_rounds = 10;     ///< rounds at most (paper: 10–20), [0, 200]
    /// Stop when the mean boundary gap is below this fraction of L. [0, 1]
    double target_gap = 1e-4;
    /// A round that raises the RMS vertex error above this factor of its value before the
    /// refinement is undone and tried again with half the β step, twice, before the stage
    /// ends. [1, 10]
    double max_rms_growth = 1.1;
    double flat_epsilon = 0.05;  ///< ε of the flat-boundary weight 1/(|n_i × n_k| + ε), (0, 1]
    int max_faces_per_part = 250;         ///< fit-term faces per part (deterministic subsample), ≥ 16
    int max_vertices_per_boundary = 80;   ///< gap residuals per neighbouring pair, ≥ 4
    int threads = 1;                      ///< Ceres threads (results do not depend on it), ≥ 1
    ProgressCallback progress;

    /// Throws InvalidOptionError.
    void validate() const;
};

/// Gap between neighbouring surfaces over the boundary vertices: ProjError(u) = |u_i −
/// Proj_i(u_k)| with u_i = Proj_i(u), u_k = Proj_k(u), for every vertex u on the boundary of
/// two parts i and k (each pair at vertices where more meet). Absolute units.
/// Beside it, the distance from u to the intersection of the two surfaces, linearised at u (the
/// refinement's gap residual, with ε = flat_epsilon): how far the seam must run from the mesh
/// boundary to lie on both surfaces.
struct BoundaryGap {
    double mean = 0.0;
    double max = 0.0;
    double to_intersection_mean = 0.0;
    double to_intersection_max = 0.0;
    int vertices = 0;
};

BoundaryGap boundary_gap(const TriMesh& mesh, const MeshTopology& topology,
                         const Segmentation& segmentation, double flat_epsilon = 0.05);

struct RefineResult {
    Segmentation segmentation;  ///< the same parts with moved surfaces and updated errors
    BoundaryGap gap_before;
    BoundaryGap gap_after;
    double rms_before = 0.0;  ///< RMS vertex error over vertex–part incidences, absolute
    double rms_after = 0.0;
    int rounds = 0;  ///< rounds kept
    /// The λ of the fit residuals used: options.lambda, or 0 when no round could be kept with
    /// it and plain vertex residuals (λ = 0) kept some.
    double lambda = 0.0;
    double final_beta = 0.0;
    double seconds = 0.0;
};

/// A mirrored segmentation (segment_mirrored): the mesh is its own mirror image in `plane`, and
/// `twin[p]` is the part whose surface part p is the reflection of, p itself for a part of the
/// half and for a part across the plane. The refinement then solves for those parts' surfaces
/// only, each other part held to its twin's reflection all along, and each pair of mirror-image
/// terms counted once, twice weighted: the same optimum as the whole problem's over symmetric
/// kits, at about half the cost. Parts across the plane stay free (enforce_symmetry makes them
/// symmetric afterwards).
struct RefineMirror {
    SymmetryPlane plane;
    std::vector<int> twin;
};

/// Runs the refinement. Plane parts stay planes and cylinders cylinders; cones keep
/// θ ∈ (0, π/2). Throws InvalidOptionError.
RefineResult refine_boundaries(const TriMesh& mesh, const MeshTopology& topology,
                               const Segmentation& segmentation, const RefineOptions& options = {},
                               const RefineMirror* mirror = nullptr);

}  // namespace papercraft
