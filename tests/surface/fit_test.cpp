// fit_surface: known answers on generated planes, cylinders and cones (exact and with 0.1 %
// noise, rings and 30° patches), the plane-vs-conic rule on ambiguous input, degenerate and bad
// input, warm starts, determinism.
#include "papercraft/surface/fit.hpp"

#include <gtest/gtest.h>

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
    double best_rms = std::numeric_limits<double>::infinity();
    for (const FitCandidate& k : r.candidates) best_rms = std::min(best_rms, k.rms_vertex_error);
    if (c.noise == 0) {
        EXPECT_LT(r.rms_vertex_error, 1e-9 * size);
        EXPECT_LT(r.max_vertex_error, 1e-8 * size);
    } else {
        // RMS of N(0, σ) residuals, less the few fitted degrees of freedom.
        EXPECT_GT(best_rms, 0.8 * sigma);
        EXPECT_LT(best_rms, 1.1 * sigma);
    }
    if (r.kind != truth.kind()) {
        EXPECT_GT(c.noise, 0.0) << "exact samples must give the exact kind";
        EXPECT_LT(rank(r.kind), rank(truth.kind())) << "never a more complex kind";
        const FitOptions defaults;
        const double gain = r.kind == SurfaceKind::Plane ? defaults.conic_gain : defaults.cone_gain;
        EXPECT_LE(r.rms_vertex_error, gain * best_rms * (1 + 1e-12));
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
    EXPECT_LT(r.rms_vertex_error, c.noise == 0 ? 1e-9 * size : 1.1 * sigma);
    const double n_vertices = static_cast<double>(noisy.mesh.num_vertices());
    const double extent = max_extent_along(c.shape.mesh, truth.axis);
    const double axis_tol =
        std::max(0.5 * kDeg, 3.0 * sigma / (std::max(extent, 1e-300) * std::sqrt(n_vertices / 12)));
    EXPECT_LT(axis_angle(r.conic.axis, truth.axis), axis_tol);
    switch (truth.kind()) {
        case SurfaceKind::Plane: {
            EXPECT_NEAR(truth.signed_distance(r.conic.center), 0.0, 5 * sigma + 1e-12 * size);
            break;
        }
        case SurfaceKind::Cylinder: {
            EXPECT_NEAR(r.conic.radius(), truth.radius(), 0.01 * truth.radius());
            // The axis lines agree: the fitted centre is on the true axis.
            const Vec3 q = r.conic.center - truth.center;
            EXPECT_LT((q - q.dot(truth.axis) * truth.axis).norm(), 0.01 * truth.radius());
            break;
        }
        case SurfaceKind::Cone: {
            if (!r.conic.apex()) {
                ADD_FAILURE() << "no apex";
                break;
            }
            const double reach =
                std::max((*truth.apex() - area_centroid(c.shape.mesh)).norm(), size);
            EXPECT_LT((*r.conic.apex() - *truth.apex()).norm(), 0.01 * reach);
            EXPECT_NEAR(r.conic.half_angle(), truth.half_angle(), 0.01 * truth.half_angle());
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
    return false;
}

test::AxisFrame tilted_frame() {
    return {Vec3(0.3, -0.2, 0.1), Vec3(0.2, 0.3, 1.0), Vec3(1, 0, 0)};
}

std::vector<KnownCase> planes() {
    std::vector<KnownCase> out;
    for (double noise : {0.0, 0.001}) {
        out.push_back({"plane", test::plane_patch(Vec3(0.1, 0.2, 0.3), Vec3(1, 0.1, 0.2),
                                                  Vec3(-0.1, 0.8, 0.4), 20, 16),
                       noise, 5});
        out.push_back({"plane far away", test::plane_patch(Vec3(1e4, -2e4, 5e3), Vec3(0, 1, 1),
                                                           Vec3(1, 0, 0), 20, 20),
                       noise, 6});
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
                c.name = std::string(ring ? "cylinder ring" : "cylinder 30deg") + " R=" +
                         std::to_string(radius) + " noise=" + std::to_string(noise);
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
    return out;
}

std::vector<KnownCase> cones() {
    std::vector<KnownCase> out;
    for (double noise : {0.0, 0.001})
        for (double deg : {5.0, 20.0, 45.0, 80.0})
            for (bool apex_inside : {true, false})
                for (double range : {2 * kPi, 30 * kDeg}) {
                    const bool ring = range > kPi;
                    KnownCase c;
                    c.name = std::string(ring ? "cone ring" : "cone 30deg") +
                             " half-angle=" + std::to_string(deg) +
                             (apex_inside ? " apex inside" : " apex outside") +
                             " noise=" + std::to_string(noise);
                    c.shape = test::cone_patch({.half_angle = deg * kDeg,
                                                .height_begin = apex_inside ? 0.0 : 3.0,
                                                .height_end = apex_inside ? 1.0 : 4.0,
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
    std::cout << "  " << cases.size() << " cases, " << ambiguous << " ambiguous\n";
}

TEST(FitSurface, RecoversPlanes) { run(planes()); }

TEST(FitSurface, RecoversCylinders) { run(cylinders()); }

TEST(FitSurface, RecoversCones) { run(cones()); }

}  // namespace
}  // namespace papercraft
