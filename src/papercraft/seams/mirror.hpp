#pragma once
/// Mirror symmetry of the seam graph (paper §2 "Pre-processing"): on a mirror-symmetric
/// segmentation, the seams of one side are made the exact reflections of the other's.

#include <vector>

#include "papercraft/preprocess/symmetry.hpp"
#include "papercraft/seams/seams.hpp"

namespace papercraft {

/// Pairs every seam and branch point of `graph` with its mirror image (by the parts it joins,
/// mapped by `part_mirror`, and the reflected geometry), then makes the pairs exact: branch
/// points on the plane are put on it, the seam of a pair with the higher index gets the
/// reflected points of the other (in its own direction), and every open seam ends exactly at
/// its branch points. Topology is unchanged. Returns the mirror of every seam, or an empty
/// vector (graph unchanged) when the graph is not symmetric enough to be paired.
std::vector<int> mirror_seams(SeamGraph& graph, const SymmetryPlane& plane,
                              const std::vector<int>& part_mirror);

/// True when the mirror of `seam` runs against the reflection of seam's points.
bool mirror_reverses(const SeamGraph& graph, const std::vector<int>& part_mirror,
                     const std::vector<int>& seam_mirror, int seam);

}  // namespace papercraft
