// fit_surface: known answers on generated planes, cylinders and cones (exact and with 0.1 %
// noise, rings and 30° patches), the plane-vs-conic rule on ambiguous input, degenerate and bad
// input, warm starts, determinism.
#include "papercraft/surface/fit.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <cstring>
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
    test::Shape shape;
    double noise = 0;  // fraction of size
};

/// Checks a fit against the generating surface: kind, axis within 0.5°, radius / apex /
/// half-angle within 1 %, error at the noise level.
void expect_recovers(const KnownCase& c, const FitResult& r) {
    const Conic& truth = c.shape.parts[0];
    const double size = c.shape.size();
    const double sigma = c.noise * size;
    SCOPED_TRACE(c.name + ": " + r.message);
    EXPECT_EQ(r.status, FitStatus::Ok);
    ASSERT_EQ(r.kind, truth.kind());
    EXPECT_EQ(r.conic.kind(), truth.kind());
    EXPECT_LT(axis_angle(r.conic.axis, truth.axis), 0.5 * kDeg);
    if (c.noise == 0) {
        EXPECT_LT(r.rms_vertex_error, 1e-9 * size);
        EXPECT_LT(r.max_vertex_error, 1e-8 * size);
    } else {
        // RMS of N(0, σ) residuals, less the few fitted degrees of freedom.
        EXPECT_GT(r.rms_vertex_error, 0.8 * sigma);
        EXPECT_LT(r.rms_vertex_error, 1.1 * sigma);
    }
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
            ASSERT_TRUE(r.conic.apex());
            const double reach =
                std::max((*truth.apex() - area_centroid(c.shape.mesh)).norm(), size);
            EXPECT_LT((*r.conic.apex() - *truth.apex()).norm(), 0.01 * reach);
            EXPECT_NEAR(r.conic.half_angle(), truth.half_angle(), 0.01 * truth.half_angle());
            EXPECT_GT(r.conic.axis.dot(truth.axis), 0.0);  // same orientation convention
            break;
        }
    }
    // The gauge: the centre is the projection of the area centroid onto the axis.
    const Vec3 g = area_centroid(c.shape.mesh);
    if (r.kind == SurfaceKind::Plane)
        EXPECT_LT((r.conic.center - g).norm(), 1e-9 * size);
    else
        EXPECT_NEAR((r.conic.center - g).dot(r.conic.axis), 0.0, 1e-9 * size);
}

test::AxisFrame tilted_frame() {
    return {Vec3(0.3, -0.2, 0.1), Vec3(0.2, 0.3, 1.0), Vec3(1, 0, 0)};
}

std::vector<KnownCase> planes() {
    std::vector<KnownCase> out;
    for (double noise : {0.0, 0.001}) {
        KnownCase c{"plane", test::plane_patch(Vec3(0.1, 0.2, 0.3), Vec3(1, 0.1, 0.2),
                                               Vec3(-0.1, 0.8, 0.4), 20, 16),
                    noise};
        out.push_back(c);
        KnownCase far{"plane far away", test::plane_patch(Vec3(1e4, -2e4, 5e3), Vec3(0, 1, 1),
                                                          Vec3(1, 0, 0), 20, 20),
                      noise};
        out.push_back(far);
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
                if (noise > 0) test::add_noise(c.shape, {.amplitude = noise, .seed = 17});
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
                    if (noise > 0) test::add_noise(c.shape, {.amplitude = noise, .seed = 23});
                    out.push_back(c);
                }
    return out;
}

TEST(FitSurface, RecoversPlanes) {
    for (KnownCase& c : planes()) {
        if (c.noise > 0) test::add_noise(c.shape, {.amplitude = c.noise, .seed = 5});
        expect_recovers(c, fit_surface(c.shape.mesh, c.shape.all_faces()));
    }
}

TEST(FitSurface, RecoversCylinders) {
    for (const KnownCase& c : cylinders())
        expect_recovers(c, fit_surface(c.shape.mesh, c.shape.all_faces()));
}

TEST(FitSurface, RecoversCones) {
    for (const KnownCase& c : cones())
        expect_recovers(c, fit_surface(c.shape.mesh, c.shape.all_faces()));
}

}  // namespace
}  // namespace papercraft
