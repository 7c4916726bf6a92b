// Development maps. All three are written in the axis frame (e1, e2, n) of the conic, e1 its
// reference_direction(), so the angle φ of a point is atan2(<x − c, e2>, <x − c, e1>).
//
// Cone numerics. A point of the surface is (r, h) = (0, a) + ρ·(cosθ, −sinθ) in the (r, h)
// half-plane, a = d / cosθ the apex height and ρ the distance from the apex. Near a cylinder
// a and ρ are huge (~ R / cosθ) while the part is small, so ρ is never formed from a
// difference of large numbers: everything is measured from a reference generator point
// (r_ref, h_ref) at distance ρ0 from the apex, δ = ρ − ρ0 = (r − r_ref)·cosθ − (h − h_ref)·sinθ,
// and the 2D point (ρ sinψ, ρ0 − ρ cosψ) is evaluated as (ρ sinψ, −δ + 2ρ sin²(ψ/2)). The inverse
// recovers δ from (X, Y) as (X² − Y(2ρ0 − Y)) / (ρ + ρ0), free of cancellation for ρ0 > 0.
// For flat cones (θ < π/4) the apex itself is the reference (ρ0 = 0, no large numbers there);
// for steep ones the circle at the height of c is (ρ0 = d / (sinθ cosθ)), which lies near the
// part when the conic's gauge is fixed at the part's centroid.
#include "papercraft/surface/development.hpp"

#include <cmath>
#include <limits>
#include <numbers>

#include "papercraft/core/error.hpp"
#include "papercraft/surface/detail/frame.hpp"

namespace papercraft {

namespace {

constexpr double kTwoPi = 2.0 * std::numbers::pi;

/// x wrapped into [0, 2π). Within (−2π, 4π), where nearly every call is, without fmod (slow):
/// fmod leaves |x| < 2π as it is, and x − 2π is exact for x in [2π, 4π) (Sterbenz), so the
/// result is fmod's to the bit.
double wrap_angle(double x) {
    double y = x;
    if (x >= kTwoPi && x < 2.0 * kTwoPi)
        y = x - kTwoPi;
    else if (!(x > -kTwoPi && x < kTwoPi))
        y = std::fmod(x, kTwoPi);
    if (y < 0.0) y += kTwoPi;
    if (y >= kTwoPi) y = 0.0;
    return y;
}

/// std::remainder(x, 2π), without the call where |x| ≤ π (it returns x there).
double remainder_two_pi(double x) {
    return std::abs(x) <= 0.5 * kTwoPi ? x : std::remainder(x, kTwoPi);
}

}  // namespace

void DevelopmentOptions::validate() const {
    if (!std::isfinite(angle_origin))
        throw InvalidOptionError("DevelopmentOptions::angle_origin must be finite");
}

Development::Development(const Conic& conic, const DevelopmentOptions& options)
    : conic_(conic), options_(options) {
    options_.validate();
    Conic check = conic;
    check.canonicalize();  // throws on non-finite input
    if (std::abs(conic.axis.norm() - 1.0) > 1e-12 || !(conic.angle >= 0.0) ||
        !(conic.angle <= std::numbers::pi / 2))
        throw InvalidInputError(
            "Development: the conic must be canonical (unit axis, angle in [0, pi/2])");

    const detail::SinCos t = detail::sin_cos(conic.angle);
    sin_t_ = t.s;
    cos_t_ = t.c;
    e1_ = conic.reference_direction();
    e2_ = conic.axis.cross(e1_);
    u_ = std::cos(options.angle_origin) * e1_ + std::sin(options.angle_origin) * e2_;
    v_ = conic.axis.cross(u_);

    if (t.s == 0.0) {
        formula_ = Formula::Plane;
        origin_ = conic.center + conic.offset * conic.axis;
    } else if (t.c == 0.0) {
        formula_ = Formula::Cylinder;
        if (!(conic.offset > 0.0))
            throw InvalidInputError("Development: a cylinder needs a radius > 0");
    } else {
        formula_ = Formula::Cone;
        sin_a_ = t.c;
        const double apex_h = conic.offset / t.c;
        if (conic.angle < std::numbers::pi / 4) {
            r_ref_ = 0.0;
            h_ref_ = apex_h;
            rho0_ = 0.0;
        } else {
            r_ref_ = conic.offset / t.s;
            h_ref_ = 0.0;
            rho0_ = conic.offset / (t.s * t.c);
        }
    }
}

double Development::angle_of(const Vec3& x) const {
    const Vec3 q = x - conic_.center;
    const double a = q.dot(e1_);
    const double b = q.dot(e2_);
    // On the axis (radial part at rounding level) the angle is undefined: 0.
    if (std::hypot(a, b) <= 8.0 * std::numeric_limits<double>::epsilon() * q.norm()) return 0.0;
    return std::atan2(b, a);
}

Vec2 Development::develop(const Vec3& x) const { return develop_impl(x, 0.0, true); }

Vec2 Development::develop(const Vec3& x, double angle) const {
    return develop_impl(x, angle, false);
}

std::vector<Vec2> Development::develop_curve(const std::vector<Vec3>& points, double start,
                                             std::vector<double>* angles) const {
    std::vector<Vec2> out;
    out.reserve(points.size());
    if (angles) angles->clear();
    double psi = start, last = 0.0;
    for (size_t k = 0; k < points.size(); ++k) {
        const double phi = angle_of(points[k]);
        if (k > 0) {
            const double d = phi - last;
            psi += d - 2.0 * std::numbers::pi * std::round(d / (2.0 * std::numbers::pi));
        }
        last = phi;
        out.push_back(develop_impl(points[k], psi, false));
        if (angles) angles->push_back(psi);
    }
    return out;
}

Vec2 Development::develop_impl(const Vec3& x, double psi, bool wrap) const {
    const Vec3 q = x - conic_.center;
    const double sign = options_.mirror ? -1.0 : 1.0;
    if (formula_ == Formula::Plane) {
        const Vec3 p = x - origin_;
        return {p.dot(u_), sign * p.dot(v_)};
    }
    const double h = q.dot(conic_.axis);
    if (wrap) psi = wrap_angle(angle_of(x) - options_.angle_origin);
    if (formula_ == Formula::Cylinder) return {conic_.offset * psi, sign * h};

    const double r = std::hypot(q.dot(e1_), q.dot(e2_));
    double delta = (r - r_ref_) * cos_t_ - (h - h_ref_) * sin_t_;
    double rho = rho0_ + delta;
    if (!(rho > 0.0)) {  // past the apex: the apex
        rho = 0.0;
        delta = -rho0_;
    }
    const double a = psi * sin_a_;
    const double sh = std::sin(0.5 * a);
    return {rho * std::sin(a), sign * (-delta + 2.0 * rho * sh * sh)};
}

Vec3 Development::roll(const Vec2& p) const {
    const double X = p.x();
    const double Y = options_.mirror ? -p.y() : p.y();
    if (formula_ == Formula::Plane) return origin_ + X * u_ + Y * v_;
    const Vec3& n = conic_.axis;
    if (formula_ == Formula::Cylinder) {
        const double phi = options_.angle_origin + X / conic_.offset;
        return conic_.center + Y * n + conic_.offset * (std::cos(phi) * e1_ + std::sin(phi) * e2_);
    }
    const double Z = rho0_ - Y;
    const double rho = std::hypot(X, Z);
    const double delta =
        rho0_ > 0.0 ? (X * X - Y * (2.0 * rho0_ - Y)) / (rho + rho0_) : rho - rho0_;
    // Branch cut of the polar angle opposite the middle of the developed sector.
    const double mid = std::numbers::pi * sin_a_;
    const double a = rho > 0.0 ? mid + remainder_two_pi(std::atan2(X, Z) - mid) : 0.0;
    const double phi = options_.angle_origin + a / sin_a_;
    const double r = rho * cos_t_;
    const double h = h_ref_ - delta * sin_t_;
    return conic_.center + h * n + r * (std::cos(phi) * e1_ + std::sin(phi) * e2_);
}

std::optional<Vec2> Development::apex_2d() const {
    if (formula_ != Formula::Cone) return std::nullopt;
    return Vec2(0.0, options_.mirror ? -rho0_ : rho0_);
}

bool Development::rolls_back(double psi) const {
    if (formula_ != Formula::Cone) return true;
    return std::abs(psi - std::numbers::pi) < std::numbers::pi / sin_a_;
}

double Development::sector_angle() const {
    return formula_ == Formula::Cone ? kTwoPi * sin_a_ : 0.0;
}

}  // namespace papercraft
