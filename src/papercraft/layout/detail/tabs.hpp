#pragma once
/// Glue tabs (DESIGN §9): a strip of trapezoids on the outside of a seam edge, one trapezoid per
/// nearly straight stretch of the edge, narrowed or steepened where it would overlap its own
/// part or the part's other tabs. Coordinates: millimetres, y up, the part on the left of the
/// edge's direction (outer loops counter-clockwise, holes clockwise).

#include <limits>
#include <utility>
#include <vector>

#include "papercraft/layout/detail/polygon.hpp"

namespace papercraft::layout_detail {

struct TabParams {
    double width_mm = 6.0;         ///< nominal trapezoid height
    double angle = 0.96;           ///< nominal angle between base and sides, radians
    double max_sagitta_mm = 0.25;  ///< a hinge stays this close to its chord
    double min_hinge_mm = 0.5;     ///< shorter stretches get no trapezoid
};

/// Splits a polyline into consecutive stretches [i, j] (point indices, j > i, each one starting
/// where the previous ended, covering the polyline) whose points all lie within `max_sagitta`
/// of the chord from point i to point j. Greedy, longest first stretch first; a last stretch
/// under half the one before shares their points with it half and half by length (when both
/// halves stay within the sagitta), so no edge ends in a stub too short for a tab. No stretch's
/// chord is longer than `max_chord`.
std::vector<std::pair<int, int>> split_stretches(
    const std::vector<Vec2>& points, double max_sagitta,
    double max_chord = std::numeric_limits<double>::infinity());

/// The longest hinge for the tabs of an edge `length` long folding onto `partner` (the seam's
/// edge as printed on the other part, in one or more pieces): `length` over the partner's count
/// of stretches (split_stretches), so that a straight edge glued to a curved one gets as many
/// trapezoids as the curve would.
double longest_hinge_onto(const std::vector<std::vector<Vec2>>& partner, double length,
                          double max_sagitta);

/// One trapezoid in the part's frame.
struct LocalTab {
    int first = 0, last = 0;  ///< hinge: indices (into the edge's points) of its ends
    Loop polygon;             ///< hinge points first..last, then the outer corners (far, near)
    bool reduced = false;     ///< smaller than nominal
};

/// The strip of one edge.
struct Strip {
    std::vector<LocalTab> tabs;
    int stretches = 0;          ///< trapezoids a full strip would have
    int missing = 0;            ///< stretches left without a trapezoid
    int reduced = 0;            ///< trapezoids made smaller than nominal
    double nominal_area = 0.0;  ///< mm², of the nominal trapezoids
    double area = 0.0;          ///< mm², of the trapezoids made
    /// Fraction of the nominal area kept, 1 when the edge needs no tab area (empty strip).
    double kept() const { return nominal_area > 0.0 ? area / nominal_area : 0.0; }
};

/// Builds the strip along `edge` (points in loop direction, the part on their left), each
/// trapezoid the largest of a fixed list of candidates (height 100/75/50/35 % of the nominal,
/// side angles nominal/30°/18° at each end; on a hinge too short for the slants to leave 35 %,
/// also 75° sides) that overlaps neither `blocked` (the part and its tabs so far) nor the
/// strip's earlier trapezoids. Heights count from the hinge's furthest point out, so a hinge
/// bulging out (a convex curve) does not cut through a low tab. A stretch where every candidate
/// is blocked is halved at its middle point and each half tried alike, down to two halvings.
/// No hinge is longer than `max_hinge` (see longest_hinge_onto()).
Strip build_strip(const std::vector<Vec2>& edge, const Region& blocked, const TabParams& params,
                  double max_hinge = std::numeric_limits<double>::infinity());

}  // namespace papercraft::layout_detail
