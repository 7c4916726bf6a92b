#pragma once
/// A seam's print reshaped on one part's surface to a given length, and the two prints of a
/// seam evened out so (seams.cpp), for its tests: private to seams/.

#include <array>
#include <functional>
#include <optional>
#include <vector>

#include "papercraft/core/mesh.hpp"
#include "papercraft/seams/seams.hpp"
#include "papercraft/surface/conic.hpp"

namespace papercraft::detail {

/// The curve `pts` (a ring when `ring`) reshaped on `conic` so that its print is `target`
/// long, rolled back onto the surface. Its print's offsets from the straight line through its
/// printed ends are scaled: down, it shortens towards that line; up, it lengthens. A ring that
/// closes on the print is scaled about its centroid instead (an open curve whose ends meet,
/// about its ends). An open print too straight to be lengthened so (its offsets would have to
/// grow over nine times) gets a bump instead: a half sine wave across the straight line, on the
/// side its offsets lean to, up to half the line's length high. The ends of an open curve stay
/// where they are; with `held` > 0 the change fades in smoothly over that fraction of the
/// length from each end of an open curve, which leaves its ends as the curve does. nullopt
/// where no such shape prints `target` (shorter than the straight line), where the reshaped
/// print crosses itself, or where it does not roll back onto the surface (round a cone's apex).
std::optional<std::vector<Vec3>> reshaped_print(const Conic& conic, const std::vector<Vec3>& pts,
                                                bool ring, double target, double held = 0.0);

/// How many times a print of a seam on its side 0 (part_a) or 1 (part_b) crosses each of that
/// part's other edges, in one order for one side.
using PrintCrossings = std::function<std::vector<int>(int side, const std::vector<Vec3>& print)>;

/// How many times the developed print `flat` (open) crosses each of `others` (its part's other
/// edges, developed on the same chart, open), with its ends moved onto an end of another edge
/// within `tolerance` first: two edges from a shared branch point then touch there (not a
/// crossing) instead of crossing or not by rounding.
std::vector<int> crossings_with_shared_ends(std::vector<Vec2> flat,
                                            const std::vector<std::vector<Vec2>>& others,
                                            double tolerance);

/// Where seam `s`'s curve prints more than `tolerance` (relative) longer on one of its
/// surfaces `a`, `b` than on the other, both prints reshaped (reshaped_print) to one length:
/// of the curve's own length (within the two prints), the nearer print's, the other print's,
/// and a half, a quarter and three quarters of the way from the shorter to the longer, the one
/// that moves the prints least (the largest distance between a reshaped print and the one it
/// replaces; the first on ties), among those where neither reshaped print crosses one of its part's
/// other edges more often than the seam's curve does (`crossings`; where one does, it is reshaped
/// again with its ends held) nor lies farther than `reach[side]` from the print it replaces. Sets
/// s.prints (empty: the side prints s.points) and s.print_moved; leaves both empty where no length
/// does.
void even_out_prints(Seam& s, const Conic& a, const Conic& b, double tolerance,
                     const std::array<double, 2>& reach, const PrintCrossings& crossings);

}  // namespace papercraft::detail
