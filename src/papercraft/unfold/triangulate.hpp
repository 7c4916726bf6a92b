#pragma once
/// Constrained Delaunay triangulation of a flat outline (CGAL), subdivided until every triangle
/// is small and keeps its edge lengths when rolled onto its surface.

#include <array>
#include <functional>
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
/// region is where the nesting level is odd). Triangles are refined until each edge is at most
/// `max_edge` long and `edge_change(a, b)` — the relative length change of the edge when rolled
/// onto the surface — is at most `max_change` for each of its edges. Outline vertices are kept
/// (constraint edges may be split); subdivision stops near `max_vertices` triangles. Never throws: a crossing outline returns no triangle and
/// `crossing`.
FlatTriangulation triangulate_outline(const std::vector<std::vector<Vec2>>& loops, double max_edge,
                                      double max_change,
                                      const std::function<double(const Vec2&, const Vec2&)>& edge_change,
                                      size_t max_vertices = 20000);

}  // namespace papercraft
