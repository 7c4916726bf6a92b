#pragma once
/// The paper's developable surface family (DESIGN §2, paper eq. 1–3): a conic (n, c, d, θ)
/// that is a plane (θ = 0), a cylinder (θ = π/2) or a cone, with its signed distance, normal
/// field and closest-point projection.

#include <Eigen/Geometry>
#include <optional>

#include "papercraft/core/mesh.hpp"

namespace papercraft {

/// The three kinds of developable surface a part can be.
enum class SurfaceKind { Plane, Cylinder, Cone };

/// "plane" | "cylinder" | "cone" (the strings report.json uses).
const char* to_string(SurfaceKind kind);

/// The paper's conic (n, c, d, θ) (DESIGN §2). For a point x let h = <x − c, n>,
/// w = (x − c) − h·n, r = |w|, r̂ = w / r. Then
///
///     s(x) = r·sinθ + h·cosθ − d          (signed distance, eq. 2)
///     N(x) = r̂·sinθ + n·cosθ              (normal field)
///
/// and the surface is s(x) = 0 with r ≥ 0: in the (r, h) half-plane the straight line
/// r·sinθ + h·cosθ = d, revolved about the axis.
/// - θ = 0: the plane <n, x − c> = d; N = n.
/// - θ = π/2: the cylinder of radius d about the line through c along n.
/// - otherwise one nappe of a cone with apex c + (d / cosθ)·n and half-angle α = π/2 − θ
///   (generator to axis). The cone opens towards −n: n points from the cone's opening
///   towards its apex.
///
/// N always points away from the axis (its radial part is ≥ 0) and, for cones, towards the
/// apex side (axial part cosθ ≥ 0). Whether that is the outward side of a mesh is the
/// caller's business (FitResult::orientation says it for fitted patches).
///
/// Invariants of a canonical conic (what every constructor and fit returns; canonicalize()
/// restores them): |n| = 1, θ ∈ [0, π/2] and all fields finite. (A cylinder with d < 0, or a
/// cone whose apex lies below c, d < 0, is a valid value that describes no surface near c.)
/// The description has a gauge freedom (c slides along the axis, d changes with it; for a
/// plane c also slides within the plane); fix_gauge() removes it.
struct Conic {
    Vec3 axis{0, 0, 1};    ///< n, unit
    Vec3 center{0, 0, 0};  ///< c, a point on the axis
    double offset = 0;     ///< d, in the units of the mesh
    double angle = 0;      ///< θ in [0, π/2], radians: the angle between N and the axis

    /// The same four values, bit for bit (not the same surface described another way).
    bool operator==(const Conic& o) const {
        return axis == o.axis && center == o.center && offset == o.offset && angle == o.angle;
    }

    /// |θ − 0| or |θ − π/2| below this (radians) counts as a plane or a cylinder in kind().
    /// A cone that close to a cylinder deviates from it by less than 1e-6 of the patch length,
    /// invisible on paper; fits snap θ to exactly 0 or π/2 when they choose those kinds.
    static constexpr double kKindTolerance = 1e-6;

    /// The plane through point with the given normal (need not be unit). Throws
    /// InvalidInputError if normal is zero or anything is not finite.
    static Conic plane(const Vec3& normal, const Vec3& point);
    /// The cylinder of radius ≥ 0 about the line through point_on_axis along axis (need not
    /// be unit). Throws InvalidInputError on a zero axis, a negative radius or non-finite input.
    static Conic cylinder(const Vec3& axis, const Vec3& point_on_axis, double radius);
    /// The cone with the given apex and half-angle α ∈ (0, π/2) (generator to axis, radians).
    /// `axis` points from the apex into the cone, the way it opens (the stored n is −axis).
    /// Throws InvalidInputError on a zero axis, α outside (0, π/2) or non-finite input.
    static Conic cone(const Vec3& axis, const Vec3& apex, double half_angle);

    /// s(x): the signed distance (exact while the foot point is not past the apex; see
    /// project()). Positive on the side N points to.
    double signed_distance(const Vec3& x) const;
    /// N(x): unit normal of the surface at the foot point of x. On the axis (r = 0), where r̂
    /// is undefined, r̂ is taken as reference_direction(), so the result is always finite.
    Vec3 normal_at(const Vec3& x) const;
    /// The closest point of the surface: Proj(x) = x − s(x)·N(x), except when that foot point
    /// would lie past the apex of a cone (r < 0 in the (r, h) half-plane): then it is the
    /// apex, which is the closest point there. Well defined on the axis and at the apex.
    Vec3 project(const Vec3& x) const;

    /// Plane if θ ≤ kKindTolerance, Cylinder if θ ≥ π/2 − kKindTolerance, else Cone.
    SurfaceKind kind() const;
    /// The apex c + (d / cosθ)·n if kind() is Cone, otherwise nullopt.
    std::optional<Vec3> apex() const;
    /// α = π/2 − θ (0 for a cylinder, π/2 for a plane), radians.
    double half_angle() const;
    /// Radius of the surface's circle at the height of c, d / sinθ: the radius of a cylinder.
    /// +infinity for θ = 0 (a plane).
    double radius() const;
    /// A fixed unit vector orthogonal to the axis, a function of the axis only: r̂ on the axis
    /// and the zero angle of Development::angle_of().
    Vec3 reference_direction() const;

    /// Moves c to the projection of `centroid` onto the axis and adjusts d so that s() is
    /// unchanged (for θ = 0 c becomes `centroid` itself). Call with the segment's area
    /// centroid to make the description unique (DESIGN §2).
    void fix_gauge(const Vec3& centroid);
    /// Restores the canonical invariants without changing the surface: normalises n, wraps θ
    /// into [0, π/2] (flipping n, and d when θ < 0, which also flips the sign of s). Throws
    /// InvalidInputError if n is zero or a field is not finite.
    void canonicalize();
};

}  // namespace papercraft
