// The fitting cost with an analytic Jacobian. One CostFunction holds every face of the
// segment: Ceres' per-residual-block overhead (a few hundred ns per block and per evaluation)
// would otherwise dominate a 10K-face fit, and per-face autodiff Jets cost ~8× the plain
// arithmetic. The derivatives below are those of the formulas exactly as written, with n
// an arbitrary (not necessarily unit) 3-vector, so the ambient Jacobian is exact and
// ceres::GradientChecker can compare it without a manifold as well as with one.
//
// Smoothing near the axis. With ρ = sqrt(|w|² + ε²) and u = w / ρ (DESIGN §2's smoothed
// radius), the distance uses r = <w, u> = |w|² / ρ rather than ρ itself: both have bounded
// derivatives on the axis, but this one is exact there (r = 0) and elsewhere off by only
// ε²/(2|w|), where ρ would add up to ε·sinθ to every vertex near an apex and keep exact cones
// from fitting exactly. The normal uses u (|u| < 1 within ~ε of the axis).
//
// Per face-vertex, with q = x − c, hc = <q, n>, w = q − hc·n, and (uᵀ ∂w) the derivative of ρ:
//   ∂w/∂n = −(hc·I + n qᵀ)      ∂w/∂a = −e1 + <e1, n>·n   (b: e2)
//   ∂ρ/∂n = −(hc·u + <u, n>·q)  ∂ρ/∂a = −<u, e1> + <e1, n><u, n>
//   ∂r = (2 − |u|²)·∂ρ
//   ∂s/∂n = sinθ·∂r/∂n + cosθ·x    ∂s/∂d = −1    ∂s/∂θ = r cosθ − h sinθ
// and for m = <N, N_f> = sinθ·<u, N_f> + cosθ·<n, N_f>, with z = (N_f − u<u, N_f>) / ρ
// (= the derivative of <u, N_f> with respect to w):
//   ∂m/∂n = −sinθ·(hc·z + <z, n>·q) + cosθ·N_f  ∂m/∂a = sinθ·(−<z, e1> + <e1, n><z, n>)
//   ∂m/∂θ = cosθ·<u, N_f> − sinθ·<n, N_f>
// NormDiff = 1 + λ Σ (1 − |m|) has ∂ = −λ Σ sign(m)·∂m; residual = ω·NormDiff·s.
#include "papercraft/surface/detail/fit_cost.hpp"

#include <array>
#include <cmath>

#include "papercraft/surface/detail/frame.hpp"

namespace papercraft::detail {

FitCost::FitCost(const FitData& data, const Vec3& e1, const Vec3& e2, double lambda, double eps)
    : data_(data), e1_(e1), e2_(e2), lambda_(lambda), eps2_(eps * eps) {
    set_num_residuals(3 * data.num_faces());
    mutable_parameter_block_sizes()->push_back(3);
    mutable_parameter_block_sizes()->push_back(4);
}

bool FitCost::Evaluate(double const* const* parameters, double* residuals,
                       double** jacobians) const {
    const Vec3 n(parameters[0][0], parameters[0][1], parameters[0][2]);
    const double a = parameters[1][0];
    const double b = parameters[1][1];
    const double d = parameters[1][2];
    const double theta = parameters[1][3];
    const SinCos t = sin_cos(theta);
    const double S = t.s;
    const double C = t.c;
    const Vec3 c = a * e1_ + b * e2_;
    const double e1n = e1_.dot(n);
    const double e2n = e2_.dot(n);

    double* jn = jacobians ? jacobians[0] : nullptr;
    double* jp = jacobians ? jacobians[1] : nullptr;
    const bool need_jacobian = jn || jp;

    const int nf = data_.num_faces();
    for (int f = 0; f < nf; ++f) {
        const Vec3& Nf = data_.N[f];
        const double omega = data_.w[f];
        const double nNf = n.dot(Nf);
        std::array<double, 3> s{};
        std::array<double, 3> m{};
        // Derivatives of s and m: [0..2] n, [3] a, [4] b, [5] d, [6] θ.
        std::array<std::array<double, 7>, 3> ds{};
        std::array<std::array<double, 7>, 3> dm{};
        for (int k = 0; k < 3; ++k) {
            const Vec3& x = data_.X[3 * f + k];
            const Vec3 q = x - c;
            const double hc = q.dot(n);
            const Vec3 w = q - hc * n;
            const double w2 = w.squaredNorm();
            const double rho = std::sqrt(w2 + eps2_);
            const Vec3 u = w / rho;
            const double r = w2 / rho;
            const double h = x.dot(n);
            const double uNf = u.dot(Nf);
            s[k] = r * S + h * C - d;
            m[k] = S * uNf + C * nNf;
            if (!need_jacobian) continue;
            const double un = u.dot(n);
            const double kr = 2.0 - u.squaredNorm();  // ∂r = kr·∂ρ
            const Vec3 drn = -kr * (hc * u + un * q);
            const Vec3 dsn = S * drn + C * x;
            const double dra = kr * (-u.dot(e1_) + e1n * un);
            const double drb = kr * (-u.dot(e2_) + e2n * un);
            const Vec3 z = (Nf - uNf * u) / rho;
            const double zn = z.dot(n);
            const Vec3 dmn = -S * (hc * z + zn * q) + C * Nf;
            auto& dsk = ds[k];
            auto& dmk = dm[k];
            dsk[0] = dsn.x();
            dsk[1] = dsn.y();
            dsk[2] = dsn.z();
            dsk[3] = S * dra;
            dsk[4] = S * drb;
            dsk[5] = -1.0;
            dsk[6] = r * C - h * S;
            dmk[0] = dmn.x();
            dmk[1] = dmn.y();
            dmk[2] = dmn.z();
            dmk[3] = S * (-z.dot(e1_) + e1n * zn);
            dmk[4] = S * (-z.dot(e2_) + e2n * zn);
            dmk[5] = 0.0;
            dmk[6] = C * uNf - S * nNf;
        }
        const double nd = 1.0 + lambda_ * (3.0 - std::abs(m[0]) - std::abs(m[1]) - std::abs(m[2]));
        const double wnd = omega * nd;
        for (int k = 0; k < 3; ++k) residuals[3 * f + k] = wnd * s[k];
        if (!need_jacobian) continue;
        std::array<double, 7> dnd{};
        for (int k = 0; k < 3; ++k) {
            const double sg = m[k] > 0.0 ? 1.0 : (m[k] < 0.0 ? -1.0 : 0.0);
            for (int j = 0; j < 7; ++j) dnd[j] -= lambda_ * sg * dm[k][j];
        }
        for (int k = 0; k < 3; ++k) {
            const int row = 3 * f + k;
            std::array<double, 7> g{};
            for (int j = 0; j < 7; ++j) g[j] = omega * (dnd[j] * s[k] + nd * ds[k][j]);
            if (jn) {
                jn[3 * row + 0] = g[0];
                jn[3 * row + 1] = g[1];
                jn[3 * row + 2] = g[2];
            }
            if (jp) {
                jp[4 * row + 0] = g[3];
                jp[4 * row + 1] = g[4];
                jp[4 * row + 2] = g[5];
                jp[4 * row + 3] = g[6];
            }
        }
    }
    return true;
}

}  // namespace papercraft::detail
