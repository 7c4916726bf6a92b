// Boundary refinement (paper §4, eq. 7–8; DESIGN §6).
//
// One sparse Ceres problem holds every part's conic as the two parameter blocks of
// detail::FitCost (axis n on the unit sphere; a, b, d, θ), in the part's normalised frame
// x' = (x − g) / L (g its area centroid, L the model's size) with the centre a·e1 + b·e2 in
// the plane through g orthogonal to the axis at the start of the round: that removes the
// centre's slide along the axis (and, for planes, which hold a and b, within the plane).
// Residuals, all in units of L:
//   - fit (eq. 6): per part, detail::CompressedFitCost over its faces, ω(f) = √n_p · area share
//     of f in p: the per-face rows √n_p · ω(f) · NormDiff(f) · s_p(v) folded into 8 (the solver
//     takes the same steps); the constant √n_p (faces in the part's residual set) turns each
//     part's sum into a mean so that it is on the scale of the gap term;
//   - gap (eq. 7): per boundary vertex u of parts i and k: √(β / n_ik) · (the distance from u to
//     the intersection of the two surfaces, linearised at u), which weighs flat boundaries more
//     (eq. 8: they move a lot when a surface moves a little); detail::GapCost, with its
//     Jacobian written out.
// Planes keep θ = 0 and cylinders θ = π/2; cones keep θ inside (0, π/2).
// β grows by beta_step per round, each round started from the last, until the mean gap is
// small; a round that lets the RMS vertex error grow beyond max_rms_growth is undone and tried
// again with half the step (twice at most).
// Large parts and long boundaries are subsampled with a fixed stride (deterministic); Ceres runs
// single-threaded so that results are bit-identical whatever the machine.
#include "papercraft/seams/refine.hpp"

#include <ceres/ceres.h>
#include <ceres/manifold.h>

#include <algorithm>
#include <cmath>
#include <map>
#include <numbers>
#include <numeric>

#include "papercraft/core/error.hpp"
#include "papercraft/core/geometry.hpp"
#include "papercraft/core/resources.hpp"
#include "papercraft/segment/constrained.hpp"
#include "papercraft/seams/detail/gap_cost.hpp"
#include "papercraft/surface/detail/fit_cost.hpp"
#include "papercraft/surface/fit.hpp"

namespace papercraft {

void RefineOptions::validate() const {
    auto fail = [](const std::string& m) { throw InvalidOptionError(m); };
    if (!(lambda >= 0.0 && lambda <= 1000.0)) fail("refine lambda must be in [0, 1000]");
    if (!(beta_step > 0.0 && beta_step <= 10.0)) fail("beta_step must be in (0, 10]");
    if (max_rounds < 0 || max_rounds > 200) fail("max_rounds must be in [0, 200]");
    if (!(target_gap >= 0.0 && target_gap <= 1.0)) fail("target_gap must be in [0, 1]");
    if (!(max_rms_growth >= 1.0 && max_rms_growth <= 10.0)) fail("max_rms_growth must be in [1, 10]");
    if (!(flat_epsilon > 0.0 && flat_epsilon <= 1.0)) fail("flat_epsilon must be in (0, 1]");
    if (max_faces_per_part < 16) fail("max_faces_per_part must be ≥ 16");
    if (max_vertices_per_boundary < 4) fail("max_vertices_per_boundary must be ≥ 4");
    if (threads < 1) fail("threads must be ≥ 1");
}

namespace {

constexpr int kMaxHalvings = 2;

// ε of the smoothed radius (in units of L): keeps the derivatives finite on a cone's axis.
constexpr double kAxisSmoothing = 1e-9;

// A part's surface as the solver sees it: detail::FitCost's blocks in the part's frame
// x' = (x − g) / L.
struct Params {
    detail::FitBlocks blocks;
    Vec3 g;
    double L = 1.0;

    static Params of(const Conic& k, const Vec3& g, double L) {
        Conic c = k;
        c.fix_gauge(g);  // then gauge-fixed at the frame's origin
        return {detail::fit_blocks(detail::to_frame(c, g, L)), g, L};
    }
    double* n() { return blocks.axis; }
    double* rest() { return blocks.rest; }
    bool finite() const {
        bool ok = true;
        for (double v : blocks.axis) ok &= std::isfinite(v);
        for (double v : blocks.rest) ok &= std::isfinite(v);
        return ok;
    }
    Conic conic() const {
        return detail::from_frame(detail::conic_of(blocks.axis, blocks.rest, blocks.e1, blocks.e2),
                                  g, L);
    }
};

// Distance from u to the intersection of the two surfaces, linearised at u: with s = s(u),
// c = <N_i, N_k> there, D² = (s_i² − 2c·s_i·s_k + s_k²) / (1 − c²), written as the two residuals
// (s_i − c·s_k, √(1 − c²)·s_k) / √(1 − c² + ε²). For nearly tangent surfaces (a flat boundary)
// this is |s_i − s_k| / √(sin²φ + ε²): the distance the seam runs from the mesh boundary (eq. 8);
// for a sharp one about |s|. Independent of the surfaces' orientations.
// The solver's residual is detail::GapCost (with its Jacobian); the report's boundary_gap()
// evaluates the same formula here.
void to_intersection(double si, double sk, double c, double flat_eps2, double* res) {
    const double sin2 = 1.0 - c * c;
    const double scale = 1.0 / std::sqrt(sin2 + flat_eps2);
    res[0] = scale * (si - c * sk);
    res[1] = scale * std::sqrt(sin2 + 1e-30) * sk;
}

struct BoundaryVertex {
    int vertex, i, k;  // i < k
};

std::vector<BoundaryVertex> boundary_vertices(const TriMesh& mesh, const MeshTopology& topo,
                                              const std::vector<int>& fp) {
    std::vector<BoundaryVertex> out;
    for (int f = 0; f < mesh.num_faces(); ++f)
        for (int j = 0; j < 3; ++j) {
            const int g = topo.neighbor(f, j);
            if (g < 0 || fp[g] == fp[f]) continue;
            const int i = std::min(fp[f], fp[g]), k = std::max(fp[f], fp[g]);
            out.push_back({mesh.F[f][j], i, k});
            out.push_back({mesh.F[f][(j + 1) % 3], i, k});
        }
    std::sort(out.begin(), out.end(), [](const BoundaryVertex& a, const BoundaryVertex& b) {
        return std::tie(a.i, a.k, a.vertex) < std::tie(b.i, b.k, b.vertex);
    });
    out.erase(std::unique(out.begin(), out.end(),
                          [](const BoundaryVertex& a, const BoundaryVertex& b) {
                              return a.i == b.i && a.k == b.k && a.vertex == b.vertex;
                          }),
              out.end());
    return out;
}

double proj_error(const Conic& ci, const Conic& ck, const Vec3& u) {
    const Vec3 ui = ci.project(u);
    const Vec3 uk = ck.project(u);
    return (ui - ci.project(uk)).norm();
}

// RMS of s(v) over every vertex–part incidence; updates the per-part errors.
double update_errors(const TriMesh& mesh, Segmentation& seg) {
    double total = 0.0;
    long long count = 0;
    for (Part& p : seg.parts) {
        count += measure_part(mesh, p);
        total += p.sq_error;
    }
    return count > 0 ? std::sqrt(total / count) : 0.0;
}

}  // namespace

BoundaryGap boundary_gap(const TriMesh& mesh, const MeshTopology& topology,
                         const Segmentation& seg, double flat_epsilon) {
    BoundaryGap gap;
    double sum = 0.0, sum_d = 0.0;
    for (const BoundaryVertex& b : boundary_vertices(mesh, topology, seg.face_part)) {
        const Conic& ci = seg.parts[b.i].conic;
        const Conic& ck = seg.parts[b.k].conic;
        const Vec3& u = mesh.V[b.vertex];
        const double e = proj_error(ci, ck, u);
        sum += e;
        gap.max = std::max(gap.max, e);
        double r[2];
        to_intersection(ci.signed_distance(u), ck.signed_distance(u),
                        ci.normal_at(u).dot(ck.normal_at(u)), flat_epsilon * flat_epsilon, r);
        const double d = std::hypot(r[0], r[1]);
        sum_d += d;
        gap.to_intersection_max = std::max(gap.to_intersection_max, d);
        ++gap.vertices;
    }
    gap.mean = gap.vertices > 0 ? sum / gap.vertices : 0.0;
    gap.to_intersection_mean = gap.vertices > 0 ? sum_d / gap.vertices : 0.0;
    return gap;
}

namespace {

RefineResult refine_with(const TriMesh& mesh, const MeshTopology& topology,
                         const Segmentation& input, const RefineOptions& options,
                         const RefineMirror* mirror) {
    const Stopwatch clock;
    RefineResult result;
    result.segmentation = input;
    Segmentation& seg = result.segmentation;
    const int np = static_cast<int>(seg.parts.size());
    // With a mirror: the part whose blocks each part reads (its twin, where it reflects one),
    // and how often a term stands for itself and its mirror image (the other half's part held
    // to a twin's reflection gives each term of the half an exact copy there).
    std::vector<int> owner(np);
    std::iota(owner.begin(), owner.end(), 0);
    std::vector<char> across(np, 0);  // a part across the plane: free, so its terms are its own
    if (mirror) {
        PAPERCRAFT_ASSERT(static_cast<int>(mirror->twin.size()) == np, "refine: one twin per part");
        owner = mirror->twin;
        for (int p = 0; p < np; ++p) {
            PAPERCRAFT_ASSERT(owner[p] >= 0 && owner[p] < np && owner[owner[p]] == owner[p],
                              "refine: a twin must be its own");
        }
    }
    const Mat3 reflection =
        mirror ? Mat3(Mat3::Identity() - 2.0 * mirror->plane.normal * mirror->plane.normal.transpose())
               : Mat3::Identity();
    // The mirror image of a part: the part reflecting it, or its twin; itself across the plane.
    std::vector<int> image(np);
    std::iota(image.begin(), image.end(), 0);
    if (mirror) {
        for (int p = 0; p < np; ++p)
            if (owner[p] != p) image[p] = owner[p], image[owner[p]] = p;
        for (int p = 0; p < np; ++p) across[p] = image[p] == p;
    }
    const double L = std::max(bounding_box(mesh).longest_side(), 1e-300);

    result.rms_before = update_errors(mesh, seg);
    result.gap_before = boundary_gap(mesh, topology, seg, options.flat_epsilon);
    result.gap_after = result.gap_before;
    result.rms_after = result.rms_before;

    const std::vector<BoundaryVertex> boundary = boundary_vertices(mesh, topology, seg.face_part);
    if (np < 2 || boundary.empty() || options.max_rounds == 0) {
        result.seconds = clock.seconds();
        return result;
    }
    // Boundary vertices per pair, subsampled.
    std::vector<std::pair<size_t, size_t>> pair_ranges;  // [begin, end) into boundary
    for (size_t b = 0; b < boundary.size();) {
        size_t e = b;
        while (e < boundary.size() && boundary[e].i == boundary[b].i && boundary[e].k == boundary[b].k) ++e;
        pair_ranges.emplace_back(b, e);
        b = e;
    }
    // Faces per part (subsampled), centroids, and the fit term's data in each part's frame.
    std::vector<Vec3> centroid(np, Vec3::Zero());
    std::vector<detail::FitData> fit_data(np);
    std::vector<detail::Smoothing> smoothing(np);
    for (int p = 0; p < np; ++p) {
        const std::vector<int>& faces = seg.parts[p].faces;
        double area = 0.0;
        for (int f : faces) {
            const double a = face_area(mesh, f);
            centroid[p] += a * face_centroid(mesh, f);
            area += a;
        }
        centroid[p] = area > 0.0 ? Vec3(centroid[p] / area) : face_centroid(mesh, faces.front());
        std::vector<int> sample;
        const size_t want = static_cast<size_t>(options.max_faces_per_part);
        const double stride = faces.size() > want ? static_cast<double>(faces.size()) / want : 1.0;
        for (double x = 0.0; x < faces.size(); x += stride) sample.push_back(faces[static_cast<size_t>(x)]);
        double sample_area = 0.0;
        for (int f : sample) sample_area += face_area(mesh, f);
        const double n_faces = static_cast<double>(sample.size());
        // ω(f) = √n · area(f) / sample area: the area given is the sample's over √n.
        fit_data[p] = detail::make_fit_data(mesh, sample, centroid[p], L,
                                            std::max(sample_area, 1e-300) / std::sqrt(n_faces));
        // The normal is smoothed near a cone's axis as fit_surface does.
        smoothing[p] = detail::smoothing_for(kAxisSmoothing, FitOptions{}.normal_smoothing,
                                             sample_area, n_faces, L);
    }

    std::vector<DevelopmentCheck> develops;
    for (int p = 0; p < np; ++p) develops.emplace_back(mesh, seg.parts[p].faces);
    const double half_pi = std::numbers::pi / 2;
    const double flat_eps2 = options.flat_epsilon * options.flat_epsilon;
    ceres::SphereManifold<3> sphere;
    ceres::SubsetManifold hold_theta(4, {3});
    ceres::SubsetManifold hold_plane(4, {0, 1, 3});

    // β of the last kept round, and the step to the next; a round that fails the RMS bound is
    // tried again with half the step, twice, before the stage ends (a CAD model's surfaces fit so
    // closely that the first full step already moves them too far).
    double kept_beta = 0.0, step = options.beta_step;
    int halvings = 0;
    for (int round = 1; round <= options.max_rounds; ++round) {
        report_progress(options.progress, "refine", static_cast<double>(round - 1) / options.max_rounds);
        const double beta = kept_beta + step;
        std::vector<Params> params(np);
        for (int p = 0; p < np; ++p) params[p] = Params::of(seg.parts[p].conic, centroid[p], L);

        ceres::Problem::Options po;
        po.manifold_ownership = ceres::DO_NOT_TAKE_OWNERSHIP;
        ceres::Problem problem(po);
        // A term and its mirror image (a copy under the mirror) count as one, twice weighted.
        auto twice = [] { return new ceres::ScaledLoss(nullptr, 2.0, ceres::TAKE_OWNERSHIP); };
        for (int p = 0; p < np; ++p) {
            if (owner[p] != p) continue;  // the reflection of its twin's, counted there
            Params& q = params[p];
            const SurfaceKind kind = seg.parts[p].kind;
            problem.AddResidualBlock(new detail::CompressedFitCost(fit_data[p], q.blocks.e1,
                                                                   q.blocks.e2, options.lambda,
                                                                   smoothing[p]),
                                     mirror && !across[p] ? twice() : nullptr, q.n(), q.rest());
            problem.SetManifold(q.n(), &sphere);
            if (kind == SurfaceKind::Plane) {
                problem.SetManifold(q.rest(), &hold_plane);
            } else if (kind == SurfaceKind::Cylinder) {
                problem.SetManifold(q.rest(), &hold_theta);
            } else {
                problem.SetParameterLowerBound(q.rest(), 3, 1e-3);
                problem.SetParameterUpperBound(q.rest(), 3, half_pi - 1e-3);
            }
        }
        for (auto [b, e] : pair_ranges) {
            const int i = boundary[b].i, k = boundary[b].k;
            // With a mirror, of a pair and its mirror image (no part across the plane in either)
            // one stands for both; a pair that is its own image, or has a part across the plane,
            // for itself.
            bool both = false;
            if (mirror) {
                const std::pair<int, int> mirrored = std::minmax(image[i], image[k]);
                const bool own_image = mirrored == std::pair<int, int>(i, k);
                if (!own_image && !across[i] && !across[k]) {
                    if (mirrored < std::pair<int, int>(i, k)) continue;
                    both = true;
                }
            }
            const size_t count = e - b;
            const size_t want = static_cast<size_t>(options.max_vertices_per_boundary);
            const double stride = count > want ? static_cast<double>(count) / want : 1.0;
            const double n_used = std::ceil(count / stride);
            Params& pi = params[owner[i]];
            Params& pk = params[owner[k]];
            for (double x = 0.0; x < count; x += stride) {
                const Vec3& u = mesh.V[boundary[b + static_cast<size_t>(x)].vertex];
                // A part held to its twin's reflection reads the twin's blocks at the mirrored
                // vertex, its normal reflected back.
                auto side = [&](int part, const Params& q) {
                    const bool reflected = owner[part] != part;
                    const Vec3 at = reflected ? mirror->plane.reflect(u) : u;
                    return detail::GapSide{(at - q.g) / L, q.blocks.e1, q.blocks.e2,
                                           reflected ? &reflection : nullptr};
                };
                const double weight = std::sqrt(beta / n_used);
                ceres::LossFunction* loss = both ? twice() : nullptr;
                if (owner[i] == owner[k]) {
                    problem.AddResidualBlock(new detail::GapSelfCost(side(i, pi), side(k, pk), weight,
                                                                     flat_eps2, kAxisSmoothing),
                                             loss, pi.n(), pi.rest());
                } else {
                    problem.AddResidualBlock(new detail::GapCost(side(i, pi), side(k, pk), weight,
                                                                 flat_eps2, kAxisSmoothing),
                                             loss, pi.n(), pi.rest(), pk.n(), pk.rest());
                }
            }
        }
        ceres::Solver::Options so;
        so.linear_solver_type = ceres::SPARSE_NORMAL_CHOLESKY;
        so.max_num_iterations = 15;
        so.num_threads = 1;
        so.function_tolerance = 1e-8;
        so.parameter_tolerance = 1e-10;
        // Ceres' gradient tolerance is absolute and the gradient scales with the model's size:
        // its default (1e-10) stopped the solve early on a model 1e-6 units across, so the
        // kit depended on the input's unit. The relative tolerances above decide instead.
        so.gradient_tolerance = 1e-20;
        so.logging_type = ceres::SILENT;
        ceres::Solver::Summary summary;
        ceres::Solve(so, &problem, &summary);

        Segmentation trial = seg;
        bool finite = summary.IsSolutionUsable();
        for (int p = 0; p < np && finite; ++p) {
            if (owner[p] != p) continue;  // below, from its twin
            finite = params[p].finite();
            if (!finite) break;
            Conic k = params[p].conic();
            k.canonicalize();
            k.fix_gauge(centroid[p]);
            if (seg.parts[p].kind == SurfaceKind::Plane) k.angle = 0.0;
            if (seg.parts[p].kind == SurfaceKind::Cylinder) k.angle = half_pi;
            // A surface moved so that the part no longer develops keeps its old place.
            if (develops[p](k) || !develops[p](seg.parts[p].conic)) trial.parts[p].conic = k;
        }
        if (finite)
            for (int p = 0; p < np; ++p)
                if (owner[p] != p) {
                    trial.parts[p].conic = reflect(trial.parts[owner[p]].conic, mirror->plane);
                    trial.parts[p].kind = trial.parts[owner[p]].kind;
                }
        const double rms = finite ? update_errors(mesh, trial) : 0.0;
        if (!finite || rms > options.max_rms_growth * result.rms_before) {
            if (++halvings > kMaxHalvings) break;
            step *= 0.5;
            continue;
        }
        kept_beta = beta;
        seg = std::move(trial);
        result.rms_after = rms;
        ++result.rounds;
        result.final_beta = beta;
        result.gap_after = boundary_gap(mesh, topology, seg, options.flat_epsilon);
        if (result.gap_after.mean <= options.target_gap * L) break;
    }
    update_errors(mesh, seg);
    result.seconds = clock.seconds();
    report_progress(options.progress, "refine", 1.0);
    return result;
}

}  // namespace

RefineResult refine_boundaries(const TriMesh& mesh, const MeshTopology& topology,
                               const Segmentation& input, const RefineOptions& options,
                               const RefineMirror* mirror) {
    options.validate();
    RefineResult result = refine_with(mesh, topology, input, options, mirror);
    result.lambda = options.lambda;
    if (result.rounds > 0 || options.lambda == 0.0) return result;
    // Not one round could be kept: the λ-weighted fit term's optimum, even at β ≈ 0, lies too
    // far from the segmentation's surfaces for the RMS bound (fandisk's close CAD fits). With
    // plain vertex residuals (λ = 0) the optimum at β = 0 is the least-squares fit the bound
    // measures, so the first rounds can be kept.
    RefineOptions plain = options;
    plain.lambda = 0.0;
    RefineResult second = refine_with(mesh, topology, input, plain, mirror);
    second.seconds += result.seconds;
    second.lambda = 0.0;
    return second.rounds > 0 ? second : result;
}

}  // namespace papercraft
