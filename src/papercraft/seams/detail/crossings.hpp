#pragma once
/// Where stage 4's seams cross, on a part's surface, each other beside a branch point or
/// themselves (seams.cpp), for its tests: private to seams/.

#include <vector>

#include "papercraft/seams/seams.hpp"

namespace papercraft::detail {

/// Where two seams leaving a branch point along one part cross just beside it, moves the
/// branch point to the crossing, extends the junction's third seam to it and evens out the
/// three seams' prints (see seams.cpp). `h` the point spacing, `L` the model's size, `tol` the
/// solver's tolerance, all absolute. With `cache`, a corner whose move has exactly the inputs
/// of one made before gets its result. With `split_junctions`, a junction of four parts (or
/// of three and the border) is split into two of three first, and the corner's own moves.
/// Returns the branch points moved.
int remove_branch_lenses(SeamGraph& graph, const Segmentation& seg, double h, double L,
                         double tol, SharedMap<LensKey, LensMove>* cache = nullptr,
                         bool split_junctions = true);

/// Where a part's outline runs over itself round a short seam, its neighbours on the outline
/// crossing beside it: both end at the crossing, the short seam's two branch points move there
/// and the short seam is left a point, for the contraction of short seams (see seams.cpp).
/// `vertex_parts`: the parts round every mesh vertex (−1 for the border); the others as for
/// remove_branch_lenses. Returns the tips moved.
int move_tips(SeamGraph& graph, const Segmentation& seg,
              const std::vector<std::vector<int>>& vertex_parts, double h);

/// Where the seam's print on surface a or b (null for a border seam) crosses itself, cuts the
/// loop between the two crossing edges out of the 3D curve, which then runs through the
/// crossing point, until it crosses itself no more: loops of up to 0.3 of the seam's length
/// (kSmallLoop), the end points kept. Returns the loops cut.
int cut_small_loops(const Conic& a, const Conic* b, std::vector<Vec3>& pts);

/// Where an open curve runs out from one of its ends and back to within `h` of it without
/// crossing itself (a spike), cuts the points between the end and its last such return (within
/// 0.3 of the curve's length from the end, after going more than 2·h away): the curve runs
/// from its end straight to the return. Returns the spikes cut (0, 1 or 2).
int cut_end_spikes(std::vector<Vec3>& pts, double h);

/// Drops the interior points of an open curve nearer one of its ends than `min_gap` (where a
/// solved seam hooks into its branch point), keeping three points at least. Returns the
/// points dropped.
int straighten_ends(std::vector<Vec3>& pts, double min_gap);

}  // namespace papercraft::detail
