#pragma once
/// The least-squares cost of fit_surface (eq. 6 with smooth residuals) as one Ceres cost
/// function over all faces of a segment, with a hand-written Jacobian. Private to surface/
/// (and its tests): it includes Ceres, which the public headers must not.

#include <ceres/cost_function.h>

#include <vector>

#include "papercraft/core/mesh.hpp"

namespace papercraft::detail {

/// A segment in normalised coordinates x' = (x − g) / L (g the area centroid, L the size).
struct FitData {
    std::vector<Vec3> X;       ///< 3 per face: the face's vertices, normalised
    std::vector<Vec3> N;       ///< 1 per face: unit face normal (zero for a degenerate face)
    std::vector<double> w;     ///< 1 per face: ω(f) = area / segment area (sums to 1)
    int num_faces() const { return static_cast<int>(N.size()); }
};

/// Parameter layout. Block 0: the axis n (3, kept unit by ceres::SphereManifold<3>).
/// Block 1: (a, b, d, θ) with the center c = a·e1 + b·e2 restricted to the plane through the
/// (normalised) centroid 0 orthogonal to the initial axis n0 = e1 × e2, which removes the gauge
/// of c sliding along the axis (DESIGN §2); heights are measured from the centroid:
///     h = <x, n>,   w = (x − c) − <x − c, n>·n,   ρ = sqrt(|w|² + ε²),
///     r = |w|² / ρ,   s = r·sinθ + h·cosθ − d,    N = (w / ρ)·sinθ + n·cosθ
/// (r is |w| smoothed on the axis: exact at 0 and within ε²/(2|w|) elsewhere; fit_cost.cpp).
/// This is the conic (n, c − <c, n>·n, d, θ) with its gauge fixed at the centroid.
/// Residuals: three per face, ω(f)·NormDiff(f)·s(v) for its vertices v, with
/// NormDiff(f) = 1 + λ·Σ_v (1 − |<N(v), N_f>|) (eq. 5 with Σ|s| replaced by the smooth
/// per-vertex terms). Planes and cylinders hold θ (and for planes a, b) constant through a
/// ceres::SubsetManifold on block 1.
class FitCost final : public ceres::CostFunction {
public:
    /// `data` must outlive the cost function. eps = ε of the smoothed radius (normalised), > 0.
    FitCost(const FitData& data, const Vec3& e1, const Vec3& e2, double lambda, double eps);

    bool Evaluate(double const* const* parameters, double* residuals,
                  double** jacobians) const override;

private:
    const FitData& data_;
    Vec3 e1_, e2_;
    double lambda_;
    double eps2_;
};

}  // namespace papercraft::detail
