#pragma once
/// A seam's print reshaped on one part's surface to a given length (seams.cpp, step 8), for
/// its tests: private to seams/.

#include <optional>
#include <vector>

#include "papercraft/core/mesh.hpp"
#include "papercraft/surface/conic.hpp"

namespace papercraft::detail {

/// The curve `pts` (a ring when `ring`) reshaped on `conic` so that its print is `target`
/// long, rolled back onto the surface. Its print is blended, point by point, with the straight
/// line between its printed ends (the point at the same fraction of the length), which
/// shortens it down to that line; blended the other way, away from the line, it lengthens. A
/// ring that closes on the print is scaled about its centroid instead. The ends of an open
/// curve stay where they are. nullopt where no such blend prints `target` (shorter than the
/// straight line, or over eight times as far from it as the print), where the reshaped print
/// crosses itself, or where it does not roll back onto the surface (round a cone's apex).
std::optional<std::vector<Vec3>> reshaped_print(const Conic& conic, const std::vector<Vec3>& pts,
                                                bool ring, double target);

}  // namespace papercraft::detail
