// Boundary refinement on generated shapes whose surfaces were moved off their faces: the fit
// and gap terms agree at the exact surfaces, so the refinement must bring them back, and their
// boundaries with them, keep every part's kind, and give the same answer in any unit.
#include "papercraft/seams/refine.hpp"

#include <ceres/gradient_checker.h>
#include <ceres/sphere_manifold.h>
#include <gtest/gtest.h>

#include <cmath>
#include <numbers>

#include "papercraft/core/geometry.hpp"
#include "papercraft/seams/detail/gap_cost.hpp"
#include "papercraft/surface/fit.hpp"
#include "support/gradient_probe.hpp"
#include "support/shapes.hpp"

namespace papercraft {
namespace {

// The gap residual's Jacobian against Ceres' numeric derivatives (Ridders), ambient and on the
// sphere manifold the solver uses, for cone, cylinder and plane angles, a vertex near one
// surface's axis, and nearly parallel surfaces (a flat boundary).
TEST(Refine, GapResidualJacobianMatchesNumericDerivatives) {
    struct Case {
        Vec3 ni, nk, xi, xk;
        double ri[4], rk[4];
    };
    const double half_pi = std::numbers::pi / 2;
    const std::vector<Case> cases = {
        // cone against cylinder, a sharp boundary
        {{0.2, 0.9, 0.3}, {0.8, -0.1, 0.5}, {0.3, -0.2, 0.4}, {0.1, 0.25, -0.3},
         {0.05, -0.1, 0.2, 0.7}, {0.02, 0.03, 0.15, half_pi}},
        // plane against cone, nearly parallel (flat boundary)
        {{0, 0, 1}, {0.02, 0.01, 1}, {0.3, 0.1, 0.01}, {0.2, -0.1, 0.05},
         {0, 0, 0.01, 0}, {0.1, -0.05, 0.3, 1.4}},
        // the vertex 10⁻³ from the cone's axis
        {{0.1, 0.2, 1}, {1, 0, 0.1}, {0.0011, 0.0004, 0.2}, {0.3, 0.1, 0.1},
         {0, 0, 0.05, 0.6}, {0.2, 0.1, 0.25, 0.9}},
    };
    ceres::NumericDiffOptions nd;
    nd.ridders_relative_initial_step_size = 1e-4;
    for (const Case& c : cases) {
        const Vec3 ei1 = c.ni.normalized().unitOrthogonal(), ei2 = c.ni.normalized().cross(ei1);
        const Vec3 ek1 = c.nk.normalized().unitOrthogonal(), ek2 = c.nk.normalized().cross(ek1);
        const detail::GapCost cost({c.xi, ei1, ei2}, {c.xk, ek1, ek2}, 0.7, 0.05 * 0.05, 1e-9);
        double ni[3] = {c.ni.x(), c.ni.y(), c.ni.z()}, nk[3] = {c.nk.x(), c.nk.y(), c.nk.z()};
        double ri[4] = {c.ri[0], c.ri[1], c.ri[2], c.ri[3]};
        double rk[4] = {c.rk[0], c.rk[1], c.rk[2], c.rk[3]};
        const double* params[4] = {ni, ri, nk, rk};
        const std::vector<const ceres::Manifold*>* none = nullptr;
        EXPECT_TRUE(test::probe(ceres::GradientChecker(&cost, none, nd), params));
        // On the sphere, with unit axes as the solver keeps them.
        const Vec3 ui = c.ni.normalized(), uk = c.nk.normalized();
        double ni1[3] = {ui.x(), ui.y(), ui.z()}, nk1[3] = {uk.x(), uk.y(), uk.z()};
        const double* unit[4] = {ni1, ri, nk1, rk};
        ceres::SphereManifold<3> sphere;
        const std::vector<const ceres::Manifold*> manifolds = {&sphere, nullptr, &sphere, nullptr};
        EXPECT_TRUE(test::probe(ceres::GradientChecker(&cost, &manifolds, nd), unit));
    }
}

// A side held to its twin's reflection (the twin's blocks, the mirrored vertex, the normal
// reflected back), and both sides read from one part's blocks (a part and its mirror image).
TEST(Refine, MirroredGapResidualsJacobiansMatchNumericDerivatives) {
    const double half_pi = std::numbers::pi / 2;
    const Vec3 m = Vec3(0.3, -0.5, 0.8).normalized();
    const Mat3 R = Mat3::Identity() - 2.0 * m * m.transpose();
    const Vec3 ni(0.2, 0.9, 0.3), nk(0.8, -0.1, 0.5);
    const Vec3 ei1 = ni.normalized().unitOrthogonal(), ei2 = ni.normalized().cross(ei1);
    const Vec3 ek1 = nk.normalized().unitOrthogonal(), ek2 = nk.normalized().cross(ek1);
    double pni[3] = {ni.x(), ni.y(), ni.z()}, pnk[3] = {nk.x(), nk.y(), nk.z()};
    double ri[4] = {0.05, -0.1, 0.2, 0.7}, rk[4] = {0.02, 0.03, 0.15, half_pi};
    ceres::NumericDiffOptions nd;
    nd.ridders_relative_initial_step_size = 1e-4;
    const std::vector<const ceres::Manifold*>* none = nullptr;
    const detail::GapSide side_i{Vec3(0.3, -0.2, 0.4), ei1, ei2};
    const detail::GapSide side_k{Vec3(0.1, 0.25, -0.3), ek1, ek2, &R};
    const detail::GapCost pair(side_i, side_k, 0.7, 0.05 * 0.05, 1e-9);
    const double* params[4] = {pni, ri, pnk, rk};
    EXPECT_TRUE(test::probe(ceres::GradientChecker(&pair, none, nd), params));
    // The residual is the plain one's with the second normal reflected: c = <N_i, R N_k>.
    const detail::GapSide side_i_reflected{side_i.x, ei1, ei2, &R};
    const detail::GapCost both_reflected(side_i_reflected, {side_k.x, ek1, ek2},
                                         0.7, 0.05 * 0.05, 1e-9);
    double r1[2], r2[2];
    ASSERT_TRUE(pair.Evaluate(params, r1, nullptr));
    ASSERT_TRUE(both_reflected.Evaluate(params, r2, nullptr));
    EXPECT_NEAR(r1[0], r2[0], 1e-12);  // <N_i, R N_k> = <R N_i, N_k>
    EXPECT_NEAR(r1[1], r2[1], 1e-12);
    const detail::GapSelfCost self(side_i, {Vec3(0.2, -0.1, 0.45), ei1, ei2, &R}, 0.7, 0.05 * 0.05, 1e-9);
    const double* own[2] = {pni, ri};
    EXPECT_TRUE(test::probe(ceres::GradientChecker(&self, none, nd), own));
}

// The shape's ground-truth segmentation, with its surfaces as given.
Segmentation segmentation_of(const test::Shape& shape, const std::vector<Conic>& surfaces) {
    Segmentation seg;
    seg.face_part = shape.face_part;
    for (size_t p = 0; p < surfaces.size(); ++p) {
        Part part;
        part.faces = shape.faces_of(static_cast<int>(p));
        part.conic = surfaces[p];
        part.kind = surfaces[p].kind();
        measure_part(shape.mesh, part);
        seg.parts.push_back(std::move(part));
    }
    return seg;
}

// A capped cylinder (radius 0.5, length 2) with the side's radius 2 % too large and the top
// disc lifted by 0.01.
Segmentation moved_capped_cylinder(const test::Shape& shape) {
    std::vector<Conic> surfaces = shape.parts;
    surfaces[1].offset *= 1.02;
    surfaces[2].center += 0.01 * surfaces[2].axis;
    return segmentation_of(shape, surfaces);
}

TEST(Refine, SurfacesMovedOffTheirFacesComeBackAndMeet) {
    const test::Shape shape = test::capped_cylinder(0.5, 2.0);
    const double L = shape.size();
    const MeshTopology topo(shape.mesh);
    const RefineResult r = refine_boundaries(shape.mesh, topo, moved_capped_cylinder(shape));
    ASSERT_GT(r.rounds, 0);
    EXPECT_GT(r.gap_before.mean, 1e-3 * L);
    EXPECT_LT(r.gap_after.mean, 1e-8 * L);
    EXPECT_LT(r.rms_after, 1e-8 * L);
    const Segmentation& seg = r.segmentation;
    ASSERT_EQ(seg.parts.size(), 3u);
    EXPECT_EQ(seg.parts[0].kind, SurfaceKind::Plane);
    EXPECT_EQ(seg.parts[1].kind, SurfaceKind::Cylinder);
    EXPECT_EQ(seg.parts[2].kind, SurfaceKind::Plane);
    EXPECT_EQ(seg.parts[0].conic.angle, 0.0);
    EXPECT_EQ(seg.parts[1].conic.angle, std::numbers::pi / 2);
    EXPECT_NEAR(seg.parts[1].conic.radius(), 0.5, 1e-8);
    for (const Part& p : seg.parts) EXPECT_LT(p.max_error, 1e-8 * L);
}

TEST(Refine, AConeKeepsItsKindAndFindsItsAngle) {
    const test::Shape shape = test::cone_with_base(0.5, 1.0);
    const double L = shape.size();
    std::vector<Conic> surfaces = shape.parts;
    ASSERT_EQ(surfaces[1].kind(), SurfaceKind::Cone);
    const double angle = surfaces[1].angle;
    surfaces[1].angle += 0.03;
    surfaces[0].center -= 0.01 * surfaces[0].axis;
    const MeshTopology topo(shape.mesh);
    const RefineResult r = refine_boundaries(shape.mesh, topo, segmentation_of(shape, surfaces));
    ASSERT_GT(r.rounds, 0);
    EXPECT_GT(r.gap_before.mean, 1e-3 * L);
    EXPECT_LT(r.gap_after.mean, 1e-8 * L);
    const Conic& k = r.segmentation.parts[1].conic;
    EXPECT_EQ(r.segmentation.parts[1].kind, SurfaceKind::Cone);
    EXPECT_GT(k.angle, 0.0);
    EXPECT_LT(k.angle, std::numbers::pi / 2);
    EXPECT_NEAR(k.angle, angle, 1e-8);
    for (const Part& p : r.segmentation.parts) EXPECT_LT(p.max_error, 1e-8 * L);
}

// A roof with a rounded ridge: z = t·((y − 1) + sqrt((y − 1)² + r²)) / 2 over [0, 2]², t =
// tan 30°, r = 0.3, split at y = 1. Each half's least-squares plane leans into the rounding, so
// the two planes meet away from the boundary between the halves; the gap term (eq. 7) must
// bring their intersection towards it, within the RMS growth the stage allows. (Measured: ten
// rounds to β = 1, the distance to the intersection 0.022 → 0.014, RMS 0.0089 → 0.0097; with
// no gap term the planes would stay where they are.)
TEST(Refine, PlanesFittedAcrossARoundedRidgeAreMovedToMeetAtTheBoundary) {
    TriMesh mesh;
    const int n = 24;
    const double t = std::tan(std::numbers::pi / 6), rr = 0.3;
    for (int j = 0; j <= n; ++j)
        for (int i = 0; i <= n; ++i) {
            const double x = 2.0 * i / n, y = 2.0 * j / n - 1.0;
            mesh.V.emplace_back(x, y + 1.0, t * (y + std::sqrt(y * y + rr * rr)) / 2.0);
        }
    test::Shape shape;
    for (int j = 0; j < n; ++j)
        for (int i = 0; i < n; ++i) {
            const int a = j * (n + 1) + i, b = a + 1, c = a + n + 1, d = c + 1;
            mesh.F.push_back({a, b, d});
            mesh.F.push_back({a, d, c});
            shape.face_part.push_back(j < n / 2 ? 0 : 1);
            shape.face_part.push_back(j < n / 2 ? 0 : 1);
        }
    shape.mesh = mesh;
    std::vector<Conic> planes;
    for (int p = 0; p < 2; ++p)
        planes.push_back(fit_surface(mesh, shape.faces_of(p), {.allow_conic = false}).conic);
    const Segmentation seg = segmentation_of(shape, planes);
    const RefineResult r = refine_boundaries(mesh, MeshTopology(mesh), seg);
    ASSERT_GT(r.rounds, 0);
    EXPECT_LT(r.gap_after.to_intersection_mean, 0.75 * r.gap_before.to_intersection_mean);
    EXPECT_LT(r.gap_after.mean, 0.75 * r.gap_before.mean);
    EXPECT_LE(r.rms_after, RefineOptions{}.max_rms_growth * r.rms_before);
    for (const Part& p : r.segmentation.parts) {
        EXPECT_EQ(p.kind, SurfaceKind::Plane);
        EXPECT_EQ(p.conic.angle, 0.0);
    }
}

// The stage works in units of L: a model a millionth or a million times the size gets the
// same surfaces, scaled.
TEST(Refine, TheResultDoesNotDependOnTheModelsUnit) {
    const test::Shape shape = test::capped_cylinder(0.5, 2.0);
    const Segmentation moved = moved_capped_cylinder(shape);
    const RefineResult unit = refine_boundaries(shape.mesh, MeshTopology(shape.mesh), moved);
    for (const double scale : {1e-6, 1e6}) {
        test::Shape scaled = shape;
        for (Vec3& v : scaled.mesh.V) v *= scale;
        Segmentation seg = moved;
        for (Part& p : seg.parts) {
            p.conic.center *= scale;
            p.conic.offset *= scale;
            measure_part(scaled.mesh, p);
        }
        const RefineResult r = refine_boundaries(scaled.mesh, MeshTopology(scaled.mesh), seg);
        EXPECT_EQ(r.rounds, unit.rounds) << scale;
        EXPECT_NEAR(r.gap_after.mean / scale, unit.gap_after.mean, 1e-6 * unit.gap_before.mean)
            << scale;
        for (size_t p = 0; p < seg.parts.size(); ++p) {
            const Conic& a = r.segmentation.parts[p].conic;
            const Conic& b = unit.segmentation.parts[p].conic;
            EXPECT_NEAR(a.axis.dot(b.axis), 1.0, 1e-9) << scale << " part " << p;
            EXPECT_NEAR(a.offset / scale, b.offset, 1e-7) << scale << " part " << p;
            EXPECT_LT((a.center / scale - b.center).norm(), 1e-7) << scale << " part " << p;
        }
    }
}

}  // namespace
}  // namespace papercraft
