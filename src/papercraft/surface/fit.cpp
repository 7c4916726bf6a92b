// fit_surface: closed-form guesses, Levenberg–Marquardt in Ceres, model selection.
//
// 1. The segment is copied into normalised coordinates x' = (x − g) / L (g the area centroid,
//    L the bounding-box diagonal), its distinct vertices once each, so that tolerances, the
//    smoothing lengths and the conditioning of the solves do not depend on where the segment is
//    or how big it is.
// 2. Plane: the area-weighted PCA plane from exact triangle moments (PlaneMoments). An exact
//    plane (RMS ≤ exact_tolerance·L), one within accept_error, too few faces or
//    allow_conic = false end the fit there. Otherwise the eq. 6 plane is solved (LM from the
//    PCA plane) only if the plane could be chosen (step 6).
// 3. Conic guesses, scored on the vertices of ≤ 256 faces: cones and cylinders for axis
//    directions from the face normals (detail/initial_guess.cpp explains the scan), nearly flat
//    cylinders for axis directions in the tangent plane (a curvature fit; a circle fit cannot
//    see them), and the warm start.
// 4. LM (Ceres, axis on SphereManifold<3>, detail::solve) from the best cone guess, then from
//    the better of the best cylinder guess and that cone made cylindrical. Segments with more
//    than subsample_faces faces are solved on a fixed-stride subsample first. A solve that after
//    8 iterations is still worse than the plane by the gain, and whose surface is too nearly
//    planar to ever close the gap, gives up (a degenerate fit creeping towards a plane).
// 5. Candidates that could be chosen are polished by LM on all faces (the subsample's optimum is
//    within a few percent of the full one, so the others cannot be chosen).
// 6. Selection, the plane-vs-conic rule: with accept_error set, the simplest surface (plane,
//    cylinder, cone) within it. Otherwise the cone is kept over the cylinder only if
//    RMS_cyl > cone_gain·RMS_cone + tol, the conic over the plane only if
//    RMS_plane > conic_gain·RMS_conic + tol, tol = exact_tolerance·L. RMS is the area-weighted
//    vertex RMS of |s|, a stable measure of how well each surface explains the data.
// 7. The result is converted back, canonicalised and gauge-fixed at g (c = projection of g on
//    the axis), with θ exactly 0 or π/2 for planes and cylinders.
// Residuals are the smooth ω·NormDiff·s(v) (detail/fit_cost.hpp), not eq. 6's ω·NormDiff·Σ|s|:
// the same minimiser for exact data, differentiable everywhere, and within a factor 3 of eq. 6.
// Ceres sees them compressed to 8 residuals with the same normal equations
// (detail::CompressedFitCost), so its LM takes the same steps at a fraction of the cost.
#include "papercraft/surface/fit.hpp"

#include <Eigen/Eigenvalues>
#include <algorithm>
#include <array>
#include <chrono>
#include <cstdint>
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
constexpr int kSampleFaces = 256;

using detail::Solved;

/// Errors of a conic on the normalised data (exact r, no smoothing).
struct Metrics {
    double cost = 0;
    double max = 0;
    double rms = 0;
};

Metrics measure(const Conic& k, const detail::FitData& data, double lambda) {
    const detail::ConicEvaluator e(k);
    thread_local std::vector<double> s;
    thread_local std::vector<Vec3> normal;
    s.resize(data.X.size());
    normal.resize(data.X.size());
    Metrics m;
    for (size_t i = 0; i < data.X.size(); ++i) {
        s[i] = e.s(data.X[i]);
        normal[i] = e.normal(data.X[i]);
        m.max = std::max(m.max, std::abs(s[i]));
    }
    double sum = 0.0;
    for (int f = 0; f < data.num_faces(); ++f) {
        double ss = 0.0, nd = 1.0;
        for (int v : data.F[f]) {
            ss += s[v] * s[v];
            nd += lambda * (1.0 - std::abs(normal[v].dot(data.N[f])));
        }
        sum += data.w[f] / 3.0 * ss;
        m.cost += data.w[f] * data.w[f] * nd * nd * ss;
    }
    m.rms = std::sqrt(std::max(sum, 0.0));
    return m;
}

/// The distinct vertices of `faces`, ascending, and each face's corners as indices into them.
/// A marker array over all vertices when the segment is not tiny relative to the mesh, a sort
/// otherwise; both give the same result.
void gather_vertices(const TriMesh& mesh, std::span<const int> faces, std::vector<int>& ids,
                     std::vector<std::array<int, 3>>& corners) {
    const size_t nf = faces.size();
    corners.resize(nf);
    ids.clear();
    if (static_cast<size_t>(mesh.num_vertices()) <= 16 * 3 * nf) {
        std::vector<int> local(mesh.num_vertices(), -1);
        for (int f : faces)
            for (int v : mesh.F[f]) local[v] = 0;
        for (int v = 0; v < mesh.num_vertices(); ++v)
            if (local[v] == 0) {
                local[v] = static_cast<int>(ids.size());
                ids.push_back(v);
            }
        for (size_t i = 0; i < nf; ++i)
            for (int k = 0; k < 3; ++k) corners[i][k] = local[mesh.F[faces[i]][k]];
        return;
    }
    for (int f : faces)
        for (int v : mesh.F[f]) ids.push_back(v);
    std::sort(ids.begin(), ids.end());
    ids.erase(std::unique(ids.begin(), ids.end()), ids.end());
    for (size_t i = 0; i < nf; ++i)
        for (int k = 0; k < 3; ++k)
            corners[i][k] = static_cast<int>(
                std::lower_bound(ids.begin(), ids.end(), mesh.F[faces[i]][k]) - ids.begin());
}

/// The segment copied into normalised coordinates, with what the fit needs about it.
struct Prepared {
    detail::FitData data;
    Vec3 g = Vec3::Zero();  // area centroid
    double L = 0;           // bounding-box diagonal
    double area = 0;
    Vec3 plane_normal{0, 0, 1};
};

/// Throws InvalidInputError unless every face index is in range, refers to existing vertices
/// and those are finite.
void check_faces(const TriMesh& mesh, std::span<const int> faces, const char* caller) {
    const int nv = mesh.num_vertices();
    for (int f : faces) {
        if (f < 0 || f >= mesh.num_faces())
            throw InvalidInputError(std::string(caller) + ": face index " + std::to_string(f) +
                                    " out of range");
        for (int v : mesh.F[f]) {
            if (v < 0 || v >= nv)
                throw InvalidInputError(std::string(caller) + ": face " + std::to_string(f) +
                                        " refers to missing vertex " + std::to_string(v));
            if (!mesh.V[v].allFinite())
                throw InvalidInputError(std::string(caller) + ": vertex " + std::to_string(v) +
                                        " is not finite");
        }
    }
}

/// The size, moments and normalised data of `faces` (not empty, checked). `data` is left empty
/// when the faces have no area (or no finite size): then `g` is where a plane through them goes.
Prepared prepare(const TriMesh& mesh, std::span<const int> faces) {
    Prepared p;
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
    p.plane_normal = moments.fit().normal;
    if (!(p.L > 0.0) || !(p.area > 1e-24 * p.L * p.L) || !std::isfinite(p.L)) {
        if (!(p.area > 1e-24 * p.L * p.L)) p.g = 0.5 * (lo + hi);
        return p;
    }
    p.data = detail::make_fit_data(mesh, faces, p.g, p.L, p.area);
    return p;
}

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
        for (int v : mesh.F[f])
            cov.noalias() += (mesh.V[v] - mean) * (mesh.V[v] - mean).transpose();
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

/// A candidate in mesh units (metrics filled in by the caller).
FitCandidate to_absolute(const Solved& s, SurfaceKind kind, const Prepared& p) {
    FitCandidate c;
    c.kind = kind;
    c.status = s.status;
    c.iterations = s.iterations;
    Conic k = detail::from_frame(s.conic, p.g, p.L);
    k.fix_gauge(p.g);
    if (kind == SurfaceKind::Plane) k.angle = 0.0;
    if (kind == SurfaceKind::Cylinder) k.angle = kHalfPi;
    c.conic = k;
    return c;
}

/// The inverse of to_absolute: a conic in mesh units (any finite one) in the normalised frame
/// of `p`, canonical and gauge-fixed at the centroid; nullopt if it is not finite.
std::optional<Conic> to_normalised(Conic k, const Prepared& p) {
    if (!(k.axis.allFinite() && k.center.allFinite() && std::isfinite(k.offset) &&
          std::isfinite(k.angle) && k.axis.norm() > 0.0))
        return std::nullopt;
    k.canonicalize();
    k = detail::to_frame(k, p.g, p.L);
    k.fix_gauge(Vec3::Zero());
    return k;
}

/// The solves' smoothing lengths for the data of `p` (normalised): ε as given, ε_N in units of
/// the typical edge length (that of an equilateral triangle of the mean face area).
detail::Smoothing smoothing_of(const FitOptions& options, const Prepared& p) {
    return detail::smoothing_for(options.axis_smoothing, options.normal_smoothing, p.area,
                                 p.data.num_faces(), p.L);
}

/// RMS distance of the sample points, projected onto the conic, to their least-squares plane:
/// how far from planar the conic is over the segment.
double nonplanarity(const Conic& k, const detail::Sample& sample) {
    Vec3 mean = Vec3::Zero();
    double total = 0.0;
    std::vector<Vec3> on(sample.x.size());
    for (size_t i = 0; i < sample.x.size(); ++i) {
        on[i] = k.project(sample.x[i]);
        mean += sample.w[i] * on[i];
        total += sample.w[i];
    }
    if (!(total > 0.0)) return 0.0;
    mean /= total;
    Mat3 cov = Mat3::Zero();
    for (size_t i = 0; i < on.size(); ++i)
        cov.noalias() += sample.w[i] * (on[i] - mean) * (on[i] - mean).transpose();
    const Eigen::SelfAdjointEigenSolver<Mat3> eig(cov / total);
    return std::sqrt(std::max(eig.eigenvalues()[0], 0.0));
}

/// At most max_faces faces of `data` at a fixed stride, weights renormalised, vertices
/// re-indexed.
detail::FitData subsample(const detail::FitData& data, int max_faces) {
    detail::FitData out;
    const int nf = data.num_faces();
    const int stride = (nf + max_faces - 1) / max_faces;
    std::vector<int> local(data.X.size(), -1);
    double total = 0.0;
    for (int f = 0; f < nf; f += stride) {
        std::array<int, 3> corners;
        for (int k = 0; k < 3; ++k) {
            int& id = local[data.F[f][k]];
            if (id < 0) {
                id = static_cast<int>(out.X.size());
                out.X.push_back(data.X[data.F[f][k]]);
            }
            corners[k] = id;
        }
        out.F.push_back(corners);
        out.N.push_back(data.N[f]);
        out.w.push_back(data.w[f]);
        total += data.w[f];
    }
    for (double& w : out.w) w = total > 0.0 ? w / total : 1.0 / out.w.size();
    return out;
}

std::string format(const char* fmt, double a, double b = 0, double c = 0, double d = 0) {
    char buf[256];
    std::snprintf(buf, sizeof buf, fmt, a, b, c, d);
    return buf;
}

}  // namespace

detail::FitData detail::make_fit_data(const TriMesh& mesh, std::span<const int> faces,
                                      const Vec3& origin, double scale, double area) {
    FitData data;
    std::vector<int> ids;
    gather_vertices(mesh, faces, ids, data.F);
    data.X.resize(ids.size());
    for (size_t i = 0; i < ids.size(); ++i) data.X[i] = (mesh.V[ids[i]] - origin) / scale;
    data.N.resize(faces.size());
    data.w.resize(faces.size());
    for (size_t i = 0; i < faces.size(); ++i) {
        const Vec3 cr = face_cross(mesh, faces[i]);
        const double len = cr.norm();
        data.N[i] = len > 0.0 ? Vec3(cr / len) : Vec3::Zero();
        data.w[i] = 0.5 * len / area;
    }
    return data;
}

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
    const detail::ConicEvaluator eval(conic);
    VertexError e;
    double sum = 0.0;
    double weight = 0.0;
    double plain = 0.0;
    int count = 0;
    for (int f : faces) {
        const double a = face_area(mesh, f) / 3.0;
        for (int v : mesh.F[f]) {
            const double s = eval.s(mesh.V[v]);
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

double surface_cost(const Conic& conic, const TriMesh& mesh, std::span<const int> faces,
                    double lambda) {
    const detail::ConicEvaluator eval(conic);
    double area = 0.0;
    for (int f : faces) area += face_area(mesh, f);
    if (!(area > 0.0)) return 0.0;
    double cost = 0.0;
    for (int f : faces) {
        const Vec3 nf = face_normal(mesh, f);
        const double w = face_area(mesh, f) / area;
        double ss = 0.0, nd = 1.0;
        for (int v : mesh.F[f]) {
            const double s = eval.s(mesh.V[v]);
            ss += s * s;
            nd += lambda * (1.0 - std::abs(eval.normal(mesh.V[v]).dot(nf)));
        }
        cost += w * w * nd * nd * ss;
    }
    return cost;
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
    if (!std::isfinite(normal_smoothing) || !(normal_smoothing > 0.0))
        fail("normal_smoothing must be finite and > 0");
    if (axis_candidates < 2) fail("axis_candidates must be >= 2");
    if (min_conic_faces < 1) fail("min_conic_faces must be >= 1");
    if (subsample_faces < 0 || (subsample_faces > 0 && subsample_faces < 100))
        fail("subsample_faces must be 0 or >= 100");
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

namespace {
// How far towards the axis a vertex may lie, as a fraction of the distance from the surface to
// the axis along the normal (the focal distance): nearest-point projection onto the surface
// stretches the region around it by 1 / (1 − fraction), 2 at one half.
constexpr double kMaxFocalFraction = 0.5;
// A patch folds over its surface when more than this fraction of its projected area faces the
// other way from the rest (a noisy scan's creases stay far below it; a thin plate's two sides
// are at one half).
constexpr double kMaxFoldedFraction = 0.05;
// A curved surface may pass through every vertex of a coarse mesh and still miss its faces: a
// tilted cylinder through the corners of a polygonal cylinder's two rims (xcylinder.obj, 20
// sides: every vertex within 0.064 of it, face centroids up to 0.57 away). Refused when a face
// centroid lies farther from the surface than twice the largest vertex distance plus this
// fraction of the patch's bounding-box diagonal (a fine mesh's chords sag far less).
constexpr double kMaxCentroidGap = 0.05;
}  // namespace

DevelopmentCheck::DevelopmentCheck(const TriMesh& mesh, std::span<const int> faces)
    : mesh_(&mesh), faces_(faces.begin(), faces.end()) {
    if (faces_.empty()) return;
    Vec3 lo = mesh.V[mesh.F[faces_[0]][0]], hi = lo;
    for (int f : faces_)
        for (int v : mesh.F[f]) lo = lo.cwiseMin(mesh.V[v]), hi = hi.cwiseMax(mesh.V[v]);
    diagonal_ = (hi - lo).norm();
}

const std::vector<std::pair<int, int>>& DevelopmentCheck::boundary() const {
    if (boundary_ready_) return boundary_;
    // Half-edges as 64-bit keys (from, to): sorting those is several times faster than pairs.
    auto key = [](int a, int b) { return (static_cast<std::uint64_t>(a) << 32) | static_cast<std::uint32_t>(b); };
    std::vector<std::uint64_t> half_edges;
    half_edges.reserve(3 * faces_.size());
    for (int f : faces_)
        for (int i = 0; i < 3; ++i) half_edges.push_back(key(mesh_->F[f][i], mesh_->F[f][(i + 1) % 3]));
    std::sort(half_edges.begin(), half_edges.end());
    for (const std::uint64_t e : half_edges) {
        const int a = static_cast<int>(e >> 32), b = static_cast<int>(e & 0xffffffffu);
        if (!std::binary_search(half_edges.begin(), half_edges.end(), key(b, a))) boundary_.emplace_back(a, b);
    }
    boundary_ready_ = true;
    return boundary_;
}

bool DevelopmentCheck::operator()(const Conic& conic) const {
    if (faces_.empty()) return true;
    const TriMesh& mesh = *mesh_;
    if (conic.kind() == SurfaceKind::Plane) {
        // Folds: the faces' area projected onto the plane, by the side of it they face. The part
        // unrolls to its boundary's projection; where faces turn their back on the plane (the
        // two sides of a thin plate) that outline no longer covers them. (Curved surfaces are
        // not tested so: on truck.obj that refused parts whose outlines did cover their faces,
        // and left more of the input uncovered, RMS 0.0179 -> 0.0214 L.)
        double facing = 0.0, away = 0.0;
        for (int f : faces_) {
            const double a = conic.axis.dot(face_cross(mesh, f));
            (a >= 0.0 ? facing : away) += std::abs(a);
        }
        return std::min(facing, away) <= kMaxFoldedFraction * (facing + away);
    }
    const Vec3 e1 = detail::perpendicular(conic.axis), e2 = conic.axis.cross(e1);
    // Angles about the axis as a "diamond" pseudo-angle in [0, 4): monotone in the true angle,
    // a turn is 4 and opposite directions differ by exactly 2, so sectors, the short way round
    // and winding numbers come out as with atan2, at a fraction of its cost.
    constexpr double kTurn = 4.0;
    auto angle = [&](const Vec3& x) {
        const Vec3 w = x - conic.center;
        const double u = w.dot(e1), v = w.dot(e2);
        const double m = std::abs(u) + std::abs(v);
        if (!(m > 0.0)) return 0.0;
        return v >= 0.0 ? (u >= 0.0 ? v / m : 1.0 - u / m) : (u < 0.0 ? 2.0 - v / m : 3.0 + u / m);
    };
    const std::optional<Vec3> apex = conic.apex();
    const double sin_theta = std::sin(conic.angle);
    // One pass over the vertices (each once per face using it): the largest error (for the
    // apex reach), vertices halfway to the axis, and which of 64 sectors about the axis the
    // patch's edges sweep (a boundary can wind round the axis only if they sweep them all).
    constexpr int kSectors = 64;
    std::array<bool, kSectors> covered{};
    auto sector = [&](double phi) {
        return std::clamp(static_cast<int>(phi / kTurn * kSectors), 0, kSectors - 1);
    };
    for (int f : faces_) {
        const double phi[3] = {angle(mesh.V[mesh.F[f][0]]), angle(mesh.V[mesh.F[f][1]]),
                               angle(mesh.V[mesh.F[f][2]])};
        for (int i = 0; i < 3; ++i) {
            double d = phi[(i + 1) % 3] - phi[i];
            d -= kTurn * std::round(d / kTurn);  // the short way round
            const int first = sector(phi[i]), steps = static_cast<int>(std::abs(d) / kTurn * kSectors) + 1;
            for (int k = 0; k <= steps; ++k) covered[(first + (d >= 0 ? k : -k) + 2 * kSectors) % kSectors] = true;
        }
    }
    // A vertex halfway or more from the surface to the axis, along the normal (the focal
    // distance there is r/sinθ for the foot of the normal, r from the axis), fails the patch
    // unless it lies within `reach` of the apex, where every vertex is near the axis; reach
    // depends on the largest error, so the farthest such vertex from the apex is kept.
    double max_error = 0.0, nearest_apex = std::numeric_limits<double>::infinity();
    double farthest_halfway = -1.0;  // from the apex (infinite without one); −1: none
    double centroid_gap = 0.0;       // the largest distance of a face centroid (kMaxCentroidGap)
    for (int f : faces_) {
        centroid_gap = std::max(centroid_gap, std::abs(conic.signed_distance(face_centroid(mesh, f))));
        for (int v : mesh.F[f]) {
            const Vec3& x = mesh.V[v];
            const double s = conic.signed_distance(x);
            max_error = std::max(max_error, std::abs(s));
            const double to_apex = apex ? (x - *apex).norm() : std::numeric_limits<double>::infinity();
            nearest_apex = std::min(nearest_apex, to_apex);
            if (s >= 0.0) continue;
            const Vec3 w = x - conic.center;
            const double r = (w - w.dot(conic.axis) * conic.axis).norm();
            if (-s > kMaxFocalFraction * (r - s * sin_theta) / sin_theta)
                farthest_halfway = std::max(farthest_halfway, to_apex);
        }
    }
    const double reach = std::max(2.0 * max_error, 0.02 * diagonal_);
    if (farthest_halfway > reach) return false;
    if (centroid_gap > 2.0 * max_error + kMaxCentroidGap * diagonal_) return false;
    if (!std::all_of(covered.begin(), covered.end(), [](bool c) { return c; })) return true;
    double total = 0.0;
    for (const auto& [a, b] : boundary()) {
        const double d = angle(mesh.V[b]) - angle(mesh.V[a]);
        total += d - kTurn * std::round(d / kTurn);
    }
    const bool winds = std::abs(std::round(total / kTurn)) >= 1.0;
    return !winds || (apex && nearest_apex <= reach);
}

bool has_development(const Conic& conic, const TriMesh& mesh, std::span<const int> faces) {
    return DevelopmentCheck(mesh, faces)(conic);
}

FitResult fit_surface(const TriMesh& mesh, std::span<const int> faces, const FitOptions& options) {
    const auto start_time = std::chrono::steady_clock::now();
    options.validate();
    check_faces(mesh, faces, "fit_surface");

    FitResult result;
    auto finish = [&](FitResult& r) {
        const VertexError e = vertex_error(r.conic, mesh, faces);
        r.max_vertex_error = e.max;
        r.rms_vertex_error = e.rms;
        const detail::ConicEvaluator eval(r.conic);
        double agree = 0.0;
        for (int f : faces)
            agree += eval.normal(face_centroid(mesh, f)).dot(face_cross(mesh, f));  // area-weighted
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
    const Prepared p = prepare(mesh, faces);
    if (p.data.F.empty()) {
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
    result.size = p.L;
    const double tol = options.exact_tolerance;  // normalised units
    const int nf = p.data.num_faces();
    const detail::Smoothing eps = smoothing_of(options, p);

    // Large segments are solved on a subsample first, then polished on all faces.
    const bool subsampled = options.subsample_faces > 0 && nf > options.subsample_faces;
    const detail::FitData sub =
        subsampled ? subsample(p.data, options.subsample_faces) : detail::FitData{};
    const detail::FitData& first = subsampled ? sub : p.data;

    struct Work {
        SurfaceKind kind;
        Solved solved;
        Metrics metrics;
        bool polished = false;
    };
    std::vector<Work> work;
    auto add = [&](SurfaceKind kind, const Solved& s) {
        work.push_back({kind, s, measure(s.conic, p.data, options.lambda), !subsampled});
        result.iterations += s.iterations;
    };
    auto orient_plane = [&](Solved& s) {
        if (s.status == FitStatus::Failed) s.conic = Conic::plane(p.plane_normal, Vec3::Zero());
        if (s.conic.axis.dot(p.plane_normal) < 0.0) {  // orient along the vector area
            s.conic.axis = -s.conic.axis;
            s.conic.offset = -s.conic.offset;
        }
    };
    // Brings a candidate to the optimum on all faces (from its subsample solution, or for the
    // PCA plane from scratch). Exact candidates are left alone: the solver could only fail to
    // improve them, step after rejected step.
    auto polish = [&](Work& w) {
        if (w.polished) return;
        w.polished = true;
        if (w.metrics.rms <= tol) return;
        Conic start = w.solved.conic;
        int spent = 0;
        if (subsampled && w.solved.iterations == 0) {  // the PCA plane: the subsample first
            const Solved q = detail::solve(first, start, w.kind, options, eps);
            spent = q.iterations;
            result.iterations += q.iterations;
            if (q.status != FitStatus::Failed) start = q.conic;
        }
        Solved s = detail::solve(p.data, start, w.kind, options, eps);
        s.iterations += spent;
        result.iterations += s.iterations;
        if (s.status == FitStatus::Failed) {  // keep the parameters from before
            w.solved.status = FitStatus::Failed;
            w.solved.iterations += s.iterations;
            return;
        }
        const int before = w.solved.iterations;
        w.solved = s;
        w.solved.iterations += before;
        if (w.kind == SurfaceKind::Plane) orient_plane(w.solved);
        w.metrics = measure(s.conic, p.data, options.lambda);
    };
    auto publish = [&]() {
        result.candidates.clear();
        for (const Work& w : work) {
            FitCandidate c = to_absolute(w.solved, w.kind, p);
            c.cost = w.metrics.cost * p.L * p.L;
            c.max_vertex_error = w.metrics.max * p.L;
            c.rms_vertex_error = w.metrics.rms * p.L;
            result.candidates.push_back(c);
        }
    };
    auto choose = [&](size_t i, const std::string& why) -> FitResult {
        polish(work[i]);
        publish();
        const FitCandidate& c = result.candidates[i];
        result.conic = c.conic;
        result.kind = c.kind;
        result.status = c.status;
        result.cost = c.cost;
        result.message = std::string(to_string(c.kind)) + ": " + why;
        finish(result);
        return result;
    };

    // Plane: the PCA plane decides the early exits; the eq. 6 plane is solved only if the plane
    // could be chosen (below, with the other candidates that could).
    {
        Solved pca;
        pca.conic = Conic::plane(p.plane_normal, Vec3::Zero());
        pca.status = FitStatus::Ok;
        work.push_back(
            {SurfaceKind::Plane, pca, measure(pca.conic, p.data, options.lambda), false});
    }
    if (!options.allow_conic) return choose(0, "conics not allowed");
    if (nf < options.min_conic_faces) return choose(0, "too few faces for a conic");
    if (work[0].metrics.rms <= tol) return choose(0, "exact plane");
    if (options.accept_error > 0.0 && work[0].metrics.max * p.L <= options.accept_error)
        return choose(0, "within accept_error");

    // Conic guesses.
    const detail::Sample sample = detail::make_sample(p.data, kSampleFaces);
    std::vector<Vec3> axes = detail::candidate_axes(p.data, options.axis_candidates);
    std::vector<Conic> extra;
    if (options.warm_start)
        if (const std::optional<Conic> w = to_normalised(*options.warm_start, p)) {
            axes.push_back(w->axis);
            extra.push_back(*w);
        }
    detail::Guess best_cone, best_cyl;
    for (const Vec3& n : axes) {
        detail::Guess g = detail::cone_given_axis(n, sample);
        if (g.score < best_cone.score) best_cone = g;
        g = detail::cylinder_given_axis(n, sample);
        if (g.score < best_cyl.score) best_cyl = g;
    }
    // Nearly flat cylinders: their axis lies in the tangent plane, and a circle fit does not
    // find them (a flat arc is nearly a line); a curvature fit across each of `axis_candidates`
    // in-plane directions does, and where no cylinder beats the plane it starts the solve near
    // the flat limit instead of far from it.
    {
        const Vec3 t1 = detail::perpendicular(p.plane_normal);
        const Vec3 t2 = p.plane_normal.cross(t1);
        for (int k = 0; k < options.axis_candidates; ++k) {
            const double beta = std::numbers::pi * k / options.axis_candidates;
            const Vec3 axis = std::cos(beta) * t1 + std::sin(beta) * t2;
            const detail::Guess g = detail::flat_cylinder_given_axis(axis, p.plane_normal, sample);
            if (g.score < best_cyl.score) best_cyl = g;
        }
    }
    for (const Conic& w : extra) {
        const double score = detail::sample_score(w, sample);
        if (w.kind() != SurfaceKind::Cylinder && score < best_cone.score) best_cone = {w, score};
        if (w.kind() == SurfaceKind::Cylinder && score < best_cyl.score) best_cyl = {w, score};
    }

    // Conic solves give up early when they cannot win. A conic must beat the plane's RMS by the
    // gain to be chosen. If after a few iterations it is still short of that, and its surface
    // over the segment (the sample points projected onto it) is so nearly planar that even the
    // whole of its deviation from a plane could not close the gap (the RMS of a conic is at least
    // the plane's minus that deviation), it is a degenerate fit creeping towards a plane
    // (typically noise on a plane: the cylinder's radius grows without end). It stays among the
    // candidates (status not_converged) but is not chosen.
    constexpr int kTrialIterations = 8;
    const double plane_rms = work[0].metrics.rms;
    std::vector<bool> gave_up(1, false);
    auto solve_conic = [&](const Conic& init, SurfaceKind kind) -> std::optional<size_t> {
        FitOptions trial = options;
        trial.max_iterations = std::min(options.max_iterations, kTrialIterations);
        Solved s = detail::solve(first, init, kind, trial, eps);
        bool stop = false;
        if (s.status == FitStatus::NotConverged && options.max_iterations > kTrialIterations) {
            // On the solve's own data (the subsample's RMS estimates the full one).
            const double r = measure(s.conic, first, options.lambda).rms;
            const double target = plane_rms / options.conic_gain;
            if (r > target && nonplanarity(s.conic, sample) < plane_rms - target) {
                stop = true;
            } else {
                FitOptions more = options;
                more.max_iterations = options.max_iterations - s.iterations;
                Solved t = detail::solve(first, s.conic, kind, more, eps);
                if (t.status == FitStatus::Failed) {
                    result.iterations += t.iterations;
                } else {
                    t.iterations += s.iterations;
                    s = t;
                }
            }
        }
        if (s.status == FitStatus::Failed) {
            result.iterations += s.iterations;
            return std::nullopt;
        }
        // A cone that came out as (numerically) a cylinder or a plane is left to those fits.
        if (kind == SurfaceKind::Cone && s.conic.kind() != SurfaceKind::Cone) {
            result.iterations += s.iterations;
            return std::nullopt;
        }
        add(kind, s);
        gave_up.push_back(stop);
        return work.size() - 1;
    };

    std::optional<size_t> cone_index, cyl_index;
    if (std::isfinite(best_cone.score)) {
        cone_index = solve_conic(best_cone.conic, SurfaceKind::Cone);
        // The refined cone made cylindrical, as a cylinder guess.
        if (cone_index && work[*cone_index].solved.conic.angle > 0.0) {
            Conic k = work[*cone_index].solved.conic;
            k.offset = k.radius();
            k.angle = kHalfPi;
            const double score = detail::sample_score(k, sample);
            if (score < best_cyl.score) best_cyl = {k, score};
        }
    }
    if (std::isfinite(best_cyl.score))
        cyl_index = solve_conic(best_cyl.conic, SurfaceKind::Cylinder);
    if (cone_index && gave_up[*cone_index]) cone_index.reset();
    if (cyl_index && gave_up[*cyl_index]) cyl_index.reset();
    // A curved surface the part does not develop on cannot be chosen.
    if (options.check_development && (cone_index || cyl_index)) {
        const DevelopmentCheck develops(mesh, faces);
        for (std::optional<size_t>* i : {&cone_index, &cyl_index})
            if (*i && !develops(to_absolute(work[**i].solved, work[**i].kind, p).conic)) i->reset();
    }

    // The rule (see the top of this file), on the current metrics; `boosted` pretends that
    // candidate's errors were `boost` times smaller.
    const double abs_tol = tol * p.L;
    struct Choice {
        size_t index;
        std::string why;
    };
    auto select = [&](std::optional<size_t> boosted, double boost) -> Choice {
        auto scale = [&](size_t i) { return boosted && *boosted == i ? p.L / boost : p.L; };
        auto rms = [&](size_t i) { return work[i].metrics.rms * scale(i); };
        auto max_error = [&](size_t i) { return work[i].metrics.max * scale(i); };
        if (options.accept_error > 0.0) {
            if (max_error(0) <= options.accept_error) return {0, "within accept_error"};
            for (const std::optional<size_t>& i : {cyl_index, cone_index})
                if (i && max_error(*i) <= options.accept_error)
                    return {*i, format("max error %.3g within accept_error %.3g", max_error(*i),
                                       options.accept_error)};
        }
        std::optional<size_t> conic = cyl_index ? cyl_index : cone_index;
        if (cyl_index && cone_index &&
            rms(*cyl_index) > options.cone_gain * rms(*cone_index) + abs_tol)
            conic = cone_index;
        if (!conic) return {0, "no conic could be fitted, or none came close"};
        if (rms(0) > options.conic_gain * rms(*conic) + abs_tol) {
            std::string why = format("RMS %.3g vs plane %.3g", rms(*conic), rms(0));
            if (cyl_index && cone_index)
                why += conic == cone_index ? format(", cylinder %.3g", rms(*cyl_index))
                                           : format(", cone %.3g", rms(*cone_index));
            return {*conic, why};
        }
        return {0, format("RMS %.3g, within %.3g x the best conic's %.3g", rms(0),
                          options.conic_gain, rms(*conic))};
    };

    // Polish on all faces (or, for the PCA plane, solve eq. 6) exactly the candidates that could
    // be chosen: those the rule would pick if polishing improved their errors by 20 % and
    // nobody else's. A subsample's optimum is within a few percent of the full one, and the PCA
    // plane within a few percent of the eq. 6 plane, so the others cannot be chosen.
    for (size_t i = 0; i < work.size(); ++i)
        if (!gave_up[i] && select(i, 1.2).index == i) polish(work[i]);
    const Choice choice = select(std::nullopt, 1.0);
    return choose(choice.index, choice.why);
}

FitCandidate solve_surface(const TriMesh& mesh, std::span<const int> faces, const Conic& init,
                           const FitOptions& options) {
    options.validate();
    check_faces(mesh, faces, "solve_surface");
    FitCandidate c;
    c.kind = init.kind();
    c.conic = init;
    c.status = FitStatus::Degenerate;
    const Prepared p = faces.empty() ? Prepared{} : prepare(mesh, faces);
    if (!p.data.F.empty()) {
        const std::optional<Conic> start = to_normalised(init, p);
        const Solved s =
            start ? detail::solve(p.data, *start, c.kind, options, smoothing_of(options, p))
                  : Solved{};  // not finite: Failed
        c.status = s.status;
        c.iterations = s.iterations;
        if (s.status != FitStatus::Failed) c.conic = to_absolute(s, c.kind, p).conic;
    }
    const VertexError e = vertex_error(c.conic, mesh, faces);
    c.max_vertex_error = e.max;
    c.rms_vertex_error = e.rms;
    c.cost = faces.empty() ? 0.0 : surface_cost(c.conic, mesh, faces, options.lambda);
    return c;
}

}  // namespace papercraft
