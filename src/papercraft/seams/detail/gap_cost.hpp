#pragma once
/// The refinement's gap residual (eq. 7–8) as a Ceres cost with a hand-written Jacobian.
/// Private to seams/ (refine.cpp) and its tests: it includes Ceres.

#include <ceres/sized_cost_function.h>

#include "papercraft/core/mesh.hpp"

namespace papercraft::detail {

/// One side of a boundary vertex: the vertex in the part's frame x' = (x − g)/L, and the plane
/// e1, e2 of the part's centre (detail::FitCost's parametrisation: blocks n (3) and
/// (a, b, d, θ), centre c = a·e1 + b·e2, s = r·sinθ + <x', n>·cosθ − d with r = |w|²/ρ,
/// w = (x' − c) − <x' − c, n>·n, ρ = sqrt(|w|² + ε²), and N = (w/ρ)·sinθ + n·cosθ).
struct GapSide {
    Vec3 x, e1, e2;
    /// Applied to the side's normal, if set: a reflection where the side is a part held to the
    /// mirror image of the part whose blocks it reads (x is then the reflected vertex, in that
    /// part's frame). It must outlive the cost.
    const Mat3* reflect = nullptr;
};

/// Residuals weight·(s_i − c·s_k, √(1 − c²)·s_k)/√(1 − c² + ε_f²), c = <N_i, N_k>: the distance
/// from the vertex to the intersection of the two surfaces, linearised there. Parameter blocks:
/// n_i (3), (a, b, d, θ)_i (4), n_k (3), (a, b, d, θ)_k (4). The Jacobian is exact for any n
/// (not only unit ones), so GradientChecker can compare it without manifolds.
class GapCost final : public ceres::SizedCostFunction<2, 3, 4, 3, 4> {
  public:
    GapCost(const GapSide& i, const GapSide& k, double weight, double flat_eps2, double eps)
        : side_{i, k}, weight_(weight), flat_eps2_(flat_eps2), eps2_(eps * eps) {}

    bool Evaluate(double const* const* parameters, double* residuals,
                  double** jacobians) const override;

  private:
    GapSide side_[2];
    double weight_, flat_eps2_, eps2_;
};

/// GapCost with both sides read from one part's blocks (a part and its own mirror image across
/// the plane): blocks n (3), (a, b, d, θ) (4), the two sides' derivatives summed.
class GapSelfCost final : public ceres::SizedCostFunction<2, 3, 4> {
  public:
    GapSelfCost(const GapSide& i, const GapSide& k, double weight, double flat_eps2, double eps)
        : both_(i, k, weight, flat_eps2, eps) {}

    bool Evaluate(double const* const* parameters, double* residuals,
                  double** jacobians) const override;

  private:
    GapCost both_;
};

}  // namespace papercraft::detail
