#pragma once
/// Mirror symmetry of the unfolding (paper §2 "Pre-processing"): each mirrored part gets the
/// flat outline and paper model of its twin, reflected.

#include <vector>

#include "papercraft/preprocess/symmetry.hpp"
#include "papercraft/unfold/unfold.hpp"

namespace papercraft {

/// For every part p with part_mirror[p] ≠ p that is not `primary`, replaces its FlatPart by
/// its twin's reflected in 2D (x ↦ −x, loops reversed so the outer one stays counter-clockwise;
/// seam pieces mapped by seam_mirror) and its paper-model triangles by the twin's reflected in
/// `plane`; then recomputes the seam lengths, their mismatch and the counts
/// (tally_flat_parts). `seam_mirror` is what mirror_seams() returned for `graph`. The parts it
/// replaces need not have been developed (UnfoldOptions::develop).
void mirror_unfold(UnfoldResult& result, const SeamGraph& graph, const SymmetryPlane& plane,
                   const std::vector<int>& part_mirror, const std::vector<int>& seam_mirror,
                   const std::vector<bool>& primary);

}  // namespace papercraft
