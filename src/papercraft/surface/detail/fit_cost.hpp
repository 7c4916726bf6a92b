#pragma once
/// The least-squares cost of fit_surface (eq. 6 with smooth residuals) as Ceres cost functions
/// over all faces of a segment, with a hand-written Jacobian. Private to surface/, its tests and
/// the boundary refinement (seams/refine.cpp, whose fit term is this cost): it includes Ceres,
/// which the public headers must not.

#include <ceres/cost_function.h>

#include <array>
#include <span>
#include <vector>

#include "papercraft/core/mesh.hpp"
#include "papercraft/surface/fit.hpp"

namespace papercraft::detail {

/// A segment in normalised coordinates x' = (x − g) / L (g the area centroid, L the size).
struct FitData {
    std::vector<Vec3> X;                ///< the segment's distinct vertices, normalised
    std::vector<std::array<int, 3>> F;  ///< per face: its vertices, indices into X
    std::vector<Vec3> N;                ///< per face: unit normal (zero for a degenerate face)
    std::vector<double> w;              ///< per face: ω(f) = area / segment area (sums to 1)
    int num_faces() const { return static_cast<int>(F.size()); }
};

/// `faces` (indices into mesh.F, unchecked) as FitData with x' = (x − origin) / scale and
/// ω(f) = area(f) / `area` (fit.cpp).
FitData make_fit_data(const TriMesh& mesh, std::span<const int> faces, const Vec3& origin,
                      double scale, double area);

/// The two smoothing lengths of the cost (normalised units, > 0): ε of the distance's radius
/// and ε_N of the normal's.
struct Smoothing {
    double distance = 1e-7;
    double normal = 1e-3;
};

/// A conic in the frame x' = (x − g) / L of a segment (FitData's coordinates), and back. The
/// description is kept as it is (no gauge fixing).
Conic to_frame(Conic k, const Vec3& g, double L);
Conic from_frame(Conic k, const Vec3& g, double L);

/// The smoothing lengths for a segment of `faces` faces of total `area` in a frame of scale
/// `L`: ε = axis (already in frame units) and ε_N = normal_edges typical edge lengths (that of an
/// equilateral triangle of the mean face area) + ε.
Smoothing smoothing_for(double axis, double normal_edges, double area, double faces, double L);

/// FitCost's parameter blocks (below) for a conic in the frame, gauge-fixed at the origin
/// (fix_gauge(0)): e1, e2 orthogonal to its axis, axis = n, rest = (<c, e1>, <c, e2>, d, θ).
struct FitBlocks {
    double axis[3];
    double rest[4];
    Vec3 e1, e2;
};
FitBlocks fit_blocks(const Conic& k);
/// The conic the blocks describe, in the frame: (n/|n|, c − <c, n̂>·n̂, d, θ), c = a·e1 + b·e2
/// (not canonicalised). `axis` must not be zero.
Conic conic_of(const double* axis, const double* rest, const Vec3& e1, const Vec3& e2);

/// Parameter layout. Block 0: the axis n (3, kept unit by ceres::SphereManifold<3>).
/// Block 1: (a, b, d, θ) with the center c = a·e1 + b·e2 restricted to the plane through the
/// (normalised) centroid 0 orthogonal to the initial axis n0 = e1 × e2, which removes the gauge
/// of c sliding along the axis (DESIGN §2); heights are measured from the centroid:
///     h = <x, n>,   w = (x − c) − <x − c, n>·n,   ρ = sqrt(|w|² + ε²),
///     r = |w|² / ρ,   s = r·sinθ + h·cosθ − d,    N = (w / ρ_N)·sinθ + n·cosθ
/// with ρ_N = sqrt(|w|² + ε_N²) (r is |w| smoothed on the axis: exact at 0 and within
/// ε²/(2|w|) elsewhere; N is the normal field smoothed within ~ε_N of the axis; fit_cost.cpp).
/// This is the conic (n, c − <c, n>·n, d, θ).
/// Residuals: three per face, ω(f)·NormDiff(f)·s(v) for its vertices v (in face order), with
/// NormDiff(f) = 1 + λ·Σ_v (1 − |<N(v), N_f>|) (eq. 5 with Σ|s| replaced by the smooth
/// per-vertex terms). Planes and cylinders hold θ (and for planes a, b) constant through a
/// ceres::SubsetManifold on block 1.
class FitCost final : public ceres::CostFunction {
  public:
    /// `data` must outlive the cost function.
    FitCost(const FitData& data, const Vec3& e1, const Vec3& e2, double lambda,
            const Smoothing& eps);

    bool Evaluate(double const* const* parameters, double* residuals,
                  double** jacobians) const override;

  private:
    const FitData& data_;
    Vec3 e1_, e2_;
    double lambda_;
    Smoothing eps_;
};

/// The same least-squares problem handed to Ceres in compressed form: 8 residuals whose
/// squared norm is the full cost Σρ², and at every point where a Jacobian is asked for, an 8×7
/// "Jacobian" J' with J'ᵀJ' = JᵀJ and J'ᵀr' = Jᵀr (J, r the full ones; J' = Λ^½Vᵀ from
/// JᵀJ = VΛVᵀ). Levenberg–Marquardt sees only the cost, JᵀJ and Jᵀr, so it takes exactly the
/// steps it would take on the 3F residuals, while Ceres' per-residual work (copying, scaling,
/// the dense factorisation of a 3F×7 matrix) drops to a constant. J' is not the derivative of
/// the compressed residuals, so this one is not for GradientChecker: FitCost is, and the tests
/// check that both give the same solves.
class CompressedFitCost final : public ceres::CostFunction {
  public:
    CompressedFitCost(const FitData& data, const Vec3& e1, const Vec3& e2, double lambda,
                      const Smoothing& eps);

    bool Evaluate(double const* const* parameters, double* residuals,
                  double** jacobians) const override;

  private:
    const FitData& data_;
    Vec3 e1_, e2_;
    double lambda_;
    Smoothing eps_;
};

/// One Levenberg–Marquardt solve (Ceres, axis on SphereManifold<3>) of the given kind from
/// `init` (normalised coordinates, canonical). Planes hold θ = 0 and (a, b), cylinders θ = π/2.
/// The result is canonical, gauge-fixed at the centroid 0, θ exact for planes and cylinders.
struct Solved {
    Conic conic;
    FitStatus status = FitStatus::Failed;
    int iterations = 0;
    /// Relative cost decrease of the last successful step (0 if there was none).
    double last_decrease = 0;
};
/// `compressed` selects CompressedFitCost (what fit_surface uses) or the full FitCost (for
/// tests that compare the two).
Solved solve(const FitData& data, const Conic& init, SurfaceKind kind, const FitOptions& options,
             const Smoothing& eps, bool compressed = true);

}  // namespace papercraft::detail
