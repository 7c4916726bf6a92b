// The shape generators: watertight and outward where closed, vertices on their exact surfaces,
// ground-truth orientation right, noise deterministic and of the requested size.
#include "support/shapes.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <numbers>

#include "papercraft/core/geometry.hpp"
#include "papercraft/core/topology.hpp"

namespace papercraft::test {
namespace {

constexpr double kPi = std::numbers::pi;

void expect_on_parts(const Shape& s, double tol) {
    ASSERT_EQ(s.face_part.size(), s.mesh.F.size());
    ASSERT_EQ(s.parts.size(), s.part_orientation.size());
    for (int f = 0; f < s.mesh.num_faces(); ++f) {
        const Conic& k = s.parts[s.face_part[f]];
        for (int v : s.mesh.F[f])
            ASSERT_LT(std::abs(k.signed_distance(s.mesh.V[v])), tol) << "face " << f;
        // The face's normal agrees with the part's N up to the recorded orientation (faces are
        // chords, so only roughly).
        const Vec3 c = face_centroid(s.mesh, f);
        const double agree = k.normal_at(c).dot(face_normal(s.mesh, f));
        EXPECT_GT(agree * s.part_orientation[s.face_part[f]], 0.5) << "face " << f;
    }
}

void expect_closed_outward(const Shape& s) {
    const MeshTopology topo(s.mesh);
    EXPECT_EQ(topo.num_border_edges(), 0);
    EXPECT_EQ(topo.num_nonmanifold_edges(), 0);
    EXPECT_EQ(topo.num_misoriented_edges(), 0);
    EXPECT_EQ(topo.num_components(), 1);
    EXPECT_GT(signed_volume(s.mesh), 0.0);
    for (int f = 0; f < s.mesh.num_faces(); ++f) EXPECT_GT(face_area(s.mesh, f), 0.0);
}

TEST(Shapes, ClosedSolidsAreWatertightAndOutward) {
    const AxisFrame tilted{Vec3(1, 2, 3), Vec3(1, 1, 0.5), Vec3(0, 0, 1)};
    const Shape box = closed_box(Vec3(1, 2, 3), 4, Vec3(-1, 0, 1));
    expect_closed_outward(box);
    expect_on_parts(box, 1e-14);
    EXPECT_NEAR(signed_volume(box.mesh), 6.0, 1e-12);
    EXPECT_EQ(box.parts.size(), 6u);

    const Shape cyl =
        capped_cylinder(0.5, 2.0, {.n_around = 24, .n_along = 5, .n_radial = 3}, tilted);
    expect_closed_outward(cyl);
    expect_on_parts(cyl, 1e-13);
    ASSERT_EQ(cyl.parts.size(), 3u);
    EXPECT_EQ(cyl.parts[0].kind(), SurfaceKind::Plane);
    EXPECT_EQ(cyl.parts[1].kind(), SurfaceKind::Cylinder);
    EXPECT_EQ(cyl.parts[2].kind(), SurfaceKind::Plane);
    // Inscribed polygon prism: volume n/2·R²·sin(2π/n)·length.
    EXPECT_NEAR(signed_volume(cyl.mesh), 12 * 0.25 * std::sin(2 * kPi / 24) * 2.0, 1e-12);

    const Shape cone = cone_with_base(1.0, 2.0, {}, tilted);
    expect_closed_outward(cone);
    expect_on_parts(cone, 1e-13);
    ASSERT_EQ(cone.parts.size(), 2u);
    EXPECT_EQ(cone.parts[1].kind(), SurfaceKind::Cone);
    EXPECT_NEAR(cone.parts[1].half_angle(), std::atan(0.5), 1e-14);

    const Shape tower = cylinder_with_frustum(1.0, 2.0, 0.4, 1.0, {}, tilted);
    expect_closed_outward(tower);
    expect_on_parts(tower, 1e-13);
    ASSERT_EQ(tower.parts.size(), 4u);
    EXPECT_EQ(tower.parts[1].kind(), SurfaceKind::Cylinder);
    EXPECT_EQ(tower.parts[2].kind(), SurfaceKind::Cone);
}

TEST(Shapes, OpenPatchesLieOnTheirSurfaces) {
    const Shape plane = plane_patch(Vec3(1, 1, 1), Vec3(2, 0, 0), Vec3(0, 1, 1), 5, 3);
    EXPECT_EQ(plane.mesh.num_faces(), 30);
    expect_on_parts(plane, 1e-14);

    const Shape ring = cylinder_patch({.radius = 2.0, .n_around = 16, .n_along = 2});
    const MeshTopology topo(ring.mesh);
    EXPECT_EQ(topo.num_boundary_loops(), 2);  // a ring: two border loops, no seam
    EXPECT_EQ(topo.num_misoriented_edges(), 0);
    expect_on_parts(ring, 1e-14);

    const Shape arc = cylinder_patch({.radius = 0.5, .angle_begin = 1.0, .angle_end = 1.5});
    EXPECT_EQ(MeshTopology(arc.mesh).num_boundary_loops(), 1);
    expect_on_parts(arc, 1e-14);

    const Shape half = half_cylinder(1.0, 3.0);
    expect_on_parts(half, 1e-14);
    EXPECT_EQ(half.parts[0].kind(), SurfaceKind::Cylinder);

    const Shape with_apex = cone_patch({.half_angle = 0.3, .height_begin = 0.0, .height_end = 1.0});
    expect_on_parts(with_apex, 1e-14);
    EXPECT_EQ(MeshTopology(with_apex.mesh).num_boundary_loops(), 1);  // a disc-like cap
    ASSERT_TRUE(with_apex.parts[0].apex());
    EXPECT_LT(with_apex.parts[0].apex()->norm(), 1e-15);

    const Shape frustum = cone_patch({.half_angle = 1.2,
                                      .height_begin = 2.0,
                                      .height_end = 3.0,
                                      .angle_begin = 0.0,
                                      .angle_end = kPi / 6,
                                      .frame = {Vec3(0, 0, 5), Vec3(0, 1, -1), Vec3(1, 0, 0)}});
    expect_on_parts(frustum, 1e-13);
}

TEST(Shapes, NoiseIsDeterministicAndOfTheRequestedSize) {
    Shape a = cylinder_patch({.radius = 1.0, .length = 2.0, .n_around = 64, .n_along = 32});
    Shape b = a;
    add_noise(a, {.amplitude = 0.01, .seed = 42});
    add_noise(b, {.amplitude = 0.01, .seed = 42});
    ASSERT_EQ(a.mesh.V.size(), b.mesh.V.size());
    for (size_t i = 0; i < a.mesh.V.size(); ++i) EXPECT_EQ(a.mesh.V[i], b.mesh.V[i]);
    double sum = 0;
    for (const Vec3& v : a.mesh.V) {
        const double s = a.parts[0].signed_distance(v);
        sum += s * s;
    }
    const double rms = std::sqrt(sum / a.mesh.V.size());
    EXPECT_NEAR(rms, 0.01 * a.size(), 0.1 * 0.01 * a.size());
}

}  // namespace
}  // namespace papercraft::test
