#pragma once
/// Constrained Delaunay triangulation of a flat outline (CGAL) with interior lattice points, so
/// that every triangle is small enough to follow its curved surface once rolled onto it.

#include <array>
#include <functional>
#include <optional>
#include <vector>

#include "papercraft/core/mesh.hpp"

namespace papercraft {

struct FlatTriangulation {
    std::vector<Vec2> vertices;
    std::vector<std::array<int, 3>> triangles;  ///< counter-clockwise
    bool crossing = false;  ///< the outline crosses itself: nothing was triangulated
    bool budget_reached = false;  ///< the lattice was coarsened to stay within max_vertices
};

/// Finer triangles near a cone's apex: the local spacing is per_radius·ρ at distance ρ from
/// `apex` (flat coordinates), never below per_radius·min_radius.
struct ApexGrading {
    Vec2 apex = Vec2::Zero();
    double per_radius = 0.1;
    double min_radius = 0.0;
};

/// Triangulates the region bounded by `loops` (outer boundary and holes, any orientation; the
/// region is where the nesting level is odd) with edges of at most about `max_edge`: outline
/// pieces longer than 0.8·max_edge are split, and interior points lie on a triangular lattice of
/// that spacing, with `grading` on rings around the apex where that is finer (all coarser, and
/// `budget_reached`, if they would exceed `max_vertices` vertices).
/// Then, while `split` (if given) asks for it, up to four times: the midpoints of the interior
/// edges it names are added (the Delaunay edges from the outline to the lattice can be longer
/// than the spacing).
/// Outline vertices are kept; vertices are shared between triangles. Never throws: a crossing
/// outline returns no triangle and `crossing`. With `may_touch` (the caller knows the outline
/// does not cross itself), an outline whose loops only touch (an edge through a vertex, which
/// the strict triangulation refuses as a crossing) is triangulated with its constraints split
/// where they meet.
FlatTriangulation triangulate_outline(
    const std::vector<std::vector<Vec2>>& loops, double max_edge,
    const std::optional<ApexGrading>& grading = std::nullopt, size_t max_vertices = 20000,
    const std::function<bool(const Vec2&, const Vec2&)>& split = {}, bool may_touch = false);

}  // namespace papercraft
