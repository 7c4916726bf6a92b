#pragma once
/// Small helpers shared by the surface sources: exact sin/cos at the canonical angles and a
/// deterministic orthonormal frame about an axis. Private to surface/.

#include <cmath>
#include <numbers>

#include "papercraft/core/mesh.hpp"

namespace papercraft::detail {

struct SinCos {
    double s;
    double c;
};

/// sin and cos of θ, exactly (0, 1) at θ = 0 and (1, 0) at the double nearest π/2.
inline SinCos sin_cos(double theta) {
    if (theta == 0.0) return {0.0, 1.0};
    if (theta == std::numbers::pi / 2) return {1.0, 0.0};
    return {std::sin(theta), std::cos(theta)};
}

/// A unit vector orthogonal to the unit vector n, a fixed function of n: the coordinate axis
/// least aligned with n, made orthogonal to it. Discontinuous where two components of n tie in
/// magnitude, which is harmless: callers only need it to be deterministic.
inline Vec3 perpendicular(const Vec3& n) {
    const Vec3 a = n.cwiseAbs();
    Vec3 e = Vec3::Zero();
    if (a.x() <= a.y() && a.x() <= a.z())
        e.x() = 1.0;
    else if (a.y() <= a.z())
        e.y() = 1.0;
    else
        e.z() = 1.0;
    const Vec3 p = e - e.dot(n) * n;
    return p / p.norm();
}

}  // namespace papercraft::detail
