// fit_surface: known answers on generated planes, cylinders and cones (exact and with 0.1 %
// noise, rings and 30° patches), the plane-vs-conic rule on ambiguous input, degenerate and bad
// input, warm starts, determinism.
#include "papercraft/surface/fit.hpp"

#include <gtest/gtest.h>

#include <Eigen/Geometry>
#include <cmath>
#include <cstring>
#include <iostream>
#include <limits>
#include <numbers>
#include <string>

#include "papercraft/core/error.hpp"
#include "papercraft/core/geometry.hpp"
#include "support/shapes.hpp"

namespace papercraft {
namespace {

constexpr double kPi = std::numbers::pi;
constexpr double kDeg = kPi / 180;

double axis_angle(const Vec3& a, const Vec3& b) {
    return std::acos(std::min(1.0, std::abs(a.normalized().dot(b.normalized()))));
}

Vec3 area_centroid(const TriMesh& m) {
    Vec3 c = Vec3::Zero();
    double a = 0;
    for (int f = 0; f < m.num_faces(); ++f) {
        c += face_area(m, f) * face_centroid(m, f);
        a += face_area(m, f);
    }
    return c / a;
}

struct KnownCase {
    std::string name;
    test::Shape shape;  // the exact samples; noise is added by the check
    double noise = 0;   // fraction of size
    std::uint32_t seed = 1;
};

double max_extent_along(const TriMesh& m, const Vec3& axis) {
    double lo = std::numeric_limits<double>::infinity(), hi = -lo;
    for (const Vec3& v : m.V) {
        lo = std::min(lo, v.dot(axis));
        hi = std::max(hi, v.dot(axis));
    }
    return hi - lo;
}

int rank(SurfaceKind k) { return k == SurfaceKind::Plane ? 0 : k == SurfaceKind::Cylinder ? 1 : 2; }

/// Fits the case and checks the result against the generating surface:
/// - exact samples: the right kind, axis within 0.5°, radius / apex / half-angle within 1 %,
///   errors at rounding level;
/// - 0.1 % noise: the same, with the error at the noise level (RMS within [0.8, 1.1]·σ) and the
///   axis tolerance widened to 3 standard errors where those exceed 0.5° (σ / (extent along the
///   axis · sqrt(N/12)): a band much wider than long, such as a radius-20 ring of length 1 with
///   σ = 0.1 % of its diameter, cannot pin its axis to 0.5°);
/// - or, with noise, a simpler kind when the case is intrinsically ambiguous. The rule keeps
///   the simpler kind while its RMS is within the gain g of the better one's; with noise σ that
///   happens when the noise-free samples are within about sqrt(g² − 1)·σ of the simpler kind,
///   i.e. when the noise hides the difference. Checked independently: the simpler kind's fit
///   to the noise-free samples must be within 1.2·sqrt(g² − 1)·σ, and the best candidate's RMS
///   at the noise level. Returns true for those.
bool expect_recovers(const KnownCase& c) {
    const Conic& truth = c.shape.parts[0];
    test::Shape noisy = c.shape;
    if (c.noise > 0) test::add_noise(noisy, {.amplitude = c.noise, .seed = c.seed});
    const FitResult r = fit_surface(noisy.mesh, noisy.all_faces());
    const double size = c.shape.size();
    const double sigma = c.noise * size;
    SCOPED_TRACE(c.name + ": " + r.message);
    EXPECT_EQ(r.status, FitStatus::Ok);
    EXPECT_EQ(r.conic.kind(), r.kind);
    if (c.noise == 0) {
        EXPECT_LT(r.rms_vertex_error, 1e-9 * size);
        EXPECT_LT(r.max_vertex_error, 1e-8 * size);
    } else if (r.kind == truth.kind()) {
        // RMS of N(0, σ) residuals, less the few fitted degrees of freedom.
        EXPECT_GT(r.rms_vertex_error, 0.8 * sigma);
        EXPECT_LT(r.rms_vertex_error, 1.1 * sigma);
    }
    if (r.kind != truth.kind()) {
        EXPECT_GT(c.noise, 0.0) << "exact samples must give the exact kind";
        EXPECT_LT(rank(r.kind), rank(truth.kind())) << "never a more complex kind";
        const FitOptions defaults;
        const double gain = r.kind == SurfaceKind::Plane ? defaults.conic_gain : defaults.cone_gain;
        EXPECT_LT(r.rms_vertex_error, 1.1 * gain * sigma);
        const FitResult clean = fit_surface(c.shape.mesh, c.shape.all_faces());
        double model_error = std::numeric_limits<double>::infinity();
        for (const FitCandidate& k : clean.candidates)
            if (k.kind == r.kind) model_error = k.rms_vertex_error;
        EXPECT_LT(model_error, 1.2 * std::sqrt(gain * gain - 1) * sigma)
            << "not ambiguous: the noise-free samples are " << model_error / sigma
            << " sigma from a " << to_string(r.kind);
        std::cout << "  ambiguous: " << c.name << " -> " << to_string(r.kind) << " (noise-free "
                  << to_string(r.kind) << " fit " << model_error / sigma << " sigma)\n";
        return true;
    }
    // Parameters against the truth.
    std::vector<std::string> off;
    auto check = [&](bool ok, const std::string& what) {
        if (!ok) off.push_back(what);
    };
    const double n_vertices = static_cast<double>(noisy.mesh.num_vertices());
    const double extent = max_extent_along(c.shape.mesh, truth.axis);
    const double axis_tol =
        std::max(0.5 * kDeg, 3.0 * sigma / (std::max(extent, 1e-300) * std::sqrt(n_vertices / 12)));
    const double axis_error = axis_angle(r.conic.axis, truth.axis);
    check(axis_error < axis_tol, "axis off by " + std::to_string(axis_error / kDeg) + " deg");
    switch (truth.kind()) {
        case SurfaceKind::Plane:
            check(std::abs(truth.signed_distance(r.conic.center)) < 5 * sigma + 1e-12 * size,
                  "plane offset");
            break;
        case SurfaceKind::Cylinder: {
            check(std::abs(r.conic.radius() - truth.radius()) < 0.01 * truth.radius(), "radius");
            // The axis lines agree: the fitted centre is on the true axis.
            const Vec3 q = r.conic.center - truth.center;
            check((q - q.dot(truth.axis) * truth.axis).norm() < 0.01 * truth.radius(),
                  "axis position");
            break;
        }
        case SurfaceKind::Cone: {
            if (!r.conic.apex()) {
                ADD_FAILURE() << "no apex";
                break;
            }
            const double reach =
                std::max((*truth.apex() - area_centroid(c.shape.mesh)).norm(), size);
            const double apex_error = (*r.conic.apex() - *truth.apex()).norm() / reach;
            check(apex_error < 0.01, "apex off by " + std::to_string(100 * apex_error) + " %");
            const double angle_error = std::abs(r.conic.half_angle() / truth.half_angle() - 1.0);
            check(angle_error < 0.01,
                  "half-angle off by " + std::to_string(100 * angle_error) + " %");
            EXPECT_GT(r.conic.axis.dot(truth.axis), 0.0);  // same orientation convention
            break;
        }
    }
    // The gauge: the centre is the projection of the area centroid onto the axis.
    const Vec3 g = area_centroid(noisy.mesh);
    if (r.kind == SurfaceKind::Plane)
        EXPECT_LT((r.conic.center - g).norm(), 1e-9 * size);
    else
        EXPECT_NEAR((r.conic.center - g).dot(r.conic.axis), 0.0, 1e-9 * size);
    if (off.empty()) return false;

    std::string what;
    for (const std::string& o : off) what += (what.empty() ? "" : ", ") + o;
    if (c.noise == 0) {
        ADD_FAILURE() << what;
        return false;
    }
    // With noise, parameters off by more than the tolerance are right only if the data cannot
    // tell them from the truth: the fitted surface must lie within a fraction of the noise of
    // the true one over the patch (RMS of its distance at the noise-free vertices), and explain
    // the noisy data as well as the truth does.
    const VertexError apart = vertex_error(r.conic, c.shape.mesh, c.shape.all_faces());
    const VertexError truth_error = vertex_error(truth, noisy.mesh, noisy.all_faces());
    EXPECT_LT(apart.rms, 0.5 * sigma) << what << ": the fitted surface is not within noise";
    EXPECT_LT(r.rms_vertex_error, 1.05 * truth_error.rms) << what;
    std::cout << "  not identifiable at this noise: " << c.name << ": " << what << " (fit within "
              << apart.rms / sigma << " sigma of the true surface)\n";
    return true;
}

test::AxisFrame tilted_frame() {
    return {Vec3(0.3, -0.2, 0.1), Vec3(0.2, 0.3, 1.0), Vec3(1, 0, 0)};
}

std::vector<KnownCase> planes() {
    std::vector<KnownCase> out;
    for (double noise : {0.0, 0.001}) {
        out.push_back({"plane",
                       test::plane_patch(Vec3(0.1, 0.2, 0.3), Vec3(1, 0.1, 0.2),
                                         Vec3(-0.1, 0.8, 0.4), 20, 16),
                       noise, 5});
        out.push_back(
            {"plane far away",
             test::plane_patch(Vec3(1e4, -2e4, 5e3), Vec3(0, 1, 1), Vec3(1, 0, 0), 20, 20), noise,
             6});
    }
    return out;
}

std::vector<KnownCase> cylinders() {
    std::vector<KnownCase> out;
    for (double noise : {0.0, 0.001})
        for (double radius : {0.05, 0.5, 2.0, 20.0})
            for (double range : {2 * kPi, 30 * kDeg}) {
                const bool ring = range > kPi;
                KnownCase c;
                c.name = std::string(ring ? "cylinder ring" : "cylinder 30deg") +
                         " R=" + std::to_string(radius) + " noise=" + std::to_string(noise);
                c.shape = test::cylinder_patch({.radius = radius,
                                                .length = 1.0,
                                                .angle_begin = 0.4,
                                                .angle_end = 0.4 + range,
                                                .n_around = ring ? 48 : 16,
                                                .n_along = 16,
                                                .frame = tilted_frame()});
                c.noise = noise;
                c.seed = 17;
                out.push_back(c);
            }
    // Nearly a plane: an arc of a radius-20 cylinder as wide as it is long (sagitta 0.3 % of
    // the width).
    for (double noise : {0.0, 0.001}) {
        KnownCase c;
        c.name = "cylinder R=20 arc 1 wide noise=" + std::to_string(noise);
        c.shape = test::cylinder_patch({.radius = 20.0,
                                        .length = 1.0,
                                        .angle_begin = 0.4,
                                        .angle_end = 0.4 + 1.0 / 20.0,
                                        .n_around = 16,
                                        .n_along = 16,
                                        .frame = tilted_frame()});
        c.noise = noise;
        c.seed = 19;
        out.push_back(c);
    }
    return out;
}

std::vector<KnownCase> cones() {
    std::vector<KnownCase> out;
    for (double noise : {0.0, 0.001})
        for (double deg : {5.0, 20.0, 45.0, 80.0})
            for (double apex_distance : {0.0, 3.0, 10.0})  // 0: the apex is in the patch
                for (double range : {2 * kPi, 30 * kDeg}) {
                    const bool ring = range > kPi;
                    KnownCase c;
                    c.name = std::string(ring ? "cone ring" : "cone 30deg") +
                             " half-angle=" + std::to_string(deg) +
                             (apex_distance == 0
                                  ? " apex inside"
                                  : " apex " + std::to_string(apex_distance) + " lengths away") +
                             " noise=" + std::to_string(noise);
                    c.shape = test::cone_patch({.half_angle = deg * kDeg,
                                                .height_begin = apex_distance,
                                                .height_end = apex_distance + 1.0,
                                                .angle_begin = 0.4,
                                                .angle_end = 0.4 + range,
                                                .n_around = ring ? 48 : 16,
                                                .n_along = 16,
                                                .frame = tilted_frame()});
                    c.noise = noise;
                    c.seed = 23;
                    out.push_back(c);
                }
    return out;
}

void run(const std::vector<KnownCase>& cases) {
    int ambiguous = 0;
    for (const KnownCase& c : cases)
        if (expect_recovers(c)) ++ambiguous;
    std::cout << "  " << cases.size() << " cases, " << ambiguous
              << " ambiguous or not identifiable with noise\n";
}

TEST(FitSurface, RecoversPlanes) { run(planes()); }

TEST(FitSurface, RecoversCylinders) { run(cylinders()); }

TEST(FitSurface, RecoversCones) { run(cones()); }

TEST(FitSurface, FitsEachPartOfClosedShapes) {
    const test::AxisFrame frame{Vec3(1, -2, 0.5), Vec3(0.3, 1, 0.2), Vec3(1, 0, 0)};
    std::vector<test::Shape> shapes;
    shapes.push_back(test::closed_box(Vec3(1, 2, 0.5), 6, Vec3(3, 1, 2)));
    shapes.push_back(test::capped_cylinder(0.5, 2.0, {.n_around = 32, .n_along = 8}, frame));
    shapes.push_back(test::cone_with_base(1.0, 1.5, {.n_around = 32, .n_along = 8}, frame));
    shapes.push_back(test::cylinder_with_frustum(1.0, 1.0, 0.4, 0.8, {.n_around = 32}, frame));
    shapes.push_back(test::half_cylinder(0.8, 2.0, 16, 8, frame));
    for (const test::Shape& s : shapes)
        for (int part = 0; part < static_cast<int>(s.parts.size()); ++part) {
            const std::vector<int> faces = s.faces_of(part);
            const FitResult r = fit_surface(s.mesh, faces);
            SCOPED_TRACE(r.message);
            const Conic& truth = s.parts[part];
            EXPECT_EQ(r.kind, truth.kind());
            EXPECT_LT(r.max_vertex_error, 1e-9 * s.size());
            EXPECT_LT(axis_angle(r.conic.axis, truth.axis), 1e-6);
            EXPECT_EQ(r.orientation, s.part_orientation[part]);
            if (truth.kind() == SurfaceKind::Cylinder) {
                EXPECT_NEAR(r.conic.radius(), truth.radius(), 1e-9);
            }
            if (truth.kind() == SurfaceKind::Cone) {
                EXPECT_LT((*r.conic.apex() - *truth.apex()).norm(), 1e-8);
                EXPECT_NEAR(r.conic.half_angle(), truth.half_angle(), 1e-9);
            }
        }
}

TEST(FitSurface, DegenerateInputGivesAPlaneNeverNaN) {
    auto expect_sane = [](const FitResult& r) {
        EXPECT_EQ(r.kind, SurfaceKind::Plane);
        EXPECT_TRUE(r.conic.axis.allFinite());
        EXPECT_TRUE(r.conic.center.allFinite());
        EXPECT_TRUE(std::isfinite(r.conic.offset));
        EXPECT_EQ(r.conic.angle, 0.0);
        EXPECT_NEAR(r.conic.axis.norm(), 1.0, 1e-15);
        EXPECT_TRUE(std::isfinite(r.max_vertex_error));
        EXPECT_TRUE(std::isfinite(r.rms_vertex_error));
        EXPECT_FALSE(r.message.empty());
    };
    TriMesh m;
    m.V = {Vec3(0, 0, 0), Vec3(1, 0, 0), Vec3(0, 1, 0), Vec3(1, 1, 0.0),
           Vec3(2, 2, 2), Vec3(3, 3, 3), Vec3(4, 4, 4), Vec3(5, 5, 5)};
    m.F = {{0, 1, 2}, {1, 3, 2}, {4, 5, 6}, {4, 6, 7}, {5, 5, 5}};

    const std::vector<int> none;
    FitResult r = fit_surface(m, none);
    expect_sane(r);
    EXPECT_EQ(r.status, FitStatus::Degenerate);

    const std::vector<int> one = {0};
    r = fit_surface(m, one);
    expect_sane(r);
    EXPECT_EQ(r.status, FitStatus::Ok);
    EXPECT_EQ(r.max_vertex_error, 0.0);
    EXPECT_NEAR(std::abs(r.conic.axis.z()), 1.0, 1e-15);

    const std::vector<int> square = {0, 1};
    r = fit_surface(m, square);
    expect_sane(r);
    EXPECT_LT(r.max_vertex_error, 1e-15);

    const std::vector<int> collinear = {2, 3};  // all on the line x = y = z
    r = fit_surface(m, collinear);
    expect_sane(r);
    EXPECT_EQ(r.status, FitStatus::Degenerate);
    EXPECT_LT(r.max_vertex_error, 1e-12);  // the plane contains the line

    const std::vector<int> point = {4};  // one vertex three times
    r = fit_surface(m, point);
    expect_sane(r);
    EXPECT_EQ(r.status, FitStatus::Degenerate);
    EXPECT_EQ(r.max_vertex_error, 0.0);

    // A zero-area face among good ones is ignored by the fit but its vertex counts.
    const std::vector<int> mixed = {0, 1, 4};
    r = fit_surface(m, mixed);
    EXPECT_EQ(r.kind, SurfaceKind::Plane);
    EXPECT_TRUE(std::isfinite(r.max_vertex_error));
}

TEST(FitSurface, TinyAndFarAwaySegmentsFitLikeOrdinaryOnes) {
    // The fit is done in normalised coordinates: scale and position do not matter.
    test::Shape s = test::cone_patch({.half_angle = 0.5,
                                      .height_begin = 1.0,
                                      .height_end = 2.0,
                                      .angle_end = 2.0,
                                      .n_around = 12,
                                      .n_along = 6});
    const FitResult base = fit_surface(s.mesh, s.all_faces());
    for (double scale : {1e-9, 1e4})
        for (const Vec3& shift : {Vec3(0, 0, 0), Vec3(1e3, -2e3, 5e2)}) {
            test::Shape t = s;
            for (Vec3& v : t.mesh.V) v = scale * (v + shift);
            const FitResult r = fit_surface(t.mesh, t.all_faces());
            SCOPED_TRACE(r.message);
            EXPECT_EQ(r.kind, SurfaceKind::Cone);
            EXPECT_LT(r.max_vertex_error, 1e-7 * t.size());
            EXPECT_NEAR(r.conic.half_angle(), base.conic.half_angle(), 1e-6);
        }
}

TEST(FitSurface, BadInputThrows) {
    const test::Shape s = test::plane_patch(Vec3::Zero(), Vec3(1, 0, 0), Vec3(0, 1, 0), 2, 2);
    const std::vector<int> negative = {-1};
    const std::vector<int> beyond = {s.mesh.num_faces()};
    EXPECT_THROW(fit_surface(s.mesh, negative), InvalidInputError);
    EXPECT_THROW(fit_surface(s.mesh, beyond), InvalidInputError);
    TriMesh broken = s.mesh;
    broken.V[0].x() = NAN;
    EXPECT_THROW(fit_surface(broken, s.all_faces()), InvalidInputError);
    broken = s.mesh;
    broken.F[0][1] = 999;
    EXPECT_THROW(fit_surface(broken, s.all_faces()), InvalidInputError);

    const std::vector<FitOptions> bad = {{.lambda = -1},
                                         {.lambda = NAN},
                                         {.max_iterations = 0},
                                         {.conic_gain = 0.5},
                                         {.cone_gain = INFINITY},
                                         {.accept_error = -1},
                                         {.exact_tolerance = -1},
                                         {.axis_smoothing = 0},
                                         {.normal_smoothing = -1},
                                         {.axis_candidates = 1},
                                         {.min_conic_faces = 0},
                                         {.subsample_faces = 10},
                                         {.function_tolerance = 0},
                                         {.parameter_tolerance = NAN}};
    for (const FitOptions& o : bad) {
        EXPECT_THROW(o.validate(), InvalidOptionError);
        EXPECT_THROW(fit_surface(s.mesh, s.all_faces(), o), InvalidOptionError);
    }
    EXPECT_NO_THROW(FitOptions{}.validate());
}

TEST(FitSurface, IsDeterministic) {
    test::Shape s = test::cone_patch({.half_angle = 0.4,
                                      .height_begin = 0.5,
                                      .height_end = 1.5,
                                      .angle_end = 2.5,
                                      .n_around = 60,
                                      .n_along = 30});
    test::add_noise(s, {.amplitude = 0.002, .seed = 8});
    for (int subsample : {0, 500}) {
        const FitOptions o{.subsample_faces = subsample};
        const FitResult a = fit_surface(s.mesh, s.all_faces(), o);
        const FitResult b = fit_surface(s.mesh, s.all_faces(), o);
        EXPECT_EQ(std::memcmp(&a.conic, &b.conic, sizeof(Conic)), 0);
        EXPECT_EQ(a.kind, b.kind);
        EXPECT_EQ(a.iterations, b.iterations);
        EXPECT_EQ(a.message, b.message);
        ASSERT_EQ(a.candidates.size(), b.candidates.size());
        for (size_t i = 0; i < a.candidates.size(); ++i) {
            EXPECT_EQ(std::memcmp(&a.candidates[i].conic, &b.candidates[i].conic, sizeof(Conic)),
                      0);
            EXPECT_EQ(a.candidates[i].cost, b.candidates[i].cost);
        }
    }
}

TEST(FitSurface, SubsampledSolveReachesTheFullOptimum) {
    test::Shape s = test::cone_patch({.half_angle = 0.6,
                                      .height_begin = 1.0,
                                      .height_end = 2.0,
                                      .angle_end = 2.0,
                                      .n_around = 80,
                                      .n_along = 40});
    test::add_noise(s, {.amplitude = 0.001, .seed = 4});
    const FitResult direct = fit_surface(s.mesh, s.all_faces(), {.subsample_faces = 0});
    const FitResult staged = fit_surface(s.mesh, s.all_faces(), {.subsample_faces = 800});
    ASSERT_EQ(direct.kind, SurfaceKind::Cone);
    ASSERT_EQ(staged.kind, SurfaceKind::Cone);
    EXPECT_NEAR(staged.cost, direct.cost, 1e-8 * direct.cost);
    EXPECT_LT(axis_angle(staged.conic.axis, direct.conic.axis), 1e-5);
    EXPECT_LT((*staged.conic.apex() - *direct.conic.apex()).norm(), 1e-5 * s.size());
}

TEST(FitSurface, WarmStartsAreUsedButNotTrusted) {
    test::Shape s = test::cylinder_patch({.radius = 0.7,
                                          .length = 2.0,
                                          .angle_end = 1.0,
                                          .n_around = 12,
                                          .n_along = 12,
                                          .frame = tilted_frame()});
    test::add_noise(s, {.amplitude = 0.0005, .seed = 2});
    const FitResult cold = fit_surface(s.mesh, s.all_faces());
    const FitResult warm = fit_surface(s.mesh, s.all_faces(), {.warm_start = &cold.conic});
    EXPECT_EQ(warm.kind, cold.kind);
    EXPECT_LE(warm.cost, cold.cost * (1 + 1e-9));
    // A wrong or broken warm start does not spoil the fit.
    const Conic wrong = Conic::cone(Vec3(1, 0, 0), Vec3(5, 5, 5), 1.2);
    Conic broken = cold.conic;
    broken.offset = NAN;
    for (const Conic* w : {&wrong, static_cast<const Conic*>(&broken)}) {
        const FitResult r = fit_surface(s.mesh, s.all_faces(), {.warm_start = w});
        EXPECT_EQ(r.kind, SurfaceKind::Cylinder);
        EXPECT_NEAR(r.cost, cold.cost, 1e-6 * cold.cost);
    }
}

TEST(FitSurface, AcceptErrorPicksTheSimplestSurfaceWithinIt) {
    const test::Shape s = test::cone_patch({.half_angle = 0.3,
                                            .height_begin = 2.0,
                                            .height_end = 3.0,
                                            .angle_end = 0.8,
                                            .n_around = 12,
                                            .n_along = 12});
    const FitResult free = fit_surface(s.mesh, s.all_faces());
    ASSERT_EQ(free.kind, SurfaceKind::Cone);
    ASSERT_EQ(free.candidates.size(), 3u);
    double plane_max = 0, cyl_max = 0;
    for (const FitCandidate& c : free.candidates) {
        if (c.kind == SurfaceKind::Plane) plane_max = c.max_vertex_error;
        if (c.kind == SurfaceKind::Cylinder) cyl_max = c.max_vertex_error;
    }
    ASSERT_LT(cyl_max, plane_max);
    EXPECT_EQ(fit_surface(s.mesh, s.all_faces(), {.accept_error = 1.01 * plane_max}).kind,
              SurfaceKind::Plane);
    const FitResult cyl = fit_surface(s.mesh, s.all_faces(), {.accept_error = 1.01 * cyl_max});
    EXPECT_EQ(cyl.kind, SurfaceKind::Cylinder);
    EXPECT_LE(cyl.max_vertex_error, 1.01 * cyl_max);
    EXPECT_EQ(fit_surface(s.mesh, s.all_faces(), {.accept_error = 0.5 * cyl_max}).kind,
              SurfaceKind::Cone);
    EXPECT_EQ(fit_surface(s.mesh, s.all_faces(), {.allow_conic = false}).kind, SurfaceKind::Plane);
}

TEST(FitSurface, ReportsOrientationAgainstTheMesh) {
    test::Shape tube = test::cylinder_patch({.radius = 1.0, .n_around = 24, .n_along = 4});
    EXPECT_EQ(fit_surface(tube.mesh, tube.all_faces()).orientation, 1);
    for (Face& f : tube.mesh.F) std::swap(f[1], f[2]);  // the inside of the tube
    const FitResult inside = fit_surface(tube.mesh, tube.all_faces());
    EXPECT_EQ(inside.kind, SurfaceKind::Cylinder);
    EXPECT_EQ(inside.orientation, -1);
    // Planes are oriented along the faces.
    const test::Shape p = test::plane_patch(Vec3::Zero(), Vec3(0, 1, 0), Vec3(1, 0, 0), 3, 3);
    const FitResult pr = fit_surface(p.mesh, p.all_faces());
    EXPECT_NEAR(pr.conic.axis.z(), -1.0, 1e-15);
    EXPECT_EQ(pr.orientation, 1);
}

TEST(FitSurface, ReportedErrorsAndCostsMatchTheFreeFunctions) {
    test::Shape s =
        test::cylinder_patch({.radius = 0.5, .angle_end = 2.0, .n_around = 16, .n_along = 8});
    test::add_noise(s, {.amplitude = 0.001, .seed = 12});
    const std::vector<int> faces = s.all_faces();
    const FitResult r = fit_surface(s.mesh, faces);
    const VertexError e = vertex_error(r.conic, s.mesh, faces);
    EXPECT_EQ(r.max_vertex_error, e.max);
    EXPECT_EQ(r.rms_vertex_error, e.rms);
    EXPECT_NEAR(r.cost, surface_cost(r.conic, s.mesh, faces, 5.0), 1e-9 * r.cost);
    for (const FitCandidate& c : r.candidates) {
        EXPECT_NEAR(c.max_vertex_error, vertex_error(c.conic, s.mesh, faces).max, 1e-9 * s.size());
        EXPECT_NEAR(c.cost, surface_cost(c.conic, s.mesh, faces, 5.0), 1e-6 * c.cost);
    }
}

TEST(FaceDistance, IsEquationFive) {
    TriMesh m;
    m.V = {Vec3(0, 0, 1), Vec3(1, 0, 2), Vec3(0, 1, 3)};
    m.F = {{0, 1, 2}};
    const Conic plane = Conic::plane(Vec3(0, 0, 1), Vec3::Zero());
    const Vec3 nf = face_normal(m, 0);
    const double nd = 1.0 + 5.0 * 3.0 * (1.0 - std::abs(nf.z()));
    EXPECT_NEAR(face_distance(plane, m, 0, 5.0), nd * (1 + 2 + 3), 1e-12);
    EXPECT_NEAR(face_distance(plane, m, 0, 0.0), 6.0, 1e-15);
    // Zero on an exact surface, whatever λ.
    const test::Shape s = test::cone_patch({.half_angle = 0.7, .n_around = 8, .n_along = 2});
    for (int f = 0; f < s.mesh.num_faces(); ++f)
        EXPECT_LT(face_distance(s.parts[0], s.mesh, f, 5.0), 1e-13);
}

}  // namespace
}  // namespace papercraft

namespace papercraft {
namespace {

std::vector<int> faces_of(const test::Shape& s, std::initializer_list<int> parts) {
    std::vector<int> out;
    for (int p : parts)
        for (int f : s.faces_of(p)) out.push_back(f);
    return out;
}

TEST(HasDevelopment, BandsAndConeCapsDevelopClosedTubesDoNot) {
    // An open tube: its two boundary loops wind round the axis in opposite senses.
    const test::Shape band = test::cylinder_patch({.radius = 1.0, .length = 2.0});
    EXPECT_TRUE(has_development(band.parts[0], band.mesh, band.all_faces()));
    // A tube closed at one end (side and top disc of a capped cylinder) as one cylinder: its
    // one loop winds round the axis, and a cylinder has no apex to close it.
    const test::Shape can = test::capped_cylinder(0.5, 2.0);
    EXPECT_TRUE(has_development(can.parts[1], can.mesh, can.faces_of(1)));
    EXPECT_FALSE(has_development(can.parts[1], can.mesh, faces_of(can, {1, 2})));
    // A cone reaching its apex (a cap) develops to a sector.
    const test::Shape cone = test::cone_with_base(1.0, 1.5);
    EXPECT_TRUE(has_development(cone.parts[1], cone.mesh, cone.faces_of(1)));
    // A frustum closed by its top disc, as that cone: it winds and stops short of the apex.
    const test::Shape frustum = test::cylinder_with_frustum(1.0, 1.0, 0.8, 0.5);
    EXPECT_TRUE(has_development(frustum.parts[2], frustum.mesh, frustum.faces_of(2)));
    EXPECT_FALSE(has_development(frustum.parts[2], frustum.mesh, faces_of(frustum, {2, 3})));
}

// A cylinder through every vertex of a coarse prism misses its faces: a triangular prism's
// face centroids lie a third of the radius inside it. A fine prism's chords sag far less.
TEST(HasDevelopment, SurfacesThroughTheVerticesThatMissTheFacesDoNot) {
    const Conic c = Conic::cylinder(Vec3::UnitZ(), Vec3::Zero(), 1.0);
    const test::Shape three =
        test::cylinder_patch({.radius = 1.0, .length = 2.0, .n_around = 3, .n_along = 1});
    EXPECT_FALSE(has_development(c, three.mesh, three.all_faces()));
    const test::Shape many =
        test::cylinder_patch({.radius = 1.0, .length = 2.0, .n_around = 32, .n_along = 1});
    EXPECT_TRUE(has_development(c, many.mesh, many.all_faces()));
}

TEST(HasDevelopment, PatchesFoldedOverTheirSurfaceDoNot) {
    // A thin plate (a box 1 × 1 × 0.02): its top with a few side faces develops on the plane
    // z = const; top and bottom together are within 0.01 of that plane but fold over it.
    const test::Shape plate = test::closed_box(Vec3(1, 1, 0.02), 4);
    const Conic z = Conic::plane(Vec3::UnitZ(), Vec3(0, 0, 0.01));
    std::vector<int> top, both;
    for (int f = 0; f < plate.mesh.num_faces(); ++f) {
        const Vec3 n = face_normal(plate.mesh, f);
        if (n.z() > 0.5 || std::abs(n.z()) < 0.5) top.push_back(f);
        if (std::abs(n.z()) > 0.5) both.push_back(f);
    }
    EXPECT_TRUE(has_development(z, plate.mesh, top));
    EXPECT_FALSE(has_development(z, plate.mesh, both));
    // A closed can against the plane of a cap: the caps fold over it.
    const test::Shape can = test::capped_cylinder(0.5, 2.0);
    EXPECT_FALSE(has_development(Conic::plane(Vec3::UnitZ(), Vec3::Zero()), can.mesh, can.all_faces()));
}

TEST(HasDevelopment, VerticesHalfwayToTheAxisDoNot) {
    // A half-cylinder of radius 1 against coaxial cylinders: of radius 1.5 (its vertices a
    // third of the way to the axis) it develops; of radius 3 (two thirds) it does not.
    const test::Shape half = test::half_cylinder(1.0, 2.0);
    Conic c = half.parts[0];
    c.offset = 1.5;
    EXPECT_TRUE(has_development(c, half.mesh, half.all_faces()));
    c.offset = 3.0;
    EXPECT_FALSE(has_development(c, half.mesh, half.all_faces()));
    const DevelopmentCheck check(half.mesh, half.all_faces());
    EXPECT_FALSE(check(c));
    c.offset = 1.0;
    EXPECT_TRUE(check(c));
}

TEST(FitSurface, NeverReturnsASurfaceThePartDoesNotDevelopOn) {
    // A can closed at one end is fitted by a cylinder within a few per cent, but that cylinder
    // cannot be unrolled; a cone that develops, or else a plane, is returned instead (the
    // caller, the segmentation, refuses a plane the part folds over).
    test::Shape can = test::capped_cylinder(0.5, 3.0, {.n_around = 32, .n_along = 12, .n_radial = 3});
    const std::vector<int> faces = faces_of(can, {1, 2});
    const FitResult r = fit_surface(can.mesh, faces);
    EXPECT_NE(r.kind, SurfaceKind::Cylinder) << r.message;
    if (r.kind != SurfaceKind::Plane) {
        EXPECT_TRUE(has_development(r.conic, can.mesh, faces)) << r.message;
    }
}

TEST(SolveSurface, PolishesAStartNearACylinderOrConeOntoIt) {
    // From a start 3° and 2 % off, one solve of the start's kind reaches the exact surface.
    test::ConePatch co;
    co.angle_end = 2.0;
    test::CylinderPatch cy;
    cy.angle_end = 2.0;
    const test::Shape cone = test::cone_patch(co), cylinder = test::cylinder_patch(cy);
    const Vec3 tilted = Eigen::AngleAxisd(0.05, Vec3(1, 0, 0)) * Vec3(0, 0, 1);
    const std::vector<std::pair<const test::Shape*, Conic>> cases{
        {&cone, Conic::cone(tilted, Vec3(0.02, 0, 0), std::numbers::pi / 6 * 1.02)},
        {&cylinder, Conic::cylinder(tilted, Vec3(0.02, 0, 0), 1.02)}};
    for (const auto& [shape, start] : cases) {
        const std::vector<int> faces = shape->all_faces();
        const FitCandidate c = solve_surface(shape->mesh, faces, start);
        EXPECT_NE(c.status, FitStatus::Failed);
        EXPECT_EQ(c.kind, start.kind());
        EXPECT_EQ(c.conic.kind(), start.kind());
        EXPECT_GT(vertex_error(start, shape->mesh, faces).max, 0.01);
        EXPECT_LT(c.max_vertex_error, 1e-6);
        EXPECT_DOUBLE_EQ(c.max_vertex_error, vertex_error(c.conic, shape->mesh, faces).max);
    }
}

TEST(SolveSurface, BadInput) {
    const test::Shape s = test::cylinder_patch({});
    const std::vector<int> bad{0, s.mesh.num_faces()};
    EXPECT_THROW(solve_surface(s.mesh, bad, s.parts[0]), InvalidInputError);
    const FitCandidate none = solve_surface(s.mesh, std::vector<int>{}, s.parts[0]);
    EXPECT_EQ(none.status, FitStatus::Degenerate);
}

}  // namespace
}  // namespace papercraft
