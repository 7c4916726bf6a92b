// Conic: factories, signed distance, normal, projection — against closed forms and against a
// brute-force closest-point search over the parametrised surface.
#include "papercraft/surface/conic.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <numbers>
#include <random>

#include "papercraft/core/error.hpp"

namespace papercraft {
namespace {

constexpr double kPi = std::numbers::pi;

Vec3 random_unit(std::mt19937& rng) {
    std::normal_distribution<double> g;
    Vec3 v(g(rng), g(rng), g(rng));
    return v.normalized();
}

/// A random canonical conic; kind chosen by `which` (0 plane, 1 cylinder, 2 cone).
Conic random_conic(std::mt19937& rng, int which) {
    std::uniform_real_distribution<double> u(-1.0, 1.0);
    const Vec3 axis = random_unit(rng);
    const Vec3 point(u(rng), u(rng), u(rng));
    if (which == 0) return Conic::plane(axis, point);
    if (which == 1) return Conic::cylinder(axis, point, 0.2 + std::abs(u(rng)));
    return Conic::cone(axis, point, 0.05 + (kPi / 2 - 0.1) * 0.5 * (1 + u(rng)));
}

/// Point of the surface at parameters (t, φ): height t for planes/cylinders (plane: t, φ polar
/// radius and angle), distance from the apex along the generator for cones.
Vec3 surface_point(const Conic& k, double t, double phi) {
    const Vec3 e1 = k.reference_direction();
    const Vec3 e2 = k.axis.cross(e1);
    const Vec3 rhat = std::cos(phi) * e1 + std::sin(phi) * e2;
    switch (k.kind()) {
        case SurfaceKind::Plane:
            return k.center + k.offset * k.axis + t * rhat;
        case SurfaceKind::Cylinder:
            return k.center + t * k.axis + k.radius() * rhat;
        case SurfaceKind::Cone: {
            const double a = k.half_angle();
            return *k.apex() + t * (std::sin(a) * rhat - std::cos(a) * k.axis);
        }
    }
    return Vec3::Zero();
}

/// Brute-force closest point of the surface (restricted to t ∈ [t0, t1]) by nested grid search.
Vec3 brute_force_closest(const Conic& k, const Vec3& x, double t0, double t1) {
    double best_t = 0, best_phi = 0, best = std::numeric_limits<double>::infinity();
    double tlo = t0, thi = t1, plo = 0.0, phi_hi = 2 * kPi;
    for (int level = 0; level < 12; ++level) {
        const int nt = level == 0 ? 200 : 24, np = level == 0 ? 360 : 24;
        for (int i = 0; i <= nt; ++i)
            for (int j = 0; j <= np; ++j) {
                const double t = std::clamp(tlo + (thi - tlo) * i / nt, t0, t1);
                const double phi = plo + (phi_hi - plo) * j / np;
                const double dist = (surface_point(k, t, phi) - x).squaredNorm();
                if (dist < best) {
                    best = dist;
                    best_t = t;
                    best_phi = phi;
                }
            }
        const double wt = (thi - tlo) / nt * 2;
        const double wp = (phi_hi - plo) / np * 2;
        tlo = best_t - wt;
        thi = best_t + wt;
        plo = best_phi - wp;
        phi_hi = best_phi + wp;
    }
    return surface_point(k, best_t, best_phi);
}

TEST(Conic, FactoriesGiveTheRequestedSurface) {
    const Conic p = Conic::plane(Vec3(0, 0, 2), Vec3(1, 2, 3));
    EXPECT_EQ(p.kind(), SurfaceKind::Plane);
    EXPECT_DOUBLE_EQ(p.signed_distance(Vec3(5, -7, 4)), 1.0);
    EXPECT_FALSE(p.apex());
    EXPECT_TRUE(std::isinf(p.radius()));

    const Conic c = Conic::cylinder(Vec3(0, 0, 1), Vec3(1, 1, 0), 2.0);
    EXPECT_EQ(c.kind(), SurfaceKind::Cylinder);
    EXPECT_DOUBLE_EQ(c.radius(), 2.0);
    EXPECT_DOUBLE_EQ(c.half_angle(), 0.0);
    EXPECT_DOUBLE_EQ(c.signed_distance(Vec3(1 + 3, 1, 17)), 1.0);
    EXPECT_DOUBLE_EQ(c.signed_distance(Vec3(1, 1, -3)), -2.0);

    const double alpha = kPi / 6;
    const Vec3 apex(0, 0, 5);
    const Conic k = Conic::cone(Vec3(0, 0, -1), apex, alpha);  // opens downwards
    EXPECT_EQ(k.kind(), SurfaceKind::Cone);
    ASSERT_TRUE(k.apex());
    EXPECT_NEAR((*k.apex() - apex).norm(), 0.0, 1e-15);
    EXPECT_NEAR(k.half_angle(), alpha, 1e-15);
    // A point at height 5 − z below the apex and radius z·tanα lies on the cone.
    const double z = 2.0;
    EXPECT_NEAR(k.signed_distance(Vec3(z * std::tan(alpha), 0, 5 - z)), 0.0, 1e-14);
    // Outside (further from the axis) is positive; on the axis below the apex the distance is
    // the perpendicular one, z·sinα, negative.
    EXPECT_GT(k.signed_distance(Vec3(3, 0, 3)), 0.0);
    EXPECT_NEAR(k.signed_distance(Vec3(0, 0, 5 - z)), -z * std::sin(alpha), 1e-14);
    // Normal: away from the axis and towards the apex side.
    const Vec3 nrm = k.normal_at(Vec3(z * std::tan(alpha), 0, 5 - z));
    EXPECT_NEAR(nrm.x(), std::cos(alpha), 1e-15);
    EXPECT_NEAR(nrm.z(), std::sin(alpha), 1e-15);
}

TEST(Conic, BadFactoryInputThrows) {
    EXPECT_THROW(Conic::plane(Vec3::Zero(), Vec3::Zero()), InvalidInputError);
    EXPECT_THROW(Conic::plane(Vec3(0, 0, 1), Vec3(NAN, 0, 0)), InvalidInputError);
    EXPECT_THROW(Conic::cylinder(Vec3(0, 0, 1), Vec3::Zero(), -1.0), InvalidInputError);
    EXPECT_THROW(Conic::cone(Vec3(0, 0, 1), Vec3::Zero(), 0.0), InvalidInputError);
    EXPECT_THROW(Conic::cone(Vec3(0, 0, 1), Vec3::Zero(), kPi / 2), InvalidInputError);
    Conic bad;
    bad.axis = Vec3::Zero();
    EXPECT_THROW(bad.canonicalize(), InvalidInputError);
}

TEST(Conic, ToString) {
    EXPECT_STREQ(to_string(SurfaceKind::Plane), "plane");
    EXPECT_STREQ(to_string(SurfaceKind::Cylinder), "cylinder");
    EXPECT_STREQ(to_string(SurfaceKind::Cone), "cone");
}

TEST(Conic, KindUsesTheDocumentedTolerance) {
    Conic k;
    k.angle = 0.5 * Conic::kKindTolerance;
    EXPECT_EQ(k.kind(), SurfaceKind::Plane);
    k.angle = 2 * Conic::kKindTolerance;
    EXPECT_EQ(k.kind(), SurfaceKind::Cone);
    k.angle = kPi / 2 - 0.5 * Conic::kKindTolerance;
    EXPECT_EQ(k.kind(), SurfaceKind::Cylinder);
}

TEST(Conic, NormalIsUnitAndFiniteEverywhereIncludingTheAxis) {
    std::mt19937 rng(7);
    for (int which = 0; which < 3; ++which)
        for (int i = 0; i < 20; ++i) {
            const Conic k = random_conic(rng, which);
            for (const Vec3& x : {Vec3(k.center), Vec3(k.center + 0.3 * k.axis),
                                  Vec3(k.center + Vec3(0.1, -0.2, 0.3))}) {
                const Vec3 n = k.normal_at(x);
                ASSERT_TRUE(n.allFinite());
                EXPECT_NEAR(n.norm(), 1.0, 1e-14);
            }
        }
}

TEST(Conic, ProjectionsLieOnTheSurface) {
    std::mt19937 rng(11);
    std::uniform_real_distribution<double> u(-3.0, 3.0);
    for (int which = 0; which < 3; ++which)
        for (int i = 0; i < 50; ++i) {
            const Conic k = random_conic(rng, which);
            std::vector<Vec3> xs = {k.center, k.center + 1e-300 * Vec3(1, 0, 0),
                                    k.center + 2.0 * k.axis, k.center - 2.0 * k.axis};
            if (k.apex()) {
                xs.push_back(*k.apex());
                xs.push_back(*k.apex() + 1e-9 * k.axis);
                xs.push_back(*k.apex() + 1.0 * k.axis);  // beyond the apex: projects to it
            }
            for (int j = 0; j < 40; ++j) xs.push_back(k.center + Vec3(u(rng), u(rng), u(rng)));
            for (const Vec3& x : xs) {
                const Vec3 p = k.project(x);
                ASSERT_TRUE(p.allFinite());
                const double scale = 1.0 + (x - k.center).norm() + std::abs(k.offset);
                EXPECT_LT(std::abs(k.signed_distance(p)), 1e-12 * scale);
                // Projecting again does not move it.
                EXPECT_LT((k.project(p) - p).norm(), 1e-12 * scale);
            }
        }
}

TEST(Conic, SignedDistanceMatchesBruteForceClosestPoint) {
    std::mt19937 rng(3);
    std::uniform_real_distribution<double> u(-1.5, 1.5);
    int compared = 0;
    for (int which = 0; which < 3; ++which)
        for (int i = 0; i < 6; ++i) {
            const Conic k = random_conic(rng, which);
            for (int j = 0; j < 6; ++j) {
                const Vec3 x = k.center + Vec3(u(rng), u(rng), u(rng));
                const Vec3 p = k.project(x);
                // Search range for the parameter t: wide around the projection's.
                double t0 = -6, t1 = 6;
                if (k.kind() == SurfaceKind::Cone) {
                    t0 = 0.0;
                    t1 = 3.0 * ((x - *k.apex()).norm() + 1.0);
                } else if (k.kind() == SurfaceKind::Plane) {
                    t0 = 0.0;
                    t1 = 2.0 * ((x - k.center).norm() + std::abs(k.offset) + 1.0);
                }
                const Vec3 q = brute_force_closest(k, x, t0, t1);
                const double d_brute = (q - x).norm();
                const double d_proj = (p - x).norm();
                EXPECT_NEAR(d_proj, d_brute, 1e-9) << "kind " << to_string(k.kind());
                const bool past_apex = k.apex() && (p - *k.apex()).norm() < 1e-12;
                if (!past_apex) {
                    EXPECT_NEAR(std::abs(k.signed_distance(x)), d_brute, 1e-9);
                    // The projection moves along N(x), by s(x).
                    EXPECT_LT((x - k.signed_distance(x) * k.normal_at(x) - p).norm(), 1e-12);
                }
                ++compared;
            }
        }
    EXPECT_EQ(compared, 108);
}

TEST(Conic, FixGaugeAndCanonicalizeKeepTheSurface) {
    std::mt19937 rng(5);
    std::uniform_real_distribution<double> u(-2.0, 2.0);
    for (int which = 0; which < 3; ++which)
        for (int i = 0; i < 10; ++i) {
            const Conic k = random_conic(rng, which);
            Conic g = k;
            const Vec3 centroid(u(rng), u(rng), u(rng));
            g.fix_gauge(centroid);
            if (which == 0) {
                EXPECT_LT((g.center - centroid).norm(), 1e-15);
            } else {
                EXPECT_NEAR((g.center - centroid).dot(g.axis), 0.0, 1e-14);
            }
            // Equivalent descriptions: n → −n with θ → π − θ; and (n, d, θ) → (−n, −d, −θ).
            Conic flipped = k;
            flipped.axis = -k.axis;
            flipped.angle = kPi - k.angle;
            Conic negated = k;
            negated.axis = -k.axis;
            negated.offset = -k.offset;
            negated.angle = -k.angle + 4 * kPi;
            Conic renegated = negated;
            renegated.axis *= 2.0;  // canonicalize also normalises
            flipped.canonicalize();
            renegated.canonicalize();  // back to k, and s back to k's sign
            for (int j = 0; j < 20; ++j) {
                const Vec3 x = k.center + Vec3(u(rng), u(rng), u(rng));
                const double s = k.signed_distance(x);
                EXPECT_NEAR(g.signed_distance(x), s, 1e-13);
                EXPECT_NEAR(flipped.signed_distance(x), s, 1e-13);
                EXPECT_NEAR(negated.signed_distance(x), -s, 1e-12);
                // For θ = 0 the negated conic (−n, −d, 0) is canonical already and keeps −s.
                EXPECT_NEAR(renegated.signed_distance(x), which == 0 ? -s : s, 1e-12);
            }
            negated = renegated;
            EXPECT_GE(negated.angle, 0.0);
            EXPECT_LE(negated.angle, kPi / 2);
        }
}

}  // namespace
}  // namespace papercraft
