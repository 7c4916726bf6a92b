// Development: round trips, exact isometry (2D distances against arc lengths of rolled-up
// segments, generator edges against 3D chords), orientation, ring cuts, bad input.
#include "papercraft/surface/development.hpp"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <numbers>
#include <random>

#include "papercraft/core/error.hpp"
#include "support/shapes.hpp"

namespace papercraft {
namespace {

constexpr double kPi = std::numbers::pi;

/// A conic whose gauge sits at the middle of the test region, with the parameter range of the
/// test region: t is the distance from the axis for flat conics (θ < π/4), the height for steep
/// ones, so that every t in [t0, t1] is on the surface (r ≥ 0).
struct Case {
    const char* name;
    Conic conic;
    double t0, t1;
};

Conic make(const Vec3& axis, const Vec3& center, double offset, double angle) {
    Conic k;
    k.axis = axis.normalized();
    k.center = center;
    k.offset = offset;
    k.angle = angle;
    return k;
}

std::vector<Case> cases() {
    const Vec3 axis = Vec3(0.3, -0.4, 0.8).normalized();
    const Vec3 c(0.5, 1.0, -2.0);
    std::vector<Case> out;
    out.push_back({"plane", Conic::plane(axis, c), 0.1, 2.0});
    for (double R : {0.05, 1.0, 20.0})
        out.push_back({"cylinder", Conic::cylinder(axis, c, R), -1.0, 1.0});
    // Cones through the circle of radius 1 at the height of c (gauge at the region).
    for (double deg : {5.0, 30.0, 45.0, 60.0, 85.0}) {
        const double theta = kPi / 2 - deg * kPi / 180;
        const double d = std::sin(theta);
        if (theta >= kPi / 4)
            out.push_back({"cone", make(axis, c, d, theta), -0.5, 0.5});
        else
            out.push_back({"cone", make(axis, c, d, theta), 0.2, 1.5});
    }
    // Nearly a cylinder (apex 1e7 away) and nearly a plane.
    out.push_back(
        {"near-cylinder cone", make(axis, c, std::sin(kPi / 2 - 1e-7), kPi / 2 - 1e-7), -1.0, 1.0});
    out.push_back({"near-plane cone", make(axis, c, 0.3 * std::sin(1e-7), 1e-7), 0.1, 2.0});
    // A cone whose apex is inside the region (t = 0 is the apex for flat cones).
    out.push_back({"cone with apex", make(axis, c, 0.0, 0.6), 0.0, 1.0});
    return out;
}

Vec3 point_at(const Conic& k, double t, double phi) {
    const Vec3 e1 = k.reference_direction();
    const Vec3 e2 = k.axis.cross(e1);
    const Vec3 rhat = std::cos(phi) * e1 + std::sin(phi) * e2;
    const double S = std::sin(k.angle), C = std::cos(k.angle);
    double r, h;
    if (k.angle == 0.0) {
        r = t;
        h = k.offset;
    } else if (k.angle == kPi / 2) {
        h = t;
        r = k.offset;
    } else if (k.angle < kPi / 4) {
        r = t;
        h = (k.offset - r * S) / C;
    } else {
        h = t;
        r = (k.offset - h * C) / S;
    }
    return k.center + h * k.axis + r * rhat;
}

double scale_of(const Case& c) { return 1.0 + std::abs(c.t1) + std::abs(c.t0); }

TEST(Development, RoundTripsAreIdentities) {
    std::mt19937 rng(1);
    for (const Case& c : cases()) {
        for (double origin : {0.0, 2.5, -1.0}) {
            for (bool mirror : {false, true}) {
                const Development dev(c.conic, {.angle_origin = origin, .mirror = mirror});
                std::uniform_real_distribution<double> ut(c.t0, c.t1), up(0.02, 2 * kPi - 0.02);
                for (int i = 0; i < 50; ++i) {
                    const Vec3 x = point_at(c.conic, ut(rng), origin + up(rng));
                    const Vec2 p = dev.develop(x);
                    const Vec3 back = dev.roll(p);
                    EXPECT_LT((back - x).norm(), 1e-9 * scale_of(c)) << c.name;
                    EXPECT_LT((dev.develop(back) - p).norm(), 1e-9 * scale_of(c)) << c.name;
                    // The rolled point lies on the surface.
                    EXPECT_LT(std::abs(c.conic.signed_distance(back)), 1e-12 * scale_of(c))
                        << c.name;
                    // Developing a point off the surface develops its projection.
                    const Vec3 off = x + 0.01 * c.conic.normal_at(x);
                    EXPECT_LT((dev.develop(off) - p).norm(), 1e-9 * scale_of(c)) << c.name;
                }
            }
        }
    }
}

/// Arc length of the rolled-up straight segment P → Q, by chord sums with Richardson
/// extrapolation (error O(n⁻⁴)).
double rolled_length(const Development& dev, const Vec2& P, const Vec2& Q) {
    auto chords = [&](int n) {
        double sum = 0.0;
        Vec3 prev = dev.roll(P);
        for (int i = 1; i <= n; ++i) {
            const Vec3 x = dev.roll(P + (static_cast<double>(i) / n) * (Q - P));
            sum += (x - prev).norm();
            prev = x;
        }
        return sum;
    };
    return (4.0 * chords(2000) - chords(1000)) / 3.0;
}

TEST(Development, IsAnExactIsometry) {
    std::mt19937 rng(2);
    for (const Case& c : cases()) {
        const Development dev(c.conic, {.angle_origin = 0.7});
        std::uniform_real_distribution<double> ut(c.t0, c.t1), up(0.1, 2 * kPi - 0.1),
            dp(-0.4, 0.4);
        for (int i = 0; i < 10; ++i) {
            const double phi = 0.7 + up(rng);
            const Vec3 a = point_at(c.conic, ut(rng), phi);
            const Vec3 b =
                point_at(c.conic, ut(rng), std::clamp(phi + dp(rng), 0.75, 0.65 + 2 * kPi));
            const Vec2 P = dev.develop(a), Q = dev.develop(b);
            const double flat = (Q - P).norm();
            const double curved = rolled_length(dev, P, Q);
            EXPECT_NEAR(curved, flat, 1e-9 * flat) << c.name;
            EXPECT_GE(flat, (b - a).norm() * (1 - 1e-12)) << c.name;  // geodesic ≥ chord
            // The rolled-up midpoint lies on the surface.
            EXPECT_LT(std::abs(c.conic.signed_distance(dev.roll(0.5 * (P + Q)))),
                      1e-12 * scale_of(c))
                << c.name;
        }
    }
}

TEST(Development, PreservesOrientationUnlessMirrored) {
    for (const Case& c : cases()) {
        for (bool mirror : {false, true}) {
            const Development dev(c.conic, {.angle_origin = 0.3, .mirror = mirror});
            const Vec3 x = point_at(c.conic, 0.5 * (c.t0 + c.t1) + 0.1, 2.0);
            const Vec2 p = dev.develop(x);
            const double h = 1e-6;
            const Vec3 du = (dev.roll(p + Vec2(h, 0)) - dev.roll(p - Vec2(h, 0))) / (2 * h);
            const Vec3 dv = (dev.roll(p + Vec2(0, h)) - dev.roll(p - Vec2(0, h))) / (2 * h);
            // Unit speed, orthogonal: the metric is the identity.
            EXPECT_NEAR(du.norm(), 1.0, 1e-6) << c.name;
            EXPECT_NEAR(dv.norm(), 1.0, 1e-6) << c.name;
            EXPECT_NEAR(du.dot(dv), 0.0, 1e-6) << c.name;
            const double side = du.cross(dv).dot(c.conic.normal_at(x));
            EXPECT_NEAR(side, mirror ? -1.0 : 1.0, 1e-6) << c.name;
        }
    }
}

/// The angle in the middle of the largest gap of the vertices' angles about the axis (where the
/// unfolder cuts a part open).
double middle_of_largest_gap(const Development& probe, const TriMesh& mesh) {
    std::vector<double> angles;
    const Conic& k = probe.conic();
    for (const Vec3& v : mesh.V) {
        const Vec3 q = v - k.center;
        if ((q - q.dot(k.axis) * k.axis).norm() < 1e-12) continue;  // on the axis: no angle
        angles.push_back(probe.angle_of(v));
    }
    std::sort(angles.begin(), angles.end());
    double best = angles.front() + 2 * kPi - angles.back(), at = angles.back() + 0.5 * best;
    for (size_t i = 0; i + 1 < angles.size(); ++i)
        if (angles[i + 1] - angles[i] > best) {
            best = angles[i + 1] - angles[i];
            at = angles[i] + 0.5 * best;
        }
    return at;
}

TEST(Development, GeneratorEdgesOfTriangulatedPatchesKeepTheirLength) {
    // Edges of a triangulated patch are chords. Along a generator (and for a plane, every edge)
    // chord = geodesic, so 3D and 2D lengths agree exactly; every other edge's 2D length is the
    // geodesic distance, the arc length of its rolled-up segment, and exceeds the chord.
    std::vector<test::Shape> shapes;
    shapes.push_back(test::plane_patch(Vec3(1, 2, 3), Vec3(1, 0.5, 0), Vec3(0, 1, 2), 6, 4));
    shapes.push_back(test::cylinder_patch({.radius = 0.7,
                                           .length = 2.0,
                                           .angle_begin = 0.2,
                                           .angle_end = 5.0,
                                           .n_around = 24,
                                           .n_along = 4}));
    shapes.push_back(test::cone_patch({.half_angle = 0.4,
                                       .height_begin = 0.0,
                                       .height_end = 2.0,
                                       .angle_begin = 0.2,
                                       .angle_end = 5.0,
                                       .n_around = 24,
                                       .n_along = 4}));
    shapes.push_back(test::cone_patch({.half_angle = 1.3,
                                       .height_begin = 1.0,
                                       .height_end = 1.5,
                                       .angle_begin = 0.2,
                                       .angle_end = 0.8,
                                       .n_around = 6,
                                       .n_along = 3,
                                       .frame = {Vec3(5, 0, 0), Vec3(0, 1, 1), Vec3(1, 0, 0)}}));
    for (const test::Shape& s : shapes) {
        Conic k = s.parts[0];
        // Gauge at the patch, as a fit would leave it.
        Vec3 centroid = Vec3::Zero();
        for (const Vec3& v : s.mesh.V) centroid += v;
        k.fix_gauge(centroid / s.mesh.num_vertices());
        const Development probe(k);
        const Development dev(k, {.angle_origin = middle_of_largest_gap(probe, s.mesh)});
        int generators = 0, others = 0;
        for (const Face& t : s.mesh.F)
            for (int i = 0; i < 3; ++i) {
                const Vec3& a = s.mesh.V[t[i]];
                const Vec3& b = s.mesh.V[t[(i + 1) % 3]];
                const Vec2 A = dev.develop(a), B = dev.develop(b);
                const double chord = (a - b).norm(), flat = (A - B).norm();
                const bool along_generator =
                    k.kind() == SurfaceKind::Plane ||
                    std::abs(probe.angle_of(a) - probe.angle_of(b)) < 1e-12 ||
                    (k.apex() && std::min((a - *k.apex()).norm(), (b - *k.apex()).norm()) < 1e-12);
                if (along_generator) {
                    EXPECT_NEAR(flat, chord, 1e-9 * chord);
                    ++generators;
                } else {
                    EXPECT_NEAR(rolled_length(dev, A, B), flat, 1e-9 * flat);
                    EXPECT_GT(flat, chord);
                    ++others;
                }
            }
        EXPECT_GT(generators, 0);
        if (k.kind() != SurfaceKind::Plane) {
            EXPECT_GT(others, 0);
        }
    }
}

TEST(Development, RingCutGivesTwoImagesOfTheCutGenerator) {
    const Conic cyl = Conic::cylinder(Vec3(0, 0, 1), Vec3::Zero(), 2.0);
    const Conic cone = Conic::cone(Vec3(0, 0, -1), Vec3(0, 0, 3), kPi / 6);
    for (const Conic& k : {cyl, cone}) {
        const Development dev(k, {.angle_origin = 0.4});
        const Vec3 x = k.center + 1.5 * (std::cos(0.4) * k.reference_direction() +
                                         std::sin(0.4) * k.axis.cross(k.reference_direction()));
        const Vec3 on = k.project(x);
        const Vec2 first = dev.develop(on, 0.0);
        const Vec2 second = dev.develop(on, 2 * kPi);
        EXPECT_LT((dev.roll(first) - on).norm(), 1e-12);
        EXPECT_LT((dev.roll(second) - on).norm(), 1e-12);
        const double gap = (second - first).norm();
        if (k.kind() == SurfaceKind::Cylinder) {
            EXPECT_NEAR(gap, 2 * kPi * 2.0, 1e-12);
            EXPECT_EQ(dev.sector_angle(), 0.0);
        } else {
            const double rho = (on - *k.apex()).norm();
            EXPECT_NEAR(gap, 2 * rho * std::sin(kPi * std::sin(kPi / 6)), 1e-12);
            EXPECT_NEAR(dev.sector_angle(), 2 * kPi * 0.5, 1e-15);
            EXPECT_LT((dev.develop(*k.apex()) - *dev.apex_2d()).norm(), 1e-12);
        }
    }
}

TEST(Development, AngleOfIsMeasuredFromTheReferenceDirection) {
    const Conic k = Conic::cylinder(Vec3(1, 1, 1), Vec3(1, 0, 0), 1.0);
    const Development dev(k);
    const Vec3 e1 = k.reference_direction(), e2 = k.axis.cross(e1);
    for (double phi : {-3.0, -1.0, 0.0, 0.5, 3.1})
        EXPECT_NEAR(dev.angle_of(k.center + 2.0 * k.axis + std::cos(phi) * e1 + std::sin(phi) * e2),
                    phi, 1e-14);
    EXPECT_EQ(dev.angle_of(k.center + k.axis), 0.0);
}

TEST(Development, RollsBackAnglesWithinItsWindow) {
    // A cone with sinα = 0.4 reads ψ back within π ± 2.5π: a point developed at ψ rolls back
    // to the angle φ0 + ψ exactly where rolls_back(ψ) says so (outside, a turn of the developed
    // sector is 2.5 turns round the axis, so it lands half a turn off). A cylinder reads back
    // any ψ.
    const Conic cone = Conic::cone(Vec3(0, 0, 1), Vec3::Zero(), std::asin(0.4));
    const Development dev(cone);
    const Vec3 x = cone.project(Vec3(1.0, 0.0, 2.0));
    for (double psi : {-1.6 * kPi, -1.4 * kPi, 0.5 * kPi, 3.4 * kPi, 3.6 * kPi}) {
        const Vec3 back = dev.roll(dev.develop(x, psi));
        const double expected = dev.options().angle_origin + psi;
        const bool same = std::abs(std::remainder(dev.angle_of(back) - expected, 2 * kPi)) < 1e-9;
        EXPECT_EQ(dev.rolls_back(psi), same) << "psi / pi = " << psi / kPi;
    }
    EXPECT_TRUE(dev.rolls_back(3.4 * kPi));
    EXPECT_FALSE(dev.rolls_back(3.6 * kPi));
    const Development cyl(Conic::cylinder(Vec3(0, 0, 1), Vec3::Zero(), 1.0));
    EXPECT_TRUE(cyl.rolls_back(7.0 * kPi));
    EXPECT_TRUE(cyl.rolls_back(-7.0 * kPi));
}

TEST(Development, BadInputThrows) {
    Conic k = Conic::cylinder(Vec3(0, 0, 1), Vec3::Zero(), 0.0);
    EXPECT_THROW(Development{k}, InvalidInputError);
    k = Conic::plane(Vec3(0, 0, 1), Vec3::Zero());
    k.angle = 2.0;
    EXPECT_THROW(Development{k}, InvalidInputError);
    k.angle = 0.0;
    k.axis = Vec3(0, 0, 2);
    EXPECT_THROW(Development{k}, InvalidInputError);
    EXPECT_THROW(Development(Conic{}, {.angle_origin = NAN}), InvalidOptionError);
}

}  // namespace
}  // namespace papercraft
