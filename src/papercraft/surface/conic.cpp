// Conic evaluation. Everything is written in the axis frame (h along n, w orthogonal to it)
// and the (r, h) half-plane picture of DESIGN §2: the surface is the half-line
// r·sinθ + h·cosθ = d, r ≥ 0, so the closest point of x is its foot on that line unless the
// foot has r < 0, in which case it is the apex (the end of the half-line). The generator on
// the opposite side of the axis is never closer (reflecting x across the axis only moves it
// away from the half-line), so this is the exact closest point of the one-nappe cone.
//
// sin and cos of θ are taken exactly as (0, 1) and (1, 0) at θ = 0 and θ = π/2 (the double
// nearest π/2), so planes and cylinders built by the factories evaluate without a stray 1e-17.
#include "papercraft/surface/conic.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <numbers>
#include <string>

#include "papercraft/core/error.hpp"
#include "papercraft/surface/detail/frame.hpp"

namespace papercraft {

namespace {

constexpr double kHalfPi = std::numbers::pi / 2;

bool finite(const Vec3& v) { return v.allFinite(); }

Vec3 unit_or_throw(const Vec3& v, const char* what) {
    const double n = v.norm();
    if (!finite(v) || !(n > 0.0) || !std::isfinite(n))
        throw InvalidInputError(std::string("Conic: ") + what +
                                " must be a finite non-zero vector");
    return v / n;
}

}  // namespace

const char* to_string(SurfaceKind kind) {
    switch (kind) {
        case SurfaceKind::Plane:
            return "plane";
        case SurfaceKind::Cylinder:
            return "cylinder";
        case SurfaceKind::Cone:
            return "cone";
    }
    return "unknown";
}

Conic Conic::plane(const Vec3& normal, const Vec3& point) {
    if (!finite(point)) throw InvalidInputError("Conic::plane: point must be finite");
    Conic k;
    k.axis = unit_or_throw(normal, "plane normal");
    k.center = point;
    k.offset = 0.0;
    k.angle = 0.0;
    return k;
}

Conic Conic::cylinder(const Vec3& axis, const Vec3& point_on_axis, double radius) {
    if (!finite(point_on_axis) || !std::isfinite(radius) || radius < 0.0)
        throw InvalidInputError(
            "Conic::cylinder: the point must be finite and the radius finite and >= 0");
    Conic k;
    k.axis = unit_or_throw(axis, "cylinder axis");
    k.center = point_on_axis;
    k.offset = radius;
    k.angle = kHalfPi;
    return k;
}

Conic Conic::cone(const Vec3& axis, const Vec3& apex, double half_angle) {
    if (!finite(apex) || !std::isfinite(half_angle) || !(half_angle > 0.0) ||
        !(half_angle < kHalfPi))
        throw InvalidInputError(
            "Conic::cone: the apex must be finite and the half-angle in (0, pi/2) radians");
    Conic k;
    k.axis = -unit_or_throw(axis, "cone axis");
    k.center = apex;
    k.offset = 0.0;
    k.angle = kHalfPi - half_angle;
    return k;
}

double Conic::signed_distance(const Vec3& x) const { return detail::ConicEvaluator(*this).s(x); }

Vec3 Conic::normal_at(const Vec3& x) const { return detail::ConicEvaluator(*this).normal(x); }

Vec3 Conic::project(const Vec3& x) const {
    const detail::SinCos t = detail::sin_cos(angle);
    const detail::AxisCoords a = detail::axis_coords(x - center, axis);
    const double r = a.r, h = a.h;
    const Vec3 rhat = r > 0.0 ? Vec3(a.w / r) : reference_direction();
    const double s = r * t.s + h * t.c - offset;
    // Foot point in the (r, h) half-plane.
    const double rf = r - s * t.s;
    const double hf = h - s * t.c;
    if (rf < 0.0 && t.c > 0.0) {
        // Past the apex (only possible for a cone or a plane-like θ > 0): the apex.
        return center + (offset / t.c) * axis;
    }
    return center + hf * axis + std::max(rf, 0.0) * rhat;
}

SurfaceKind Conic::kind() const {
    if (angle <= kKindTolerance) return SurfaceKind::Plane;
    if (angle >= kHalfPi - kKindTolerance) return SurfaceKind::Cylinder;
    return SurfaceKind::Cone;
}

std::optional<Vec3> Conic::apex() const {
    if (kind() != SurfaceKind::Cone) return std::nullopt;
    return Vec3(center + (offset / std::cos(angle)) * axis);
}

double Conic::half_angle() const { return kHalfPi - angle; }

double Conic::radius() const {
    const detail::SinCos t = detail::sin_cos(angle);
    if (t.s == 0.0) return std::numeric_limits<double>::infinity();
    return offset / t.s;
}

Vec3 Conic::reference_direction() const { return detail::perpendicular(axis); }

void Conic::fix_gauge(const Vec3& centroid) {
    const detail::SinCos t = detail::sin_cos(angle);
    if (t.s == 0.0) {
        // Plane: s(x) = <x − c, n> − d, so c may move anywhere.
        offset += (center - centroid).dot(axis);
        center = centroid;
        return;
    }
    const double shift = (centroid - center).dot(axis);
    center += shift * axis;
    offset -= shift * t.c;
}

void Conic::canonicalize() {
    if (!finite(center) || !std::isfinite(offset) || !std::isfinite(angle))
        throw InvalidInputError("Conic::canonicalize: the conic has non-finite fields");
    axis = unit_or_throw(axis, "axis");
    double a = std::remainder(angle, 2.0 * std::numbers::pi);  // [−π, π]
    if (a < 0.0) {
        // s' = −s: same surface, other side positive.
        a = -a;
        axis = -axis;
        offset = -offset;
    }
    if (a > kHalfPi) {
        a = std::numbers::pi - a;
        axis = -axis;
    }
    angle = a;
}

}  // namespace papercraft
