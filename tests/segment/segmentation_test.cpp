// Known answers on generated shapes (issue: "a finely triangulated box gives exactly 6 planes"
// etc.), the invariants, determinism and thread independence.
#include "papercraft/segment/segmentation.hpp"

#include "papercraft/segment/constrained.hpp"

#include <gtest/gtest.h>
#include <tbb/global_control.h>

#include <cmath>
#include <map>
#include <numbers>

#include "papercraft/core/geometry.hpp"
#include "support/shapes.hpp"

namespace papercraft {
namespace {

using test::Shape;

std::map<SurfaceKind, int> kinds(const Segmentation& seg) {
    std::map<SurfaceKind, int> k;
    for (const Part& p : seg.parts) ++k[p.kind];
    return k;
}

SegmentResult run(const Shape& s, double max_error = 0.01) {
    const MeshTopology topo(s.mesh);
    SegmentResult r = segment(s.mesh, topo, {.max_error = max_error});
    const std::string problem = check_segmentation(s.mesh, topo, r.segmentation, max_error * s.size());
    EXPECT_TRUE(problem.empty()) << problem;
    return r;
}

double angle_between_axes(const Vec3& a, const Vec3& b) {
    return std::acos(std::min(1.0, std::abs(a.normalized().dot(b.normalized()))));
}

TEST(Segmentation, BoxGivesSixPlanes) {
    const Shape box = test::closed_box(Vec3(1.0, 0.7, 0.4), 12);
    const SegmentResult r = run(box);
    ASSERT_EQ(r.segmentation.parts.size(), 6u);
    EXPECT_EQ(kinds(r.segmentation)[SurfaceKind::Plane], 6);
    for (const Part& p : r.segmentation.parts) {
        EXPECT_LT(p.max_error, 1e-9);
        EXPECT_EQ(p.neighbors.size(), 4u);
    }
}

TEST(Segmentation, CappedCylinderGivesTwoPlanesAndACylinder) {
    const Shape s = test::capped_cylinder(0.5, 2.0, {.n_around = 48, .n_along = 16, .n_radial = 6});
    const SegmentResult r = run(s);
    ASSERT_EQ(r.segmentation.parts.size(), 3u);
    auto k = kinds(r.segmentation);
    EXPECT_EQ(k[SurfaceKind::Plane], 2);
    ASSERT_EQ(k[SurfaceKind::Cylinder], 1);
    for (const Part& p : r.segmentation.parts) {
        if (p.kind != SurfaceKind::Cylinder) continue;
        EXPECT_NEAR(p.conic.radius(), 0.5, 0.5 * 0.01);
        EXPECT_LT(angle_between_axes(p.conic.axis, s.parts[1].axis), 0.5 * std::numbers::pi / 180);
    }
}

TEST(Segmentation, ConeWithBaseGivesAConeAndAPlane) {
    const Shape s = test::cone_with_base(0.6, 1.2, {.n_around = 48, .n_along = 16, .n_radial = 6});
    const SegmentResult r = run(s);
    ASSERT_EQ(r.segmentation.parts.size(), 2u);
    auto k = kinds(r.segmentation);
    EXPECT_EQ(k[SurfaceKind::Plane], 1);
    ASSERT_EQ(k[SurfaceKind::Cone], 1);
    for (const Part& p : r.segmentation.parts) {
        if (p.kind != SurfaceKind::Cone) continue;
        EXPECT_NEAR(p.conic.half_angle(), std::atan2(0.6, 1.2), 0.01 * std::atan2(0.6, 1.2));
        ASSERT_TRUE(p.conic.apex().has_value());
        EXPECT_LT((*p.conic.apex() - *s.parts[1].apex()).norm(), 0.01 * 1.2);
    }
}

TEST(Segmentation, CylinderWithFrustumGivesFourParts) {
    const Shape s = test::cylinder_with_frustum(0.5, 1.0, 0.25, 0.6,
                                                {.n_around = 48, .n_along = 12, .n_radial = 6});
    const SegmentResult r = run(s);
    ASSERT_EQ(r.segmentation.parts.size(), 4u);
    auto k = kinds(r.segmentation);
    EXPECT_EQ(k[SurfaceKind::Plane], 2);
    EXPECT_EQ(k[SurfaceKind::Cylinder], 1);
    EXPECT_EQ(k[SurfaceKind::Cone], 1);
}

TEST(Segmentation, OpenHalfCylinderIsOneCylinder) {
    const Shape s = test::half_cylinder(1.0, 3.0, 32, 16);
    const SegmentResult r = run(s);
    ASSERT_EQ(r.segmentation.parts.size(), 1u);
    const Part& p = r.segmentation.parts[0];
    EXPECT_EQ(p.kind, SurfaceKind::Cylinder);
    EXPECT_NEAR(p.conic.radius(), 1.0, 0.01);
}

TEST(Segmentation, SplitPartGivesTwoConnectedHalvesOnItsSurface) {
    // The open half-cylinder is one part, 3 long (32 × 16 grid): split, it becomes two parts
    // on the same cylinder, grown from two far corners, each about half of it, neighbours.
    const Shape s = test::half_cylinder(1.0, 3.0, 32, 16);
    const MeshTopology topo(s.mesh);
    Segmentation seg = run(s).segmentation;
    ASSERT_EQ(seg.parts.size(), 1u);
    const Conic conic = seg.parts[0].conic;
    ASSERT_TRUE(split_part(s.mesh, topo, seg, 0));
    ASSERT_EQ(seg.parts.size(), 2u);
    const std::string problem = check_segmentation(s.mesh, topo, seg, 0.01 * s.size());
    EXPECT_TRUE(problem.empty()) << problem;
    const double total = seg.parts[0].area + seg.parts[1].area;
    EXPECT_NEAR(total, std::numbers::pi * 3.0, 0.02);
    for (int p = 0; p < 2; ++p) {
        const Part& part = seg.parts[p];
        EXPECT_EQ(part.conic.axis, conic.axis);
        EXPECT_EQ(part.kind, SurfaceKind::Cylinder);
        EXPECT_NEAR(part.area / total, 0.5, 0.1) << p;
        EXPECT_EQ(part.neighbors, std::vector<int>{1 - p});
        EXPECT_LT(part.max_error, 0.01 * s.size());
    }
    // Parts stay ordered by smallest face; a part of one face is not split.
    EXPECT_LT(seg.parts[0].faces.front(), seg.parts[1].faces.front());
    Segmentation one;
    one.face_part.assign(s.mesh.F.size(), 0);
    one.parts.resize(1);
    one.parts[0].faces = {0};
    EXPECT_FALSE(split_part(s.mesh, topo, one, 0));
}

TEST(Segmentation, AbsorbedPartGoesIntoTheNeighbourSharingMostEdges) {
    // The closed box's six planes; one face inside a side made a part of its own (as the seams
    // can squeeze a part to nothing), then merged again: it goes back into its side, whose
    // plane stays, and the parts are as before.
    const Shape box = test::closed_box(Vec3(1.0, 1.0, 1.0), 8);
    const MeshTopology topo(box.mesh);
    const Segmentation six = run(box).segmentation;
    ASSERT_EQ(six.parts.size(), 6u);
    int inner = -1;
    for (int f : six.parts[2].faces) {
        bool all = true;
        for (int g : topo.neighbors(f)) all = all && g >= 0 && six.face_part[g] == 2;
        if (all && f != six.parts[2].faces.front()) {
            inner = f;
            break;
        }
    }
    ASSERT_GE(inner, 0);
    Segmentation seg = six;
    const std::vector<int> alone = {inner};
    ASSERT_TRUE(split_part(box.mesh, topo, seg, 2, &alone));
    ASSERT_EQ(seg.parts.size(), 7u);
    // Within a bound no surface keeps (negative), it stays.
    Segmentation kept = seg;
    EXPECT_EQ(absorb_parts(box.mesh, topo, kept, {inner}, -1.0), std::optional<int>(0));
    EXPECT_EQ(kept.parts.size(), 7u);
    const std::optional<int> merged = absorb_parts(box.mesh, topo, seg, {inner}, 0.01);
    ASSERT_TRUE(merged);
    EXPECT_EQ(*merged, 1);
    ASSERT_EQ(seg.parts.size(), 6u);
    EXPECT_EQ(seg.face_part, six.face_part);
    for (size_t p = 0; p < 6; ++p) {
        EXPECT_EQ(seg.parts[p].faces, six.parts[p].faces) << p;
        EXPECT_EQ(seg.parts[p].neighbors, six.parts[p].neighbors) << p;
        EXPECT_EQ(seg.parts[p].conic.axis, six.parts[p].conic.axis) << p;
    }
    EXPECT_TRUE(check_segmentation(box.mesh, topo, seg, 0.01 * box.size()).empty());
    // Five sides named at once: each may only go into the one side kept, which would then be
    // the whole closed box, with no edge to cut along. None is merged.
    std::vector<int> five;
    for (size_t p = 1; p < 6; ++p) five.push_back(six.parts[p].faces.front());
    Segmentation again = six;
    EXPECT_EQ(absorb_parts(box.mesh, topo, again, five, 1.0), std::optional<int>(0));
    EXPECT_EQ(again.face_part, six.face_part);
}

TEST(Segmentation, SplitHalvesAlongAValueCutsStraightWhereBothSidesHold) {
    // The half-cylinder (axis z, angles 0 … π from +x through +y) cut by the faces' height: the
    // faces above the area-weighted median height, a straight cut into two halves.
    const Shape s = test::half_cylinder(1.0, 3.0, 32, 16);
    const MeshTopology topo(s.mesh);
    Segmentation seg = run(s).segmentation;
    ASSERT_EQ(seg.parts.size(), 1u);
    std::vector<double> height(s.mesh.F.size()), across(s.mesh.F.size());
    for (int f = 0; f < s.mesh.num_faces(); ++f) {
        height[f] = face_centroid(s.mesh, f).z();
        across[f] = std::abs(face_centroid(s.mesh, f).x());
    }
    const std::vector<int> upper = split_halves(s.mesh, topo, seg, 0, &height);
    ASSERT_FALSE(upper.empty());
    double upper_area = 0.0, lowest_upper = 1e9, highest_lower = -1e9;
    for (int f = 0; f < s.mesh.num_faces(); ++f) {
        const bool in = std::binary_search(upper.begin(), upper.end(), f);
        if (in) upper_area += face_area(s.mesh, f), lowest_upper = std::min(lowest_upper, height[f]);
        else highest_lower = std::max(highest_lower, height[f]);
    }
    EXPECT_NEAR(upper_area / seg.parts[0].area, 0.5, 0.05);
    EXPECT_LE(highest_lower, lowest_upper);  // straight across
    // By |x| the upper side would be the two ends of the arc, apart: the halves are grown
    // instead, and both are connected.
    const std::vector<int> grown = split_halves(s.mesh, topo, seg, 0, &across);
    ASSERT_FALSE(grown.empty());
    Segmentation two = seg;
    ASSERT_TRUE(split_part(s.mesh, topo, two, 0, &grown));
    const std::string problem = check_segmentation(s.mesh, topo, two, 0.01 * s.size());
    EXPECT_TRUE(problem.empty()) << problem;
}

TEST(Segmentation, TargetPartCountStopsMerging) {
    // A capped cylinder starts as many planar strips; asking for 5 parts stops the merging there.
    const Shape s = test::capped_cylinder(0.5, 2.0, {.n_around = 48, .n_along = 16, .n_radial = 6});
    const MeshTopology topo(s.mesh);
    const SegmentResult r = segment(s.mesh, topo, {.max_error = 0.01, .target_parts = 5});
    EXPECT_EQ(r.segmentation.parts.size(), 5u);
    EXPECT_EQ(r.status, SegmentStatus::Ok);
    EXPECT_TRUE(check_segmentation(s.mesh, topo, r.segmentation, 0.01 * s.size()).empty());
    // Fewer parts than the bound allows: the bound wins and the result says so.
    const Shape box = test::closed_box(Vec3(1.0, 1.0, 1.0), 8);
    const MeshTopology box_topo(box.mesh);
    const SegmentResult t = segment(box.mesh, box_topo, {.max_error = 0.01, .target_parts = 3});
    EXPECT_EQ(t.segmentation.parts.size(), 6u);
    EXPECT_EQ(t.status, SegmentStatus::TargetNotReached);
    EXPECT_FALSE(t.message.empty());
}

TEST(Segmentation, ClosedComponentIsNeverOnePart) {
    // A coarse closed cylinder fits one cylinder within a loose bound, but one part could not
    // be unrolled: at least two parts remain.
    const Shape s = test::capped_cylinder(0.5, 4.0, {.n_around = 12, .n_along = 2, .n_radial = 1});
    const SegmentResult r = run(s, 0.5);
    EXPECT_GE(r.segmentation.parts.size(), 2u);
}

TEST(Segmentation, DeterministicAndIndependentOfThreads) {
    Shape s = test::cylinder_with_frustum(0.5, 1.0, 0.25, 0.6, {.n_around = 32, .n_along = 8});
    test::add_noise(s, {.amplitude = 0.002});
    const MeshTopology topo(s.mesh);
    auto run_with = [&](int threads) {
        tbb::global_control limit(tbb::global_control::max_allowed_parallelism, threads);
        return segment(s.mesh, topo, {.max_error = 0.02}).segmentation;
    };
    const Segmentation a = run_with(1), b = run_with(2), c = run_with(2);
    ASSERT_EQ(a.face_part, b.face_part);
    ASSERT_EQ(b.face_part, c.face_part);
    ASSERT_EQ(a.parts.size(), b.parts.size());
    for (size_t i = 0; i < a.parts.size(); ++i) {
        EXPECT_EQ(a.parts[i].conic.axis, b.parts[i].conic.axis);
        EXPECT_EQ(a.parts[i].conic.offset, b.parts[i].conic.offset);
        EXPECT_EQ(a.parts[i].conic.angle, b.parts[i].conic.angle);
    }
}

}  // namespace
}  // namespace papercraft
