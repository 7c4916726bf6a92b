// The fitting cost with an analytic Jacobian. One CostFunction holds every face of the
// segment: Ceres' per-residual-block overhead (a few hundred ns per block and per evaluation)
// would otherwise dominate a 10K-face fit, and per-face autodiff Jets cost ~8× the plain
// arithmetic. Work that depends only on a vertex (its distance and its derivatives) is done
// once per distinct vertex, the normal terms once per face corner. The derivatives below are those
// of the formulas exactly as written, with n an arbitrary (not necessarily unit) 3-vector, so the
// ambient Jacobian is exact and ceres::GradientChecker can compare it without a manifold as well as
// with one.
//
// Smoothing near the axis. With ρ = sqrt(|w|² + ε²) and u = w / ρ (DESIGN §2's smoothed
// radius), the distance uses r = <w, u> = |w|² / ρ rather than ρ itself: both have bounded
// derivatives on the axis, but this one is exact there (r = 0) and elsewhere off by only
// ε²/(2|w|), where ρ would add up to ε·sinθ to every vertex near an apex and keep exact cones
// from fitting exactly. The normal uses u = w / sqrt(|w|² + ε_N²) with a larger ε_N: at the
// apex the cone's normal jumps, and a vertex there would flip its NormDiff term as the axis
// crosses it, a crease in the cost that makes LM crawl. Within ~ε_N of the axis |u| < 1, which
// only reweights the residuals of faces at the apex (exact fits stay exact: s = 0 there).
//
// Per face-vertex, with q = x − c, hc = <q, n>, w = q − hc·n, ρ = sqrt(|w|² + ε²), u_s = w / ρ
// and (u_sᵀ ∂w) the derivative of ρ:
//   ∂w/∂n = −(hc·I + n qᵀ)           ∂w/∂a = −e1 + <e1, n>·n   (b: e2)
//   ∂ρ/∂n = −(hc·u_s + <u_s, n>·q)   ∂ρ/∂a = −<u_s, e1> + <e1, n><u_s, n>
//   ∂r = (2 − |u_s|²)·∂ρ
//   ∂s/∂n = sinθ·∂r/∂n + cosθ·x    ∂s/∂d = −1    ∂s/∂θ = r cosθ − h sinθ
// and for m = <N, N_f> = sinθ·<u, N_f> + cosθ·<n, N_f>, u = w / ρ_N, ρ_N = sqrt(|w|² + ε_N²),
// with z = (N_f − u<u, N_f>) / ρ_N (= the derivative of <u, N_f> with respect to w):
//   ∂m/∂n = −sinθ·(hc·z + <z, n>·q) + cosθ·N_f  ∂m/∂a = sinθ·(−<z, e1> + <e1, n><z, n>)
//   ∂m/∂θ = cosθ·<u, N_f> − sinθ·<n, N_f>
// NormDiff = 1 + λ Σ (1 − |m|) has ∂ = −λ Σ sign(m)·∂m; residual = ω·NormDiff·s.
#include "papercraft/surface/detail/fit_cost.hpp"

#include <ceres/manifold.h>
#include <ceres/problem.h>
#include <ceres/solver.h>
#include <ceres/sphere_manifold.h>

#include <Eigen/Eigenvalues>
#include <cmath>
#include <numbers>

#include "papercraft/surface/detail/frame.hpp"

namespace papercraft::detail {

namespace {

constexpr double kHalfPi = std::numbers::pi / 2;

/// What the face pass needs of a vertex: u is the normal's radial part (smoothed with ε_N).
struct VertexTerms {
    Vec3 q, u;
    double hc, inv_rho, s;
    double un, ue1, ue2;
    std::array<double, 7> ds;
};

/// Calls visit(row, ρ, g) for every residual row, g = ∂ρ/∂(n, a, b, d, θ) (7 values, only
/// when kJacobian). The heart of both cost functions.
template <bool kJacobian, class Visit>
void evaluate_rows(const FitData& data, const Vec3& e1, const Vec3& e2, double lambda,
                   const Smoothing& eps, double const* const* parameters, Visit&& visit) {
    const Vec3 n(parameters[0][0], parameters[0][1], parameters[0][2]);
    const double a = parameters[1][0];
    const double b = parameters[1][1];
    const double d = parameters[1][2];
    const SinCos t = sin_cos(parameters[1][3]);
    const double S = t.s;
    const double C = t.c;
    const Vec3 c = a * e1 + b * e2;
    const double e1n = e1.dot(n);
    const double e2n = e2.dot(n);
    const double eps2 = eps.distance * eps.distance;
    const double epsn2 = eps.normal * eps.normal;

    // Vertex pass: everything that does not depend on the face.
    thread_local std::vector<VertexTerms> terms;
    terms.resize(data.X.size());
    for (size_t i = 0; i < data.X.size(); ++i) {
        const Vec3& x = data.X[i];
        VertexTerms& v = terms[i];
        v.q = x - c;
        v.hc = v.q.dot(n);
        const Vec3 w = v.q - v.hc * n;
        const double w2 = w.squaredNorm();
        const double inv_rho_s = 1.0 / std::sqrt(w2 + eps2);
        v.inv_rho = 1.0 / std::sqrt(w2 + epsn2);
        v.u = w * v.inv_rho;
        const double r = w2 * inv_rho_s;
        const double h = x.dot(n);
        v.s = r * S + h * C - d;
        if constexpr (kJacobian) {
            v.un = v.u.dot(n);
            v.ue1 = v.u.dot(e1);
            v.ue2 = v.u.dot(e2);
            const Vec3 us = w * inv_rho_s;
            const double us_n = us.dot(n);
            const double kr = 2.0 - us.squaredNorm();
            const Vec3 dsn = (-S * kr) * (v.hc * us + us_n * v.q) + C * x;
            v.ds = {dsn.x(),
                    dsn.y(),
                    dsn.z(),
                    S * kr * (-us.dot(e1) + e1n * us_n),
                    S * kr * (-us.dot(e2) + e2n * us_n),
                    -1.0,
                    r * C - h * S};
        }
    }

    // Face pass: the normal terms and the residual rows.
    const int nf = data.num_faces();
    for (int f = 0; f < nf; ++f) {
        const Vec3& Nf = data.N[f];
        const double omega = data.w[f];
        const double nNf = n.dot(Nf);
        std::array<double, 3> m;
        std::array<std::array<double, 7>, 3> dm;
        double Nfe1 = 0.0, Nfe2 = 0.0;
        if constexpr (kJacobian) {
            Nfe1 = Nf.dot(e1);
            Nfe2 = Nf.dot(e2);
        }
        for (int k = 0; k < 3; ++k) {
            const VertexTerms& v = terms[data.F[f][k]];
            const double uNf = v.u.dot(Nf);
            m[k] = S * uNf + C * nNf;
            if constexpr (kJacobian) {
                const Vec3 z = (Nf - uNf * v.u) * v.inv_rho;
                const double zn = (nNf - uNf * v.un) * v.inv_rho;
                const double ze1 = (Nfe1 - uNf * v.ue1) * v.inv_rho;
                const double ze2 = (Nfe2 - uNf * v.ue2) * v.inv_rho;
                const Vec3 dmn = -S * (v.hc * z + zn * v.q) + C * Nf;
                dm[k] = {dmn.x(),
                         dmn.y(),
                         dmn.z(),
                         S * (-ze1 + e1n * zn),
                         S * (-ze2 + e2n * zn),
                         0.0,
                         C * uNf - S * nNf};
            }
        }
        const double nd = 1.0 + lambda * (3.0 - std::abs(m[0]) - std::abs(m[1]) - std::abs(m[2]));
        const double wnd = omega * nd;
        if constexpr (!kJacobian) {
            for (int k = 0; k < 3; ++k) visit(3 * f + k, wnd * terms[data.F[f][k]].s, nullptr);
        } else {
            std::array<double, 7> dnd{};
            for (int k = 0; k < 3; ++k) {
                const double sg = m[k] > 0.0 ? lambda : (m[k] < 0.0 ? -lambda : 0.0);
                for (int j = 0; j < 7; ++j) dnd[j] -= sg * dm[k][j];
            }
            for (int k = 0; k < 3; ++k) {
                const VertexTerms& v = terms[data.F[f][k]];
                std::array<double, 7> g;
                for (int j = 0; j < 7; ++j) g[j] = omega * (dnd[j] * v.s + nd * v.ds[j]);
                visit(3 * f + k, wnd * v.s, g.data());
            }
        }
    }
}

}  // namespace

Conic to_frame(Conic k, const Vec3& g, double L) {
    k.center = (k.center - g) / L;
    k.offset /= L;
    return k;
}

Conic from_frame(Conic k, const Vec3& g, double L) {
    k.center = g + L * k.center;
    k.offset *= L;
    return k;
}

Smoothing smoothing_for(double axis, double normal_edges, double area, double faces, double L) {
    return {axis, normal_edges * 1.52 * std::sqrt(area / faces) / L + axis};
}

FitBlocks fit_blocks(const Conic& c) {
    FitBlocks b;
    b.e1 = perpendicular(c.axis);
    b.e2 = c.axis.cross(b.e1);
    for (int i = 0; i < 3; ++i) b.axis[i] = c.axis[i];
    b.rest[0] = c.center.dot(b.e1);
    b.rest[1] = c.center.dot(b.e2);
    b.rest[2] = c.offset;
    b.rest[3] = c.angle;
    return b;
}

Conic conic_of(const double* axis, const double* rest, const Vec3& e1, const Vec3& e2) {
    Conic k;
    k.axis = Vec3(axis[0], axis[1], axis[2]).normalized();
    const Vec3 c = rest[0] * e1 + rest[1] * e2;
    k.center = c - c.dot(k.axis) * k.axis;
    k.offset = rest[2];
    k.angle = rest[3];
    return k;
}

FitCost::FitCost(const FitData& data, const Vec3& e1, const Vec3& e2, double lambda,
                 const Smoothing& eps)
    : data_(data), e1_(e1), e2_(e2), lambda_(lambda), eps_(eps) {
    set_num_residuals(3 * data.num_faces());
    mutable_parameter_block_sizes()->push_back(3);
    mutable_parameter_block_sizes()->push_back(4);
}

bool FitCost::Evaluate(double const* const* parameters, double* residuals,
                       double** jacobians) const {
    double* jn = jacobians ? jacobians[0] : nullptr;
    double* jp = jacobians ? jacobians[1] : nullptr;
    if (!jn && !jp) {
        evaluate_rows<false>(data_, e1_, e2_, lambda_, eps_, parameters,
                             [&](int row, double rho, const double*) { residuals[row] = rho; });
        return true;
    }
    evaluate_rows<true>(data_, e1_, e2_, lambda_, eps_, parameters,
                        [&](int row, double rho, const double* g) {
                            residuals[row] = rho;
                            if (jn)
                                for (int j = 0; j < 3; ++j) jn[3 * row + j] = g[j];
                            if (jp)
                                for (int j = 0; j < 4; ++j) jp[4 * row + j] = g[3 + j];
                        });
    return true;
}

CompressedFitCost::CompressedFitCost(const FitData& data, const Vec3& e1, const Vec3& e2,
                                     double lambda, const Smoothing& eps)
    : data_(data), e1_(e1), e2_(e2), lambda_(lambda), eps_(eps) {
    set_num_residuals(8);
    mutable_parameter_block_sizes()->push_back(3);
    mutable_parameter_block_sizes()->push_back(4);
}

bool CompressedFitCost::Evaluate(double const* const* parameters, double* residuals,
                                 double** jacobians) const {
    double* jn = jacobians ? jacobians[0] : nullptr;
    double* jp = jacobians ? jacobians[1] : nullptr;
    double cost = 0.0;
    if (!jn && !jp) {
        evaluate_rows<false>(data_, e1_, e2_, lambda_, eps_, parameters,
                             [&](int, double rho, const double*) { cost += rho * rho; });
        residuals[0] = std::sqrt(cost);
        for (int i = 1; i < 8; ++i) residuals[i] = 0.0;
        return std::isfinite(cost);
    }
    using Mat7 = Eigen::Matrix<double, 7, 7>;
    using Vec7 = Eigen::Matrix<double, 7, 1>;
    // Rows [g | ρ] are buffered and folded in by a blocked product: M = [J r]ᵀ[J r] holds JᵀJ,
    // Jᵀr and Σρ² at once (an unblocked rank-1 update per row costs three times as much).
    constexpr int kBlock = 256;
    using Block = Eigen::Matrix<double, kBlock, 8, Eigen::RowMajor>;
    thread_local Block block;
    Eigen::Matrix<double, 8, 8> M = Eigen::Matrix<double, 8, 8>::Zero();
    int fill = 0;
    evaluate_rows<true>(data_, e1_, e2_, lambda_, eps_, parameters,
                        [&](int, double rho, const double* g) {
                            double* row = block.row(fill).data();
                            for (int j = 0; j < 7; ++j) row[j] = g[j];
                            row[7] = rho;
                            if (++fill == kBlock) {
                                M.noalias() += block.transpose() * block;
                                fill = 0;
                            }
                        });
    if (fill > 0) M.noalias() += block.topRows(fill).transpose() * block.topRows(fill);
    const Mat7 G = M.topLeftCorner<7, 7>();
    const Vec7 jr = M.topRightCorner<7, 1>();
    cost = M(7, 7);
    if (!std::isfinite(cost) || !G.allFinite()) return false;
    const Eigen::SelfAdjointEigenSolver<Mat7> eig(G);
    const Vec7 lambda = eig.eigenvalues();
    const Mat7& V = eig.eigenvectors();
    const double floor = 1e-300 + 1e-15 * std::max(lambda.maxCoeff(), 0.0);
    const Vec7 vjr = V.transpose() * jr;
    double explained = 0.0;
    Eigen::Matrix<double, 8, 7> Jc = Eigen::Matrix<double, 8, 7>::Zero();
    for (int i = 0; i < 7; ++i) {
        if (lambda[i] > floor) {
            const double root = std::sqrt(lambda[i]);
            residuals[i] = vjr[i] / root;
            Jc.row(i) = root * V.col(i).transpose();
        } else {
            residuals[i] = 0.0;
        }
        explained += residuals[i] * residuals[i];
    }
    residuals[7] = std::sqrt(std::max(cost - explained, 0.0));
    if (jn)
        for (int r = 0; r < 8; ++r)
            for (int j = 0; j < 3; ++j) jn[3 * r + j] = Jc(r, j);
    if (jp)
        for (int r = 0; r < 8; ++r)
            for (int j = 0; j < 4; ++j) jp[4 * r + j] = Jc(r, 3 + j);
    return true;
}

Solved solve(const FitData& data, const Conic& init, SurfaceKind kind, const FitOptions& options,
             const Smoothing& eps, bool compressed) {
    Conic start = init;
    if (kind == SurfaceKind::Plane) start.angle = 0.0;
    if (kind == SurfaceKind::Cylinder) start.angle = kHalfPi;
    start.fix_gauge(Vec3::Zero());
    FitBlocks blocks = fit_blocks(start);
    double* axis = blocks.axis;
    double* rest = blocks.rest;
    const Vec3& e1 = blocks.e1;
    const Vec3& e2 = blocks.e2;
    if (kind == SurfaceKind::Plane) rest[0] = rest[1] = 0.0;

    FitCost full(data, e1, e2, options.lambda, eps);
    CompressedFitCost small(data, e1, e2, options.lambda, eps);
    ceres::CostFunction* cost = compressed ? static_cast<ceres::CostFunction*>(&small) : &full;
    ceres::SphereManifold<3> sphere;
    ceres::SubsetManifold hold_theta(4, {3});
    ceres::SubsetManifold hold_plane(4, {0, 1, 3});
    ceres::Problem::Options po;
    po.cost_function_ownership = ceres::DO_NOT_TAKE_OWNERSHIP;
    po.manifold_ownership = ceres::DO_NOT_TAKE_OWNERSHIP;
    po.loss_function_ownership = ceres::DO_NOT_TAKE_OWNERSHIP;
    ceres::Problem problem(po);
    problem.AddResidualBlock(cost, nullptr, axis, rest);
    problem.SetManifold(axis, &sphere);
    if (kind == SurfaceKind::Plane) problem.SetManifold(rest, &hold_plane);
    if (kind == SurfaceKind::Cylinder) problem.SetManifold(rest, &hold_theta);

    ceres::Solver::Options so;
    so.linear_solver_type = ceres::DENSE_QR;
    so.num_threads = 1;
    so.max_num_iterations = options.max_iterations;
    so.function_tolerance = options.function_tolerance;
    so.parameter_tolerance = options.parameter_tolerance;
    so.gradient_tolerance = 1e-20;
    so.logging_type = ceres::SILENT;
    so.minimizer_progress_to_stdout = false;
    ceres::Solver::Summary summary;
    ceres::Solve(so, &problem, &summary);

    Solved out;
    out.iterations = summary.num_successful_steps + summary.num_unsuccessful_steps;
    for (const ceres::IterationSummary& it : summary.iterations)
        if (it.iteration > 0 && it.step_is_successful && it.cost + it.cost_change > 0.0)
            out.last_decrease = it.cost_change / (it.cost + it.cost_change);
    // The cost measures h from the centroid 0, so the conic is (n, c − <c, n>·n, d, θ).
    const double len = Vec3(axis[0], axis[1], axis[2]).norm();
    bool finite = std::isfinite(len) && len > 0.0;
    for (int i = 0; i < 4; ++i) finite &= std::isfinite(rest[i]);
    if (!finite) {
        out.conic = start;
        out.status = FitStatus::Failed;
        return out;
    }
    Conic k = conic_of(axis, rest, e1, e2);
    k.canonicalize();
    if (kind == SurfaceKind::Plane) k.angle = 0.0;
    if (kind == SurfaceKind::Cylinder) k.angle = kHalfPi;
    k.fix_gauge(Vec3::Zero());
    out.conic = k;
    switch (summary.termination_type) {
        case ceres::CONVERGENCE:
            out.status = FitStatus::Ok;
            break;
        case ceres::NO_CONVERGENCE:
            out.status = FitStatus::NotConverged;
            break;
        default:
            out.status = FitStatus::Failed;
            break;
    }
    return out;
}

}  // namespace papercraft::detail
