#pragma once
/// Stage 4's lens removal at branch points (seams.cpp), for its tests: private to seams/.

#include <vector>

#include "papercraft/seams/seams.hpp"

namespace papercraft::detail {

/// Where two seams leaving a branch point along one part cross just beside it, moves the
/// branch point to the crossing, extends the junction's third seam to it and evens out the
/// three seams' prints (see seams.cpp). `vertex_parts`: the parts round every mesh vertex (−1
/// for the border); `h` the point spacing, `L` the model's size, `tol` the solver's tolerance,
/// all absolute. Returns the branch points moved.
int remove_branch_lenses(SeamGraph& graph, const Segmentation& seg,
                         const std::vector<std::vector<int>>& vertex_parts, double h, double L,
                         double tol);

}  // namespace papercraft::detail
