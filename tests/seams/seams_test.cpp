// Seams on generated shapes: exact answers (box corners and edges, circles of a capped
// cylinder), every seam point on both surfaces, closed outlines.
#include "papercraft/seams/seams.hpp"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <functional>
#include <numbers>
#include <optional>

#include "papercraft/core/geometry.hpp"
#include "papercraft/seams/detail/crossings.hpp"
#include "papercraft/seams/detail/reshape.hpp"
#include "papercraft/seams/refine.hpp"
#include "papercraft/segment/constrained.hpp"
#include "papercraft/surface/development.hpp"
#include "support/shapes.hpp"

namespace papercraft {
namespace {

struct Kit {
    test::Shape shape;
    MeshTopology topo;
    Segmentation seg;
    SeamResult seams;
};

Kit make(test::Shape shape, double max_error = 0.01) {
    MeshTopology topo(shape.mesh);
    Segmentation seg = segment(shape.mesh, topo, {.max_error = max_error}).segmentation;
    seg = refine_boundaries(shape.mesh, topo, seg).segmentation;
    SeamResult seams = extract_seams(shape.mesh, topo, seg);
    return {std::move(shape), std::move(topo), std::move(seg), std::move(seams)};
}

void expect_on_both_surfaces(const Kit& k, double tolerance) {
    for (const Seam& s : k.seams.graph.seams) {
        for (const Vec3& p : s.points) {
            EXPECT_LT(std::abs(k.seg.parts[s.part_a].conic.signed_distance(p)), tolerance);
            if (s.part_b >= 0)
                EXPECT_LT(std::abs(k.seg.parts[s.part_b].conic.signed_distance(p)), tolerance);
        }
    }
}

TEST(Seams, BoxHasTwelveStraightSeamsAndEightCorners) {
    const Vec3 extent(1.0, 0.7, 0.4);
    const Kit k = make(test::closed_box(extent, 10));
    const double L = k.shape.size();
    ASSERT_EQ(k.seg.parts.size(), 6u);
    EXPECT_TRUE(check_seam_graph(k.seams.graph, 6).empty()) << check_seam_graph(k.seams.graph, 6);
    ASSERT_EQ(k.seams.graph.seams.size(), 12u);
    ASSERT_EQ(k.seams.graph.branches.size(), 8u);
    for (const BranchPoint& b : k.seams.graph.branches) {
        EXPECT_EQ(b.parts.size(), 3u);
        // Each corner is at 0 or the extent in every coordinate.
        for (int i = 0; i < 3; ++i) {
            const double x = b.position[i];
            EXPECT_LT(std::min(std::abs(x), std::abs(x - extent[i])), 1e-9 * L)
                << b.position.transpose();
        }
    }
    for (const Seam& s : k.seams.graph.seams) {
        EXPECT_FALSE(s.closed);
        const Vec3 a = s.points.front(), d = (s.points.back() - a).normalized();
        for (const Vec3& p : s.points) EXPECT_LT((p - a - (p - a).dot(d) * d).norm(), 1e-9 * L);
        EXPECT_NEAR(s.length, (s.points.back() - a).norm(), 1e-9 * L);
    }
    expect_on_both_surfaces(k, 1e-6 * L);
}

TEST(Seams, CappedCylinderHasTwoCircles) {
    const double r = 0.5;
    const Kit k =
        make(test::capped_cylinder(r, 2.0, {.n_around = 48, .n_along = 16, .n_radial = 6}));
    const double L = k.shape.size();
    ASSERT_EQ(k.seg.parts.size(), 3u);
    EXPECT_TRUE(check_seam_graph(k.seams.graph, 3).empty()) << check_seam_graph(k.seams.graph, 3);
    ASSERT_EQ(k.seams.graph.seams.size(), 2u);
    EXPECT_TRUE(k.seams.graph.branches.empty());
    const Conic& axis = k.shape.parts[1];
    for (const Seam& s : k.seams.graph.seams) {
        EXPECT_TRUE(s.closed);
        for (const Vec3& p : s.points) {
            const Vec3 w = p - axis.center - (p - axis.center).dot(axis.axis) * axis.axis;
            EXPECT_NEAR(w.norm(), r, 2e-3 * r);
        }
        EXPECT_NEAR(s.length, 2 * M_PI * r, 1e-3 * 2 * M_PI * r);
    }
    expect_on_both_surfaces(k, 1e-6 * L);
    // The side has two loops, each disc one.
    int two = 0;
    for (const PartOutline& o : k.seams.graph.outlines) two += o.loops.size() == 2;
    EXPECT_EQ(two, 1);
}

// xcylinder.obj's mesh: a 20-gon prism. Each rim's chain is 20 long straight edges; along a
// spine with such edges the seam points' planes stayed parallel along each edge and bunched at
// its corners, and the solve stopped a quarter of the way from the smoothed (shrunk) chain to
// the rim circle, its points 0.06·L off the side's cylinder and its two printed edges 22 %
// apart. The spine is a smooth curve through the smoothed chain, and the rims lie on both
// surfaces.
TEST(Seams, ACoarseCappedCylinderStillHasTwoCirclesOnBothSurfaces) {
    const Kit k = make(test::capped_cylinder(0.5, 2.0, {.n_around = 20, .n_along = 4, .n_radial = 2}));
    const double L = k.shape.size();
    ASSERT_EQ(k.seg.parts.size(), 3u);
    ASSERT_EQ(k.seams.graph.seams.size(), 2u);
    const Part* side = nullptr;
    for (const Part& p : k.seg.parts)
        if (p.kind == SurfaceKind::Cylinder) side = &p;
    ASSERT_NE(side, nullptr);
    const double radius = side->conic.radius();
    for (const Seam& s : k.seams.graph.seams) {
        EXPECT_TRUE(s.closed);
        EXPECT_NEAR(s.length, 2 * M_PI * radius, 1e-3 * 2 * M_PI * radius);
    }
    expect_on_both_surfaces(k, 1e-6 * L);
}

TEST(Seams, OpenHalfCylinderHasBorderSeams) {
    const Kit k = make(test::half_cylinder(1.0, 3.0, 32, 16));
    ASSERT_EQ(k.seg.parts.size(), 1u);
    EXPECT_TRUE(check_seam_graph(k.seams.graph, 1).empty()) << check_seam_graph(k.seams.graph, 1);
    ASSERT_EQ(k.seams.graph.outlines[0].loops.size(), 1u);
    for (const Seam& s : k.seams.graph.seams) EXPECT_EQ(s.part_b, -1);
    double length = 0.0;
    for (const Seam& s : k.seams.graph.seams) length += s.length;
    EXPECT_NEAR(length, 2 * 3.0 + 2 * M_PI, 1e-2);
}

}  // namespace
}  // namespace papercraft

namespace papercraft {
namespace {

// A roof: the plane z = 0 for y ≤ 1 and, beyond y = 1, a plane rising at `degrees` from it
// (the dihedral angle is 180° − degrees), as a 20 × 20 grid over [0, 2]², split into its two
// halves. The parts' surfaces are the exact planes, the first lifted by `lift` along z and
// tilted by `slope_x` about the line x = 1 (z = lift + slope_x·(x − 1)).
Segmentation roof(TriMesh& mesh, double degrees, double lift, double slope_x = 0.0) {
    const int nx = 20, ny = 20;
    const double t = std::tan(degrees * M_PI / 180.0);
    for (int j = 0; j <= ny; ++j)
        for (int i = 0; i <= nx; ++i) {
            const double x = 2.0 * i / nx, y = 2.0 * j / ny;
            mesh.V.emplace_back(x, y, y > 1.0 ? (y - 1.0) * t : 0.0);
        }
    Segmentation seg;
    for (int j = 0; j < ny; ++j)
        for (int i = 0; i < nx; ++i) {
            const int a = j * (nx + 1) + i, b = a + 1, c = a + nx + 1, d = c + 1;
            mesh.F.push_back({a, b, d});
            mesh.F.push_back({a, d, c});
            const int part = j < ny / 2 ? 0 : 1;
            seg.face_part.push_back(part);
            seg.face_part.push_back(part);
        }
    seg.parts.resize(2);
    seg.parts[0].conic = Conic::plane(Vec3(-slope_x, 0, 1).normalized(), Vec3(1, 0, lift));
    seg.parts[1].conic = Conic::plane(Vec3(0, -t, 1).normalized(), Vec3(0, 1, 0));
    for (int f = 0; f < mesh.num_faces(); ++f) seg.parts[seg.face_part[f]].faces.push_back(f);
    for (int p = 0; p < 2; ++p) {
        seg.parts[p].kind = SurfaceKind::Plane;
        seg.parts[p].neighbors = {1 - p};
        measure_part(mesh, seg.parts[p]);
    }
    return seg;
}

// Two planes at a dihedral angle of 120° meet in their straight intersection line, y = 1,
// z = 0, which is the seam, from border to border.
TEST(Seams, TwoPlanesMeetInTheirIntersectionLine) {
    TriMesh mesh;
    const Segmentation seg = roof(mesh, 60.0, 0.0);
    const double L = bounding_box(mesh).longest_side();
    const SeamResult r = extract_seams(mesh, MeshTopology(mesh), seg);
    EXPECT_TRUE(check_seam_graph(r.graph, 2).empty()) << check_seam_graph(r.graph, 2);
    int between = 0;
    for (const Seam& s : r.graph.seams) {
        if (s.part_b < 0) continue;
        ++between;
        for (const Vec3& p : s.points) {
            EXPECT_LT(std::abs(p.y() - 1.0), 1e-9 * L);
            EXPECT_LT(std::abs(p.z()), 1e-9 * L);
        }
        EXPECT_NEAR(s.length, 2.0, 1e-9 * L);
    }
    EXPECT_EQ(between, 1);
}

// Two planes 2° apart meeting along y = 1 (a "flat boundary", paper §4 Fig. 3), with one
// surface lifted by 0.002·L: their exact intersection then runs 0.057 L away from the mesh
// boundary. The seam must stay near the mesh boundary (within the reach the stage allows,
// 1.5 × the larger of the part errors and the spacing), and stay smooth, not run out to the
// intersection.
TEST(Seams, NearlyFlatBoundaryStaysNearTheMeshBoundary) {
    TriMesh mesh;
    const double L = 2.0;  // the grid's longest side
    const Segmentation seg = roof(mesh, 2.0, 0.002 * L);
    ASSERT_NEAR(bounding_box(mesh).longest_side(), L, 1e-12);
    const MeshTopology topo(mesh);
    const SeamOptions options;
    const SeamResult r = extract_seams(mesh, topo, seg, options);
    EXPECT_TRUE(check_seam_graph(r.graph, 2).empty()) << check_seam_graph(r.graph, 2);
    const double h = options.spacing * L;
    const double reach = 1.5 * std::max({seg.parts[0].max_error, seg.parts[1].max_error, h});
    int between = 0;
    for (const Seam& s : r.graph.seams) {
        if (s.part_b < 0) continue;
        ++between;
        for (size_t k = 0; k < s.points.size(); ++k) {
            EXPECT_LT(std::abs(s.points[k].y() - 1.0), 1.05 * reach) << k;  // a soft bound
            if (k > 0) EXPECT_LT((s.points[k] - s.points[k - 1]).norm(), 2.0 * h) << k;
        }
    }
    EXPECT_EQ(between, 1);
}

// Two parts of `mesh` (face_part 0 or 1 per face) on the given surfaces, neighbours of each
// other, measured.
Segmentation two_parts(const TriMesh& mesh, std::vector<int> face_part, const Conic& a,
                       const Conic& b) {
    Segmentation seg;
    seg.face_part = std::move(face_part);
    seg.parts.resize(2);
    seg.parts[0].conic = a;
    seg.parts[1].conic = b;
    for (int f = 0; f < mesh.num_faces(); ++f) seg.parts[seg.face_part[f]].faces.push_back(f);
    for (int p = 0; p < 2; ++p) {
        seg.parts[p].kind = seg.parts[p].conic.kind();
        seg.parts[p].neighbors = {1 - p};
        measure_part(mesh, seg.parts[p]);
    }
    return seg;
}

// The seams of `seg` on `mesh`, their graph checked.
SeamResult seams_of(const TriMesh& mesh, const Segmentation& seg) {
    const MeshTopology topo(mesh);
    SeamResult r = extract_seams(mesh, topo, seg);
    EXPECT_TRUE(check_seam_graph(r.graph, static_cast<int>(seg.parts.size())).empty())
        << check_seam_graph(r.graph, static_cast<int>(seg.parts.size()));
    return r;
}

// The seams of `r` between two parts (not along the mesh border).
std::vector<const Seam*> between_parts(const SeamResult& r) {
    std::vector<const Seam*> out;
    for (const Seam& s : r.graph.seams)
        if (s.part_b >= 0) out.push_back(&s);
    return out;
}

// The length of the print of a closed curve on `surface` (developed from its first point).
double printed_length(const Conic& surface, const std::vector<Vec3>& curve) {
    const Development dev(surface,
                          {.angle_origin = Development(surface).angle_of(curve.front()) - M_PI});
    const std::vector<Vec2> flat = dev.develop_curve(curve, M_PI);
    double length = 0.0;
    for (size_t k = 1; k < flat.size(); ++k) length += (flat[k] - flat[k - 1]).norm();
    return length;
}

// A patch of a cylinder (radius 1, axis z) taken by the plane x = 1 that touches the cylinder
// along its generator at angle 0: the patch spans ±20° round and 0.6 along. Off that line the
// two surfaces miss each other (the plane runs up to 1/cos 20° − 1 = 6 % of the radius out),
// and the seam round the patch runs between them. The cylinder prints a curve's angles (R φ,
// whatever its radius ρ), the plane its y = ρ sin φ: the top and bottom edges print
// 2·20°·R on the cylinder, 2ρ sin 20° on the plane, equal where ρ ≈ 1.02 R, inside the gap
// (the seam's sides draw in towards the line where the surfaces touch, as far as reach lets
// them, which shortens those edges, but not so far that the two prints meet there). The seam
// is moved across the gap to where both parts print it equally long.
TEST(Seams, WhereTheSurfacesMissBothPrintsOfTheSeamAreEquallyLong) {
    const double th = 20.0 * M_PI / 180.0;
    test::Shape shape = test::cylinder_patch(
        {.radius = 1.0, .length = 2.0, .angle_begin = -3 * th, .angle_end = 3 * th, .n_around = 60, .n_along = 40});
    const TriMesh& mesh = shape.mesh;
    std::vector<int> face_part;
    for (int f = 0; f < mesh.num_faces(); ++f) {
        const Vec3 c = face_centroid(mesh, f);
        const bool patch = std::abs(std::atan2(c.y(), c.x())) < th && std::abs(c.z() - 1.0) < 0.3;
        face_part.push_back(patch ? 1 : 0);
    }
    const Segmentation seg =
        two_parts(mesh, std::move(face_part), Conic::cylinder(Vec3::UnitZ(), Vec3::Zero(), 1.0),
                  Conic::plane(Vec3::UnitX(), Vec3(1, 0, 0)));
    const SeamResult r = seams_of(mesh, seg);
    const std::vector<const Seam*> glued = between_parts(r);
    ASSERT_EQ(glued.size(), 1u);
    const Seam& s = *glued.front();
    ASSERT_TRUE(s.closed);
    double off = 0.0;  // how far the seam runs off the plane: it is in the gap
    for (const Vec3& x : s.points)
        off = std::max(off, std::abs(seg.parts[1].conic.signed_distance(x)));
    EXPECT_GT(off, 0.01);
    const double printed = printed_length(seg.parts[0].conic, s.points);
    EXPECT_NEAR(printed_length(seg.parts[1].conic, s.points), printed, 1e-3 * printed);
}

TEST(Seams, ARingWhoseSurfacesMeetFarInsideItFollowsTheMeshBoundary) {
    // A tube of radius 1 cut at half its length, each half given a cone that passes through
    // its far rim and narrows to the cut: the cones meet in a circle of radius 1/6 round the
    // axis, well within the seam's reach of the mesh boundary (the parts' own error is large).
    // A ring solved onto that circle would print a sixth of the boundary's length on both
    // parts, which then print almost nothing; under half of it, the ring is the boundary
    // smoothed (the spine), evened out between the two prints.
    test::Shape shape =
        test::cylinder_patch({.radius = 1.0, .length = 2.0, .n_around = 48, .n_along = 16});
    const TriMesh& mesh = shape.mesh;
    std::vector<int> face_part;
    for (int f = 0; f < mesh.num_faces(); ++f)
        face_part.push_back(face_centroid(mesh, f).z() < 1.0 ? 0 : 1);
    const double delta = 0.2, alpha = std::atan(1.0 / (1.0 + delta));
    const Segmentation seg = two_parts(mesh, std::move(face_part),
                                       Conic::cone(-Vec3::UnitZ(), Vec3(0, 0, 1.0 + delta), alpha),
                                       Conic::cone(Vec3::UnitZ(), Vec3(0, 0, 1.0 - delta), alpha));
    const SeamResult r = seams_of(mesh, seg);
    const std::vector<const Seam*> glued = between_parts(r);
    ASSERT_EQ(glued.size(), 1u);
    const Seam& s = *glued.front();
    ASSERT_TRUE(s.closed);
    EXPECT_TRUE(s.replaced);
    double length = 0.0, nearest = 1.0;
    for (size_t k = 1; k < s.points.size(); ++k) {
        length += (s.points[k] - s.points[k - 1]).norm();
        nearest = std::min(nearest, Vec2(s.points[k].x(), s.points[k].y()).norm());
    }
    EXPECT_GT(length, 0.9 * 2 * std::numbers::pi);
    EXPECT_GT(nearest, 0.9);  // along the mesh boundary, not the cones' circle
    const double printed = printed_length(seg.parts[0].conic, s.points);
    EXPECT_NEAR(printed_length(seg.parts[1].conic, s.points), printed, 1e-3 * printed);
    EXPECT_GE(r.replaced, 1);
}

// The flat roof with its first plane tilted along the seam: the planes' intersection crosses
// the mesh boundary at x = 1 and runs off it at 1/17 of the way along, out of reach near the
// ends. The seam lies on both planes in the middle and runs smoothly between them towards the
// ends, with no step where it leaves the intersection (points were snapped onto it up to two
// spacings away, next to points that were not).
TEST(Seams, ACachedCurveIsTheCurveSolvedAgain) {
    // A box with a noisy mesh; its largest face split in two on its plane, as the pipeline's
    // rounds do. With a cache filled by the first extraction, the second solves only the seams
    // whose inputs changed (those at the split face), and every seam is the same, bit for bit,
    // as without the cache.
    test::Shape shape = test::closed_box(Vec3(1.0, 0.7, 0.4), 10);
    test::add_noise(shape, {.amplitude = 0.001});
    Kit k = make(std::move(shape), 0.02);
    ASSERT_EQ(k.seg.parts.size(), 6u);
    SeamCache caches;
    SharedMap<SeamCurveKey, SeamCurve>& cache = caches.curves;
    const SeamResult first = extract_seams(k.shape.mesh, k.topo, k.seg, {.cache = &caches});
    size_t two_part = 0;
    for (const Seam& s : first.graph.seams) two_part += s.part_b >= 0 ? 1 : 0;
    ASSERT_GT(two_part, 0u);
    EXPECT_EQ(cache.size(), two_part);
    int largest = 0;
    for (size_t p = 0; p < k.seg.parts.size(); ++p)
        if (k.seg.parts[p].faces.size() > k.seg.parts[largest].faces.size()) largest = static_cast<int>(p);
    ASSERT_TRUE(split_part(k.shape.mesh, k.topo, k.seg, largest));
    const size_t before = cache.size();
    const SeamResult cached = extract_seams(k.shape.mesh, k.topo, k.seg, {.cache = &caches});
    const SeamResult plain = extract_seams(k.shape.mesh, k.topo, k.seg);
    EXPECT_GT(cache.size(), before);  // the seams at the split were solved
    size_t now_two_part = 0;
    for (const Seam& s : plain.graph.seams) now_two_part += s.part_b >= 0 ? 1 : 0;
    EXPECT_LT(cache.size() - before, now_two_part);  // and not all of them
    ASSERT_EQ(cached.graph.seams.size(), plain.graph.seams.size());
    for (size_t i = 0; i < plain.graph.seams.size(); ++i) {
        EXPECT_EQ(cached.graph.seams[i].points, plain.graph.seams[i].points) << "seam " << i;
        EXPECT_EQ(cached.graph.seams[i].replaced, plain.graph.seams[i].replaced) << "seam " << i;
    }
}

TEST(Seams, TheSeamBetweenTwoPiecesOfOneSurfaceIsStraightOnThePrint) {
    // The half-cylinder (radius 1, length 3) cut in two along a slanted line of its print: the
    // faces above the median of z + 0.3·(arc length) go to the second piece, so the mesh
    // boundary between the pieces is a staircase of grid edges. Their seam lies on their one
    // cylinder and runs straight on the print: developed, its points are on one line.
    const test::Shape s = test::half_cylinder(1.0, 3.0, 32, 16);
    const MeshTopology topo(s.mesh);
    Segmentation seg = segment(s.mesh, topo, {.max_error = 0.01}).segmentation;
    ASSERT_EQ(seg.parts.size(), 1u);
    std::vector<double> along(s.mesh.F.size());
    for (int f = 0; f < s.mesh.num_faces(); ++f) {
        const Vec3 c = face_centroid(s.mesh, f);
        along[f] = c.z() + 0.3 * std::atan2(c.y(), c.x());
    }
    const std::vector<int> second = split_halves(s.mesh, topo, seg, 0, &along);
    ASSERT_TRUE(split_part(s.mesh, topo, seg, 0, &second));
    const SeamResult r = extract_seams(s.mesh, topo, seg);
    const Seam* cut = nullptr;
    for (const Seam& seam : r.graph.seams)
        if (seam.part_a >= 0 && seam.part_b >= 0 && seam.part_a != seam.part_b) cut = &seam;
    ASSERT_NE(cut, nullptr);
    ASSERT_GE(cut->points.size(), 10u);
    // On the cylinder of radius 1 the print is (angle, z): straight means z linear in angle.
    auto flat = [](const Vec3& x) { return Vec2(std::atan2(x.y(), x.x()), x.z()); };
    const Vec2 a = flat(cut->points.front()), b = flat(cut->points.back());
    const Vec2 d = (b - a).normalized();
    double off = 0.0;
    for (const Vec3& x : cut->points) {
        const Vec2 q = flat(x) - a;
        off = std::max(off, std::abs(q.x() * d.y() - q.y() * d.x()));
        EXPECT_NEAR(std::hypot(x.x(), x.y()), 1.0, 1e-9);  // on the cylinder
    }
    EXPECT_LT(off, 1e-9);
}

TEST(Seams, SeamLeavingTheIntersectionMakesNoStep) {
    TriMesh mesh;
    const double L = 2.0;
    const Segmentation seg = roof(mesh, 2.0, 0.0, 0.002);
    const SeamOptions options;
    const SeamResult r = extract_seams(mesh, MeshTopology(mesh), seg, options);
    const double h = options.spacing * L;
    int between = 0, on_both = 0, off = 0;
    for (const Seam& s : r.graph.seams) {
        if (s.part_b < 0) continue;
        ++between;
        for (size_t k = 0; k < s.points.size(); ++k) {
            const Vec3& p = s.points[k];
            const bool on = std::abs(seg.parts[0].conic.signed_distance(p)) < 1e-9 * L &&
                            std::abs(seg.parts[1].conic.signed_distance(p)) < 1e-9 * L;
            (on ? on_both : off)++;
            if (k == 0 || k + 1 == s.points.size()) continue;
            const double bend = (s.points[k - 1] - 2.0 * p + s.points[k + 1]).norm();
            EXPECT_LT(bend, 0.25 * h) << "point " << k << " of " << s.points.size();
        }
    }
    EXPECT_EQ(between, 1);
    EXPECT_GT(on_both, 10);  // the middle is on the intersection
    EXPECT_GT(off, 10);      // the ends are not
}

TEST(Seams, APartPinchedAtABranchPointHasTwoLoops) {
    // A band round a cylinder whose two borders touch at one vertex, where the parts above and
    // below it meet it: its boundary passes that branch point twice. It is two loops (each
    // winding round the axis once, so the band unrolls as a ring), not one that winds round
    // and back.
    constexpr int kAround = 16, kAlong = 6;
    test::Shape shape = test::cylinder_patch(
        {.radius = 1.0, .length = 6.0, .n_around = kAround, .n_along = kAlong});
    const Conic cylinder = shape.parts.front();
    const MeshTopology topo(shape.mesh);
    // Cell (column, row) of every face from its centroid.
    auto cell = [&](int f) {
        const Vec3 c = face_centroid(shape.mesh, f);
        double a = std::atan2(c.y(), c.x());
        if (a < 0) a += 2 * std::numbers::pi;
        return std::pair(static_cast<int>(a / (2 * std::numbers::pi) * kAround),
                         static_cast<int>(c.z()));
    };
    // Band: rows 1 and 2; column 0 lacks row 2 (above's), column 1 lacks row 1 (below's), so
    // the vertex at column 1, height 2 is on both of the band's borders.
    Segmentation seg;
    seg.face_part.resize(shape.mesh.num_faces());
    for (int f = 0; f < shape.mesh.num_faces(); ++f) {
        const auto [col, row] = cell(f);
        int part = row >= 3 ? 0 : row == 0 ? 2 : 1;
        if (col == 0 && row == 2) part = 0;
        if (col == 1 && row == 1) part = 2;
        seg.face_part[f] = part;
    }
    seg.parts.resize(3);
    for (int f = 0; f < shape.mesh.num_faces(); ++f) seg.parts[seg.face_part[f]].faces.push_back(f);
    for (Part& p : seg.parts) {
        p.conic = cylinder;
        p.kind = SurfaceKind::Cylinder;
        measure_part(shape.mesh, p);
    }
    for (Part& p : seg.parts) {
        for (int f : p.faces)
            for (int g : topo.neighbors(f))
                if (g >= 0 && seg.face_part[g] != seg.face_part[f])
                    p.neighbors.push_back(seg.face_part[g]);
        std::sort(p.neighbors.begin(), p.neighbors.end());
        p.neighbors.erase(std::unique(p.neighbors.begin(), p.neighbors.end()), p.neighbors.end());
    }
    const SeamResult r = extract_seams(shape.mesh, topo, seg);
    EXPECT_EQ(check_seam_graph(r.graph, 3), "");
    ASSERT_EQ(r.graph.outlines[1].loops.size(), 2u);
    // Neither loop passes a branch point twice.
    for (const auto& loop : r.graph.outlines[1].loops) {
        std::vector<int> ends;
        for (const SeamUse& u : loop) {
            const Seam& sm = r.graph.seams[u.seam];
            ends.push_back(u.reversed ? sm.start : sm.end);
        }
        std::sort(ends.begin(), ends.end());
        EXPECT_EQ(std::adjacent_find(ends.begin(), ends.end()), ends.end());
    }
    // The parts above and below are bands too: the tube's open end and the band.
    EXPECT_EQ(r.graph.outlines[0].loops.size(), 2u);
    EXPECT_EQ(r.graph.outlines[2].loops.size(), 2u);
}

}  // namespace
}  // namespace papercraft

namespace papercraft {
namespace {

// A hip roof over the square [−1, 1]² with a ridge of length 2r along x: its front and back
// faces (trapezoids) meet along the ridge, its two ends (triangles) at the ridge's ends. One
// face part per roof face, the exact planes as surfaces.
Segmentation hip_roof(TriMesh& mesh, double r, double h) {
    mesh.V = {{-1, -1, 0}, {1, -1, 0}, {1, 1, 0}, {-1, 1, 0}, {-r, 0, h}, {r, 0, h}};
    mesh.F = {{0, 1, 5}, {0, 5, 4}, {2, 3, 4}, {2, 4, 5}, {1, 2, 5}, {3, 0, 4}};
    Segmentation seg;
    seg.face_part = {0, 0, 1, 1, 2, 3};
    seg.parts.resize(4);
    for (int f = 0; f < mesh.num_faces(); ++f) seg.parts[seg.face_part[f]].faces.push_back(f);
    for (Part& p : seg.parts) {
        const Face& t = mesh.F[p.faces.front()];
        const Vec3 n = (mesh.V[t[1]] - mesh.V[t[0]]).cross(mesh.V[t[2]] - mesh.V[t[0]]).normalized();
        p.conic = Conic::plane(n, mesh.V[t[0]]);
        p.kind = SurfaceKind::Plane;
        measure_part(mesh, p);
    }
    seg.parts[0].neighbors = {1, 2, 3};
    seg.parts[1].neighbors = {0, 2, 3};
    seg.parts[2].neighbors = {0, 1};
    seg.parts[3].neighbors = {0, 1};
    return seg;
}

// The ridge, shorter than min_length, becomes a point: its two junctions merge where all four
// faces meet, and the graph is still closed loops of seams ending at their branch points.
TEST(Seams, SeamShorterThanMinLengthIsContractedToAPoint) {
    TriMesh mesh;
    const Segmentation seg = hip_roof(mesh, 0.002, 0.5);
    const MeshTopology topo(mesh);
    const SeamResult kept = extract_seams(mesh, topo, seg);
    EXPECT_EQ(kept.contracted, 0);
    EXPECT_EQ(kept.graph.seams.size(), 9u);  // the ridge, four hips, four eaves
    EXPECT_EQ(kept.graph.branches.size(), 6u);

    SeamOptions o;
    o.min_length = 0.005;  // of L = 2: 0.01, above the ridge's 0.004
    const SeamResult r = extract_seams(mesh, topo, seg, o);
    EXPECT_EQ(r.contracted, 1);
    ASSERT_EQ(r.graph.seams.size(), 8u);
    ASSERT_EQ(r.graph.branches.size(), 5u);
    EXPECT_EQ(check_seam_graph(r.graph, 4), "");
    int four = 0;
    for (const BranchPoint& b : r.graph.branches)
        if (b.parts == std::vector<int>{0, 1, 2, 3}) {
            ++four;
            EXPECT_LT((b.position - Vec3(0, 0, 0.5)).norm(), 0.003);
        }
    EXPECT_EQ(four, 1);
    for (const Seam& s : r.graph.seams) {
        EXPECT_FALSE(s.part_a == 0 && s.part_b == 1) << "the ridge is still there";
        if (s.closed) continue;
        EXPECT_EQ(s.points.front(), r.graph.branches[s.start].position);
        EXPECT_EQ(s.points.back(), r.graph.branches[s.end].position);
    }
    // Both trapezoids keep a loop of three seams: an eave and two hips.
    for (int p : {0, 1}) {
        ASSERT_EQ(r.graph.outlines[p].loops.size(), 1u);
        EXPECT_EQ(r.graph.outlines[p].loops[0].size(), 3u);
    }
}

// After the ridge's contraction the four hips end at a point on none of the four planes
// exactly: each hip's curve prints a little differently on its two faces (the planes meet
// along the old hips, not the moved ones). Each face then prints its own edge, on its own
// plane, from the same ends, and both faces print every hip equally long.
TEST(Seams, PrintsThatStillDifferAreReshapedOnTheirOwnSurfaces) {
    TriMesh mesh;
    const Segmentation seg = hip_roof(mesh, 0.002, 0.5);
    const MeshTopology topo(mesh);
    SeamOptions o;
    o.min_length = 0.005;
    const SeamResult r = extract_seams(mesh, topo, seg, o);
    ASSERT_EQ(r.contracted, 1);
    EXPECT_GE(r.reshaped, 1);
    int reshaped = 0;
    for (const Seam& s : r.graph.seams) {
        if (s.part_b < 0) continue;
        const Conic &a = seg.parts[s.part_a].conic, &b = seg.parts[s.part_b].conic;
        const double on_a = print_length(a, s.printed_by(s.part_a));
        const double on_b = print_length(b, s.printed_by(s.part_b));
        EXPECT_NEAR(on_a, on_b, 1e-4 * on_a);
        if (s.prints[0].empty() && s.prints[1].empty()) continue;
        ++reshaped;
        // Without the reshaped prints the two would differ.
        const double shared_a = print_length(a, s.points), shared_b = print_length(b, s.points);
        EXPECT_GT(std::abs(shared_a - shared_b), 1e-4 * shared_a);
        for (int side = 0; side < 2; ++side) {
            const std::vector<Vec3>& print = s.prints[side];
            if (print.empty()) continue;
            ASSERT_EQ(print.size(), s.points.size());
            EXPECT_EQ(print.front(), s.points.front());
            EXPECT_EQ(print.back(), s.points.back());
            const Conic& own = side == 0 ? a : b;  // the ends are the branch points, on none
            for (size_t k = 1; k + 1 < print.size(); ++k)
                EXPECT_LT(std::abs(own.signed_distance(print[k])), 1e-12);
        }
    }
    EXPECT_EQ(reshaped, r.reshaped);
    EXPECT_LT(r.reshaped_max_move, 0.01);
}

// A seam from (0, 0, 0) to (1, 0, 0) that waves 0.1 across the plane z = 0 and 0.2 across
// y = 0: it prints shorter on the first. Where each part may move its print only a little
// more than halfway (its reach), neither print can take the other's length, but both can
// take the length halfway between.
TEST(Seams, PrintsTooFarApartForEitherAreEvenedOutHalfwayBetween) {
    const Conic a = Conic::plane(Vec3::UnitZ(), Vec3::Zero());
    const Conic b = Conic::plane(Vec3::UnitY(), Vec3::Zero());
    Seam s;
    s.part_a = 0, s.part_b = 1;
    for (int k = 0; k <= 60; ++k) {
        const double x = k / 60.0, w = std::sin(std::numbers::pi * x);
        s.points.push_back(Vec3(x, 0.1 * w, 0.2 * w));
    }
    const double on_a = print_length(a, s.points), on_b = print_length(b, s.points);
    ASSERT_GT(on_b, on_a * 1.05);
    const double half = 0.5 * (on_a + on_b);
    // How far each print moves to reach the other's length, and halfway.
    auto move = [&](const Conic& c, double target) {
        const std::optional<std::vector<Vec3>> r = detail::reshaped_print(c, s.points, false, target);
        EXPECT_TRUE(r.has_value());
        double d = 0.0;
        for (size_t k = 0; k < s.points.size(); ++k) d = std::max(d, ((*r)[k] - c.project(s.points[k])).norm());
        return d;
    };
    const double reach = 1.01 * std::max(move(a, half), move(b, half));
    ASSERT_LT(reach, std::min(move(a, on_b), move(b, on_a)));
    const detail::PrintCrossings none = [](int, const std::vector<Vec3>&) {
        return std::vector<int>{};
    };
    detail::even_out_prints(s, a, b, 1e-4, {reach, reach}, none);
    ASSERT_FALSE(s.prints[0].empty());
    ASSERT_FALSE(s.prints[1].empty());
    EXPECT_NEAR(print_length(a, s.prints[0]), half, 1e-6 * half);
    EXPECT_NEAR(print_length(b, s.prints[1]), half, 1e-6 * half);
    EXPECT_LE(s.print_moved, reach);
    // With no reach, nothing is reshaped.
    detail::even_out_prints(s, a, b, 1e-4, {1e-6, 1e-6}, none);
    EXPECT_TRUE(s.prints[0].empty() && s.prints[1].empty());
}

// The waving seam of the test above, from (0, 0, 0) to (1, 0, 0) over the planes z = 0 (its
// side 0, printed on x, y) and y = 0 (side 1, printed on x, z).
Seam waving_seam() {
    Seam s;
    s.part_a = 0, s.part_b = 1;
    for (int k = 0; k <= 60; ++k) {
        const double x = k / 60.0, w = std::sin(std::numbers::pi * x);
        s.points.push_back(Vec3(x, 0.1 * w, 0.2 * w));
    }
    return s;
}

// Crossings of a print with each of `edges` on its side's plane (side 0: x, y; side 1: x, z).
detail::PrintCrossings crossings_with(const std::array<std::vector<std::vector<Vec2>>, 2>& edges) {
    return [edges](int side, const std::vector<Vec3>& print) {
        std::vector<Vec2> flat;
        for (const Vec3& x : print) flat.emplace_back(x.x(), side == 0 ? x.y() : x.z());
        std::vector<int> n;
        for (const std::vector<Vec2>& e : edges[side]) n.push_back(polyline_crossings(flat, e));
        return n;
    };
}

// The Hausdorff distance between two polylines (every point of each to the other's edges).
double hausdorff(const std::vector<Vec3>& p, const std::vector<Vec3>& q) {
    auto one_way = [](const std::vector<Vec3>& from, const std::vector<Vec3>& to) {
        double d = 0.0;
        for (const Vec3& x : from) {
            double best = std::numeric_limits<double>::infinity();
            for (size_t i = 0; i + 1 < to.size(); ++i) {
                const Vec3 e = to[i + 1] - to[i];
                const double t = std::clamp((x - to[i]).dot(e) / e.squaredNorm(), 0.0, 1.0);
                best = std::min(best, (to[i] + t * e - x).norm());
            }
            d = std::max(d, best);
        }
        return d;
    };
    return std::max(one_way(p, q), one_way(q, p));
}

// A print that leaves a branch point 1e-17 beside where a neighbouring edge ends there, and runs
// up across that edge's line: by rounding its first edge crosses the neighbour's first edge;
// with its end moved onto the neighbour's they only touch.
TEST(Seams, APrintAndAnEdgeFromOneBranchPointTouchThereRatherThanCrossByRounding) {
    const std::vector<Vec2> print = {{1e-17, -1e-17}, {0.5, 1.0}, {1.0, 1.5}};
    const std::vector<std::vector<Vec2>> others = {{{0.0, 0.0}, {1.0, 0.0}, {2.0, 0.0}},
                                                   {{5.0, 5.0}, {6.0, 6.0}}};
    ASSERT_EQ(polyline_crossings(print, others[0]), 1);
    EXPECT_EQ(detail::crossings_with_shared_ends(print, others, 1e-9), (std::vector<int>{0, 0}));
    // An end farther than the tolerance stays where it is, and its crossing counts.
    const std::vector<Vec2> off = {{0.01, -0.01}, {0.5, 1.0}};
    EXPECT_EQ(detail::crossings_with_shared_ends(off, others, 1e-9), (std::vector<int>{1, 0}));
}

// Each part has an edge across the seam's print (x = 0.31 on part 0, x = 0.71 on part 1) that
// every reshaped print crosses once, as the seam's own print does: that does not stop them.
// Part 0 also has an edge just above the top of its print's wave, which lengthening it would
// cross: the longer print is shortened instead.
TEST(Seams, AReshapedPrintMayCrossAnEdgeAsOftenAsItsOwnPrintDoes) {
    const Conic a = Conic::plane(Vec3::UnitZ(), Vec3::Zero());
    const Conic b = Conic::plane(Vec3::UnitY(), Vec3::Zero());
    Seam s = waving_seam();
    const double on_a = print_length(a, s.points), on_b = print_length(b, s.points);
    ASSERT_GT(on_b, on_a * 1.05);
    const std::vector<Vec2> across_a = {{0.31, -1.0}, {0.31, 1.0}},
                            across_b = {{0.71, -1.0}, {0.71, 1.0}};
    const std::vector<Vec2> above_a = {{0.51, 0.101}, {0.51, 0.5}};
    const detail::PrintCrossings crossings = crossings_with({{{across_a, above_a}, {across_b}}});
    ASSERT_EQ(crossings(0, s.points), (std::vector<int>{1, 0}));
    ASSERT_EQ(crossings(1, s.points), (std::vector<int>{1}));
    detail::even_out_prints(s, a, b, 1e-4, {1.0, 1.0}, crossings);
    EXPECT_TRUE(s.prints[0].empty());
    ASSERT_FALSE(s.prints[1].empty());
    EXPECT_NEAR(print_length(b, s.prints[1]), on_a, 1e-6 * on_a);
    EXPECT_EQ(crossings(1, s.prints[1]), (std::vector<int>{1}));
    // Without the edge above, every length tried may be taken; the one that moves the prints
    // least is. Lengthening part 0's print to part 1's (the curve's own length is longer than
    // both, so it comes first) moves it more than that.
    detail::even_out_prints(s, a, b, 1e-4, {1.0, 1.0}, crossings_with({{{across_a}, {across_b}}}));
    const std::array<std::vector<Vec3>, 2> printed = {s.prints[0].empty() ? s.points : s.prints[0],
                                                      s.prints[1].empty() ? s.points : s.prints[1]};
    EXPECT_NEAR(print_length(a, printed[0]), print_length(b, printed[1]), 1e-6 * on_b);
    const std::optional<std::vector<Vec3>> lengthened =
        detail::reshaped_print(a, s.points, false, on_b);
    ASSERT_TRUE(lengthened.has_value());
    std::vector<Vec3> on_plane;
    for (const Vec3& x : s.points) on_plane.push_back(a.project(x));
    EXPECT_LT(s.print_moved, hausdorff(*lengthened, on_plane));
}

// Where a reshaped print's first edge, turned by the reshaping, would cross a neighbouring edge
// beside the branch point (a small edge placed across the way it turns, half as far out as
// the seam's first point), the print is reshaped with its ends held: it leaves the branch point
// almost as the seam does and crosses nothing.
TEST(Seams, AReshapedPrintThatWouldCrossBesideItsEndHoldsItsEnds) {
    const Conic a = Conic::plane(Vec3::UnitZ(), Vec3::Zero());
    const Conic b = Conic::plane(Vec3::UnitY(), Vec3::Zero());
    Seam s = waving_seam();
    const double on_b = print_length(b, s.points);
    const std::optional<std::vector<Vec3>> turned =
        detail::reshaped_print(a, s.points, false, on_b);
    ASSERT_TRUE(turned.has_value());
    auto angle = [](const std::vector<Vec3>& p) {
        return std::atan2(p[1].y() - p[0].y(), p[1].x() - p[0].x());
    };
    const double from = angle(s.points), to = angle(*turned), turn = to - from;
    ASSERT_GT(turn, 0.1);
    const double r = 0.5 * (s.points[1] - s.points[0]).norm();
    auto at = [&](double phi) { return Vec2(r * std::cos(phi), r * std::sin(phi)); };
    const std::vector<Vec2> beside = {at(from + 0.3 * turn), at(to + 0.5 * turn)};
    const detail::PrintCrossings crossings = crossings_with({{{beside}, {}}});
    ASSERT_EQ(crossings(0, s.points), (std::vector<int>{0}));
    ASSERT_EQ(crossings(0, *turned), (std::vector<int>{1}));
    // Part 1 may not move its print: part 0's is lengthened to it.
    detail::even_out_prints(s, a, b, 1e-4, {1.0, 0.0}, crossings);
    ASSERT_FALSE(s.prints[0].empty());
    EXPECT_TRUE(s.prints[1].empty());
    EXPECT_NEAR(print_length(a, s.prints[0]), on_b, 1e-6 * on_b);
    EXPECT_EQ(crossings(0, s.prints[0]), (std::vector<int>{0}));
    EXPECT_LT(std::abs(angle(s.prints[0]) - from), 0.3 * turn);
    EXPECT_EQ(s.prints[0].front(), s.points.front());
    EXPECT_EQ(s.prints[0].back(), s.points.back());
}

// A half circle on the plane z = 0 between (−1, 0, 0) and (1, 0, 0) (print π) reshaped to a
// given length: the offsets from the diameter scaled, the ends kept, every point on the plane.
// It cannot get shorter than the diameter.
TEST(Seams, AReshapedPrintHasTheLengthAskedOnItsSurface) {
    const Conic plane = Conic::plane(Vec3::UnitZ(), Vec3::Zero());
    std::vector<Vec3> arc;
    for (int k = 0; k <= 200; ++k) {
        const double t = M_PI * (1.0 - k / 200.0);
        arc.emplace_back(std::cos(t), std::sin(t), 0.0);
    }
    for (const double target : {2.5, 4.0}) {
        const std::optional<std::vector<Vec3>> r = detail::reshaped_print(plane, arc, false, target);
        ASSERT_TRUE(r.has_value()) << target;
        EXPECT_NEAR(print_length(plane, *r), target, 1e-6 * target);
        EXPECT_EQ(r->front(), arc.front());
        EXPECT_EQ(r->back(), arc.back());
        for (size_t k = 0; k < arc.size(); ++k) {
            EXPECT_LT(std::abs((*r)[k].z()), 1e-12);
            EXPECT_NEAR((*r)[k].x(), arc[k].x(), 1e-12);  // offsets from the diameter scaled
            EXPECT_GT((*r)[k].y() * (target > M_PI ? 1.0 : -1.0),
                      arc[k].y() * (target > M_PI ? 1.0 : -1.0) - 1e-12);
        }
    }
    EXPECT_FALSE(detail::reshaped_print(plane, arc, false, 1.9).has_value());

    // A straight print has no offsets to scale: lengthened, it gets a bump, a half sine wave
    // across the line, highest in the middle; shortened, it cannot be.
    std::vector<Vec3> straight;
    for (int k = 0; k <= 100; ++k) straight.emplace_back(k / 100.0, 0.0, 0.0);
    const std::optional<std::vector<Vec3>> bumped =
        detail::reshaped_print(plane, straight, false, 1.03);
    ASSERT_TRUE(bumped.has_value());
    EXPECT_NEAR(print_length(plane, *bumped), 1.03, 1e-6);
    EXPECT_EQ(bumped->front(), straight.front());
    EXPECT_EQ(bumped->back(), straight.back());
    const double top = std::abs((*bumped)[50].y());
    EXPECT_GT(top, 0.05);  // a half sine 1.03 long over 1 rises about 0.11
    for (size_t k = 0; k < straight.size(); ++k) {
        EXPECT_LT(std::abs((*bumped)[k].z()), 1e-12);
        EXPECT_NEAR((*bumped)[k].x(), straight[k].x(), 1e-12);
        EXPECT_NEAR(std::abs((*bumped)[k].y()), top * std::sin(M_PI * k / 100.0), 1e-9);
    }
    EXPECT_FALSE(detail::reshaped_print(plane, straight, false, 0.97).has_value());

    // A ring closed on the print is scaled about its centroid: the unit circle to radius 1/2.
    std::vector<Vec3> ring;
    for (int k = 0; k <= 120; ++k)
        ring.emplace_back(std::cos(2 * M_PI * k / 120), std::sin(2 * M_PI * k / 120), 0.0);
    ring.back() = ring.front();
    const double circle = print_length(plane, ring);
    const std::optional<std::vector<Vec3>> half = detail::reshaped_print(plane, ring, true, 0.5 * circle);
    ASSERT_TRUE(half.has_value());
    EXPECT_EQ(half->front(), half->back());
    for (const Vec3& x : *half) EXPECT_NEAR(x.norm(), 0.5, 1e-9);

    // On a cone the reshaped curve lies on the cone and prints the length asked.
    const Conic cone = Conic::cone(-Vec3::UnitZ(), Vec3(0, 0, 2), M_PI / 6);  // opens down
    std::vector<Vec3> wave;
    for (int k = 0; k <= 200; ++k) {
        const double phi = 1.5 * k / 200.0, h = 0.8 + 0.2 * std::sin(3.0 * phi);
        const double radius = (2.0 - h) * std::tan(M_PI / 6);
        wave.emplace_back(radius * std::cos(phi), radius * std::sin(phi), h);
    }
    const double printed = print_length(cone, wave);
    for (const double f : {0.97, 1.05}) {
        const std::optional<std::vector<Vec3>> r = detail::reshaped_print(cone, wave, false, f * printed);
        ASSERT_TRUE(r.has_value()) << f;
        EXPECT_NEAR(print_length(cone, *r), f * printed, 1e-6 * printed);
        for (const Vec3& x : *r) EXPECT_LT(std::abs(cone.signed_distance(x)), 1e-9);
    }
}

// The same where the short seam runs from the mesh border to the mesh border: four parts of
// one plane in a row, the middle two joined by a neck 0.004 long (truck.obj has
// such seams under a millimetre at 200 mm, with no room for a tab). The neck goes; the two
// parts meet at one point on the border.
TEST(Seams, AShortSeamFromBorderToBorderIsContractedToo) {
    TriMesh mesh;
    mesh.V = {{-1, 0, 0}, {0, 0, 0}, {0, 2, 0}, {-1, 2, 0}, {1, 0.998, 0},
              {1, 1.002, 0}, {2, 0, 0}, {2, 2, 0}, {3, 0, 0}, {3, 2, 0}};
    mesh.F = {{0, 1, 2}, {0, 2, 3}, {1, 4, 5}, {1, 5, 2}, {4, 6, 7}, {4, 7, 5}, {6, 8, 9}, {6, 9, 7}};
    Segmentation seg;
    seg.face_part = {0, 0, 1, 1, 2, 2, 3, 3};
    seg.parts.resize(4);
    for (int f = 0; f < mesh.num_faces(); ++f) seg.parts[seg.face_part[f]].faces.push_back(f);
    for (int p = 0; p < 4; ++p) {
        seg.parts[p].conic = Conic::plane(Vec3::UnitZ(), Vec3::Zero());
        seg.parts[p].kind = SurfaceKind::Plane;
        seg.parts[p].neighbors = p == 0 ? std::vector<int>{1} : p == 3 ? std::vector<int>{2} : std::vector<int>{p - 1, p + 1};
        measure_part(mesh, seg.parts[p]);
    }
    const MeshTopology topo(mesh);
    auto neck = [](const SeamResult& r) {
        int n = 0;
        for (const Seam& s : r.graph.seams) n += s.part_a == 1 && s.part_b == 2;
        return n;
    };
    const SeamResult kept = extract_seams(mesh, topo, seg);
    EXPECT_EQ(kept.contracted, 0);
    EXPECT_EQ(neck(kept), 1);
    const SeamResult r = extract_seams(mesh, topo, seg, {.min_length = 0.005});  // of L = 4
    EXPECT_EQ(r.contracted, 1);
    EXPECT_EQ(neck(r), 0);
    EXPECT_EQ(check_seam_graph(r.graph, 4), "");
    for (const Seam& s : r.graph.seams) {
        if (s.closed) continue;
        EXPECT_EQ(s.points.front(), r.graph.branches[s.start].position);
        EXPECT_EQ(s.points.back(), r.graph.branches[s.end].position);
    }
}

// For the hand-built seam graphs below: a seam's points through the corners given, no step
// longer than h; the graph's seams added with their parts and ends; a part's outline of one
// loop; and a seam's print length on a plane (its projection's).
std::vector<Vec3> dense_polyline(const std::vector<Vec3>& corners, double h) {
    std::vector<Vec3> out{corners.front()};
    for (size_t k = 1; k < corners.size(); ++k) {
        const int n = static_cast<int>(std::ceil((corners[k] - corners[k - 1]).norm() / h));
        for (int i = 1; i <= n; ++i)
            out.push_back(i == n ? corners[k]
                                 : corners[k - 1] + (corners[k] - corners[k - 1]) * (double(i) / n));
    }
    return out;
}

void add_seam(SeamGraph& g, int a, int c, int start, int end, const std::vector<Vec3>& corners,
              double h) {
    Seam s;
    s.part_a = a, s.part_b = c, s.start = start, s.end = end;
    s.points = dense_polyline(corners, h);
    g.seams.push_back(s);
}

PartOutline one_loop(std::vector<SeamUse> loop) {
    PartOutline o;
    o.loops.push_back(std::move(loop));
    return o;
}

double plane_print(const Conic& plane, const Seam& s) {
    double length = 0.0;
    for (size_t k = 1; k < s.points.size(); ++k)
        length += (plane.project(s.points[k]) - plane.project(s.points[k - 1])).norm();
    return length;
}

// Parts on planes (normal, a point of it), each holding its mesh within 0.04.
Segmentation plane_parts(const std::vector<std::pair<Vec3, Vec3>>& planes) {
    Segmentation seg;
    for (const auto& [normal, point] : planes) {
        Part& part = seg.parts.emplace_back();
        part.conic = Conic::plane(normal, point);
        part.kind = SurfaceKind::Plane;
        part.max_error = 0.04;
    }
    return seg;
}

// A seam's points seen along z: its print on the plane z = 0.
std::vector<Vec2> on_xy(const Seam& s) {
    std::vector<Vec2> out;
    for (const Vec3& x : s.points) out.emplace_back(x.x(), x.y());
    return out;
}

// The corner of the box-corner tests below: part P's (0) two seams that leave branch point 0
// at b and cross on z = 0 beside it, seam 0 with Q (part 1, to branch point 2 at (0, 1, 0))
// and seam 1 with part r (to branch point 1 at (1, 0, 0); r = −1: P's border).
void add_crossing_corner(SeamGraph& g, const Vec3& b, int r, double h) {
    add_seam(g, 1, 0, 0, 2, {b, Vec3(0.01, 0.005, 0), Vec3(0, 0.03, 0), Vec3(0, 1, 0)}, h);
    add_seam(g, 0, r, 0, 1, {b, Vec3(0.005, 0.01, 0), Vec3(0.03, 0, 0), Vec3(1, 0, 0)}, h);
}

// The three planes of the box-corner tests below: P (z = 0), Q (x = 0) and R (y = 0).
Segmentation box_corner_parts() {
    return plane_parts({{Vec3::UnitZ(), Vec3::Zero()},
                        {-Vec3::UnitX(), Vec3::Zero()},
                        {-Vec3::UnitY(), Vec3::Zero()}});
}

// The box corner's seam graph round branch point 0 at b: `corner` adds P's two seams from b,
// seam 0 with Q (to branch point 2 at (0, 1, 0)) and seam 1 with R (to branch point 1 at
// (1, 0, 0)); then the R–Q seam down from b and the three border seams, and the parts'
// loops (each part uses its seams with part_a forward, part_b reversed).
SeamGraph box_corner(const Vec3& b, double h, const std::function<void(SeamGraph&)>& corner) {
    SeamGraph g;
    g.branches = {{b, {0, 1, 2}, 0, 0.0},
                  {Vec3(1, 0, 0), {0, 2}, 1, 0.0},
                  {Vec3(0, 1, 0), {0, 1}, 2, 0.0},
                  {Vec3(0, 0, -1), {1, 2}, 3, 0.0}};
    corner(g);
    add_seam(g, 2, 1, 0, 3, {b, Vec3(0, 0, -0.03), Vec3(0, 0, -1)}, h);  // R–Q
    add_seam(g, 0, -1, 1, 2, {Vec3(1, 0, 0), Vec3(1, 1, 0), Vec3(0, 1, 0)}, h);
    add_seam(g, 1, -1, 2, 3, {Vec3(0, 1, 0), Vec3(0, 1, -1), Vec3(0, 0, -1)}, h);
    add_seam(g, 2, -1, 3, 1, {Vec3(0, 0, -1), Vec3(1, 0, -1), Vec3(1, 0, 0)}, h);
    g.outlines = {one_loop({{1, false}, {3, false}, {0, true}}),
                  one_loop({{0, false}, {4, false}, {2, true}}),
                  one_loop({{2, false}, {5, false}, {1, true}})};
    return g;
}

// Three planes of a box corner, P (z = 0), Q (x = 0) and R (y = 0), whose seams leave a
// branch point beside the corner and cross on P before they reach their intersection lines:
// the crossing is on P but 0.0086 off Q and R (no second triple point). Cut off P's outline
// alone, that loop would leave P's two edges 2.6 % shorter than Q's and R's; the branch point
// moves to the crossing instead, and the three seams' prints agree within 0.2 %.
TEST(Seams, TwoSeamsCrossingBesideTheirBranchPointMoveItWhereTheSurfacesMiss) {
    const double h = 0.005;
    const Segmentation seg = box_corner_parts();
    const Vec3 b(-0.02, -0.02, 0.0);
    SeamGraph g = box_corner(b, h, [&](SeamGraph& c) { add_crossing_corner(c, b, 2, h); });
    ASSERT_EQ(check_seam_graph(g, 3), "");

    auto print = [&](const Seam& s, int part) { return plane_print(seg.parts[part].conic, s); };
    // Before: P's print of each of its two seams less the loop, against the neighbour's.
    EXPECT_GT(std::abs(print(g.seams[0], 1) - (print(g.seams[0], 0) - 0.0429)), 0.025);

    // With a cache (the pipeline's rounds): the move is kept, and the same graph moved again
    // from the cache comes out bit for bit as it did.
    const SeamGraph before = g;
    SharedMap<LensKey, LensMove> cache;
    ASSERT_EQ(detail::remove_branch_lenses(g, seg, h, 1.0, 1e-13, &cache), 1);
    const size_t kept = cache.size();
    EXPECT_GE(kept, 1u);
    SeamGraph again = before;
    ASSERT_EQ(detail::remove_branch_lenses(again, seg, h, 1.0, 1e-13, &cache), 1);
    EXPECT_EQ(cache.size(), kept);  // the same corners, the same keys
    EXPECT_EQ(again.branches[0].position, g.branches[0].position);
    for (size_t si = 0; si < g.seams.size(); ++si)
        EXPECT_EQ(again.seams[si].points, g.seams[si].points) << "seam " << si;
    SeamGraph plain = before;
    ASSERT_EQ(detail::remove_branch_lenses(plain, seg, h, 1.0, 1e-13), 1);
    for (size_t si = 0; si < g.seams.size(); ++si)
        EXPECT_EQ(plain.seams[si].points, g.seams[si].points) << "seam " << si;
    EXPECT_EQ(check_seam_graph(g, 3), "");
    const Vec3 crossing(0.06 / 7, 0.06 / 7, 0.0);  // where the two seams' second legs cross
    EXPECT_LT((g.branches[0].position - crossing).norm(), 1e-9);
    // P's two seams run from the crossing, 0.0086 off Q and R, to the intersection lines:
    // their prints still differ by 0.0017 (0.17 %), which moving their inner points across
    // the gap cannot change (equalize_prints); the third seam's, by symmetry, not at all.
    for (int si = 0; si < 3; ++si) {
        const Seam& s = g.seams[si];
        EXPECT_EQ(s.points.front(), g.branches[0].position) << "seam " << si;
        const double a = print(s, s.part_a), c = print(s, s.part_b);
        EXPECT_LT(std::abs(a - c), (si < 2 ? 2e-3 : 1e-9) * std::max(a, c))
            << "seam " << si << ": " << a << " " << c;
    }
    // The two seams no longer cross on P.
    EXPECT_FALSE(find_crossing({on_xy(g.seams[0]), on_xy(g.seams[1])}, false).has_value());
}

// The corner of the test above, but P's seam with Q wanders before it crosses the other: down
// and along below it, then up across it at (0.068, 0, 0), within twice the seams' reach (0.06)
// of the branch point but 0.22 along the seam, more than kLensCut (3) times the reach. That is
// no lens beside the branch point: nothing moves.
TEST(Seams, TwoSeamsThatCrossFarAlongOneOfThemDoNotMoveTheirBranchPoint) {
    const double h = 0.005;
    const Segmentation seg = box_corner_parts();
    const Vec3 b(-0.02, -0.02, 0.0);
    SeamGraph g = box_corner(b, h, [&](SeamGraph& c) {
        add_seam(c, 1, 0, 0, 2,
                 {b, Vec3(0, -0.09, 0), Vec3(0.06, -0.09, 0), Vec3(0.07, 0.03, 0), Vec3(0, 1, 0)},
                 h);
        add_seam(c, 0, 2, 0, 1, {b, Vec3(0.005, 0.01, 0), Vec3(0.03, 0, 0), Vec3(1, 0, 0)}, h);
    });
    ASSERT_EQ(check_seam_graph(g, 3), "");
    // The crossing, and how far it is from b in space and along the wandering seam.
    const std::vector<Vec2> wander = on_xy(g.seams[0]), other = on_xy(g.seams[1]);
    ASSERT_TRUE(polylines_cross(wander, other));
    double along = 0.0, from_b = 0.0;  // to the start of the crossing edge
    for (size_t k = 0; k + 1 < wander.size(); ++k) {
        from_b = std::max(from_b, (wander[k] - Vec2(b.x(), b.y())).norm());
        if (polylines_cross({wander[k], wander[k + 1]}, other)) break;
        along += (wander[k + 1] - wander[k]).norm();
    }
    const double reach = 1.5 * 0.04;  // kSeamReach times the parts' largest error
    ASSERT_LT(from_b, 2.0 * reach);
    ASSERT_GT(along, 3.0 * reach);
    const SeamGraph before = g;
    EXPECT_EQ(detail::remove_branch_lenses(g, seg, h, 1.0, 1e-13, nullptr), 0);
    EXPECT_EQ(g.branches[0].position, before.branches[0].position);
    for (size_t si = 0; si < g.seams.size(); ++si)
        EXPECT_EQ(g.seams[si].points, before.seams[si].points) << "seam " << si;
}

// Three planes whose seams meet at a branch point b beside their triple point X = (0.655, 0, 0):
// P (z = 0), R (y = 0) and Q (upright, through X, meeting P along y = 0.03 (x − 0.655)). P's
// seams with R and with Q leave b along their intersection lines, the second below the first,
// cross at X and end at x = 1: P is the thin wedge beyond X, and before it its outline runs
// over itself as a long thin lens. The parts hold their mesh within 0.3 (the seams' reach
// 0.45), so X is within twice the reach of b and the pieces cut off within kLensCut times it;
// but X is at 65 % of both seams, beyond the half of each that was looked at until session 23
// (amo's part 1, whose seams 12 and 13 crossed at 51 % of the first). The branch point moves
// to X, and P's two seams no longer cross.
TEST(Seams, TwoSeamsThatCrossBeyondHalfOfThemMoveTheirBranchPoint) {
    const double h = 0.005;
    const Vec3 x(0.655, 0.0, 0.0), b(0.0, -0.03 * 0.655, 0.0), end_q(1.0, 0.03 * 0.345, 0.0);
    Segmentation seg = plane_parts({{Vec3::UnitZ(), Vec3::Zero()},
                                    {Vec3(0.03, -1.0, 0.0), x},
                                    {-Vec3::UnitY(), Vec3::Zero()}});
    for (Part& part : seg.parts) part.max_error = 0.3;
    SeamGraph g;
    g.branches = {{b, {0, 1, 2}, 0, 0.0},
                  {Vec3(1, 0, 0), {0, 2}, 1, 0.0},
                  {end_q, {0, 1}, 2, 0.0},
                  {Vec3(0.655, 0, -1), {1, 2}, 3, 0.0}};
    add_seam(g, 1, 0, 0, 2, {b, end_q}, h);                            // Q–P
    add_seam(g, 0, 2, 0, 1, {b, Vec3(0.02, 0, 0), Vec3(1, 0, 0)}, h);  // P–R
    add_seam(g, 2, 1, 0, 3, {b, Vec3(0.655, 0, -1)}, h);               // R–Q
    add_seam(g, 0, -1, 1, 2, {Vec3(1, 0, 0), end_q}, h);
    add_seam(g, 1, -1, 2, 3, {end_q, Vec3(1, end_q.y(), -1), Vec3(0.655, 0, -1)}, h);
    add_seam(g, 2, -1, 3, 1, {Vec3(0.655, 0, -1), Vec3(1, 0, -1), Vec3(1, 0, 0)}, h);
    g.outlines = {one_loop({{1, false}, {3, false}, {0, true}}),
                  one_loop({{0, false}, {4, false}, {2, true}}),
                  one_loop({{2, false}, {5, false}, {1, true}})};
    ASSERT_EQ(check_seam_graph(g, 3), "");
    for (int si : {0, 1}) {  // X beyond half of each seam, not beyond three quarters
        const std::vector<Vec3>& pts = g.seams[si].points;
        size_t at = 0;
        while (pts[at].x() < x.x()) ++at;
        ASSERT_GT(at, pts.size() / 2) << "seam " << si;
        ASSERT_LT(at, 3 * pts.size() / 4) << "seam " << si;
    }
    ASSERT_TRUE(polylines_cross(on_xy(g.seams[0]), on_xy(g.seams[1])));
    ASSERT_GE(detail::remove_branch_lenses(g, seg, h, 1.0, 1e-13), 1);
    EXPECT_EQ(check_seam_graph(g, 3), "");
    EXPECT_LT((g.branches[0].position - x).norm(), 1e-9);
    EXPECT_FALSE(find_crossing({on_xy(g.seams[0]), on_xy(g.seams[1])}, false).has_value());
}

// The corner of the test above at a junction of four parts: a chamfer S (x + y = −0.04)
// between Q and R, which meet it along seams down from the branch point b. P's two seams cross
// beside b as before. The junction is split in two: a new branch point for P, Q and R moves to
// the crossing, where P's seams now start, and a new seam between Q and R runs from it to b,
// which stays where it was, with Q, R and S; P's prints agree with Q's and R's within 0.2 %.
TEST(Seams, TwoSeamsCrossingBesideAJunctionOfFourPartsSplitItAndMoveTheirOwnHalf) {
    const double h = 0.005;
    const Vec3 b(-0.02, -0.02, 0.0);
    const Segmentation seg =
        plane_parts({{Vec3::UnitZ(), Vec3::Zero()}, {-Vec3::UnitX(), Vec3::Zero()},
                     {-Vec3::UnitY(), Vec3::Zero()}, {-Vec3(1, 1, 0).normalized(), b}});
    const Vec3 qs(0, -0.04, -1), rs(-0.04, 0, -1);  // where S meets Q and R at the bottom
    SeamGraph g;
    g.branches = {{b, {0, 1, 2, 3}, 0, 0.0},
                  {Vec3(1, 0, 0), {0, 2}, 1, 0.0},
                  {Vec3(0, 1, 0), {0, 1}, 2, 0.0},
                  {qs, {1, 3}, 3, 0.0},
                  {rs, {2, 3}, 4, 0.0}};
    auto seam = [&](int a, int c, int start, int end, const std::vector<Vec3>& corners) {
        add_seam(g, a, c, start, end, corners, h);
    };
    add_crossing_corner(g, b, 2, h);                                               // 0: Q–P, 1: P–R
    seam(3, 1, 0, 3, {b, Vec3(0, -0.04, -0.03), qs});                              // 2: S–Q
    seam(2, 3, 0, 4, {b, Vec3(-0.04, 0, -0.03), rs});                              // 3: R–S
    seam(0, -1, 1, 2, {Vec3(1, 0, 0), Vec3(1, 1, 0), Vec3(0, 1, 0)});              // borders
    seam(1, -1, 2, 3, {Vec3(0, 1, 0), Vec3(0, 1, -1), qs});
    seam(2, -1, 4, 1, {rs, Vec3(1, 0, -1), Vec3(1, 0, 0)});
    seam(3, -1, 3, 4, {qs, rs});
    g.outlines = {one_loop({{1, false}, {4, false}, {0, true}}),
                  one_loop({{0, false}, {5, false}, {2, true}}),
                  one_loop({{3, false}, {6, false}, {1, true}}),
                  one_loop({{2, false}, {7, false}, {3, true}})};
    ASSERT_EQ(check_seam_graph(g, 4), "");
    const SeamGraph before = g;
    // Not where the junction may not be split (with a mirror): nothing moves.
    SeamGraph kept = g;
    EXPECT_EQ(detail::remove_branch_lenses(kept, seg, h, 1.0, 1e-13, nullptr, false),
              0);
    EXPECT_EQ(kept.branches.size(), 5u);
    EXPECT_EQ(kept.seams.size(), 8u);

    ASSERT_EQ(detail::remove_branch_lenses(g, seg, h, 1.0, 1e-13), 1);
    EXPECT_EQ(check_seam_graph(g, 4), "");
    ASSERT_EQ(g.branches.size(), 6u);
    ASSERT_EQ(g.seams.size(), 9u);
    const BranchPoint& corner = g.branches[5];
    EXPECT_EQ(corner.parts, std::vector<int>({0, 1, 2}));
    EXPECT_EQ(g.branches[0].parts, std::vector<int>({1, 2, 3}));
    EXPECT_EQ(g.branches[0].position, b);
    const Vec3 crossing(0.06 / 7, 0.06 / 7, 0.0);
    EXPECT_LT((corner.position - crossing).norm(), 1e-9);
    for (int si : {0, 1}) {
        EXPECT_EQ(g.seams[si].start, 5) << "seam " << si;
        EXPECT_EQ(g.seams[si].points.front(), corner.position) << "seam " << si;
    }
    // The new seam, between Q and R, from b to the crossing; S's seams are as they were.
    const Seam& t = g.seams[8];
    EXPECT_EQ(std::minmax(t.part_a, t.part_b), std::minmax(1, 2));
    EXPECT_EQ(std::minmax(t.start, t.end), std::minmax(0, 5));
    EXPECT_EQ(t.start == 0 ? t.points.front() : t.points.back(), b);
    EXPECT_EQ(t.start == 5 ? t.points.front() : t.points.back(), corner.position);
    double length = 0.0;
    for (size_t k = 1; k < t.points.size(); ++k) length += (t.points[k] - t.points[k - 1]).norm();
    EXPECT_GE(length, (crossing - b).norm() * (1.0 - 1e-9));
    for (int si : {2, 3}) EXPECT_EQ(g.seams[si].points, before.seams[si].points) << si;
    auto print = [&](const Seam& s, int part) { return plane_print(seg.parts[part].conic, s); };
    for (int si : {0, 1}) {
        const Seam& s = g.seams[si];
        const double a = print(s, s.part_a), c = print(s, s.part_b);
        EXPECT_LT(std::abs(a - c), 2e-3 * std::max(a, c)) << "seam " << si << ": " << a << " " << c;
    }
    EXPECT_FALSE(find_crossing({on_xy(g.seams[0]), on_xy(g.seams[1])}, false).has_value());
}

// The same corner where Q and R reach the mesh border at the branch point instead of meeting
// a fourth part: a junction of three parts and the border, split as one of four.
TEST(Seams, TwoSeamsCrossingBesideAJunctionOfThreePartsAndTheBorderSplitItToo) {
    const double h = 0.005;
    const Segmentation seg = plane_parts(
        {{Vec3::UnitZ(), Vec3::Zero()}, {-Vec3::UnitX(), Vec3::Zero()}, {-Vec3::UnitY(), Vec3::Zero()}});
    const Vec3 b(-0.02, -0.02, 0.0), qs(0, -0.04, -1), rs(-0.04, 0, -1);
    SeamGraph g;
    g.branches = {{b, {0, 1, 2}, 0, 0.0},
                  {Vec3(1, 0, 0), {0, 2}, 1, 0.0},
                  {Vec3(0, 1, 0), {0, 1}, 2, 0.0},
                  {qs, {1}, 3, 0.0},
                  {rs, {2}, 4, 0.0}};
    auto seam = [&](int a, int c, int start, int end, const std::vector<Vec3>& corners) {
        add_seam(g, a, c, start, end, corners, h);
    };
    add_crossing_corner(g, b, 2, h);                                               // 0: Q–P, 1: P–R
    seam(1, -1, 3, 0, {qs, Vec3(0, -0.04, -0.03), b});                             // 2: Q's border
    seam(2, -1, 0, 4, {b, Vec3(-0.04, 0, -0.03), rs});                             // 3: R's border
    seam(0, -1, 1, 2, {Vec3(1, 0, 0), Vec3(1, 1, 0), Vec3(0, 1, 0)});              // borders
    seam(1, -1, 2, 3, {Vec3(0, 1, 0), Vec3(0, 1, -1), qs});
    seam(2, -1, 4, 1, {rs, Vec3(1, 0, -1), Vec3(1, 0, 0)});
    g.outlines = {one_loop({{1, false}, {4, false}, {0, true}}),
                  one_loop({{0, false}, {5, false}, {2, false}}),
                  one_loop({{3, false}, {6, false}, {1, true}})};
    ASSERT_EQ(check_seam_graph(g, 3), "");

    ASSERT_EQ(detail::remove_branch_lenses(g, seg, h, 1.0, 1e-13), 1);
    EXPECT_EQ(check_seam_graph(g, 3), "");
    ASSERT_EQ(g.branches.size(), 6u);
    ASSERT_EQ(g.seams.size(), 8u);
    EXPECT_EQ(g.branches[5].parts, std::vector<int>({0, 1, 2}));
    EXPECT_EQ(g.branches[0].parts, std::vector<int>({1, 2}));
    EXPECT_EQ(g.branches[0].position, b);
    EXPECT_LT((g.branches[5].position - Vec3(0.06 / 7, 0.06 / 7, 0.0)).norm(), 1e-9);
    const Seam& t = g.seams[7];
    EXPECT_EQ(std::minmax(t.part_a, t.part_b), std::minmax(1, 2));
    EXPECT_EQ(std::minmax(t.start, t.end), std::minmax(0, 5));
    for (int si : {0, 1}) {
        const Seam& s = g.seams[si];
        EXPECT_EQ(s.points.front(), g.branches[5].position) << "seam " << si;
        const double a = plane_print(seg.parts[s.part_a].conic, s),
                     c = plane_print(seg.parts[s.part_b].conic, s);
        EXPECT_LT(std::abs(a - c), 2e-3 * std::max(a, c)) << "seam " << si << ": " << a << " " << c;
    }
}

// A tip: on P (z = 0) seam A runs down the line y = −x to b1 = (0.02 t, −0.02 t), the short
// seam M runs across to b2 = (−0.02 t, −0.02 t) and seam B runs up the line y = x; Q, M's
// part and R are walls below P along them (x + y = 0, y = −0.02 t, x = y), and M's part meets
// Q and R along the seams T1 and T2 from b1 and b2 down to z = −1. With t = 1 A and B cross at
// the origin before they reach M: P's outline runs over itself round M (the unfolding would
// cut that loop off P, and M with it). Both ends of M move to the crossing, A and B end there,
// T1 and T2 start there, and M is left a point there. With t = −1 nothing crosses.
SeamGraph tip_graph(double t, double h) {
    const Vec3 b1(0.02 * t, -0.02 * t, 0), b2(-0.02 * t, -0.02 * t, 0);
    const Vec3 c1(-1, 1, 0), c2(1, 1, 0), d1 = b1 - Vec3::UnitZ(), d2 = b2 - Vec3::UnitZ();
    SeamGraph g;
    g.branches = {{b1, {0, 1, 2}, 0, 0.0}, {b2, {0, 2, 3}, 1, 0.0}, {c1, {0, 1}, 2, 0.0},
                  {c2, {0, 3}, 3, 0.0},    {d1, {1, 2}, 4, 0.0},    {d2, {2, 3}, 5, 0.0}};
    auto seam = [&](int a, int c, int start, int end, const std::vector<Vec3>& corners) {
        add_seam(g, a, c, start, end, corners, h);
    };
    seam(0, 1, 2, 0, {c1, b1});                            // 0: A, P–Q
    seam(0, 2, 0, 1, {b1, b2});                            // 1: M, P–M's part
    seam(0, 3, 1, 3, {b2, c2});                            // 2: B, P–R
    seam(0, -1, 3, 2, {c2, c1});                           // 3: P's border
    seam(1, 2, 4, 0, {d1, b1});                            // 4: T1, Q–M's part
    seam(1, -1, 2, 4, {c1, c1 - Vec3::UnitZ(), d1});       // 5: Q's border
    seam(2, 3, 5, 1, {d2, b2});                            // 6: T2, M's part–R
    seam(2, -1, 4, 5, {d1, d2});                           // 7: M's part's border
    seam(3, -1, 5, 3, {d2, c2 - Vec3::UnitZ(), c2});       // 8: R's border
    g.outlines = {one_loop({{0, false}, {1, false}, {2, false}, {3, false}}),
                  one_loop({{0, true}, {5, false}, {4, false}}),
                  one_loop({{1, true}, {4, true}, {7, false}, {6, false}}),
                  one_loop({{2, true}, {6, true}, {8, false}})};
    return g;
}

TEST(Seams, ATipWhereAPartsOutlineRunsOverItselfRoundAShortSeamIsContracted) {
    const double h = 0.005;
    Segmentation seg = plane_parts({{Vec3::UnitZ(), Vec3::Zero()},
                                    {Vec3(1, 1, 0).normalized(), Vec3::Zero()},
                                    {Vec3::UnitY(), Vec3(0, -0.02, 0)},
                                    {Vec3(1, -1, 0).normalized(), Vec3::Zero()}});
    const std::vector<std::vector<int>> vertex_parts = {{0, 1, 2}, {0, 2, 3}, {-1, 0, 1},
                                                        {-1, 0, 3}, {-1, 1, 2}, {-1, 2, 3}};
    SeamGraph g = tip_graph(1.0, h);
    ASSERT_EQ(check_seam_graph(g, 4), "");
    ASSERT_EQ(detail::move_tips(g, seg, vertex_parts, h), 1);
    EXPECT_EQ(check_seam_graph(g, 4), "");
    const Vec3 x = Vec3::Zero();  // where A and B cross
    for (int b : {0, 1}) EXPECT_LT((g.branches[b].position - x).norm(), 1e-12) << "branch " << b;
    EXPECT_EQ(g.seams[1].points, std::vector<Vec3>({g.branches[0].position, g.branches[0].position}));
    EXPECT_EQ(g.seams[0].points.back(), g.branches[0].position);
    EXPECT_EQ(g.seams[2].points.front(), g.branches[0].position);
    EXPECT_EQ(g.seams[4].points.back(), g.branches[0].position);
    EXPECT_EQ(g.seams[6].points.back(), g.branches[0].position);
    // A now stops at the crossing and B starts there: P's outline no longer crosses itself.
    for (const Vec3& p : g.seams[0].points) EXPECT_LE(p.x(), 1e-12);
    for (const Vec3& p : g.seams[2].points) EXPECT_GE(p.x(), -1e-12);
    EXPECT_FALSE(polylines_cross(on_xy(g.seams[0]), on_xy(g.seams[2])));
    // The other seams are as they were.
    const SeamGraph before = tip_graph(1.0, h);
    for (int si : {3, 5, 7, 8}) EXPECT_EQ(g.seams[si].points, before.seams[si].points) << si;

    // The same seams with M beyond the crossing: nothing crosses, nothing moves.
    SeamGraph open = tip_graph(-1.0, h);
    seg.parts[2].conic = Conic::plane(Vec3::UnitY(), Vec3(0, 0.02, 0));
    ASSERT_EQ(check_seam_graph(open, 4), "");
    EXPECT_EQ(detail::move_tips(open, seg, vertex_parts, h), 0);
    const SeamGraph open_before = tip_graph(-1.0, h);
    for (size_t si = 0; si < open.seams.size(); ++si)
        EXPECT_EQ(open.seams[si].points, open_before.seams[si].points) << si;
}

// The tip above where A and B both go to the same part Q, which meets M's part along one seam
// T from b2 round below to b1 (decimated-knight's parts 1, 3 and 5, armadillo's 11, 18 and
// 24): M's part is left touching P at the crossing, T running from there round and back.
TEST(Seams, ATipBetweenTwoSeamsWithTheSamePartIsContractedToo) {
    const double h = 0.005;
    const Vec3 b1(0.02, -0.02, 0), b2(-0.02, -0.02, 0), c1(-1, 1, 0), c2(1, 1, 0);
    const Vec3 z = Vec3::UnitZ();
    SeamGraph g;
    g.branches = {{b1, {0, 1, 2}, 0, 0.0},
                  {b2, {0, 1, 2}, 1, 0.0},
                  {c1, {0, 1}, 2, 0.0},
                  {c2, {0, 1}, 3, 0.0}};
    auto seam = [&](int a, int c, int start, int end, const std::vector<Vec3>& corners) {
        add_seam(g, a, c, start, end, corners, h);
    };
    seam(0, 1, 2, 0, {c1, b1});                   // 0: A, P–Q
    seam(0, 2, 0, 1, {b1, b2});                   // 1: M, P–M's part
    seam(0, 1, 1, 3, {b2, c2});                   // 2: B, P–Q
    seam(0, -1, 3, 2, {c2, c1});                  // 3: P's border
    seam(1, 2, 1, 0, {b2, b2 - z, b1 - z, b1});   // 4: T, Q–M's part
    seam(1, -1, 2, 3, {c1, c1 - z, c2 - z, c2});  // 5: Q's border
    g.outlines = {one_loop({{0, false}, {1, false}, {2, false}, {3, false}}),
                  one_loop({{0, true}, {5, false}, {2, true}, {4, false}}),
                  one_loop({{1, true}, {4, true}})};
    ASSERT_EQ(check_seam_graph(g, 3), "");
    const Segmentation seg = plane_parts({{Vec3::UnitZ(), Vec3::Zero()},
                                          {Vec3(1, 1, 0).normalized(), Vec3::Zero()},
                                          {Vec3::UnitY(), b2}});
    const std::vector<std::vector<int>> vertex_parts = {
        {0, 1, 2}, {0, 1, 2}, {-1, 0, 1}, {-1, 0, 1}};
    ASSERT_EQ(detail::move_tips(g, seg, vertex_parts, h), 1);
    EXPECT_EQ(check_seam_graph(g, 3), "");
    for (int b : {0, 1}) EXPECT_LT(g.branches[b].position.norm(), 1e-12) << "branch " << b;
    EXPECT_EQ(g.seams[1].points,
              std::vector<Vec3>({g.branches[0].position, g.branches[0].position}));
    EXPECT_EQ(g.seams[0].points.back(), g.branches[0].position);
    EXPECT_EQ(g.seams[2].points.front(), g.branches[0].position);
    EXPECT_EQ(g.seams[4].points.front(), g.branches[0].position);
    EXPECT_EQ(g.seams[4].points.back(), g.branches[0].position);
    EXPECT_FALSE(polylines_cross(on_xy(g.seams[0]), on_xy(g.seams[2])));
}

// The tip above and its mirror image across x + y = 1 on one part P: seam B runs up the line
// y = x from the first tip to the second, where a short seam M' (to the wall x = 1.02) and a
// seam A' (along x + y = 2, to the wall Q') cross B at (1, 1) as A does at the origin. Both
// tips are contracted, B taking part in both, one at each of its ends.
TEST(Seams, ASeamTakesPartInTipsAtBothItsEnds) {
    const double h = 0.005;
    const Vec3 b1(0.02, -0.02, 0), b2(-0.02, -0.02, 0), b2m(1.02, 1.02, 0), b1m(1.02, 0.98, 0);
    const Vec3 c1(-1, 1, 0), c1m(0, 2, 0), z = Vec3::UnitZ();
    SeamGraph g;
    g.branches = {{b1, {0, 1, 2}, 0, 0.0},  {b2, {0, 2, 3}, 1, 0.0},  {c1, {0, 1}, 2, 0.0},
                  {b2m, {0, 3, 4}, 3, 0.0}, {b1m, {0, 4, 5}, 4, 0.0}, {c1m, {0, 5}, 5, 0.0},
                  {b1 - z, {1, 2}, 6, 0.0}, {b2 - z, {2, 3}, 7, 0.0}, {b2m - z, {3, 4}, 8, 0.0},
                  {b1m - z, {4, 5}, 9, 0.0}};
    auto seam = [&](int a, int c, int start, int end, const std::vector<Vec3>& corners) {
        add_seam(g, a, c, start, end, corners, h);
    };
    seam(0, 1, 2, 0, {c1, b1});                  // 0: A, P–Q
    seam(0, 2, 0, 1, {b1, b2});                  // 1: M, P–M's part
    seam(0, 3, 1, 3, {b2, b2m});                 // 2: B, P–R
    seam(0, 4, 3, 4, {b2m, b1m});                // 3: M', P–M''s part
    seam(0, 5, 4, 5, {b1m, c1m});                // 4: A', P–Q'
    seam(0, -1, 5, 2, {c1m, c1});                // 5: P's border
    seam(1, 2, 6, 0, {b1 - z, b1});              // 6: T1
    seam(1, -1, 2, 6, {c1, c1 - z, b1 - z});     // 7: Q's border
    seam(2, 3, 7, 1, {b2 - z, b2});              // 8: T2
    seam(2, -1, 6, 7, {b1 - z, b2 - z});         // 9: M's part's border
    seam(3, -1, 7, 8, {b2 - z, b2m - z});        // 10: R's border
    seam(3, 4, 8, 3, {b2m - z, b2m});            // 11: T2'
    seam(4, -1, 8, 9, {b2m - z, b1m - z});       // 12: M''s part's border
    seam(4, 5, 9, 4, {b1m - z, b1m});            // 13: T1'
    seam(5, -1, 9, 5, {b1m - z, c1m - z, c1m});  // 14: Q''s border
    g.outlines = {
        one_loop({{0, false}, {1, false}, {2, false}, {3, false}, {4, false}, {5, false}}),
        one_loop({{0, true}, {7, false}, {6, false}}),
        one_loop({{1, true}, {6, true}, {9, false}, {8, false}}),
        one_loop({{2, true}, {8, true}, {10, false}, {11, false}}),
        one_loop({{3, true}, {11, true}, {12, false}, {13, false}}),
        one_loop({{4, true}, {13, true}, {14, false}})};
    ASSERT_EQ(check_seam_graph(g, 6), "");
    const Vec3 diagonal = Vec3(1, 1, 0).normalized(), across = Vec3(1, -1, 0).normalized();
    const Segmentation seg = plane_parts(
        {{Vec3::UnitZ(), Vec3::Zero()}, {diagonal, Vec3::Zero()}, {Vec3::UnitY(), b2},
         {across, Vec3::Zero()},        {Vec3::UnitX(), b2m},     {diagonal, Vec3(1, 1, 0)}});
    const std::vector<std::vector<int>> vertex_parts = {
        {0, 1, 2},  {0, 2, 3},  {-1, 0, 1}, {0, 3, 4},  {0, 4, 5},
        {-1, 0, 5}, {-1, 1, 2}, {-1, 2, 3}, {-1, 3, 4}, {-1, 4, 5}};

    ASSERT_EQ(detail::move_tips(g, seg, vertex_parts, h), 2);
    EXPECT_EQ(check_seam_graph(g, 6), "");
    const Vec3 first = Vec3::Zero(), second(1, 1, 0);  // where A and A' cross B
    for (int b : {0, 1})
        EXPECT_LT((g.branches[b].position - first).norm(), 1e-12) << "branch " << b;
    for (int b : {3, 4})
        EXPECT_LT((g.branches[b].position - second).norm(), 1e-12) << "branch " << b;
    EXPECT_EQ(g.seams[2].points.front(), g.branches[1].position);
    EXPECT_EQ(g.seams[2].points.back(), g.branches[3].position);
    for (int si : {1, 3})
        EXPECT_EQ(g.seams[si].points.front(), g.seams[si].points.back()) << "seam " << si;
}

// A seam between the planes z = 0 and x = 0 that loops over itself on z = 0 just past
// y = 0.25: the loop is cut out of the curve, which runs through the crossing point; the ends
// stay, and a loop longer than a tenth of the seam stays too.
TEST(Seams, ASmallLoopIsCutOutOfASeamThatCrossesItself) {
    const Conic p = Conic::plane(Vec3::UnitZ(), Vec3::Zero());
    const Conic q = Conic::plane(-Vec3::UnitX(), Vec3::Zero());
    const std::vector<Vec3> looped = {Vec3(0, 0, 0),         Vec3(0, 0.1, 0),  Vec3(0, 0.2, 0),
                                      Vec3(0, 0.3, 0),       Vec3(0.02, 0.25, 0),
                                      Vec3(-0.02, 0.25, 0), Vec3(0, 0.4, 0),  Vec3(0, 2, 0)};
    std::vector<Vec3> pts = looped;
    EXPECT_EQ(detail::cut_small_loops(p, &q, pts), 1);
    const std::vector<Vec3> expected = {Vec3(0, 0, 0),        Vec3(0, 0.1, 0), Vec3(0, 0.2, 0),
                                        Vec3(0, 0.25, 0),     Vec3(-0.02, 0.25, 0),
                                        Vec3(0, 0.4, 0),      Vec3(0, 2, 0)};
    ASSERT_EQ(pts.size(), expected.size());
    for (size_t k = 0; k < pts.size(); ++k) EXPECT_LT((pts[k] - expected[k]).norm(), 1e-12) << k;
    // The same loop (0.124 round) on a seam 0.37 long is more than 0.3 of it.
    std::vector<Vec3> shorter(looped.begin() + 2, looped.end() - 1);
    shorter.front() = Vec3(0, 0.18, 0);
    const std::vector<Vec3> kept = shorter;
    EXPECT_EQ(detail::cut_small_loops(p, &q, shorter), 0);
    EXPECT_EQ(shorter, kept);
}

// A seam on z = 0 that runs out along x = 0 to y = 2 and back down beside itself, zigzagging
// across its way out 200 times, then on to (3, 0, 0): every one of those small loops is cut
// (until session 21, 64 at most), and the curve no longer crosses itself.
TEST(Seams, EveryLoopIsCutOutOfASeamFoldedBackAlongItself) {
    const Conic p = Conic::plane(Vec3::UnitZ(), Vec3::Zero());
    const Conic q = Conic::plane(-Vec3::UnitX(), Vec3::Zero());
    std::vector<Vec3> pts;
    for (int k = 0; k <= 200; ++k) pts.emplace_back(0.0, 0.01 * k, 0.0);
    for (int k = 0; k < 200; ++k)
        pts.emplace_back(k % 2 == 0 ? 0.001 : -0.001, 1.995 - 0.01 * k, 0.0);
    pts.emplace_back(3.0, 0.0, 0.0);
    auto on_plane = [](const std::vector<Vec3>& c) {
        std::vector<Vec2> flat;
        for (const Vec3& x : c) flat.emplace_back(x.x(), x.y());
        return flat;
    };
    ASSERT_TRUE(find_crossing({on_plane(pts)}, false));
    const Vec3 first = pts.front(), last = pts.back();
    EXPECT_GT(detail::cut_small_loops(p, &q, pts), 64);
    EXPECT_FALSE(find_crossing({on_plane(pts)}, false));
    EXPECT_EQ(pts.front(), first);
    EXPECT_EQ(pts.back(), last);
}

// A curve at spacing 0.1 that runs from (0, 0, 0) out to (0, 1, 0), back down beside itself
// to (0.05, 0, 0), 0.05 from its start, and on to (6, 0, 0): the spike (2.0 of the curve's
// 8.0) goes, the curve runs from its start straight to where it came back. At its other end
// it comes back nowhere, and a spike longer than 0.3 of the curve stays.
TEST(Seams, ASpikeWhereASeamRunsOutFromItsEndAndBackIsCut) {
    const double h = 0.1;
    std::vector<Vec3> pts;
    for (int k = 0; k <= 10; ++k) pts.emplace_back(0.0, 0.1 * k, 0.0);
    for (int k = 9; k >= 0; --k) pts.emplace_back(0.05, 0.1 * k, 0.0);
    for (int k = 1; k <= 60; ++k) pts.emplace_back(0.05 + 0.1 * k - 0.05 * (k == 60), 0.0, 0.0);
    std::vector<Vec3> expected = {pts.front()};
    expected.insert(expected.end(), pts.begin() + 20, pts.end());
    std::vector<Vec3> cut = pts;
    EXPECT_EQ(detail::cut_end_spikes(cut, h), 1);
    EXPECT_EQ(cut, expected);
    EXPECT_EQ(detail::cut_end_spikes(cut, h), 0);
    // The same spike on a curve that runs on to (3.05, 0, 0) only (5.0 in all) is over 0.3 of it.
    std::vector<Vec3> short_tail(pts.begin(), pts.begin() + 51);
    const std::vector<Vec3> kept = short_tail;
    EXPECT_EQ(detail::cut_end_spikes(short_tail, h), 0);
    EXPECT_EQ(short_tail, kept);
}

// A curve from (0, 0, 0) to (1, 0, 0) at spacing 0.1 that hooks into its ends: two points
// within 0.01 of its start and one within 0.02 of its end. Those go, the ends and the rest
// stay; a curve of three points is left as it is.
TEST(Seams, ASeamsEndsAreStraightenedIntoItsBranchPoints) {
    std::vector<Vec3> pts = {Vec3(0, 0, 0), Vec3(0.004, -0.003, 0), Vec3(0.002, 0.006, 0)};
    for (int k = 1; k <= 9; ++k) pts.emplace_back(0.1 * k, 0.01 * std::sin(k), 0.0);
    pts.emplace_back(0.99, 0.015, 0.0);
    pts.emplace_back(1.0, 0.0, 0.0);
    std::vector<Vec3> expected = {pts.front()};
    expected.insert(expected.end(), pts.begin() + 3, pts.begin() + 12);
    expected.push_back(pts.back());
    EXPECT_EQ(detail::straighten_ends(pts, 0.05), 3);
    EXPECT_EQ(pts, expected);
    EXPECT_EQ(detail::straighten_ends(pts, 0.05), 0);
    std::vector<Vec3> three = {Vec3(0, 0, 0), Vec3(0.001, 0, 0), Vec3(1, 0, 0)};
    EXPECT_EQ(detail::straighten_ends(three, 0.05), 0);
    EXPECT_EQ(three.size(), 3u);
}

// The same corner at the mesh border: P (z = 0) and Q (x = 0) meet the border at the branch
// point, and P's seam with Q and P's border seam cross on P beside it. The branch point moves
// to the crossing, Q's border seam is extended to it on Q, and P's and Q's prints of their
// seam agree within 0.2 % (2.6 % with the loop cut off P).
TEST(Seams, TwoSeamsCrossingBesideABranchPointOnTheBorderMoveItToo) {
    const double h = 0.005;
    const Segmentation seg =
        plane_parts({{Vec3::UnitZ(), Vec3::Zero()}, {-Vec3::UnitX(), Vec3::Zero()}});
    const Vec3 b(-0.02, -0.02, 0.0);
    SeamGraph g;
    g.branches = {{b, {0, 1}, 0, 0.0},
                  {Vec3(1, 0, 0), {0}, 1, 0.0},
                  {Vec3(0, 1, 0), {0, 1}, 2, 0.0},
                  {Vec3(0, 0, -1), {1}, 3, 0.0}};
    auto seam = [&](int a, int c, int start, int end, const std::vector<Vec3>& corners) {
        add_seam(g, a, c, start, end, corners, h);
    };
    add_crossing_corner(g, b, -1, h);                                                // Q–P, P's border
    seam(1, -1, 3, 0, {Vec3(0, 0, -1), Vec3(0, 0, -0.03), b});                      // Q's border
    seam(0, -1, 1, 2, {Vec3(1, 0, 0), Vec3(1, 1, 0), Vec3(0, 1, 0)});
    seam(1, -1, 2, 3, {Vec3(0, 1, 0), Vec3(0, 1, -1), Vec3(0, 0, -1)});
    g.outlines = {one_loop({{1, false}, {3, false}, {0, true}}),
                  one_loop({{0, false}, {4, false}, {2, false}})};
    ASSERT_EQ(check_seam_graph(g, 2), "");
    auto print = [&](const Seam& s, int part) { return plane_print(seg.parts[part].conic, s); };
    EXPECT_GT(std::abs(print(g.seams[0], 1) - (print(g.seams[0], 0) - 0.0429)), 0.025);

    ASSERT_EQ(detail::remove_branch_lenses(g, seg, h, 1.0, 1e-13), 1);
    EXPECT_EQ(check_seam_graph(g, 2), "");
    const Vec3 crossing(0.06 / 7, 0.06 / 7, 0.0);
    EXPECT_LT((g.branches[0].position - crossing).norm(), 1e-9);
    EXPECT_EQ(g.seams[0].points.front(), g.branches[0].position);
    EXPECT_EQ(g.seams[1].points.front(), g.branches[0].position);
    EXPECT_EQ(g.seams[2].points.back(), g.branches[0].position);
    const double on_p = print(g.seams[0], 0), on_q = print(g.seams[0], 1);
    EXPECT_LT(std::abs(on_p - on_q), 2e-3 * std::max(on_p, on_q)) << on_p << " " << on_q;
    // Q's border seam runs on Q between its old end and the crossing.
    const std::vector<Vec3>& border = g.seams[2].points;
    const auto old_end = std::find(border.begin(), border.end(), b);
    ASSERT_NE(old_end, border.end());
    ASSERT_GT(border.end() - old_end, 2);
    for (auto x = old_end + 1; x + 1 < border.end(); ++x) EXPECT_LT(std::abs(x->x()), 1e-12);
    EXPECT_FALSE(find_crossing({on_xy(g.seams[0]), on_xy(g.seams[1])}, false).has_value());
}

// The corner above where P's border seam is one straight segment (two points: a straight
// edge of the mesh border, as truck.obj's parts 73 and 79 have) and P's seam with Q dips
// below it beside the branch point and crosses it. That is a lens like the others; until
// session 24 a seam of fewer than three points within reach was not looked along, and the
// unfolding cut the lens off P alone (truck's seams 228 and 240, 8 % apart).
TEST(Seams, ASeamCrossingAStraightBorderSeamBesideTheirBranchPointMovesItToo) {
    const double h = 0.005;
    const Segmentation seg =
        plane_parts({{Vec3::UnitZ(), Vec3::Zero()}, {-Vec3::UnitX(), Vec3::Zero()}});
    const Vec3 b(-0.02, -0.02, 0.0), end(1, 0, 0);
    SeamGraph g;
    g.branches = {{b, {0, 1}, 0, 0.0},
                  {end, {0}, 1, 0.0},
                  {Vec3(0, 1, 0), {0, 1}, 2, 0.0},
                  {Vec3(0, 0, -1), {1}, 3, 0.0}};
    auto seam = [&](int a, int c, int start, int stop, const std::vector<Vec3>& corners) {
        add_seam(g, a, c, start, stop, corners, h);
    };
    seam(1, 0, 0, 2, {b, Vec3(0.01, -0.03, 0), Vec3(0, 0.03, 0), Vec3(0, 1, 0)});  // 0: Q–P
    Seam border;  // 1: P's border, straight from b
    border.part_a = 0, border.part_b = -1, border.start = 0, border.end = 1;
    border.points = {b, end};
    g.seams.push_back(border);
    seam(1, -1, 3, 0, {Vec3(0, 0, -1), Vec3(0, 0, -0.03), b});  // 2: Q's border
    seam(0, -1, 1, 2, {end, Vec3(1, 1, 0), Vec3(0, 1, 0)});
    seam(1, -1, 2, 3, {Vec3(0, 1, 0), Vec3(0, 1, -1), Vec3(0, 0, -1)});
    g.outlines = {one_loop({{1, false}, {3, false}, {0, true}}),
                  one_loop({{0, false}, {4, false}, {2, false}})};
    ASSERT_EQ(check_seam_graph(g, 2), "");
    ASSERT_TRUE(polylines_cross(on_xy(g.seams[0]), on_xy(g.seams[1])));

    ASSERT_EQ(detail::remove_branch_lenses(g, seg, h, 1.0, 1e-13), 1);
    EXPECT_EQ(check_seam_graph(g, 2), "");
    // The branch point is where the two crossed: on the border line, and on the seam's leg
    // from (0.01, −0.03) up to (0, 0.03).
    const Vec2 x(g.branches[0].position.x(), g.branches[0].position.y());
    EXPECT_LT(std::abs(cross2(Vec2(1.02, 0.02), x - Vec2(-0.02, -0.02))), 1e-9);
    EXPECT_LT(std::abs(cross2(Vec2(-0.01, 0.06), x - Vec2(0.01, -0.03))), 1e-9);
    EXPECT_EQ(g.seams[0].points.front(), g.branches[0].position);
    EXPECT_EQ(g.seams[1].points.front(), g.branches[0].position);
    EXPECT_EQ(g.seams[2].points.back(), g.branches[0].position);
    EXPECT_FALSE(find_crossing({on_xy(g.seams[0]), on_xy(g.seams[1])}, false).has_value());
}

}  // namespace
}  // namespace papercraft
