// Unfolding oracles on generated shapes: the half-cylinder rolls out to a 3 × π rectangle, a
// full cone to a sector of angle 2π·sinα, seams have equal flat lengths on both sides, and
// every paper-model triangle keeps its flat edge lengths.
#include "papercraft/unfold/unfold.hpp"

#include <gtest/gtest.h>

#include <algorithm>
#include <array>
#include <cmath>
#include <numbers>

#include "papercraft/core/error.hpp"
#include "papercraft/core/geometry.hpp"
#include "papercraft/core/topology.hpp"
#include "papercraft/seams/refine.hpp"
#include "papercraft/segment/constrained.hpp"
#include "papercraft/unfold/triangulate.hpp"
#include "support/shapes.hpp"

namespace papercraft {
namespace {

struct Kit {
    test::Shape shape;
    Segmentation seg;
    SeamResult seams;
    UnfoldResult flat;
};

Kit make(test::Shape shape) {
    const MeshTopology topo(shape.mesh);
    Segmentation seg = segment(shape.mesh, topo, {.max_error = 0.01}).segmentation;
    seg = refine_boundaries(shape.mesh, topo, seg).segmentation;
    SeamResult seams = extract_seams(shape.mesh, topo, seg);
    UnfoldResult flat = unfold(shape.mesh, seg, seams.graph);
    return {std::move(shape), std::move(seg), std::move(seams), std::move(flat)};
}

// Length of a piece of a flat part along its loop.
double flat_piece_length(const FlatPart& p, const FlatSeamPiece& piece) {
    const std::vector<Vec2>& loop = p.loops[piece.loop];
    double len = 0.0;
    for (int k = 0; k + 1 < piece.count; ++k)
        len += (loop[(piece.begin + k + 1) % loop.size()] - loop[(piece.begin + k) % loop.size()])
                   .norm();
    return len;
}

// The whole mesh as one part on the given cylinder, its seams and its unfolding.
UnfoldResult unfold_as_one_cylinder(const TriMesh& mesh, const Conic& cylinder) {
    const MeshTopology topo(mesh);
    Segmentation seg;
    seg.face_part.assign(mesh.num_faces(), 0);
    seg.parts.resize(1);
    for (int f = 0; f < mesh.num_faces(); ++f) seg.parts[0].faces.push_back(f);
    seg.parts[0].conic = cylinder;
    seg.parts[0].kind = SurfaceKind::Cylinder;
    measure_part(mesh, seg.parts[0]);
    return unfold(mesh, seg, extract_seams(mesh, topo, seg).graph);
}

TEST(Unfold, ACachedPartIsThePartDevelopedAgain) {
    // A noisy box with one face split on its plane between two unfoldings sharing a cache: the
    // parts whose faces, surface and seams did not change come from the cache, renumbered, and
    // the whole result is the same as unfolding without it.
    test::Shape shape = test::closed_box(Vec3(1.0, 0.7, 0.4), 10);
    test::add_noise(shape, {.amplitude = 0.001});
    const MeshTopology topo(shape.mesh);
    Segmentation seg = segment(shape.mesh, topo, {.max_error = 0.02}).segmentation;
    ASSERT_EQ(seg.parts.size(), 6u);
    SeamCache curves;
    UnfoldCache cache;
    unfold(shape.mesh, seg, extract_seams(shape.mesh, topo, seg, {.cache = &curves}).graph,
           {.cache = &cache});
    EXPECT_EQ(cache.size(), 6u);
    int largest = 0;
    for (size_t p = 0; p < seg.parts.size(); ++p)
        if (seg.parts[p].faces.size() > seg.parts[largest].faces.size()) largest = static_cast<int>(p);
    ASSERT_TRUE(split_part(shape.mesh, topo, seg, largest));
    const SeamGraph graph = extract_seams(shape.mesh, topo, seg, {.cache = &curves}).graph;
    const UnfoldResult cached = unfold(shape.mesh, seg, graph, {.cache = &cache});
    const UnfoldResult plain = unfold(shape.mesh, seg, graph);
    // The two halves and their four neighbours changed; the face opposite did not.
    EXPECT_GT(cache.size(), 6u);
    EXPECT_LT(cache.size(), 6u + 7u);
    ASSERT_EQ(cached.parts.size(), plain.parts.size());
    for (size_t p = 0; p < plain.parts.size(); ++p) {
        const FlatPart &a = cached.parts[p], &b = plain.parts[p];
        EXPECT_EQ(a.part, b.part);
        EXPECT_EQ(a.loops, b.loops) << "part " << p;
        ASSERT_EQ(a.pieces.size(), b.pieces.size()) << "part " << p;
        for (size_t k = 0; k < a.pieces.size(); ++k) {
            EXPECT_EQ(a.pieces[k].seam, b.pieces[k].seam) << "part " << p << " piece " << k;
            EXPECT_EQ(a.pieces[k].begin, b.pieces[k].begin);
            EXPECT_EQ(a.pieces[k].count, b.pieces[k].count);
        }
    }
    EXPECT_EQ(cached.model.mesh.V, plain.model.mesh.V);
    EXPECT_EQ(cached.model.mesh.F, plain.model.mesh.F);
    EXPECT_EQ(cached.model.face_part, plain.model.face_part);
    EXPECT_EQ(cached.seam_lengths, plain.seam_lengths);
}

TEST(Unfold, HalfCylinderIsAThreeByPiRectangle) {
    const Kit k = make(test::half_cylinder(1.0, 3.0, 48, 16));
    ASSERT_EQ(k.flat.parts.size(), 1u);
    const FlatPart& p = k.flat.parts[0];
    EXPECT_FALSE(p.overlaps);
    EXPECT_NEAR(p.area, 3.0 * M_PI, 1e-3 * 3.0 * M_PI);
    Vec2 lo = p.loops[0][0], hi = lo;
    for (const Vec2& q : p.loops[0]) lo = lo.cwiseMin(q), hi = hi.cwiseMax(q);
    const Vec2 size = hi - lo;
    EXPECT_NEAR(std::max(size.x(), size.y()), M_PI, 1e-3);
    EXPECT_NEAR(std::min(size.x(), size.y()), 3.0, 1e-3);
    EXPECT_LT(k.flat.model.max_edge_change, 1e-3);
}

TEST(Unfold, HelicalStripGoingMoreThanATurnRollsOut) {
    // A strip 0.5 wide wound 1.25 times round a cylinder of radius 1 (pitch 0.25·2π, so its
    // turns do not touch): its one loop goes more than a turn round the axis and back. It
    // unrolls to a parallelogram 2.5π long and 0.5 high, and rolls back onto the strip.
    test::Shape shape;
    constexpr int kAlong = 120, kAcross = 4;
    const double turns = 1.25;
    for (int i = 0; i <= kAlong; ++i)
        for (int j = 0; j <= kAcross; ++j) {
            const double phi = 2.0 * M_PI * turns * i / kAlong;
            shape.mesh.V.emplace_back(std::cos(phi), std::sin(phi), 0.25 * phi + 0.5 * j / kAcross);
        }
    auto id = [&](int i, int j) { return i * (kAcross + 1) + j; };
    for (int i = 0; i < kAlong; ++i)
        for (int j = 0; j < kAcross; ++j) {
            shape.mesh.F.push_back({id(i, j), id(i + 1, j), id(i + 1, j + 1)});
            shape.mesh.F.push_back({id(i, j), id(i + 1, j + 1), id(i, j + 1)});
        }
    const Kit k = make(std::move(shape));
    ASSERT_EQ(k.flat.parts.size(), 1u);
    ASSERT_EQ(k.seg.parts[0].kind, SurfaceKind::Cylinder);
    const FlatPart& p = k.flat.parts[0];
    EXPECT_FALSE(p.overlaps) << p.overlap_reason;
    EXPECT_FALSE(p.ring_cut);
    EXPECT_NEAR(std::abs(p.area), 2.0 * M_PI * turns * 0.5, 0.01);
    EXPECT_LT(k.flat.model.max_edge_change, 1e-3);
    // The paper model lies on the strip: every vertex within the chord error of the cylinder.
    for (const Vec3& v : k.flat.model.mesh.V) EXPECT_NEAR(std::hypot(v.x(), v.y()), 1.0, 1e-3);
}

TEST(Unfold, TubeClosedAtOneEndIsCutOpenWithAFreeEdge) {
    // A cylinder of radius 0.5 and length 2 with its top disc but no bottom, taken as one part
    // on the cylinder: its one loop (the open rim) winds round the axis and no apex closes it.
    // It is cut open along a generator and runs on to its far end, where a free edge (seam −1,
    // no twin) closes the outline: a 2π·0.5 × 2 rectangle; the closed end is left out.
    const test::Shape closed =
        test::capped_cylinder(0.5, 2.0, {.n_around = 48, .n_along = 16, .n_radial = 4});
    const Conic cylinder = closed.parts[1];
    ASSERT_EQ(cylinder.kind(), SurfaceKind::Cylinder);
    TriMesh mesh;
    mesh.V = closed.mesh.V;
    for (int f = 0; f < closed.mesh.num_faces(); ++f)
        if (closed.face_part[f] != 0) mesh.F.push_back(closed.mesh.F[f]);  // drop the bottom disc
    const UnfoldResult flat = unfold_as_one_cylinder(mesh, cylinder);
    ASSERT_EQ(flat.parts.size(), 1u);
    const FlatPart& p = flat.parts[0];
    EXPECT_FALSE(p.overlaps) << p.overlap_reason;
    EXPECT_TRUE(p.ring_cut);
    ASSERT_EQ(p.loops.size(), 1u);
    Vec2 lo = p.loops[0][0], hi = lo;
    for (const Vec2& q : p.loops[0]) lo = lo.cwiseMin(q), hi = hi.cwiseMax(q);
    EXPECT_NEAR(hi.x() - lo.x(), 2 * M_PI * 0.5, 1e-2);
    EXPECT_NEAR(hi.y() - lo.y(), 2.0, 1e-6);
    EXPECT_NEAR(std::abs(p.area), 2 * M_PI * 0.5 * 2.0, 2e-2);
    // One free edge as long as the circumference, two twinned cuts as long as the tube.
    int free_edges = 0, cuts = 0;
    for (const FlatSeamPiece& piece : p.pieces) {
        if (piece.seam >= 0) continue;
        const double len = flat_piece_length(p, piece);
        if (piece.cut_twin < 0) {
            ++free_edges;
            EXPECT_NEAR(len, 2 * M_PI * 0.5, 1e-2);
        } else {
            ++cuts;
            EXPECT_NEAR(len, 2.0, 1e-6);
            EXPECT_EQ(p.pieces[piece.cut_twin].cut_twin, &piece - p.pieces.data());
        }
    }
    EXPECT_EQ(free_edges, 1);
    EXPECT_EQ(cuts, 2);
    EXPECT_LT(flat.model.max_edge_change, 1e-3);
}

TEST(Unfold, RingIsCutAtItsNarrowestGenerator) {
    // A band round the cylinder of radius 1: from z = 0 up to z = 1 − 0.3·(1 + cos(φ − 1)), as
    // one part. Every generator crosses each of its two edges once; the cut goes along the
    // shortest, at φ = 1 where the band is 0.4 high (it is 0.86 high at φ = −π, the first
    // generator tried).
    test::Shape shape;
    constexpr int kAround = 90, kAlong = 6;
    for (int i = 0; i < kAround; ++i)
        for (int j = 0; j <= kAlong; ++j) {
            const double phi = 2.0 * M_PI * i / kAround;
            const double top = 1.0 - 0.3 * (1.0 + std::cos(phi - 1.0));
            shape.mesh.V.emplace_back(std::cos(phi), std::sin(phi), top * j / kAlong);
        }
    auto id = [&](int i, int j) { return (i % kAround) * (kAlong + 1) + j; };
    for (int i = 0; i < kAround; ++i)
        for (int j = 0; j < kAlong; ++j) {
            shape.mesh.F.push_back({id(i, j), id(i + 1, j), id(i + 1, j + 1)});
            shape.mesh.F.push_back({id(i, j), id(i + 1, j + 1), id(i, j + 1)});
        }
    const UnfoldResult flat =
        unfold_as_one_cylinder(shape.mesh, Conic::cylinder(Vec3::UnitZ(), Vec3::Zero(), 1.0));
    ASSERT_EQ(flat.parts.size(), 1u);
    const FlatPart& p = flat.parts[0];
    EXPECT_FALSE(p.overlaps) << p.overlap_reason;
    ASSERT_TRUE(p.ring_cut);
    int cuts = 0;
    for (const FlatSeamPiece& piece : p.pieces)
        if (piece.seam < 0 && piece.cut_twin >= 0) {
            ++cuts;
            EXPECT_NEAR(flat_piece_length(p, piece), 0.4, 2e-3);
            // A straight line, with points between its ends, where the layout can halve a
            // tab that is blocked along part of it; its twin has as many.
            EXPECT_GE(piece.count, 5);
            EXPECT_EQ(p.pieces[piece.cut_twin].count, piece.count);
            const std::vector<Vec2>& loop = p.loops[piece.loop];
            const Vec2 a = loop[piece.begin];
            const Vec2 b = loop[(piece.begin + piece.count - 1) % loop.size()];
            for (int k = 1; k + 1 < piece.count; ++k) {
                const Vec2 x = loop[(piece.begin + k) % loop.size()];
                EXPECT_NEAR(cross2(b - a, x - a) / (b - a).norm(), 0.0, 1e-12);
                EXPECT_NEAR((x - a).norm(), (b - a).norm() * k / (piece.count - 1), 1e-12);
            }
        }
    EXPECT_EQ(cuts, 2);
}

TEST(Unfold, BoxFacesAreItsRectanglesWithEqualSeams) {
    const Kit k = make(test::closed_box(Vec3(1.0, 0.7, 0.4), 6));
    ASSERT_EQ(k.flat.parts.size(), 6u);
    double area = 0.0;
    for (const FlatPart& p : k.flat.parts) {
        EXPECT_FALSE(p.overlaps);
        EXPECT_GT(p.area, 0.0);  // counter-clockwise: printed side out
        area += p.area;
    }
    EXPECT_NEAR(area, 2 * (0.7 + 0.28 + 0.4), 1e-9);
    EXPECT_LT(k.flat.seam_mismatch_max, 1e-9);
    EXPECT_LT(k.flat.model.max_edge_change, 1e-9);
}

TEST(Unfold, ConeRollsOutToASectorOfTwoPiSinAlpha) {
    const double radius = 0.6, height = 1.2;
    const Kit k =
        make(test::cone_with_base(radius, height, {.n_around = 64, .n_along = 16, .n_radial = 6}));
    ASSERT_EQ(k.seg.parts.size(), 2u);
    int cone = k.seg.parts[0].kind == SurfaceKind::Cone ? 0 : 1;
    const FlatPart& p = k.flat.parts[cone];
    EXPECT_TRUE(p.ring_cut);
    EXPECT_FALSE(p.overlaps);
    const double slant = std::hypot(radius, height);
    const double sin_alpha = radius / slant;
    // Sector of radius = slant and angle 2π sinα: area = ½ slant² · 2π sinα.
    EXPECT_NEAR(p.area, M_PI * slant * slant * sin_alpha, 5e-3 * M_PI * slant * slant * sin_alpha);
    EXPECT_LT(k.flat.seam_mismatch_max, 1e-3);
    // Away from the apex every paper-model edge keeps its length within 0.1 %. At the apex it
    // cannot: the size bound stops at min_edge there, and a flat triangle spanning a wide angle
    // at the apex rolls onto a much shorter chord.
    EXPECT_LT(k.flat.model.max_edge_change_off_apex, 1e-3);
}

// The paper model's outline is the flat outline simplified within model_outline_tolerance:
// fewer vertices, the same paper, the same edge-length bound.
TEST(Unfold, PaperModelOutlineIsTheFlatOutlineSimplified) {
    const test::Shape shape =
        test::capped_cylinder(0.5, 2.0, {.n_around = 48, .n_along = 16, .n_radial = 6});
    const MeshTopology topo(shape.mesh);
    Segmentation seg = segment(shape.mesh, topo, {.max_error = 0.01}).segmentation;
    seg = refine_boundaries(shape.mesh, topo, seg).segmentation;
    const SeamResult seams = extract_seams(shape.mesh, topo, seg);
    UnfoldOptions all_points;
    all_points.model_outline_tolerance = 0.0;
    const UnfoldResult full = unfold(shape.mesh, seg, seams.graph, all_points);
    const UnfoldResult simple = unfold(shape.mesh, seg, seams.graph);
    EXPECT_LT(simple.model.mesh.V.size(), full.model.mesh.V.size());
    EXPECT_LT(simple.model.max_edge_change, 1e-3);
    // The flat outline the layout prints is the same; the model's paper differs by at most the
    // tolerance along the outline.
    auto flat_area = [](const UnfoldResult& u) {
        double a = 0.0;
        for (const auto& t : u.model.mesh.F) {
            const Vec2 &p = u.model.flat_vertices[t[0]], &q = u.model.flat_vertices[t[1]],
                       &r = u.model.flat_vertices[t[2]];
            a += 0.5 * ((q - p).x() * (r - p).y() - (q - p).y() * (r - p).x());
        }
        return a;
    };
    double perimeter = 0.0;
    for (size_t i = 0; i < full.parts.size(); ++i) {
        EXPECT_EQ(full.parts[i].loops, simple.parts[i].loops);
        for (const auto& loop : full.parts[i].loops)
            for (size_t k = 0; k < loop.size(); ++k)
                perimeter += (loop[(k + 1) % loop.size()] - loop[k]).norm();
    }
    const double L = bounding_box(shape.mesh).longest_side();
    EXPECT_NEAR(flat_area(simple), flat_area(full), UnfoldOptions{}.model_outline_tolerance * L * perimeter);
    UnfoldOptions bad;
    bad.model_outline_tolerance = 0.01;
    EXPECT_THROW(unfold(shape.mesh, seg, seams.graph, bad), InvalidOptionError);
}

// A hole whose corner lies on the outer loop's edge: the outline touches itself there without
// crossing. The strict triangulation refuses it; allowed to touch, it triangulates the region.
TEST(Triangulate, OutlineTouchingItselfIsTriangulatedWhenAllowed) {
    const std::vector<std::vector<Vec2>> loops = {
        {{0, 0}, {2, 0}, {2, 2}, {0, 2}},
        {{1, 0}, {0.5, 0.5}, {1.5, 0.5}}};
    EXPECT_TRUE(triangulate_outline(loops, 0.5).crossing);
    const FlatTriangulation t = triangulate_outline(loops, 0.5, std::nullopt, 20000, {}, true);
    ASSERT_FALSE(t.crossing);
    double area = 0.0;
    for (const auto& tri : t.triangles) {
        const Vec2 &p = t.vertices[tri[0]], &q = t.vertices[tri[1]], &r = t.vertices[tri[2]];
        area += 0.5 * ((q - p).x() * (r - p).y() - (q - p).y() * (r - p).x());
    }
    EXPECT_NEAR(area, 4.0 - 0.25, 1e-12);
}

// The triangulation's refinement: interior edges the predicate names get their midpoints until
// none is left (here, within the four passes).
TEST(Triangulate, EdgesTheSplitPredicateNamesAreSplit) {
    std::vector<Vec2> circle;
    for (int i = 0; i < 400; ++i) {
        const double a = 2 * std::numbers::pi * i / 400;
        circle.emplace_back(std::cos(a), std::sin(a));
    }
    const double limit = 0.15;
    auto long_edges = [&](const FlatTriangulation& t) {
        int n = 0;
        for (const auto& tri : t.triangles)
            for (int i = 0; i < 3; ++i)
                n += (t.vertices[tri[i]] - t.vertices[tri[(i + 1) % 3]]).norm() > limit;
        return n;
    };
    const FlatTriangulation plain = triangulate_outline({circle}, 0.4);
    const FlatTriangulation split = triangulate_outline(
        {circle}, 0.4, std::nullopt, 20000,
        [&](const Vec2& a, const Vec2& b) { return (a - b).norm() > limit; });
    EXPECT_GT(long_edges(plain), 0);
    EXPECT_EQ(long_edges(split), 0);
    EXPECT_GT(split.vertices.size(), plain.vertices.size());
    double area = 0.0;
    for (const auto& tri : split.triangles) {
        const Vec2 &p = split.vertices[tri[0]], &q = split.vertices[tri[1]], &r = split.vertices[tri[2]];
        area += 0.5 * ((q - p).x() * (r - p).y() - (q - p).y() * (r - p).x());
    }
    EXPECT_NEAR(area, 200 * std::sin(2 * std::numbers::pi / 400), 1e-9);  // the 400-gon's area
}

TEST(Unfold, CappedCylinderSideIsCutOpen) {
    const Kit k =
        make(test::capped_cylinder(0.5, 2.0, {.n_around = 48, .n_along = 16, .n_radial = 6}));
    ASSERT_EQ(k.flat.parts.size(), 3u);
    EXPECT_EQ(k.flat.ring_cuts, 1);
    EXPECT_EQ(k.flat.overlapping_parts, 0);
    EXPECT_LT(k.flat.seam_mismatch_max, 1e-3);
    EXPECT_LT(k.flat.model.max_edge_change, 1e-3);
}

}  // namespace
}  // namespace papercraft

namespace papercraft {
namespace {

// Total flat length of a seam's pieces on a part, and how many pieces it has there.
std::pair<double, int> seam_on_part(const FlatPart& fp, int seam) {
    double len = 0.0;
    int pieces = 0;
    for (const FlatSeamPiece& piece : fp.pieces)
        if (piece.seam == seam) len += flat_piece_length(fp, piece), ++pieces;
    return {len, pieces};
}

// Every loop's pieces follow each other round it, end to start.
void expect_tiled(const FlatPart& fp) {
    for (size_t l = 0; l < fp.loops.size(); ++l) {
        const int n = static_cast<int>(fp.loops[l].size());
        std::vector<const FlatSeamPiece*> on;
        for (const FlatSeamPiece& piece : fp.pieces)
            if (piece.loop == static_cast<int>(l)) on.push_back(&piece);
        int points = 0;
        for (const FlatSeamPiece* a : on) {
            points += a->count - 1;
            const int end = (a->begin + a->count - 1) % n;
            EXPECT_EQ(std::count_if(on.begin(), on.end(),
                                    [&](const FlatSeamPiece* b) { return b->begin == end; }),
                      1)
                << "loop " << l << ": no piece starts where one ends";
        }
        EXPECT_EQ(points, n) << "loop " << l;
    }
}

// An outline that does not cross itself but runs clockwise is turned inside out, and counted
// apart from outlines over themselves and empty ones.
TEST(Unfold, AnOutlineRunningClockwiseIsInsideOut) {
    FlatPart ccw;
    ccw.loops = {{Vec2(0, 0), Vec2(1, 0), Vec2(1, 1), Vec2(0, 1)}};
    ccw.area = 1.0;
    FlatPart cw = ccw;
    std::reverse(cw.loops[0].begin(), cw.loops[0].end());
    cw.area = -1.0;
    FlatPart over = cw;
    over.overlaps = true;
    const FlatPart empty;
    EXPECT_FALSE(ccw.inside_out());
    EXPECT_TRUE(cw.inside_out());
    EXPECT_FALSE(over.inside_out());  // counted as over itself
    EXPECT_FALSE(empty.inside_out());
    UnfoldResult r;
    r.parts = {ccw, cw, over, empty};
    tally_flat_parts(r, SeamGraph{});
    EXPECT_EQ(r.inside_out_parts, 1);
    EXPECT_EQ(r.overlapping_parts, 1);
    EXPECT_EQ(r.empty_parts, 1);
}

// A unit square whose two seam pieces meet at a corner with a small overshoot: the end of the
// first piece runs past the corner and the second starts behind it, so the outline crosses
// itself in a tiny loop there (what a branch point a little off the seams' curves gives).
FlatPart overshooting_square() {
    FlatPart fp;
    fp.loops = {{Vec2(0, 0), Vec2(1, 0), Vec2(1.0, 0.5), Vec2(1.0, 1.03), Vec2(1.03, 1.0),
                 Vec2(0.5, 1.0), Vec2(0, 1)}};
    // Piece 0: points 0..4 (up the right side past the corner), piece 1: points 4..0 (back
    // along the top from beyond the corner, round to the start).
    fp.pieces = {{.seam = 0, .loop = 0, .begin = 0, .count = 5},
                 {.seam = 1, .loop = 0, .begin = 4, .count = 4}};
    return fp;
}

TEST(Unfold, LocalCrossingAtABranchPointIsCutOut) {
    FlatPart fp = overshooting_square();
    ASSERT_TRUE(polygons_self_intersect(fp.loops));
    EXPECT_EQ(remove_local_crossings(fp), 1);
    EXPECT_FALSE(polygons_self_intersect(fp.loops));
    EXPECT_NEAR(std::abs(signed_area(fp.loops[0])), 1.0, 1e-12);
    EXPECT_EQ(fp.loops[0].size(), 6u);
    // The pieces still cover the loop in order, each with its own points.
    const int n = static_cast<int>(fp.loops[0].size());
    ASSERT_EQ(fp.pieces.size(), 2u);
    EXPECT_EQ(fp.pieces[0].seam, 0);
    EXPECT_EQ(fp.pieces[1].seam, 1);
    EXPECT_EQ((fp.pieces[0].begin + fp.pieces[0].count - 1) % n, fp.pieces[1].begin);
    EXPECT_EQ((fp.pieces[1].begin + fp.pieces[1].count - 1) % n, fp.pieces[0].begin);
}

TEST(Unfold, LocalCrossingInALoopOfOneSeamIsCutOut) {
    // A hole whose one closed seam zigzags: the piece is the whole loop before and after.
    FlatPart fp = overshooting_square();
    fp.pieces = {{.seam = 3, .loop = 0, .begin = 0, .count = 8}};
    EXPECT_EQ(remove_local_crossings(fp), 1);
    EXPECT_FALSE(polygons_self_intersect(fp.loops));
    ASSERT_EQ(fp.pieces.size(), 1u);
    EXPECT_EQ(fp.pieces[0].begin, 0);
    EXPECT_EQ(fp.pieces[0].count, static_cast<int>(fp.loops[0].size()) + 1);
}

// The unit square with the overshoot at its top right corner drawn out into a quarter circle of
// `radius` round the corner, clockwise: a loop turned inside out, of many points.
FlatPart square_with_inverted_arc(double radius) {
    FlatPart fp;
    fp.loops = {{Vec2(0, 0), Vec2(1, 0), Vec2(1.0, 0.5)}};
    const int arc = 20;
    for (int k = 0; k <= arc; ++k) {
        const double t = std::numbers::pi / 2 * (1.0 - static_cast<double>(k) / arc);
        fp.loops[0].push_back(Vec2(1.0 + radius * std::cos(t), 1.0 + radius * std::sin(t)));
    }
    const int corner = static_cast<int>(fp.loops[0].size()) - 1;
    fp.loops[0].push_back(Vec2(0.5, 1.0));
    fp.loops[0].push_back(Vec2(0, 1));
    const int n = static_cast<int>(fp.loops[0].size());
    fp.pieces = {{.seam = 0, .loop = 0, .begin = 0, .count = corner + 1},
                 {.seam = 1, .loop = 0, .begin = corner, .count = n - corner + 1}};
    return fp;
}

// A strip 4 × 0.9 whose bottom edge is four seams, arcs 0.95 high that cross its top edge (the
// seam of one neighbour) where they pass over it: its paper is what lies between the arcs and
// the top edge, about a third of the strip, in five pieces. Taken where the caller allows so
// little; kept as it was, over itself, where it asks for more paper than that.
TEST(Unfold, AnOutlineWhoseCrossingsLeaveScrapsOfPaperStaysAsItIs) {
    FlatPart fp;
    std::vector<Vec2>& loop = fp.loops.emplace_back();
    const int steps = 40;
    for (int arc = 0; arc < 4; ++arc) {
        fp.pieces.push_back(
            {.seam = arc, .loop = 0, .begin = static_cast<int>(loop.size()), .count = steps + 1});
        for (int k = 0; k < steps; ++k) {
            const double t = static_cast<double>(k) / steps;
            loop.push_back(Vec2(arc + t, 0.95 * std::sin(std::numbers::pi * t)));
        }
    }
    const int right = static_cast<int>(loop.size());
    loop.push_back(Vec2(4, 0));
    loop.push_back(Vec2(4, 0.9));
    const int top = static_cast<int>(loop.size()) - 1;
    loop.push_back(Vec2(0, 0.9));
    fp.pieces.push_back({.seam = 4, .loop = 0, .begin = right, .count = 2});
    fp.pieces.push_back({.seam = 5, .loop = 0, .begin = top, .count = 2});
    fp.pieces.push_back({.seam = 6, .loop = 0, .begin = top + 1, .count = 2});  // back to (0, 0)
    ASSERT_TRUE(polygons_self_intersect(fp.loops));
    const FlatPart before = fp;

    FlatPart scraps = fp;
    EXPECT_EQ(remove_local_crossings(scraps), 1);
    EXPECT_FALSE(polygons_self_intersect(scraps.loops));
    const double paper = total_signed_area(scraps.loops);
    EXPECT_GT(paper, 1.0);
    EXPECT_LT(paper, 1.3);
    EXPECT_EQ(scraps.loops.size(), 5u);

    EXPECT_EQ(remove_local_crossings(fp, 2.0), 0);
    EXPECT_EQ(fp.loops, before.loops);
    EXPECT_EQ(fp.pieces.size(), before.pieces.size());
    EXPECT_TRUE(polygons_self_intersect(fp.loops));
}

TEST(Unfold, LongInvertedLoopBetweenCrossingSeamsIsCutOut) {
    // 21 of 26 points and 3 % of the area: no local loop, but no paper either.
    FlatPart fp = square_with_inverted_arc(0.2);
    ASSERT_TRUE(polygons_self_intersect(fp.loops));
    EXPECT_EQ(remove_local_crossings(fp), 1);
    EXPECT_FALSE(polygons_self_intersect(fp.loops));
    EXPECT_NEAR(signed_area(fp.loops[0]), 1.0, 1e-12);
    EXPECT_EQ(fp.loops[0].size(), 6u);
    ASSERT_EQ(fp.pieces.size(), 2u);
    const int n = static_cast<int>(fp.loops[0].size());
    EXPECT_EQ((fp.pieces[0].begin + fp.pieces[0].count - 1) % n, fp.pieces[1].begin);
    EXPECT_EQ((fp.pieces[1].begin + fp.pieces[1].count - 1) % n, fp.pieces[0].begin);
    EXPECT_NE(std::find(fp.loops[0].begin(), fp.loops[0].end(), Vec2(1, 1)), fp.loops[0].end());
}

TEST(Unfold, ShortSeamInsideAnInvertedLoopGoesWithIt) {
    // A third seam piece over arc points 5 … 8 (3 of its 20 edges, 1 % of the perimeter) lies
    // inside the loop that goes: it goes too, and its seam is printed on the other part only.
    auto with_inner_piece = [](int last) {
        FlatPart fp = square_with_inverted_arc(0.2);
        const int n = static_cast<int>(fp.loops[0].size());
        const int a = 2 + 5, b = 2 + last;  // loop indices of arc points 5 and `last`
        fp.pieces = {{.seam = 0, .loop = 0, .begin = 0, .count = a + 1},
                     {.seam = 2, .loop = 0, .begin = a, .count = b - a + 1},
                     {.seam = 1, .loop = 0, .begin = b, .count = n - b + 1}};
        return fp;
    };
    FlatPart fp = with_inner_piece(8);
    EXPECT_EQ(remove_local_crossings(fp), 1);
    EXPECT_FALSE(polygons_self_intersect(fp.loops));
    ASSERT_EQ(fp.pieces.size(), 2u);
    EXPECT_EQ(fp.pieces[0].seam, 0);
    EXPECT_EQ(fp.pieces[1].seam, 1);
    const int n = static_cast<int>(fp.loops[0].size());
    EXPECT_EQ((fp.pieces[0].begin + fp.pieces[0].count - 1) % n, fp.pieces[1].begin);
    EXPECT_EQ((fp.pieces[1].begin + fp.pieces[1].count - 1) % n, fp.pieces[0].begin);
    // Over 15 of the arc's edges (5 % of the perimeter) the piece is too long to lose.
    FlatPart long_piece = with_inner_piece(20);
    EXPECT_EQ(remove_local_crossings(long_piece), 0);
}

TEST(Unfold, LargeInvertedLoopIsLeft) {
    // The same turned inside out over 20 % of the area: too much to drop without a word.
    FlatPart fp = square_with_inverted_arc(0.5);
    EXPECT_EQ(remove_local_crossings(fp), 0);
    EXPECT_TRUE(polygons_self_intersect(fp.loops));
}

// The unit square whose right side, before the top right corner, makes a small loop inward
// (counter-clockwise, like the loop of a cursive "e") of `size`, each edge of it cut into 10:
// the outline crosses itself where the loop comes back over the right side. With
// `corner_in_loop` a piece ends inside the loop (the branch point whose two seams cross beyond
// it); otherwise at the top right corner.
FlatPart square_with_curl(double size, bool corner_in_loop) {
    FlatPart fp;
    std::vector<Vec2>& loop = fp.loops.emplace_back();
    const std::vector<Vec2> curl = {Vec2(1, 0.6), Vec2(1, 0.6 + size), Vec2(1 - size, 0.6 + size),
                                    Vec2(1 - size, 0.6 + 0.45 * size),
                                    Vec2(1.05, 0.6 + 0.45 * size)};
    loop = {Vec2(0, 0), Vec2(1, 0), Vec2(1, 0.3)};
    int corner = -1;
    for (size_t e = 0; e + 1 < curl.size(); ++e)
        for (int k = 0; k < 10; ++k) {
            if (corner_in_loop && e == 2 && k == 0) corner = static_cast<int>(loop.size());
            loop.push_back(curl[e] + (curl[e + 1] - curl[e]) * (k / 10.0));
        }
    loop.push_back(Vec2(1.05, 1.0));
    if (!corner_in_loop) corner = static_cast<int>(loop.size()) - 1;
    loop.push_back(Vec2(0, 1));
    const int n = static_cast<int>(loop.size());
    fp.pieces = {{.seam = 0, .loop = 0, .begin = 0, .count = corner + 1},
                 {.seam = 1, .loop = 0, .begin = corner, .count = n - corner + 1}};
    return fp;
}

TEST(Unfold, CornerTipOverThePartIsCutOut) {
    // The loop holds most of the points and 1.4 % of the area, runs with the outline, and a branch
    // point lies in it: the corner's tip, cut off where its two seams cross.
    FlatPart fp = square_with_curl(0.17, true);
    ASSERT_TRUE(polygons_self_intersect(fp.loops));
    EXPECT_EQ(remove_local_crossings(fp), 1);
    EXPECT_FALSE(polygons_self_intersect(fp.loops));
    const int n = static_cast<int>(fp.loops[0].size());
    ASSERT_EQ(fp.pieces.size(), 2u);
    EXPECT_EQ((fp.pieces[0].begin + fp.pieces[0].count - 1) % n, fp.pieces[1].begin);
    EXPECT_EQ((fp.pieces[1].begin + fp.pieces[1].count - 1) % n, fp.pieces[0].begin);
    // Without the branch point in it, or over 5 % of the area, the loop is paper twice over,
    // which the local cuts leave; the paper's boundary then prints it once: the square and
    // the strip beside its right side above the crossing (0.9 of the way along the curl's last
    // edge, then straight to (1.05, 1)).
    for (const auto& [size, corner] : {std::pair{0.17, false}, std::pair{0.35, true}}) {
        FlatPart fp2 = square_with_curl(size, corner);
        EXPECT_EQ(remove_local_crossings(fp2), 1) << size;
        EXPECT_FALSE(polygons_self_intersect(fp2.loops)) << size;
        ASSERT_EQ(fp2.loops.size(), 1u);
        const double bottom = 0.9 * (0.05 + size) - size, height = 0.4 - 0.45 * size;
        EXPECT_NEAR(signed_area(fp2.loops[0]), 1.0 + 0.5 * (bottom + 0.05) * height, 1e-12)
            << size;
        expect_tiled(fp2);
    }
}

// A strip from a band cut open through its narrow neck: its two long edges (seams 0 and 1)
// cross just before the cut's copy at the right end (0.014 long, 0.3 % of the perimeter), so
// that end is turned inside out. The copy at the left end is 0.2 long. With `twinned` false
// both copies are free edges instead.
FlatPart strip_with_inverted_tip(bool twinned) {
    FlatPart fp;
    fp.loops = {{Vec2(0, 0), Vec2(1, 0), Vec2(1.9, 0), Vec2(2.1, 0.1), Vec2(2.12, 0.1),
                 Vec2(2.12, 0.09), Vec2(2.11, 0.08), Vec2(1.9, 0.2), Vec2(1, 0.3), Vec2(0, 0.2)}};
    fp.pieces = {{.seam = 0, .loop = 0, .begin = 0, .count = 6},
                 {.seam = -1, .loop = 0, .begin = 5, .count = 2, .cut_twin = twinned ? 3 : -1},
                 {.seam = 1, .loop = 0, .begin = 6, .count = 4},
                 {.seam = -1, .loop = 0, .begin = 9, .count = 2, .cut_twin = twinned ? 1 : -1}};
    return fp;
}

TEST(Unfold, ShortRingCutCopyInAnInvertedTipGoesAndItsTwinIsGluedToNothing) {
    FlatPart fp = strip_with_inverted_tip(true);
    ASSERT_TRUE(polygons_self_intersect(fp.loops));
    EXPECT_EQ(remove_local_crossings(fp), 1);
    EXPECT_FALSE(polygons_self_intersect(fp.loops));
    ASSERT_EQ(fp.pieces.size(), 3u);
    EXPECT_EQ(fp.pieces[0].seam, 0);
    EXPECT_EQ(fp.pieces[1].seam, 1);
    EXPECT_EQ(fp.pieces[2].seam, -1);
    EXPECT_EQ(fp.pieces[2].cut_twin, -1);  // the left copy: now glued to nothing
    EXPECT_NEAR(flat_piece_length(fp, fp.pieces[2]), 0.2, 1e-12);
    const int n = static_cast<int>(fp.loops[0].size());
    for (size_t k = 0; k < fp.pieces.size(); ++k)
        EXPECT_EQ((fp.pieces[k].begin + fp.pieces[k].count - 1) % n,
                  fp.pieces[(k + 1) % fp.pieces.size()].begin);
    // A free edge there is never lost: it closes the outline.
    FlatPart free_edges = strip_with_inverted_tip(false);
    EXPECT_EQ(remove_local_crossings(free_edges), 0);
}

// The unit square (seam 0 along the bottom and up the right side, seam 1 back along the top
// and down the left) with clockwise rectangular holes, each one closed seam.
FlatPart square_with_holes(const std::vector<std::array<double, 4>>& holes) {
    FlatPart fp;
    fp.loops = {{Vec2(0, 0), Vec2(1, 0), Vec2(1, 1), Vec2(0, 1)}};
    fp.pieces = {{.seam = 0, .loop = 0, .begin = 0, .count = 3},
                 {.seam = 1, .loop = 0, .begin = 2, .count = 3}};
    for (const auto& [x0, y0, x1, y1] : holes) {
        const int l = static_cast<int>(fp.loops.size());
        fp.loops.push_back({Vec2(x0, y0), Vec2(x0, y1), Vec2(x1, y1), Vec2(x1, y0)});
        fp.pieces.push_back({.seam = 1 + l, .loop = l, .begin = 0, .count = 5});
    }
    return fp;
}

TEST(Unfold, HoleOverTheOutlineBecomesANotch) {
    // A 0.4 × 0.2 hole over the right side: the paper is the square less the hole's 0.2 × 0.2
    // inside it. The right side's seam comes out in two pieces, the hole's is the notch.
    FlatPart fp = square_with_holes({{0.8, 0.4, 1.2, 0.6}});
    ASSERT_TRUE(polygons_self_intersect(fp.loops));
    EXPECT_EQ(remove_local_crossings(fp), 1);
    EXPECT_FALSE(polygons_self_intersect(fp.loops));
    ASSERT_EQ(fp.loops.size(), 1u);
    EXPECT_NEAR(signed_area(fp.loops[0]), 1.0 - 0.04, 1e-12);
    expect_tiled(fp);
    EXPECT_NEAR(seam_on_part(fp, 0).first, 1.0 + 0.4 + 0.4, 1e-12);
    EXPECT_EQ(seam_on_part(fp, 0).second, 2);
    EXPECT_NEAR(seam_on_part(fp, 1).first, 2.0, 1e-12);
    EXPECT_NEAR(seam_on_part(fp, 2).first, 0.6, 1e-12);
    EXPECT_EQ(seam_on_part(fp, 2).second, 1);
}

TEST(Unfold, LoopsMeetingAtAPointDoNotStopTheNotch) {
    // Two squares that meet at one corner (a part pinched to a point there: two loops sharing
    // that point) and a hole over the first one's bottom side: the shared corner is no
    // crossing, and the hole still becomes a notch.
    FlatPart fp;
    fp.loops = {{Vec2(0, 0), Vec2(1, 0), Vec2(1, 1), Vec2(0, 1)},
                {Vec2(1, 1), Vec2(2, 1), Vec2(2, 2), Vec2(1, 2)},
                {Vec2(0.3, -0.1), Vec2(0.3, 0.1), Vec2(0.6, 0.1), Vec2(0.6, -0.1)}};
    for (int l = 0; l < 3; ++l) fp.pieces.push_back({.seam = l, .loop = l, .begin = 0, .count = 5});
    ASSERT_TRUE(polygons_self_intersect(fp.loops));
    EXPECT_EQ(remove_local_crossings(fp), 1);
    EXPECT_FALSE(polygons_self_intersect(fp.loops));
    ASSERT_EQ(fp.loops.size(), 2u);
    EXPECT_NEAR(signed_area(fp.loops[0]) + signed_area(fp.loops[1]), 2.0 - 0.03, 1e-12);
    expect_tiled(fp);
}

TEST(Unfold, HolesOverEachOtherBecomeOneHole) {
    // Two 0.4 × 0.4 holes overlapping by 0.2 × 0.2: one hole, their union (0.28).
    FlatPart fp = square_with_holes({{0.2, 0.2, 0.6, 0.6}, {0.4, 0.4, 0.8, 0.8}});
    EXPECT_EQ(remove_local_crossings(fp), 1);
    EXPECT_FALSE(polygons_self_intersect(fp.loops));
    ASSERT_EQ(fp.loops.size(), 2u);
    EXPECT_NEAR(signed_area(fp.loops[0]), 1.0, 1e-12);
    EXPECT_NEAR(signed_area(fp.loops[1]), -0.28, 1e-12);
    expect_tiled(fp);
    EXPECT_NEAR(seam_on_part(fp, 2).first, 1.2, 1e-12);
    EXPECT_NEAR(seam_on_part(fp, 3).first, 1.2, 1e-12);
}

TEST(Unfold, HoleAcrossThePartSplitsItsPaperInTwo) {
    // A hole from below the square to above it crosses its outline four times: the paper is
    // the two 0.4 × 1 strips on either side, two pieces of one part; the square's two seams
    // each come out in two pieces, the hole's seam in two, one along each strip.
    FlatPart fp = square_with_holes({{0.4, -0.2, 0.6, 1.2}});
    EXPECT_EQ(remove_local_crossings(fp), 1);
    EXPECT_FALSE(polygons_self_intersect(fp.loops));
    ASSERT_EQ(fp.loops.size(), 2u);
    EXPECT_NEAR(signed_area(fp.loops[0]), 0.4, 1e-12);
    EXPECT_NEAR(signed_area(fp.loops[1]), 0.4, 1e-12);
    expect_tiled(fp);
    EXPECT_NEAR(seam_on_part(fp, 0).first, 0.4 + 1.0 + 0.4, 1e-12);
    EXPECT_EQ(seam_on_part(fp, 0).second, 2);
    EXPECT_NEAR(seam_on_part(fp, 2).first, 2.0, 1e-12);
    EXPECT_EQ(seam_on_part(fp, 2).second, 2);
}

TEST(Unfold, PaperTwiceOverIsPrintedOnce) {
    // The square's right side loops out and back over the square (a curl running with the
    // outline, no branch point in it): paper twice over there, which the local cuts leave.
    // On a developable surface the flat map is one to one, so twice over is two sheets of the
    // mesh at one place (a thin part, paper §6) or a seam's curl: printed once, the union.
    FlatPart fp;
    fp.loops = {{Vec2(0, 0), Vec2(1, 0), Vec2(1, 0.4), Vec2(1.3, 0.4), Vec2(1.3, 0.6),
                 Vec2(0.8, 0.6), Vec2(0.8, 0.5), Vec2(1.2, 0.5), Vec2(1.2, 1), Vec2(0, 1)}};
    fp.pieces = {{.seam = 0, .loop = 0, .begin = 0, .count = 11}};
    ASSERT_TRUE(polygons_self_intersect(fp.loops));
    EXPECT_EQ(remove_local_crossings(fp), 1);
    EXPECT_FALSE(polygons_self_intersect(fp.loops));
    ASSERT_EQ(fp.loops.size(), 1u);
    EXPECT_NEAR(signed_area(fp.loops[0]), 1.0 + 0.3 * 0.2 + 0.2 * 0.5 - 0.2 * 0.1, 1e-12);
    expect_tiled(fp);
}

TEST(Unfold, LargeSelfOverlapIsLeftAndReported) {
    // A bow tie: the two halves are half of the loop each, not a local loop.
    FlatPart fp;
    fp.loops = {{Vec2(0, 0), Vec2(1, 1), Vec2(1, 0), Vec2(0, 1)}};
    fp.pieces = {{.seam = 0, .loop = 0, .begin = 0, .count = 5}};
    EXPECT_EQ(remove_local_crossings(fp), 0);
    EXPECT_TRUE(polygons_self_intersect(fp.loops));
}

}  // namespace
}  // namespace papercraft
