#pragma once
/// The development (unrolling) map of a conic onto the plane (DESIGN §8): an isometry from
/// the surface cut open along one generator to a planar domain, and its inverse.

#include <optional>
#include <vector>

#include "papercraft/surface/conic.hpp"

namespace papercraft {

/// Where a Development cuts the surface open and which side faces up.
struct DevelopmentOptions {
    /// φ0, radians: the angle about the axis (as angle_of() measures it) of the generator the
    /// surface is cut along; choose it in the largest gap of the part's angular range. For a
    /// plane it sets the 2D basis instead: the 2D x axis is the in-plane direction at φ0.
    /// Any finite value.
    double angle_origin = 0.0;
    /// false: the map preserves orientation with respect to the conic's normal N (the 2D frame
    /// (∂/∂u, ∂/∂v, N) is right-handed, N faces the viewer). true: the mirror image (v → −v),
    /// for parts whose printed side is the one N points away from (FitResult::orientation < 0).
    bool mirror = false;

    /// Throws InvalidOptionError if angle_origin is not finite.
    void validate() const;
};

/// The development map of one conic. With ψ = (φ − φ0) wrapped into [0, 2π):
/// - plane: orthonormal coordinates (u, v) in the plane, origin at the foot of c, u along the
///   direction at angle φ0, v = n × u;
/// - cylinder of radius R: (R·ψ, h), h = <x − c, n>;
/// - cone with half-angle α: the polar map (ρ, ψ·sinα), ρ the distance from the apex, placed
///   as (ρ·sin(ψ sinα), ρ0 − ρ·cos(ψ sinα)): the apex at apex_2d() = (0, ρ0), the cut generator
///   pointing along −v. ρ0 is chosen for accuracy (0 for flat cones, the apex distance of the
///   circle at the height of c for steep ones), so that near-cylindrical cones develop as
///   accurately as cylinders and continuously approach their (R·ψ, h).
/// The formula is chosen by θ exactly (θ = 0 plane, θ = π/2 cylinder, otherwise cone), so the
/// map is an exact isometry of the conic's own surface for every θ. Accuracy is best when the
/// conic's center lies near the part (fix_gauge with the part's centroid; fits do this).
class Development {
  public:
    /// Throws InvalidOptionError for bad options, InvalidInputError for a non-canonical conic
    /// (see Conic::canonicalize()) or a cylinder of radius ≤ 0.
    explicit Development(const Conic& conic, const DevelopmentOptions& options = {});

    const Conic& conic() const { return conic_; }
    const DevelopmentOptions& options() const { return options_; }

    /// φ ∈ (−π, π]: the angle of x about the axis, counterclockwise about n, from
    /// conic().reference_direction(). 0 on the axis. Independent of the options.
    double angle_of(const Vec3& x) const;

    /// 2D position of Proj(x) (the closest surface point; the apex for points past it), at the
    /// wrapped angle ψ ∈ [0, 2π) from the cut.
    Vec2 develop(const Vec3& x) const;
    /// 2D position of Proj(x) using `angle` as ψ = φ − φ0 instead of wrapping: e.g. 2π for the
    /// second copy of a point on the cut of a ring. The angle of x itself is ignored (planes
    /// ignore `angle`).
    Vec2 develop(const Vec3& x, double angle) const;
    /// A curve developed with continuous angles: the first point at ψ = `start`, each next one
    /// at the previous ψ plus the step of its angle taken the short way round, so a curve that
    /// goes round the axis develops to a line longer than a turn, never with a jump at the
    /// cut. `angles`, if given, receives the ψ used for every point.
    std::vector<Vec2> develop_curve(const std::vector<Vec3>& points, double start,
                                    std::vector<double>* angles = nullptr) const;
    /// The inverse: the surface point that develops to p, for any p (a point outside the
    /// developed domain rolls on round the axis). roll(develop(x)) = Proj(x), and
    /// develop(roll(p)) = p for p in the domain (ψ ∈ [0, 2π); for a cone, whose developed
    /// polar angle ψ·sinα is read back within ±π of the middle of the sector, also a little
    /// beyond).
    Vec3 roll(const Vec2& p) const;

    /// The apex's 2D position for a cone, nullopt otherwise.
    std::optional<Vec2> apex_2d() const;
    /// The angle a full turn about the axis develops to: 2π·sinα for a cone, 0 for a cylinder
    /// (whose turn develops to the length 2πR instead) and a plane.
    double sector_angle() const;
    /// Whether roll() reads back the angle ψ (develop(x, ψ) then roll() gives the point at ψ):
    /// any ψ on a cylinder (and a plane, which ignores it), ψ within π ± π/sinα on a cone,
    /// whose developed polar angle ψ·sinα roll() reads within ±π of the sector's middle.
    bool rolls_back(double psi) const;

  private:
    enum class Formula { Plane, Cylinder, Cone };

    Vec2 develop_impl(const Vec3& x, double psi, bool wrap) const;

    Conic conic_;
    DevelopmentOptions options_;
    Formula formula_ = Formula::Plane;
    Vec3 e1_, e2_;  // in-plane basis of the axis frame (e1 = reference_direction)
    Vec3 u_, v_;    // plane: 2D basis; cylinder/cone: direction at φ0 and n × it
    Vec3 origin_;   // plane: foot of c
    double sin_t_ = 0, cos_t_ = 1;
    double sin_a_ = 1;                         // cone: sin α = cos θ
    double r_ref_ = 0, h_ref_ = 0, rho0_ = 0;  // cone: reference generator point
};

}  // namespace papercraft
