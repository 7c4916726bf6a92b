// PlaneMoments: exact triangle moments (against dense subdivision), additivity, the fit.
#include "papercraft/surface/plane_moments.hpp"

#include <gtest/gtest.h>

#include <random>

#include "papercraft/core/error.hpp"
#include "support/shapes.hpp"

namespace papercraft {
namespace {

/// Moments of a triangle by midpoint quadrature on an m×m subdivision (exact for linear
/// integrands, O(1/m²) for the quadratic one).
void quadrature(const Vec3& a, const Vec3& b, const Vec3& c, int m, double& area, Vec3& first,
                Mat3& second) {
    area = 0;
    first.setZero();
    second.setZero();
    const Vec3 u = (b - a) / m, v = (c - a) / m;
    const double small = 0.5 * u.cross(v).norm();
    for (int i = 0; i < m; ++i)
        for (int j = 0; i + j < m; ++j) {
            const Vec3 p = a + i * u + j * v;
            // Upright and (when it exists) inverted small triangles.
            const Vec3 c1 = p + (u + v) / 3.0;
            area += small;
            first += small * c1;
            second += small * c1 * c1.transpose();
            if (i + j + 1 < m) {
                const Vec3 c2 = p + 2.0 * (u + v) / 3.0;
                area += small;
                first += small * c2;
                second += small * c2 * c2.transpose();
            }
        }
}

TEST(PlaneMoments, TriangleMomentsAreExact) {
    const Vec3 a(0.3, -1, 2), b(2, 0.5, 1), c(-0.5, 1.5, 0.2);
    PlaneMoments pm;
    pm.add(a, b, c);
    double area;
    Vec3 first;
    Mat3 second;
    // Midpoint rule on sub-triangles has an O(h²) error in the second moment; Richardson removes
    // it.
    quadrature(a, b, c, 200, area, first, second);
    double area2;
    Vec3 first2;
    Mat3 second2;
    quadrature(a, b, c, 400, area2, first2, second2);
    const Mat3 extrapolated = (4.0 * second2 - second) / 3.0;
    EXPECT_NEAR(pm.area(), area, 1e-10);
    EXPECT_LT((pm.centroid() - first / area).norm(), 1e-12);
    const Vec3 m = first / area;
    const Mat3 cov = extrapolated / area - m * m.transpose();
    EXPECT_LT((pm.covariance() - cov).norm(), 1e-9);
}

TEST(PlaneMoments, AdditionEqualsAddingTheTriangles) {
    const test::Shape s = test::cylinder_patch({.angle_end = 1.0, .n_around = 6, .n_along = 3});
    const Vec3 origin(0.5, 0, 0);
    PlaneMoments all(origin), left(origin), right(origin);
    for (int f = 0; f < s.mesh.num_faces(); ++f) {
        all.add(s.mesh, f);
        (f % 2 ? left : right).add(s.mesh, f);
    }
    left += right;
    EXPECT_NEAR(left.area(), all.area(), 1e-14);
    EXPECT_LT((left.centroid() - all.centroid()).norm(), 1e-14);
    EXPECT_LT((left.covariance() - all.covariance()).norm(), 1e-14);
    PlaneMoments elsewhere(Vec3(1, 2, 3));
    EXPECT_THROW(left += elsewhere, AssertionError);
}

TEST(PlaneMoments, FitsAPlaneFarFromTheOrigin) {
    const Vec3 far(1e6, -2e6, 3e6);
    const Vec3 u(1, 0.2, 0), v(0, 1, 0.5);
    const test::Shape s = test::plane_patch(far, u, v, 10, 10);
    PlaneMoments pm(far);
    for (int f = 0; f < s.mesh.num_faces(); ++f) pm.add(s.mesh, f);
    const PlaneFit fit = pm.fit();
    EXPECT_FALSE(fit.degenerate);
    EXPECT_NEAR(fit.normal.dot(u.cross(v).normalized()), 1.0, 1e-12);  // oriented like the faces
    // sqrt(λ_min) turns the eigen solver's absolute error (~ε·λ_max) into ~sqrt(ε)·size.
    EXPECT_LT(fit.rms_distance, 1e-7);
    EXPECT_LT((fit.point - (far + 0.5 * u + 0.5 * v)).norm(), 1e-8);
    EXPECT_LE(fit.eigenvalues[0], fit.eigenvalues[1]);
    EXPECT_LE(fit.eigenvalues[1], fit.eigenvalues[2]);
}

TEST(PlaneMoments, RmsDistanceOfACylinderArc) {
    // The RMS distance of a surface to its least-squares plane: for a cylinder ring longer than
    // its diameter the plane through the axis, at RMS distance R/√2 (area-weighted).
    const test::Shape s =
        test::cylinder_patch({.radius = 1.0, .length = 4.0, .n_around = 256, .n_along = 1});
    PlaneMoments pm(Vec3(0, 0, 2.0));
    for (int f = 0; f < s.mesh.num_faces(); ++f) pm.add(s.mesh, f);
    const PlaneFit fit = pm.fit();
    EXPECT_NEAR(fit.normal.z(), 0.0, 1e-9);
    EXPECT_NEAR(fit.rms_distance, std::sqrt(0.5), 2e-4);  // chords: inscribed polygon
}

TEST(PlaneMoments, DegenerateInputGivesAFiniteNormal) {
    PlaneMoments empty;
    const PlaneFit e = empty.fit();
    EXPECT_TRUE(e.degenerate);
    EXPECT_TRUE(e.normal.allFinite());
    PlaneMoments line;
    line.add(Vec3(0, 0, 0), Vec3(1, 1, 1), Vec3(2, 2, 2));
    const PlaneFit l = line.fit();
    EXPECT_TRUE(l.degenerate);
    EXPECT_NEAR(l.normal.norm(), 1.0, 1e-15);
    // A closed box: every direction fits equally badly.
    const test::Shape box = test::closed_box(Vec3(1, 1, 1), 3);
    PlaneMoments pm(Vec3(0.5, 0.5, 0.5));
    for (int f = 0; f < box.mesh.num_faces(); ++f) pm.add(box.mesh, f);
    const PlaneFit b = pm.fit();
    EXPECT_TRUE(b.degenerate);
    EXPECT_TRUE(b.normal.allFinite());
}

}  // namespace
}  // namespace papercraft
