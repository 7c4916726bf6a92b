#pragma once
/// Distance between two surfaces the way Metro measures it (Cignoni et al. 1998): points
/// sampled uniformly by area on one surface, their distance to the closest point of the other,
/// in both directions (DESIGN §10). RMS and mean are area averages (Metro's integral over the
/// surface divided by its area), so they come from the area samples only; the maximum also
/// takes every vertex.

#include <vector>

#include "papercraft/core/geometry.hpp"  // sample_surface
#include "papercraft/core/mesh.hpp"

namespace papercraft {

struct MetroOptions {
    /// Area samples on each surface: about this many, spread uniformly by area. The vertices are
    /// measured as well, for the maximum. Range [1000, 1e8]. 50 000 puts the RMS of the shared
    /// bunny, stanford-bunny and fandisk kits within 0.4 % of its value with 10⁶ samples.
    long long samples = 50'000;

    /// Throws InvalidOptionError when out of range.
    void validate() const;
};

/// Distances from the samples of one surface to the other (absolute units).
struct OneSidedDistance {
    double rms = 0.0;           ///< over the area samples
    double mean = 0.0;          ///< over the area samples
    double max = 0.0;           ///< over the area samples and the vertices
    long long samples = 0;      ///< area samples
    long long vertices = 0;     ///< vertices measured (for the maximum)
    /// With face groups (one_sided_distance's `face_group`): per group, `max` over the samples
    /// and vertices on its faces (0 for a group with none).
    std::vector<double> max_by_group;
};

struct SurfaceDistance {
    OneSidedDistance a_to_b;
    OneSidedDistance b_to_a;
    double rms = 0.0;        ///< max of the two one-sided RMS (the conservative two-sided figure)
    double mean = 0.0;       ///< max of the two one-sided means
    double hausdorff = 0.0;  ///< max of the two one-sided maxima
};

/// Samples a and b and measures both directions with an AABB tree (CGAL). Deterministic:
/// samples are placed by a fixed low-discrepancy rule, queries run in parallel into fixed slots.
/// `a_face_group` (optional, a group id ≥ 0 per face of a) gives a_to_b.max_by_group.
/// Throws InvalidInputError if either mesh has no face of positive area.
SurfaceDistance metro_distance(const TriMesh& a, const TriMesh& b, const MetroOptions& options = {},
                               const std::vector<int>* a_face_group = nullptr);

/// The one-sided distance from the samples of `from` to the surface `to`; with `face_group`
/// (a group id ≥ 0 per face of `from`), also the largest distance per group.
OneSidedDistance one_sided_distance(const TriMesh& from, const TriMesh& to,
                                    const MetroOptions& options = {},
                                    const std::vector<int>* face_group = nullptr);

}  // namespace papercraft
