#pragma once
/// Closed-form initial guesses for the conic fits (DESIGN §3). Private to surface/.

#include <limits>
#include <vector>

#include "papercraft/surface/conic.hpp"
#include "papercraft/surface/detail/fit_cost.hpp"

namespace papercraft::detail {

/// Weighted points (normalised coordinates) the guesses are scored on.
struct Sample {
    std::vector<Vec3> x;
    std::vector<double> w;  ///< sums to 1
};

/// The vertices of at most max_faces faces of `data`, taken at a fixed stride, weighted ω/3.
Sample make_sample(const FitData& data, int max_faces);

/// A guess in normalised coordinates, gauge fixed at the centroid 0, with its score
/// Σ w·s² over the sample (+∞ when the guess could not be formed).
struct Guess {
    Conic conic;
    double score = std::numeric_limits<double>::infinity();
};

/// Σ w·s(x)² over the sample.
double sample_score(const Conic& conic, const Sample& sample);

/// Best cone (or cylinder, when that is what the data says) whose axis has direction n:
/// the axis line from a linear fit of |p|² = 2<p, c> + k0 + k1·h + k2·h² (p, h the coordinates
/// across and along n; exact for any cone or cylinder with that axis direction), then the
/// generator line r·sinθ + h·cosθ = d by total least squares in the (r, h) half-plane, the
/// exact geometric fit for that axis line.
Guess cone_given_axis(const Vec3& n, const Sample& sample);

/// Best cylinder with axis direction n: algebraic (Kåsa) circle fit across n, then the radius
/// as the weighted mean distance to that axis line.
Guess cylinder_given_axis(const Vec3& n, const Sample& sample);

/// Best nearly flat cylinder with axis direction n (orthogonal to the plane normal `normal`):
/// the cross-section is fitted as z = z0 + m·u + κ·u²/2 (u across the axis in the tangent
/// plane, z along the normal), linear in (z0, m, κ) and well conditioned however small κ is,
/// which the circle fit is not; radius 1/|κ| (capped), then as in cylinder_given_axis.
Guess flat_cylinder_given_axis(const Vec3& n, const Vec3& normal, const Sample& sample);

/// Axis directions worth trying: `count` directions evenly spread over the half-circle
/// orthogonal to the dominant direction of the face normals' spread (the axis of any cone or
/// cylinder is orthogonal to it), starting at the smallest eigenvector of the normals' centred
/// covariance, then the smallest eigenvector of the uncentred Σ ω N Nᵀ (the cylinder axis).
std::vector<Vec3> candidate_axes(const FitData& data, int count);

}  // namespace papercraft::detail
