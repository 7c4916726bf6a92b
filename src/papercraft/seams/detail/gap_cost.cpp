// The gap residual's Jacobian. Per side, with q = x − c, hc = <q, n>, w = q − hc·n,
// ρ = sqrt(|w|² + ε²), u = w/ρ, r = |w|²/ρ, S, C = sin θ, cos θ:
//   ∂w/∂n = −(hc·I + n qᵀ)   ∂w/∂a = −e1 + <e1, n>·n   (b: e2)   ∂r = (2 − |u|²)·<u, ∂w>
//   ∂s/∂n = S·∂r/∂n + C·x    ∂s/∂d = −1    ∂s/∂θ = r·C − <x, n>·S
// and for the normals' cosine c = <N, M> (M the other side's normal), with
// z = (M − u·<u, M>)/ρ (the derivative of <u, M> with respect to w):
//   ∂c/∂n = −S·(hc·z + <z, n>·q) + C·M   ∂c/∂a = S·(−<z, e1> + <e1, n><z, n>)
//   ∂c/∂θ = C·<u, M> − S·<n, M>
// (the same terms as fit_cost.cpp's, with the face normal replaced by the other surface's;
// a side's reflection R enters as c = <R_a N_a, R_b N_b>, so M is R_aᵀ R_b N_b for side a).
// The residual (ρ_0, ρ_1) = w·(s_i − c·s_k, t·s_k)·σ, σ = (1 − c² + ε_f²)^(−1/2),
// t = sqrt(1 − c² + 10⁻³⁰), has ∂σ/∂c = c·σ³ and ∂t/∂c = −c/t.
#include "papercraft/seams/detail/gap_cost.hpp"

#include <algorithm>
#include <array>
#include <cmath>

namespace papercraft::detail {

namespace {

struct SideTerms {
    double s = 0.0;
    Vec3 N, u, q, n, x;
    double hc = 0.0, inv_rho = 0.0, S = 0.0, C = 0.0, r = 0.0;
    std::array<double, 7> ds{};
};

SideTerms side_terms(const GapSide& side, const double* pn, const double* pr, double eps2,
                     bool jacobian) {
    SideTerms t;
    t.n = Vec3(pn[0], pn[1], pn[2]);
    t.x = side.x;
    const Vec3 c = pr[0] * side.e1 + pr[1] * side.e2;
    t.S = std::sin(pr[3]);
    t.C = std::cos(pr[3]);
    t.q = side.x - c;
    t.hc = t.q.dot(t.n);
    const Vec3 w = t.q - t.hc * t.n;
    const double w2 = w.squaredNorm();
    t.inv_rho = 1.0 / std::sqrt(w2 + eps2);
    t.u = w * t.inv_rho;
    t.r = w2 * t.inv_rho;
    const double xn = side.x.dot(t.n);
    t.s = t.r * t.S + xn * t.C - pr[2];
    t.N = t.u * t.S + t.n * t.C;
    if (jacobian) {
        const double kr = 2.0 - t.u.squaredNorm();
        const double un = t.u.dot(t.n);
        const Vec3 dsn = (-t.S * kr) * (t.hc * t.u + un * t.q) + t.C * side.x;
        const double e1n = side.e1.dot(t.n), e2n = side.e2.dot(t.n);
        t.ds = {dsn.x(),
                dsn.y(),
                dsn.z(),
                t.S * kr * (-t.u.dot(side.e1) + e1n * un),
                t.S * kr * (-t.u.dot(side.e2) + e2n * un),
                -1.0,
                t.r * t.C - xn * t.S};
    }
    return t;
}

// ∂<N, M>/∂(n, a, b, d, θ) of one side.
std::array<double, 7> dcos(const SideTerms& t, const GapSide& side, const Vec3& M) {
    const double uM = t.u.dot(M);
    const Vec3 z = (M - uM * t.u) * t.inv_rho;
    const double zn = z.dot(t.n);
    const Vec3 dn = -t.S * (t.hc * z + zn * t.q) + t.C * M;
    return {dn.x(),
            dn.y(),
            dn.z(),
            t.S * (-z.dot(side.e1) + side.e1.dot(t.n) * zn),
            t.S * (-z.dot(side.e2) + side.e2.dot(t.n) * zn),
            0.0,
            t.C * uM - t.S * t.n.dot(M)};
}

}  // namespace

bool GapCost::Evaluate(double const* const* parameters, double* residuals,
                       double** jacobians) const {
    const bool jac = jacobians != nullptr;
    const SideTerms a = side_terms(side_[0], parameters[0], parameters[1], eps2_, jac);
    const SideTerms b = side_terms(side_[1], parameters[2], parameters[3], eps2_, jac);
    // The normals as the two parts have them: c = <R_a N_a, R_b N_b>.
    auto as_part = [](const GapSide& side, const Vec3& N) -> Vec3 { return side.reflect ? Vec3(*side.reflect * N) : N; };
    auto back = [](const GapSide& side, const Vec3& M) -> Vec3 {
        return side.reflect ? Vec3(side.reflect->transpose() * M) : M;
    };
    const Vec3 Ma = as_part(side_[0], a.N), Mb = as_part(side_[1], b.N);
    const double c = Ma.dot(Mb);
    // |c| can pass 1 by rounding where the normals agree (a part and its mirror image meeting
    // square to the plane).
    const double sin2 = std::max(0.0, 1.0 - c * c);
    const double sigma = 1.0 / std::sqrt(sin2 + flat_eps2_);
    const double t = std::sqrt(sin2 + 1e-30);
    residuals[0] = weight_ * sigma * (a.s - c * b.s);
    residuals[1] = weight_ * sigma * t * b.s;
    if (!jac) return true;
    // ∂ρ/∂(s_i, s_k, c), rows 0 and 1.
    const double s3 = c * sigma * sigma * sigma;
    const double d0[3] = {weight_ * sigma, -weight_ * sigma * c,
                          weight_ * (s3 * (a.s - c * b.s) - sigma * b.s)};
    const double d1[3] = {0.0, weight_ * sigma * t,
                          weight_ * (s3 * t * b.s - sigma * (c / t) * b.s)};
    const std::array<double, 7> dca = dcos(a, side_[0], back(side_[0], Mb)),
                                dcb = dcos(b, side_[1], back(side_[1], Ma));
    // Block j of side k holds parameters [offset, offset + size) of its 7.
    auto fill = [&](double* J, int size, int offset, const std::array<double, 7>& ds, int s_index,
                    const std::array<double, 7>& dc) {
        if (!J) return;
        for (int m = 0; m < size; ++m) {
            J[m] = d0[s_index] * ds[offset + m] + d0[2] * dc[offset + m];
            J[size + m] = d1[s_index] * ds[offset + m] + d1[2] * dc[offset + m];
        }
    };
    fill(jacobians[0], 3, 0, a.ds, 0, dca);
    fill(jacobians[1], 4, 3, a.ds, 0, dca);
    fill(jacobians[2], 3, 0, b.ds, 1, dcb);
    fill(jacobians[3], 4, 3, b.ds, 1, dcb);
    return true;
}

bool GapSelfCost::Evaluate(double const* const* parameters, double* residuals,
                           double** jacobians) const {
    double const* both[4] = {parameters[0], parameters[1], parameters[0], parameters[1]};
    if (!jacobians) return both_.Evaluate(both, residuals, nullptr);
    double j[4][2 * 4];
    double* js[4] = {j[0], j[1], j[2], j[3]};
    if (!both_.Evaluate(both, residuals, js)) return false;
    for (int b = 0; b < 2; ++b) {
        if (!jacobians[b]) continue;
        const int size = b == 0 ? 3 : 4;
        for (int m = 0; m < 2 * size; ++m) jacobians[b][m] = j[b][m] + j[b + 2][m];
    }
    return true;
}

}  // namespace papercraft::detail
