// The Ceres cost of the fit: its analytic Jacobian passes ceres::GradientChecker, ambient and
// on the sphere manifold, for cones, cylinders and planes, near the axis too.
#include "papercraft/surface/detail/fit_cost.hpp"

#include <ceres/gradient_checker.h>
#include <ceres/manifold.h>
#include <ceres/sphere_manifold.h>
#include <gtest/gtest.h>

#include <numbers>
#include <random>

#include "papercraft/core/geometry.hpp"
#include "support/gradient_probe.hpp"
#include "support/shapes.hpp"

namespace papercraft {
namespace {

detail::FitData data_of(const test::Shape& s) {
    detail::FitData d;
    double area = 0;
    for (int f = 0; f < s.mesh.num_faces(); ++f) area += face_area(s.mesh, f);
    d.X = s.mesh.V;
    for (int f = 0; f < s.mesh.num_faces(); ++f) {
        d.F.push_back(s.mesh.F[f]);
        d.N.push_back(face_normal(s.mesh, f));
        d.w.push_back(face_area(s.mesh, f) / area);
    }
    return d;
}

void check(const detail::FitData& data, const Vec3& axis, const double rest[4], double eps,
           double lambda, double ridders_step = 1e-3) {
    const Vec3 n0 = axis.normalized();
    Vec3 e1 = n0.unitOrthogonal();
    const Vec3 e2 = n0.cross(e1);
    const detail::FitCost cost(data, e1, e2, lambda, {eps, 3 * eps});
    double n[3] = {n0.x(), n0.y(), n0.z()};
    double p[4] = {rest[0], rest[1], rest[2], rest[3]};
    const double* params[2] = {n, p};

    // GradientChecker differentiates with Ridders' method. Its default first step (1e-2 of the
    // parameter, or 1e-2 absolute for a zero parameter) is large enough for the extrapolation to
    // go wrong on this cost now and then (O(1) errors that plain central differences do not
    // show); 1e-3 is reliable, and near the axis, where the smoothed radius bends on the scale
    // ε, the test starts smaller still.
    ceres::NumericDiffOptions nd;
    nd.ridders_relative_initial_step_size = ridders_step;
    // Ambient Jacobian: exact derivatives of the formulas for any n.
    {
        const std::vector<const ceres::Manifold*>* none = nullptr;
        const ceres::GradientChecker checker(&cost, none, nd);
        EXPECT_TRUE(test::probe(checker, params));
    }
    // On the manifold the solver uses.
    {
        ceres::SphereManifold<3> sphere;
        const std::vector<const ceres::Manifold*> manifolds = {&sphere, nullptr};
        const ceres::GradientChecker checker(&cost, &manifolds, nd);
        EXPECT_TRUE(test::probe(checker, params));
    }
    // Residuals without Jacobians equal those with.
    std::vector<double> r1(cost.num_residuals()), r2(cost.num_residuals());
    std::vector<double> j0(3 * r1.size()), j1(4 * r1.size());
    double* jac[2] = {j0.data(), j1.data()};
    ASSERT_TRUE(cost.Evaluate(params, r1.data(), nullptr));
    ASSERT_TRUE(cost.Evaluate(params, r2.data(), jac));
    EXPECT_EQ(r1, r2);
}

TEST(FitCost, PassesGradientCheckerForCones) {
    test::Shape s = test::cone_patch({.half_angle = 0.5,
                                      .height_begin = 0.3,
                                      .height_end = 1.0,
                                      .angle_end = 2.0,
                                      .n_around = 6,
                                      .n_along = 3});
    test::add_noise(s, {.amplitude = 0.01, .seed = 3});
    const detail::FitData data = data_of(s);
    // Around the true cone (axis −z through the apex at 0, θ = π/2 − 0.5), far enough off it
    // that residuals and normal terms are generic, near enough that no vertex is within ε of
    // the axis and no <N, N_f> crosses 0 (where |·| has its kink).
    std::mt19937 rng(9);
    std::uniform_real_distribution<double> u(-0.05, 0.05);
    for (int i = 0; i < 10; ++i) {
        const Vec3 axis(u(rng), u(rng), -1.0);
        const double rest[4] = {u(rng), u(rng), u(rng), std::numbers::pi / 2 - 0.5 + u(rng)};
        check(data, axis, rest, 1e-3, 5.0);
    }
}

TEST(FitCost, PassesGradientCheckerForCylindersAndPlanes) {
    test::Shape s =
        test::cylinder_patch({.radius = 0.5, .angle_end = 1.5, .n_around = 5, .n_along = 2});
    test::add_noise(s, {.amplitude = 0.01, .seed = 4});
    const detail::FitData data = data_of(s);
    const double cyl[4] = {0.1, -0.05, 0.5, std::numbers::pi / 2};
    check(data, Vec3(0.05, 0.02, 1.0), cyl, 1e-3, 5.0);
    const double plane[4] = {0.0, 0.0, 0.3, 0.0};
    check(data, Vec3(0.8, 0.3, 0.1), plane, 1e-3, 3.0);
}

TEST(FitCost, PassesGradientCheckerNearTheAxis) {
    // Vertices within a few ε of the axis: the smoothed radius keeps the Jacobian finite and
    // correct there.
    test::Shape s = test::cone_patch(
        {.half_angle = 0.6, .height_begin = 0.0, .height_end = 0.5, .n_around = 8, .n_along = 2});
    const detail::FitData data = data_of(s);
    // Axis through the apex (at the origin), slightly tilted: the apex vertex is at r ≈ 0.
    const double rest[4] = {0.0, 0.0, 0.0, std::numbers::pi / 2 - 0.6};
    check(data, Vec3(0.001, 0.0, -1.0), rest, 0.05, 5.0, 1e-4);
}

TEST(CompressedFitCost, GivesLevenbergMarquardtTheSameNormalEquations) {
    test::Shape s = test::cone_patch({.half_angle = 0.5,
                                      .height_begin = 0.3,
                                      .height_end = 1.0,
                                      .angle_end = 2.0,
                                      .n_around = 10,
                                      .n_along = 5});
    test::add_noise(s, {.amplitude = 0.01, .seed = 5});
    const detail::FitData data = data_of(s);
    const Vec3 n0 = Vec3(0.02, -0.03, -1.0).normalized();
    const Vec3 e1 = n0.unitOrthogonal(), e2 = n0.cross(e1);
    const detail::Smoothing eps{1e-7, 1e-2};
    const detail::FitCost full(data, e1, e2, 5.0, eps);
    const detail::CompressedFitCost small(data, e1, e2, 5.0, eps);
    double n[3] = {n0.x(), n0.y(), n0.z()};
    double p[4] = {0.01, -0.02, 0.03, std::numbers::pi / 2 - 0.45};
    const double* params[2] = {n, p};
    const int R = full.num_residuals();
    std::vector<double> r(R), jn(3 * R), jp(4 * R), rc(8), cn(24), cp(32);
    double* jf[2] = {jn.data(), jp.data()};
    double* jc[2] = {cn.data(), cp.data()};
    ASSERT_TRUE(full.Evaluate(params, r.data(), jf));
    ASSERT_TRUE(small.Evaluate(params, rc.data(), jc));
    Eigen::MatrixXd J(R, 7), Jc(8, 7);
    for (int i = 0; i < R; ++i)
        for (int j = 0; j < 7; ++j) J(i, j) = j < 3 ? jn[3 * i + j] : jp[4 * i + j - 3];
    for (int i = 0; i < 8; ++i)
        for (int j = 0; j < 7; ++j) Jc(i, j) = j < 3 ? cn[3 * i + j] : cp[4 * i + j - 3];
    const Eigen::VectorXd rv = Eigen::Map<Eigen::VectorXd>(r.data(), R);
    const Eigen::VectorXd rcv = Eigen::Map<Eigen::VectorXd>(rc.data(), 8);
    const Eigen::MatrixXd G = J.transpose() * J;
    EXPECT_LT((Jc.transpose() * Jc - G).norm(), 1e-12 * G.norm());
    EXPECT_LT((Jc.transpose() * rcv - J.transpose() * rv).norm(),
              1e-10 * (J.transpose() * rv).norm());
    EXPECT_NEAR(rcv.squaredNorm(), rv.squaredNorm(), 1e-12 * rv.squaredNorm());
    // Without Jacobians only the norm is the same.
    std::vector<double> rn(8);
    ASSERT_TRUE(small.Evaluate(params, rn.data(), nullptr));
    EXPECT_NEAR(Eigen::Map<Eigen::VectorXd>(rn.data(), 8).squaredNorm(), rv.squaredNorm(),
                1e-12 * rv.squaredNorm());
}

TEST(CompressedFitCost, SolvesLikeTheFullCost) {
    test::Shape s = test::cone_patch({.half_angle = 0.5,
                                      .height_begin = 0.3,
                                      .height_end = 1.0,
                                      .angle_end = 2.0,
                                      .n_around = 16,
                                      .n_along = 8});
    test::add_noise(s, {.amplitude = 0.002, .seed = 6});
    detail::FitData data = data_of(s);
    for (Vec3& x : data.X) x -= Vec3(0, 0, 0.65);  // roughly centred, like fit_surface does
    const Conic truth = s.parts[0];
    Conic init = truth;
    init.center -= Vec3(0, 0, 0.65);
    init.angle += 0.05;
    init.axis = (init.axis + Vec3(0.05, -0.03, 0)).normalized();
    const FitOptions options;
    const detail::Smoothing eps{1e-7, 1e-2};
    for (SurfaceKind kind : {SurfaceKind::Cone, SurfaceKind::Cylinder, SurfaceKind::Plane}) {
        const detail::Solved a = detail::solve(data, init, kind, options, eps, true);
        const detail::Solved b = detail::solve(data, init, kind, options, eps, false);
        EXPECT_EQ(a.status, b.status);
        EXPECT_LT((a.conic.axis - b.conic.axis).norm(), 1e-7);
        EXPECT_LT((a.conic.center - b.conic.center).norm(), 1e-7);
        EXPECT_NEAR(a.conic.offset, b.conic.offset, 1e-7);
        EXPECT_NEAR(a.conic.angle, b.conic.angle, 1e-7);
        EXPECT_NEAR(a.iterations, b.iterations, 2);
    }
}

}  // namespace
}  // namespace papercraft
