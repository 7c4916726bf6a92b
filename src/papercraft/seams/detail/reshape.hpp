#pragma once
/// A seam's print reshaped on one part's surface to a given length (seams.cpp,
/// even_out_prints), for its tests: private to seams/.

#include <optional>
#include <vector>

#include "papercraft/core/mesh.hpp"
#include "papercraft/surface/conic.hpp"

namespace papercraft::detail {

/// The curve `pts` (a ring when `ring`) reshaped on `conic` so that its print is `target`
/// long, rolled back onto the surface. Its print's offsets from the straight line through its
/// printed ends are scaled: down, it shortens towards that line; up, it lengthens. A ring that
/// closes on the print is scaled about its centroid instead (an open curve whose ends meet,
/// about its ends). An open print too straight to be lengthened so (its offsets would have to
/// grow over nine times) gets a bump instead: a half sine wave across the straight line, on the
/// side its offsets lean to, up to half the line's length high. The ends of an open curve stay
/// where they are. nullopt where no such shape prints `target` (shorter than the straight
/// line), where the reshaped print crosses itself, or where it does not roll back onto the
/// surface (round a cone's apex).
std::optional<std::vector<Vec3>> reshaped_print(const Conic& conic, const std::vector<Vec3>& pts,
                                                bool ring, double target);

}  // namespace papercraft::detail
