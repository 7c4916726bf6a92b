// Meaningful components (SDF segmentation) and segmentation with fixed cuts: invariants on
// generated shapes, determinism, and what the shared meshes with limbs give.
#include <gtest/gtest.h>

#include <algorithm>

#include "papercraft/core/error.hpp"
#include "papercraft/core/geometry.hpp"
#include "papercraft/core/topology.hpp"
#include "papercraft/io/read_mesh.hpp"
#include "papercraft/preprocess/components.hpp"
#include "papercraft/preprocess/repair.hpp"
#include "papercraft/segment/constrained.hpp"
#include "support/shapes.hpp"
#include "support/test_paths.hpp"

namespace papercraft {
namespace {

// Every component non-empty and edge-connected; labels in range.
void expect_valid(const TriMesh& mesh, const ComponentsResult& r) {
    ASSERT_EQ(static_cast<int>(r.face_component.size()), mesh.num_faces());
    const MeshTopology topo(mesh);
    std::vector<int> count(r.num_components, 0);
    for (int c : r.face_component) {
        ASSERT_GE(c, 0);
        ASSERT_LT(c, r.num_components);
        ++count[c];
    }
    for (int c = 0; c < r.num_components; ++c) {
        EXPECT_GT(count[c], 0);
        const int seed = static_cast<int>(std::find(r.face_component.begin(), r.face_component.end(), c) -
                                          r.face_component.begin());
        std::vector<char> seen(mesh.num_faces(), 0);
        std::vector<int> stack = {seed};
        seen[seed] = 1;
        int reached = 0;
        while (!stack.empty()) {
            const int f = stack.back();
            stack.pop_back();
            ++reached;
            for (int g : topo.neighbors(f))
                if (g >= 0 && !seen[g] && r.face_component[g] == c) seen[g] = 1, stack.push_back(g);
        }
        EXPECT_EQ(reached, count[c]) << "component " << c << " is not connected";
    }
    double total = 0;
    for (double a : r.area_fraction) total += a;
    EXPECT_NEAR(total, 1.0, 1e-9);
}

TEST(Components, CylinderWithThinSpikeIsValidAndDeterministic) {
    // A thick cylinder topped by a long thin frustum: two very different diameters.
    const test::Shape s = test::cylinder_with_frustum(1.0, 2.0, 0.15, 3.0, {.n_around = 32, .n_along = 12});
    const ComponentsResult a = find_components(s.mesh);
    expect_valid(s.mesh, a);
    const ComponentsResult b = find_components(s.mesh);
    EXPECT_EQ(a.face_component, b.face_component);
    EXPECT_GE(a.num_components, 2) << a.message;
    // Asking for a count: the smallest pieces are merged until it is reached.
    const ComponentsResult one = find_components(s.mesh, {.count = 1});
    expect_valid(s.mesh, one);
    EXPECT_EQ(one.num_components, 1);
    const ComponentsResult two = find_components(s.mesh, {.count = 2});
    expect_valid(s.mesh, two);
    EXPECT_EQ(two.num_components, std::min(2, two.sdf_segments));
}

TEST(Components, BadOptions) {
    const test::Shape s = test::closed_box(Vec3(1, 1, 1), 2);
    EXPECT_THROW(find_components(s.mesh, {.count = 0}), InvalidOptionError);
    EXPECT_THROW(find_components(s.mesh, {.clusters = 1}), InvalidOptionError);
    EXPECT_THROW(find_components(TriMesh{}), InvalidInputError);
}

TEST(SegmentWithin, ComponentBoundariesAreFixedCuts) {
    // A box whose every side is one plane: with the faces labelled by x < 0.5 (a cut through
    // four sides), no part crosses the cut, so those four sides are two parts each.
    const test::Shape s = test::closed_box(Vec3(1, 1, 1), 6);
    const MeshTopology topo(s.mesh);
    std::vector<int> label(s.mesh.num_faces());
    for (int f = 0; f < s.mesh.num_faces(); ++f) label[f] = face_centroid(s.mesh, f).x() < 0.5 ? 0 : 1;
    const SegmentResult r = segment_within(s.mesh, topo, label, 2, {.max_error = 0.01});
    const Segmentation& seg = r.segmentation;
    EXPECT_EQ(check_segmentation(s.mesh, topo, seg, 0.01 * (1 + 1e-9)), "");
    EXPECT_EQ(seg.parts.size(), 10u);
    int last = -1;
    for (const Part& p : seg.parts) {
        const int l = label[p.faces.front()];
        for (int f : p.faces) EXPECT_EQ(label[f], l);
        EXPECT_GE(l, last);  // numbered by component
        last = l;
    }
    // Neighbours include the parts across the cut.
    int across = 0;
    for (size_t i = 0; i < seg.parts.size(); ++i)
        for (int j : seg.parts[i].neighbors) across += label[seg.parts[i].faces.front()] != label[seg.parts[j].faces.front()];
    EXPECT_GT(across, 0);
    const SegmentResult plain = segment(s.mesh, topo, {.max_error = 0.01});
    EXPECT_EQ(plain.segmentation.parts.size(), 6u);
}

TEST(SegmentWithin, OneLabelIsNoConstraint) {
    // One label over a mesh whose bounding box is not the sub-mesh's own scale still runs the
    // same segmentation as segment(): the bounds, absolute, are carried over unchanged (the
    // initial error included; it once fell back to a default 5x smaller than segment's).
    const test::Shape s = test::capped_cylinder(1.0, 3.0);
    const MeshTopology topo(s.mesh);
    const std::vector<int> one(s.mesh.num_faces(), 0);
    const SegmentResult within = segment_within(s.mesh, topo, one, 1, {.max_error = 0.02});
    const SegmentResult plain = segment(s.mesh, topo, {.max_error = 0.02});
    EXPECT_EQ(within.segmentation.face_part, plain.segmentation.face_part);
    EXPECT_EQ(within.levels, plain.levels);
}

TEST(Components, SharedMeshesWithLimbs) {
    PAPERCRAFT_REQUIRE_SHARED_MESHES();
    for (const char* name : {"hand_closed.obj", "spot_low_resolution.obj"}) {
        const RepairedMesh m = repair(read_mesh(test::shared_mesh(name)));
        const ComponentsResult r = find_components(m.mesh);
        expect_valid(m.mesh, r);
        RecordProperty(std::string(name) + "_components", r.num_components);
        // Limbs (fingers; legs, ears, horns) come out as components of their own.
        EXPECT_GE(r.num_components, 4) << name << ": " << r.message;
    }
}

}  // namespace
}  // namespace papercraft
