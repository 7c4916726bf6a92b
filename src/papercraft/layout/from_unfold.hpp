#pragma once
/// The layout's input from stage 5a's and stage 4's values (a separate library,
/// papercraft::layout_unfold, so that the layout itself depends on core only).

#include "papercraft/layout/layout.hpp"
#include "papercraft/seams/seams.hpp"
#include "papercraft/unfold/unfold.hpp"

namespace papercraft {

/// Copies the flat parts (part id = FlatPart::part) and the seams' parts; every piece gets the
/// part on the other side of its seam (−1 on the mesh border, the part itself on a ring cut).
LayoutInput layout_input_from(const UnfoldResult& unfolded, const SeamGraph& seams);

}  // namespace papercraft
