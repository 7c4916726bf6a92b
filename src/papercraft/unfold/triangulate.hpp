#pragma once
/// Constrained Delaunay triangulation of a flat outline (CGAL), subdivided until every triangle
/// is small enough to follow its curved surface once rolled onto it.

#include <array>
#include <vector>

#include "papercraft/core/mesh.hpp"

namespace papercraft {

struct FlatTriangulation {
    std::vector<Vec2> vertices;
    std::vector<std::array<int, 3>> triangles;  ///< counter-clockwise
    bool crossing = false;  ///< the outline crosses itself: nothing was triangulated
    bool budget_reached = false;  ///< refinement stopped at max_vertices before meeting the criteria
};

/// Triangulates the region bounded by `loops` (outer boundary and holes, any orientation; the
/// region is where the nesting level is odd), every triangle subdivided until its edges are at
/// most `max_edge` long. Outline vertices are kept; subdivision stops near `max_vertices`
/// triangles (`budget_reached`). Never throws: a crossing outline returns no triangle and
/// `crossing`.
FlatTriangulation triangulate_outline(const std::vector<std::vector<Vec2>>& loops, double max_edge,
                                      size_t max_vertices = 20000);

}  // namespace papercraft
