// fit_surface: closed-form guesses, then Levenberg–Marquardt in Ceres, then model selection.
//
// 1. The segment is copied into normalised coordinates x' = (x − g) / L (g the area centroid,
//    L the bounding-box diagonal) so that tolerances, the smoothing ε and the conditioning of
//    the solves do not depend on where the segment is or how big it is.
// 2. Plane: the area-weighted PCA plane from exact triangle moments (PlaneMoments), refined by
//    LM on eq. 6 (the NormDiff weights make the PCA plane slightly off the eq. 6 minimum).
//    An exact plane (RMS ≤ exact_tolerance·L) or one within accept_error ends the fit there.
// 3. Conic guesses: axis directions from the face normals (detail/initial_guess.cpp explains
//    the scan), plus the warm start's axis; for each direction the closed-form cone and
//    cylinder, scored on a subsample of ≤ 512 faces. LM refines the best cone guess; the
//    cylinder LM starts from the better of the best cylinder guess and the refined cone made
//    cylindrical (same axis line, θ = π/2, radius at the centroid's height).
// 4. Selection (the plane-vs-conic rule): the cone is kept over the cylinder only if
//    RMS_cyl > cone_gain·RMS_cone + tol, the conic over the plane only if
//    RMS_plane > conic_gain·RMS_conic + tol, with tol = exact_tolerance·L; a simpler surface
//    whose max vertex error is ≤ accept_error always wins. RMS is the area-weighted vertex RMS
//    of |s|: a statistically stable measure of how well each surface explains the data.
// 5. The result is converted back, canonicalised and gauge-fixed at g (c = projection of g on
//    the axis), with θ exactly 0 or π/2 for planes and cylinders.
// Residuals are the smooth ω·NormDiff·s(v) (detail/fit_cost.hpp), not eq. 6's ω·NormDiff·Σ|s|:
// same minimiser for exact data, differentiable everywhere, and within a factor 3 of eq. 6.
#include "papercraft/surface/fit.hpp"

#include <ceres/manifold.h>
#include <ceres/problem.h>
#include <ceres/solver.h>
#include <ceres/sphere_manifold.h>

#include <Eigen/Eigenvalues>
#include <algorithm>
#include <array>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <numbers>
#include <optional>
#include <string>

#include "papercraft/core/error.hpp"
#include "papercraft/core/geometry.hpp"
#include "papercraft/surface/detail/fit_cost.hpp"
#include "papercraft/surface/detail/frame.hpp"
#include "papercraft/surface/detail/initial_guess.hpp"
#include "papercraft/surface/plane_moments.hpp"

namespace papercraft {

namespace {

constexpr double kHalfPi = std::numbers::pi / 2;
constexpr int kSampleFaces = 512;

double abs_dot_sum(const Conic& k, const std::array<Vec3, 3>& x, const Vec3& nf) {
    double sum = 0.0;
    for (const Vec3& v : x) sum += 1.0 - std::abs(k.normal_at(v).dot(nf));
    return sum;
}

/// Errors of a conic on the normalised data (exact r, no smoothing).
struct Metrics {
    double cost = 0;
    double max = 0;
    double rms = 0;
};

Metrics measure(const Conic& k, const detail::FitData& data, double lambda) {
    Metrics m;
    double sum = 0.0;
    for (int f = 0; f < data.num_faces(); ++f) {
        const std::array<Vec3, 3> x = {data.X[3 * f], data.X[3 * f + 1], data.X[3 * f + 2]};
        double ss = 0.0;
        for (const Vec3& v : x) {
            const double s = k.signed_distance(v);
            ss += s * s;
            m.max = std::max(m.max, std::abs(s));
        }
        sum += data.w[f] / 3.0 * ss;
        const double nd = 1.0 + lambda * abs_dot_sum(k, x, data.N[f]);
        m.cost += data.w[f] * data.w[f] * nd * nd * ss;
    }
    m.rms = std::sqrt(std::max(sum, 0.0));
    return m;
}

/// One LM solve of the given kind from `init` (normalised, canonical).
struct Solved {
    Conic conic;
    FitStatus status = FitStatus::Failed;
    int iterations = 0;
};

Solved solve(const detail::FitData& data, const Conic& init, SurfaceKind kind,
             const FitOptions& options) {
    Conic start = init;
    if (kind == SurfaceKind::Plane) start.angle = 0.0;
    if (kind == SurfaceKind::Cylinder) start.angle = kHalfPi;
    start.fix_gauge(Vec3::Zero());
    const Vec3 n0 = start.axis;
    const Vec3 e1 = detail::perpendicular(n0);
    const Vec3 e2 = n0.cross(e1);
    double axis[3] = {n0.x(), n0.y(), n0.z()};
    double rest[4] = {start.center.dot(e1), start.center.dot(e2), start.offset, start.angle};
    if (kind == SurfaceKind::Plane) rest[0] = rest[1] = 0.0;

    detail::FitCost cost(data, e1, e2, options.lambda, options.axis_smoothing);
    ceres::SphereManifold<3> sphere;
    ceres::SubsetManifold hold_theta(4, {3});
    ceres::SubsetManifold hold_plane(4, {0, 1, 3});
    ceres::Problem::Options po;
    po.cost_function_ownership = ceres::DO_NOT_TAKE_OWNERSHIP;
    po.manifold_ownership = ceres::DO_NOT_TAKE_OWNERSHIP;
    po.loss_function_ownership = ceres::DO_NOT_TAKE_OWNERSHIP;
    ceres::Problem problem(po);
    problem.AddResidualBlock(&cost, nullptr, axis, rest);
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
    // The cost measures h from the centroid 0, so the conic is (n, c − <c, n>·n, d, θ).
    Conic k;
    k.axis = Vec3(axis[0], axis[1], axis[2]);
    k.offset = rest[2];
    k.angle = rest[3];
    const double len = k.axis.norm();
    if (!k.axis.allFinite() || !std::isfinite(k.offset) || !std::isfinite(k.angle) ||
        !(len > 0.0) || !std::isfinite(rest[0]) || !std::isfinite(rest[1])) {
        out.conic = start;
        out.status = FitStatus::Failed;
        return out;
    }
    k.axis /= len;
    const Vec3 c = rest[0] * e1 + rest[1] * e2;
    k.center = c - c.dot(k.axis) * k.axis;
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

/// The segment copied into normalised coordinates, with what the fit needs about it.
struct Prepared {
    detail::FitData data;
    Vec3 g = Vec3::Zero();  // area centroid
    double L = 0;           // bounding-box diagonal
    double area = 0;
    Vec3 plane_normal{0, 0, 1};
};

/// A deterministic plane through points that do not determine one (zero area).
Conic degenerate_plane(const TriMesh& mesh, std::span<const int> faces, const Vec3& g) {
    Vec3 mean = Vec3::Zero();
    int count = 0;
    for (int f : faces)
        for (int v : mesh.F[f]) {
            mean += mesh.V[v];
            ++count;
        }
    mean /= std::max(count, 1);
    Mat3 cov = Mat3::Zero();
    for (int f : faces)
        for (int v : mesh.F[f]) cov.noalias() += (mesh.V[v] - mean) * (mesh.V[v] - mean).transpose();
    const Eigen::SelfAdjointEigenSolver<Mat3> eig(cov);
    const Vec3 lambda = eig.eigenvalues();
    Vec3 normal(0, 0, 1);
    if (lambda[2] > 0.0) {
        // Points spread in a plane: its normal; on a line: a fixed perpendicular of the line.
        normal = lambda[1] > 1e-20 * lambda[2] ? Vec3(eig.eigenvectors().col(0))
                                                : detail::perpendicular(eig.eigenvectors().col(2));
    }
    Conic k = Conic::plane(normal, g);
    return k;
}

FitCandidate to_absolute(const Solved& s, SurfaceKind kind, const Prepared& p,
                         const FitOptions& options) {
    FitCandidate c;
    c.kind = kind;
    c.status = s.status;
    c.iterations = s.iterations;
    const Metrics m = measure(s.conic, p.data, options.lambda);
    c.cost = m.cost * p.L * p.L;
    c.max_vertex_error = m.max * p.L;
    c.rms_vertex_error = m.rms * p.L;
    Conic k = s.conic;
    k.center = p.g + p.L * s.conic.center;
    k.offset = p.L * s.conic.offset;
    k.fix_gauge(p.g);
    if (kind == SurfaceKind::Plane) k.angle = 0.0;
    if (kind == SurfaceKind::Cylinder) k.angle = kHalfPi;
    c.conic = k;
    return c;
}

std::string format(const char* fmt, double a, double b = 0, double c = 0, double d = 0) {
    char buf[256];
    std::snprintf(buf, sizeof buf, fmt, a, b, c, d);
    return buf;
}

}  // namespace

double face_distance(const Conic& conic, const TriMesh& mesh, int face, double lambda) {
    const Face& t = mesh.F[face];
    const Vec3 nf = face_normal(mesh, face);
    double sum_s = 0.0;
    double sum_n = 0.0;
    for (int v : t) {
        const Vec3& x = mesh.V[v];
        sum_s += std::abs(conic.signed_distance(x));
        sum_n += 1.0 - std::abs(conic.normal_at(x).dot(nf));
    }
    return (1.0 + lambda * sum_n) * sum_s;
}

VertexError vertex_error(const Conic& conic, const TriMesh& mesh, std::span<const int> faces) {
    VertexError e;
    double sum = 0.0;
    double weight = 0.0;
    double plain = 0.0;
    int count = 0;
    for (int f : faces) {
        const double a = face_area(mesh, f) / 3.0;
        for (int v : mesh.F[f]) {
            const double s = conic.signed_distance(mesh.V[v]);
            e.max = std::max(e.max, std::abs(s));
            sum += a * s * s;
            plain += s * s;
            ++count;
        }
        weight += 3.0 * a;
    }
    if (weight > 0.0)
        e.rms = std::sqrt(sum / weight);
    else if (count > 0)
        e.rms = std::sqrt(plain / count);
    return e;
}

void FitOptions::validate() const {
    auto fail = [](const char* what) {
        throw InvalidOptionError(std::string("FitOptions::") + what);
    };
    if (!std::isfinite(lambda) || lambda < 0.0) fail("lambda must be finite and >= 0");
    if (max_iterations < 1) fail("max_iterations must be >= 1");
    if (!std::isfinite(conic_gain) || conic_gain < 1.0) fail("conic_gain must be finite and >= 1");
    if (!std::isfinite(cone_gain) || cone_gain < 1.0) fail("cone_gain must be finite and >= 1");
    if (!std::isfinite(accept_error) || accept_error < 0.0)
        fail("accept_error must be finite and >= 0");
    if (!std::isfinite(exact_tolerance) || exact_tolerance < 0.0)
        fail("exact_tolerance must be finite and >= 0");
    if (!std::isfinite(axis_smoothing) || !(axis_smoothing > 0.0))
        fail("axis_smoothing must be finite and > 0");
    if (axis_candidates < 2) fail("axis_candidates must be >= 2");
    if (min_conic_faces < 1) fail("min_conic_faces must be >= 1");
    if (!std::isfinite(function_tolerance) || !(function_tolerance > 0.0))
        fail("function_tolerance must be finite and > 0");
    if (!std::isfinite(parameter_tolerance) || !(parameter_tolerance > 0.0))
        fail("parameter_tolerance must be finite and > 0");
}

const char* to_string(FitStatus status) {
    switch (status) {
        case FitStatus::Ok:
            return "ok";
        case FitStatus::NotConverged:
            return "not_converged";
        case FitStatus::Degenerate:
            return "degenerate";
        case FitStatus::Failed:
            return "failed";
    }
    return "unknown";
}

FitResult fit_surface(const TriMesh& mesh, std::span<const int> faces,
                      const FitOptions& options) {
    const auto start_time = std::chrono::steady_clock::now();
    options.validate();
    const int nv = mesh.num_vertices();
    for (int f : faces) {
        if (f < 0 || f >= mesh.num_faces())
            throw InvalidInputError("fit_surface: face index " + std::to_string(f) +
                                    " out of range");
        for (int v : mesh.F[f]) {
            if (v < 0 || v >= nv)
                throw InvalidInputError("fit_surface: face " + std::to_string(f) +
                                        " refers to missing vertex " + std::to_string(v));
            if (!mesh.V[v].allFinite())
                throw InvalidInputError("fit_surface: vertex " + std::to_string(v) +
                                        " is not finite");
        }
    }

    FitResult result;
    auto finish = [&](FitResult& r) {
        const VertexError e = vertex_error(r.conic, mesh, faces);
        r.max_vertex_error = e.max;
        r.rms_vertex_error = e.rms;
        double agree = 0.0;
        for (int f : faces)
            agree += face_area(mesh, f) *
                     r.conic.normal_at(face_centroid(mesh, f)).dot(face_normal(mesh, f));
        r.orientation = agree >= 0.0 ? 1 : -1;
        r.time_s =
            std::chrono::duration<double>(std::chrono::steady_clock::now() - start_time).count();
    };

    if (faces.empty()) {
        result.conic = Conic::plane(Vec3(0, 0, 1), Vec3::Zero());
        result.status = FitStatus::Degenerate;
        result.message = "no faces: a default plane";
        result.candidates.push_back({});
        finish(result);
        return result;
    }

    // Size, moments, normalised data.
    Prepared p;
    {
        const Vec3 origin = mesh.V[mesh.F[faces[0]][0]];
        PlaneMoments moments(origin);
        Vec3 lo = Vec3::Constant(std::numeric_limits<double>::infinity());
        Vec3 hi = -lo;
        for (int f : faces) {
            moments.add(mesh, f);
            for (int v : mesh.F[f]) {
                lo = lo.cwiseMin(mesh.V[v]);
                hi = hi.cwiseMax(mesh.V[v]);
            }
        }
        p.L = (hi - lo).norm();
        p.area = moments.area();
        p.g = moments.centroid();
        const PlaneFit pf = moments.fit();
        p.plane_normal = pf.normal;
        if (!(p.L > 0.0) || !(p.area > 1e-24 * p.L * p.L) || !std::isfinite(p.L)) {
            if (!(p.area > 1e-24 * p.L * p.L)) p.g = 0.5 * (lo + hi);
            result.conic = degenerate_plane(mesh, faces, p.g);
            result.kind = SurfaceKind::Plane;
            result.status = FitStatus::Degenerate;
            result.size = std::isfinite(p.L) ? p.L : 0.0;
            result.message = "the faces have no area: a plane through them";
            FitCandidate c;
            c.conic = result.conic;
            c.status = FitStatus::Degenerate;
            result.candidates.push_back(c);
            finish(result);
            result.candidates[0].max_vertex_error = result.max_vertex_error;
            result.candidates[0].rms_vertex_error = result.rms_vertex_error;
            return result;
        }
        const int nf = static_cast<int>(faces.size());
        p.data.X.resize(3 * static_cast<size_t>(nf));
        p.data.N.resize(nf);
        p.data.w.resize(nf);
        for (int i = 0; i < nf; ++i) {
            const int f = faces[i];
            for (int k = 0; k < 3; ++k) p.data.X[3 * i + k] = (mesh.V[mesh.F[f][k]] - p.g) / p.L;
            const Vec3 cr = face_cross(mesh, f);
            const double len = cr.norm();
            p.data.N[i] = len > 0.0 ? Vec3(cr / len) : Vec3::Zero();
            p.data.w[i] = 0.5 * len / p.area;
        }
    }
    result.size = p.L;
    const double tol = options.exact_tolerance;  // normalised units

    // Plane.
    const Solved plane = solve(p.data, Conic::plane(p.plane_normal, Vec3::Zero()),
                               SurfaceKind::Plane, options);
    Solved plane_fixed = plane;
    if (plane.status == FitStatus::Failed) {
        plane_fixed.conic = Conic::plane(p.plane_normal, Vec3::Zero());
    } else if (plane_fixed.conic.axis.dot(p.plane_normal) < 0.0) {
        plane_fixed.conic.axis = -plane_fixed.conic.axis;  // orient along the vector area
        plane_fixed.conic.offset = -plane_fixed.conic.offset;
    }
    result.candidates.push_back(to_absolute(plane_fixed, SurfaceKind::Plane, p, options));
    result.iterations = plane.iterations;
    const FitCandidate pc = result.candidates[0];  // a copy: candidates grows below

    auto choose = [&](size_t i, std::string why) -> FitResult {
        const FitCandidate& c = result.candidates[i];
        result.conic = c.conic;
        result.kind = c.kind;
        result.status = c.status;
        result.cost = c.cost;
        result.message = std::string(to_string(c.kind)) + ": " + why;
        finish(result);
        return result;
    };

    const int nf = p.data.num_faces();
    if (!options.allow_conic) return choose(0, "conics not allowed");
    if (nf < options.min_conic_faces) return choose(0, "too few faces for a conic");
    if (pc.rms_vertex_error <= tol * p.L) return choose(0, "exact plane");
    if (options.accept_error > 0.0 && pc.max_vertex_error <= options.accept_error)
        return choose(0, "within accept_error");

    // Conic guesses.
    const detail::Sample sample = detail::make_sample(p.data, kSampleFaces);
    std::vector<Vec3> axes = detail::candidate_axes(p.data, options.axis_candidates);
    std::vector<Conic> extra;
    if (options.warm_start) {
        Conic w = *options.warm_start;
        if (w.axis.allFinite() && w.center.allFinite() && std::isfinite(w.offset) &&
            std::isfinite(w.angle) && w.axis.norm() > 0.0) {
            w.canonicalize();
            w.center = (w.center - p.g) / p.L;
            w.offset /= p.L;
            w.fix_gauge(Vec3::Zero());
            axes.push_back(w.axis);
            extra.push_back(w);
        }
    }
    detail::Guess best_cone, best_cyl;
    for (const Vec3& n : axes) {
        detail::Guess g = detail::cone_given_axis(n, sample);
        if (g.score < best_cone.score) best_cone = g;
        g = detail::cylinder_given_axis(n, sample);
        if (g.score < best_cyl.score) best_cyl = g;
    }
    for (const Conic& w : extra) {
        const double score = detail::sample_score(w, sample);
        if (w.kind() != SurfaceKind::Cylinder && score < best_cone.score) best_cone = {w, score};
        if (w.kind() == SurfaceKind::Cylinder && score < best_cyl.score) best_cyl = {w, score};
    }

    std::optional<size_t> cone_index, cyl_index;
    Solved cone;
    if (std::isfinite(best_cone.score)) {
        cone = solve(p.data, best_cone.conic, SurfaceKind::Cone, options);
        result.iterations += cone.iterations;
        if (cone.status != FitStatus::Failed) {
            // A cone that came out as (numerically) a cylinder or a plane is left to those fits.
            if (cone.conic.kind() == SurfaceKind::Cone) {
                result.candidates.push_back(to_absolute(cone, SurfaceKind::Cone, p, options));
                cone_index = result.candidates.size() - 1;
            }
            // The refined cone made cylindrical, as a cylinder guess.
            if (cone.conic.angle > 0.0) {
                Conic k = cone.conic;
                k.offset = k.radius();
                k.angle = kHalfPi;
                const double score = detail::sample_score(k, sample);
                if (score < best_cyl.score) best_cyl = {k, score};
            }
        }
    }
    if (std::isfinite(best_cyl.score)) {
        const Solved cyl = solve(p.data, best_cyl.conic, SurfaceKind::Cylinder, options);
        result.iterations += cyl.iterations;
        if (cyl.status != FitStatus::Failed) {
            result.candidates.push_back(to_absolute(cyl, SurfaceKind::Cylinder, p, options));
            cyl_index = result.candidates.size() - 1;
        }
    }

    // Selection.
    const double abs_tol = tol * p.L;
    std::optional<size_t> conic_index = cyl_index ? cyl_index : cone_index;
    if (cyl_index && cone_index) {
        const FitCandidate& cy = result.candidates[*cyl_index];
        const FitCandidate& co = result.candidates[*cone_index];
        const bool cyl_accepted =
            options.accept_error > 0.0 && cy.max_vertex_error <= options.accept_error;
        if (!cyl_accepted && cy.rms_vertex_error > options.cone_gain * co.rms_vertex_error + abs_tol)
            conic_index = cone_index;
    }
    if (!conic_index) return choose(0, "no conic could be fitted");
    const FitCandidate& cc = result.candidates[*conic_index];
    if (pc.rms_vertex_error > options.conic_gain * cc.rms_vertex_error + abs_tol) {
        std::string why = format("RMS %.3g vs plane %.3g", cc.rms_vertex_error, pc.rms_vertex_error);
        if (cyl_index && cone_index && conic_index == cone_index)
            why += format(", cylinder %.3g", result.candidates[*cyl_index].rms_vertex_error);
        return choose(*conic_index, why);
    }
    return choose(0, format("RMS %.3g, within %.3g x the best conic's %.3g", pc.rms_vertex_error,
                            options.conic_gain, cc.rms_vertex_error));
}

}  // namespace papercraft
