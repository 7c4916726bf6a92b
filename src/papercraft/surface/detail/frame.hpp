#pragma once
/// Small helpers shared by the surface sources: exact sin/cos at the canonical angles and a
/// deterministic orthonormal frame about an axis. Private to surface/.

#include <cmath>
#include <limits>
#include <numbers>

#include "papercraft/core/mesh.hpp"
#include "papercraft/surface/conic.hpp"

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

/// The axis frame of q = x − c: height h, radial part w (orthogonal to n to rounding), r = |w|.
/// A second Gram–Schmidt pass removes the rounding left along n, so w / r is a unit vector
/// orthogonal to n whenever it is used; r at rounding level (a point on the axis) counts as 0.
struct AxisCoords {
    double h;
    Vec3 w;
    double r;
};

inline AxisCoords axis_coords(const Vec3& q, const Vec3& n) {
    AxisCoords a;
    a.h = q.dot(n);
    a.w = q - a.h * n;
    a.w -= a.w.dot(n) * n;
    a.r = a.w.norm();
    if (a.r <= 8.0 * std::numeric_limits<double>::epsilon() * q.norm()) a.r = 0.0;
    return a;
}

/// s and N of a conic with sinθ and cosθ computed once: what Conic's own methods use, so the
/// results are bit-identical to theirs, for loops over many points.
class ConicEvaluator {
  public:
    explicit ConicEvaluator(const Conic& k)
        : n_(k.axis), c_(k.center), d_(k.offset), t_(sin_cos(k.angle)) {}

    double s(const Vec3& x) const {
        const AxisCoords a = axis_coords(x - c_, n_);
        return a.r * t_.s + a.h * t_.c - d_;
    }
    Vec3 normal(const Vec3& x) const {
        const AxisCoords a = axis_coords(x - c_, n_);
        const Vec3 rhat = a.r > 0.0 ? Vec3(a.w / a.r) : perpendicular(n_);
        return rhat * t_.s + n_ * t_.c;
    }

  private:
    Vec3 n_, c_;
    double d_;
    SinCos t_;
};

}  // namespace papercraft::detail
