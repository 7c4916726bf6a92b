// The assembly order on generated shapes (ground-truth parts, seam lengths from the mesh edges
// between parts) and on small hand-made part graphs with known answers.
#include "papercraft/assembly/assembly.hpp"

#include <gtest/gtest.h>

#include <algorithm>
#include <map>
#include <set>

#include "papercraft/core/error.hpp"
#include "support/shapes.hpp"

namespace papercraft {
namespace {

// Parts and seams of a shape's ground truth: one seam per pair of parts sharing mesh edges,
// its length the total length of those edges.
AssemblyInput input_from(const test::Shape& s) {
    AssemblyInput in;
    const int np = static_cast<int>(s.parts.size());
    in.parts.resize(np);
    std::vector<double> area(np, 0.0);
    std::vector<Vec3> c(np, Vec3::Zero());
    std::map<std::pair<int, int>, int> edge_face;
    std::map<std::pair<int, int>, double> shared;
    for (int f = 0; f < s.mesh.num_faces(); ++f) {
        const Face& F = s.mesh.F[f];
        const Vec3 &a = s.mesh.V[F[0]], &b = s.mesh.V[F[1]], &d = s.mesh.V[F[2]];
        const double A = 0.5 * (b - a).cross(d - a).norm();
        const int p = s.face_part[f];
        area[p] += A;
        c[p] += A * (a + b + d) / 3.0;
        for (int k = 0; k < 3; ++k) {
            const int u = F[k], v = F[(k + 1) % 3];
            const std::pair<int, int> e{std::min(u, v), std::max(u, v)};
            const auto [it, fresh] = edge_face.emplace(e, f);
            if (fresh) continue;
            const int q = s.face_part[it->second];
            if (q != p)
                shared[{std::min(p, q), std::max(p, q)}] += (s.mesh.V[u] - s.mesh.V[v]).norm();
        }
    }
    for (int p = 0; p < np; ++p)
        in.parts[p] = {.id = p, .area = area[p], .centroid = c[p] / area[p]};
    int id = 0;
    for (const auto& [pq, len] : shared)
        in.seams.push_back({.id = id++, .part_a = pq.first, .part_b = pq.second, .length = len});
    return in;
}

// Every step after the first of its piece glues to an earlier part along a seam of the input;
// every part appears once; step numbers count from 1.
void expect_valid(const AssemblyInput& in, const AssemblyOrder& order) {
    ASSERT_EQ(order.steps.size(), in.parts.size());
    std::set<int> built;
    std::set<std::pair<int, int>> adjacent;
    for (const AssemblySeam& s : in.seams)
        if (s.part_b >= 0) {
            adjacent.insert({s.part_a, s.part_b});
            adjacent.insert({s.part_b, s.part_a});
        }
    for (size_t k = 0; k < order.steps.size(); ++k) {
        const AssemblyStep& st = order.steps[k];
        EXPECT_EQ(st.step, static_cast<int>(k) + 1);
        EXPECT_EQ(order.step_of(st.part), st.step);
        EXPECT_TRUE(built.insert(st.part).second) << "part " << st.part << " twice";
        if (k == 0) {
            EXPECT_TRUE(st.starts_piece);
        }
        if (st.starts_piece) {
            EXPECT_TRUE(st.glue_to.empty());
            continue;
        }
        ASSERT_FALSE(st.glue_to.empty()) << "step " << st.step << " glues to nothing";
        EXPECT_FALSE(st.seams.empty());
        EXPECT_GT(st.glued_length, 0.0);
        for (int q : st.glue_to) {
            EXPECT_TRUE(adjacent.count({st.part, q})) << st.part << " and " << q;
            EXPECT_LT(order.step_of(q), st.step) << "part " << q << " is not built yet";
        }
    }
}

std::vector<int> parts_in_order(const AssemblyOrder& o) {
    std::vector<int> v;
    for (const AssemblyStep& s : o.steps) v.push_back(s.part);
    return v;
}

TEST(Assembly, CappedCylinderStartsFromTheSideThenTheCaps) {
    const test::Shape s = test::capped_cylinder(1.0, 3.0);
    const AssemblyInput in = input_from(s);
    ASSERT_EQ(in.parts.size(), 3u);  // bottom disc, side, top disc
    const AssemblyOrder o = plan_assembly(in);
    expect_valid(in, o);
    // The side first; the two discs tie up to rounding (same area, same seam length).
    EXPECT_EQ(o.steps[0].part, 1);
    EXPECT_EQ(o.steps[1].glue_to, (std::vector<int>{1}));
    EXPECT_EQ(o.steps[2].glue_to, (std::vector<int>{1}));
    EXPECT_EQ(o.pieces, 1);
    EXPECT_FALSE(o.steps[2].closes);  // a cap has one neighbour: not a ring closer
}

TEST(Assembly, EveryStepGluesToAnEarlierPartOnGeneratedShapes) {
    const std::vector<test::Shape> shapes = {
        test::closed_box(Vec3(2.0, 1.0, 1.5), 4),
        test::cone_with_base(1.0, 2.0),
        test::cylinder_with_frustum(1.0, 2.0, 0.5, 1.0),
        test::capped_cylinder(0.5, 4.0),
    };
    for (const test::Shape& s : shapes) {
        const AssemblyInput in = input_from(s);
        const AssemblyOrder o = plan_assembly(in);
        expect_valid(in, o);
        EXPECT_EQ(o.pieces, 1);
    }
}

TEST(Assembly, BoxStartsOnALargestFaceAndClosesWithItsOpposite) {
    const AssemblyInput in = input_from(test::closed_box(Vec3(2.0, 1.0, 1.5), 4));
    ASSERT_EQ(in.parts.size(), 6u);
    const AssemblyOrder o = plan_assembly(in);
    double largest = 0.0;
    for (const AssemblyPart& p : in.parts) largest = std::max(largest, p.area);
    EXPECT_NEAR(in.parts[o.steps[0].part].area, largest, 1e-9);
    // The last face has its four neighbours built: it closes the box.
    EXPECT_TRUE(o.steps.back().closes);
    EXPECT_EQ(o.steps.back().glue_to.size(), 4u);
}

TEST(Assembly, SameOrderWhateverThePartOrderAndOnEveryRun) {
    const AssemblyInput in = input_from(test::cylinder_with_frustum(1.0, 2.0, 0.5, 1.0));
    const std::vector<int> first = parts_in_order(plan_assembly(in));
    EXPECT_EQ(parts_in_order(plan_assembly(in)), first);
    AssemblyInput reversed = in;
    std::reverse(reversed.parts.begin(), reversed.parts.end());
    EXPECT_EQ(parts_in_order(plan_assembly(reversed)), first);
}

// A ring of four equal parts 0-1-2-3-0 and part 4 hanging on 2 by a shorter seam.
AssemblyInput ring_with_tail(double tail_area) {
    AssemblyInput in;
    const Vec3 c[5] = {{0, 0, 0}, {1, 0, 0}, {1, 1, 0}, {0, 1, 0}, {2, 1, 0}};
    for (int p = 0; p < 5; ++p)
        in.parts.push_back({.id = p, .area = p == 4 ? tail_area : 1.0, .centroid = c[p]});
    const int pairs[5][2] = {{0, 1}, {1, 2}, {2, 3}, {3, 0}, {2, 4}};
    for (int s = 0; s < 5; ++s)
        in.seams.push_back(
            {.id = s, .part_a = pairs[s][0], .part_b = pairs[s][1], .length = s == 4 ? 0.5 : 1.0});
    in.seams.push_back({.id = 5, .part_a = 1, .part_b = -1, .length = 3.0});  // border: ignored
    return in;
}

TEST(Assembly, RingClosingPartsAndSmallPartsComeLast) {
    // The tail's centroid far off puts the area-weighted centre (−0.2, −0.2) nearest part 0.
    AssemblyInput in = ring_with_tail(1.0);
    in.parts[4].centroid = Vec3(-3, -3, 0);
    const AssemblyOrder o = plan_assembly(in);
    expect_valid(in, o);
    // 0; then 1 and 3 tie (length 1, area 1): 1; then 2 (length 1, not closing: 4 is unbuilt)
    // and 3 (length 1) tie: 2; now 3 would close the ring (both neighbours built): held back
    // behind 4 although 4's seam is shorter.
    EXPECT_EQ(parts_in_order(o), (std::vector<int>{0, 1, 2, 4, 3}));
    EXPECT_TRUE(o.steps[4].closes);
    EXPECT_EQ(o.steps[4].glue_to, (std::vector<int>{0, 2}));
    EXPECT_EQ(o.steps[4].seams, (std::vector<int>{2, 3}));
    EXPECT_DOUBLE_EQ(o.steps[4].glued_length, 2.0);

    // A small tail is held back too; between two held-back parts the longer seam goes first.
    AssemblyInput small = ring_with_tail(0.001);
    small.parts[4].centroid = Vec3(-3, -3, 0);
    EXPECT_EQ(parts_in_order(plan_assembly(small)), (std::vector<int>{0, 1, 2, 3, 4}));
}

TEST(Assembly, SeparatePiecesAreBuiltOneAfterTheOther) {
    AssemblyInput in;
    // Piece A: parts 0-1 (areas 1, 2); piece B: parts 2-3-4 (areas 3, 1, 1), 5 alone (area 0.5).
    const double area[6] = {1, 2, 3, 1, 1, 0.5};
    for (int p = 0; p < 6; ++p)
        in.parts.push_back({.id = p, .area = area[p], .centroid = Vec3(p, 0, 0)});
    in.seams = {{.id = 0, .part_a = 0, .part_b = 1, .length = 1},
                {.id = 1, .part_a = 2, .part_b = 3, .length = 1},
                {.id = 2, .part_a = 3, .part_b = 4, .length = 1}};
    const AssemblyOrder o = plan_assembly(in);
    expect_valid(in, o);
    EXPECT_EQ(o.pieces, 3);
    EXPECT_EQ(parts_in_order(o), (std::vector<int>{2, 3, 4, 1, 0, 5}));
    EXPECT_TRUE(o.steps[0].starts_piece);
    EXPECT_TRUE(o.steps[3].starts_piece);
    EXPECT_TRUE(o.steps[5].starts_piece);
}

TEST(Assembly, RejectsInconsistentInput) {
    AssemblyInput dup;
    dup.parts = {{.id = 0, .area = 1}, {.id = 0, .area = 1}};
    EXPECT_THROW(plan_assembly(dup), InvalidInputError);
    AssemblyInput unknown;
    unknown.parts = {{.id = 0, .area = 1}};
    unknown.seams = {{.id = 0, .part_a = 0, .part_b = 7, .length = 1}};
    EXPECT_THROW(plan_assembly(unknown), InvalidInputError);
    EXPECT_THROW(plan_assembly({}, {.small_part = 1.5}), InvalidOptionError);
    EXPECT_TRUE(plan_assembly({}).steps.empty());
}

}  // namespace
}  // namespace papercraft
