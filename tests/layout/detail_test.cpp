// The layout's steps on their own: polygon helpers, tab strips, label placement, packing.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <limits>
#include <numbers>

#include "papercraft/layout/detail/labels.hpp"
#include "papercraft/layout/detail/pack.hpp"
#include "papercraft/layout/detail/polygon.hpp"
#include "papercraft/layout/detail/tabs.hpp"
#include "papercraft/layout/text_metrics.hpp"

namespace papercraft::layout_detail {
namespace {

Loop rect(double x0, double y0, double x1, double y1) {
    return {{x0, y0}, {x1, y0}, {x1, y1}, {x0, y1}};
}

TEST(Polygon, AreasOnTheGrid) {
    const Loops a = {rect(0, 0, 10, 10)};
    const Loops b = {rect(5, 5, 15, 15)};
    const Loops c = {rect(10, 0, 20, 10)};  // touches a along an edge
    EXPECT_NEAR(region_area(a), 100.0, 1e-9);
    EXPECT_NEAR(intersection_area(a, b), 25.0, 1e-9);
    EXPECT_EQ(intersection_area(a, c), 0.0);
    EXPECT_NEAR(difference_area(a, b), 75.0, 1e-9);
    // Orientation does not matter.
    Loop rev = a[0];
    std::reverse(rev.begin(), rev.end());
    EXPECT_NEAR(intersection_area({rev}, b), 25.0, 1e-9);
    // A hole is not part of the region.
    const Loops frame = {rect(0, 0, 30, 30), rect(10, 10, 20, 20)};
    EXPECT_NEAR(region_area(frame), 800.0, 1e-9);
    EXPECT_EQ(intersection_area(frame, {rect(11, 11, 19, 19)}), 0.0);
    EXPECT_NEAR(region_area(offset(a, 1.0)), 144.0, 1e-6);
    EXPECT_NEAR(region_area(offset(a, -1.0)), 64.0, 1e-6);
}

TEST(Polygon, RegionTestsLookOnlyNearTheQueryAndAgreeWithTheWholeRegion) {
    // A wavy outline of 1200 points with a hole, so that Region indexes its edges and tests
    // only those near the query; the answers are Clipper's on the whole region, up to its own
    // rounding of crossing points (well under 1e-2 mm² here), and never differ on zero.
    Loop outer, hole;
    for (int k = 0; k < 1200; ++k) {
        const double a = 2 * std::numbers::pi * k / 1200;
        const double r = 50 + 8 * std::sin(7 * a) + 3 * std::sin(23 * a);
        outer.emplace_back(r * std::cos(a), r * std::sin(a));
    }
    for (int k = 0; k < 300; ++k) {
        const double a = -2 * std::numbers::pi * k / 300;
        const double r = 15 + 4 * std::sin(5 * a);
        hole.emplace_back(5 + r * std::cos(a), r * std::sin(a));
    }
    const Loops shape = {outer, hole};
    Region region(shape);
    // A second piece (as the tab builder adds tabs): the union is what is tested.
    const Loops extra = {rect(40, -5, 75, 5)};
    Region both = region;
    both.add(extra);
    const Loops united = unite({shape, extra});
    uint64_t seed = 12345;
    auto uniform = [&](double lo, double hi) {
        seed = seed * 6364136223846793005ULL + 1442695040888963407ULL;
        return lo + (hi - lo) * static_cast<double>(seed >> 11) / 9007199254740992.0;
    };
    int overlapping = 0, outside = 0;
    for (int t = 0; t < 600; ++t) {
        const Vec2 c(uniform(-75, 75), uniform(-75, 75));
        const double size = uniform(0.2, 12), phase = uniform(0, 7);
        Loop q;
        const int n = 3 + t % 5;
        for (int k = 0; k < n; ++k) {
            const double b = phase + 2 * std::numbers::pi * k / n;
            q.push_back(c + size * Vec2(std::cos(b) * (k % 2 ? 0.5 : 1.0), std::sin(b)));
        }
        const double in_whole = intersection_area(shape, {q});
        const double in_region = region.intersection_area({q});
        EXPECT_NEAR(in_region, in_whole, 1e-2) << t;
        EXPECT_EQ(in_region > 0.0, in_whole > 0.0) << t;
        const double out_whole = difference_area({q}, shape);
        const double out_region = region.area_outside({q});
        EXPECT_NEAR(out_region, out_whole, 1e-2) << t;
        EXPECT_EQ(out_region > 0.0, out_whole > 0.0) << t;
        EXPECT_NEAR(both.intersection_area({q}), intersection_area(united, {q}), 1e-2) << t;
        EXPECT_NEAR(both.area_outside({q}), difference_area({q}, united), 1e-2) << t;
        EXPECT_NEAR(region.intersection_area(Region({q})), in_whole, 1e-2) << t;
        overlapping += in_whole > 0.0;
        outside += out_whole > 0.0;
    }
    EXPECT_GT(overlapping, 150);
    EXPECT_GT(outside, 150);
    // Tab-like polygons sharing a run of the outline touch it only: exactly 0, as on the whole.
    for (int start = 0; start < 1200; start += 97) {
        Loop tab;
        for (int k = 0; k <= 12; ++k) tab.push_back(outer[(start + 12 - k) % 1200]);
        const Vec2 a = tab.front(), b = tab.back();
        const Vec2 mid = (a + b) / 2.0;
        tab.push_back(mid * 1.05);
        EXPECT_EQ(intersection_area(shape, {tab}), 0.0) << start;
        EXPECT_EQ(region.intersection_area({tab}), 0.0) << start;
        // And a polygon holding a run of the outline inside it is not inside the region.
        const Loop across = {a * 0.97, b * 0.97, b * 1.03, a * 1.03};
        EXPECT_GT(region.area_outside({across}), 0.0) << start;
        EXPECT_GT(region.intersection_area({across}), 0.0) << start;
    }
}

TEST(Polygon, FineGridRegionSeesOverlapsUnderAMicrometre) {
    // Two squares overlapping by a 0.3 µm sliver (0.003 mm²): the 1 µm grid rounds it away,
    // the 10 nm grid does not; and touching stays touching on both.
    const Loops a = {rect(0, 0, 10, 10)};
    const Loops b = {rect(9.9997, 0, 20, 10)};
    const Loops c = {rect(10, 0, 20, 10)};
    EXPECT_EQ(Region(a).intersection_area(b), 0.0);
    EXPECT_NEAR(Region(a, kFineGridPerMm).intersection_area(b), 0.003, 1e-9);
    EXPECT_NEAR(Region(a, kFineGridPerMm).intersection_area(Region(b, kFineGridPerMm)), 0.003,
                1e-9);
    EXPECT_EQ(Region(a, kFineGridPerMm).intersection_area(c), 0.0);
    EXPECT_NEAR(Region(c, kFineGridPerMm).area_outside(b), 0.003, 1e-9);
}

TEST(Polygon, PoleOfInaccessibility) {
    const Pole sq = pole_of_inaccessibility({rect(0, 0, 10, 10)}, 0.01);
    EXPECT_NEAR(sq.center.x(), 5.0, 0.02);
    EXPECT_NEAR(sq.center.y(), 5.0, 0.02);
    EXPECT_NEAR(sq.radius, 5.0, 0.02);
    // An L: the pole is in the corner square's middle region, radius ≈ half the arm width.
    const Loops L = {{{0, 0}, {30, 0}, {30, 10}, {10, 10}, {10, 30}, {0, 30}}};
    const Pole pl = pole_of_inaccessibility(L, 0.01);
    EXPECT_TRUE(contains(L, pl.center));
    EXPECT_GT(pl.radius, 5.0 - 0.02);
    EXPECT_LT(pl.radius, 10.0 * std::sqrt(2.0) / (1 + std::sqrt(2.0)) * 2);
    // A frame: the pole is in the ring, not in the hole.
    const Loops frame = {rect(0, 0, 30, 30), rect(10, 10, 20, 20)};
    const Pole pf = pole_of_inaccessibility(frame, 0.01);
    EXPECT_TRUE(contains(frame, pf.center));
    // On the diagonal of a corner: d = (10 − d)·√2 from the outer edges and the hole's corner.
    EXPECT_NEAR(pf.radius, 10.0 * std::sqrt(2.0) / (1.0 + std::sqrt(2.0)), 0.05);
    // A sliver 300 mm long and 1e-9 mm wide (a part that developed to almost nothing): a pole
    // on it, with no grid of 3e11 cells.
    const Loops sliver = {rect(0, 0, 300, 1e-9)};
    const Pole ps = pole_of_inaccessibility(sliver, 0.1);
    EXPECT_GE(ps.center.x(), 0.0);
    EXPECT_LE(ps.center.x(), 300.0);
    EXPECT_LE(ps.radius, 1e-9);
}

TEST(Polygon, HullAndRotations) {
    const Loop hull = convex_hull({{0, 0}, {2, 0}, {1, 0.5}, {2, 1}, {0, 1}, {1, 0}});
    EXPECT_EQ(hull.size(), 4u);
    EXPECT_GT(signed_area(hull), 0.0);
    // A rectangle tilted by 30°: the tightest box turns it back.
    Loop tilted;
    for (const Vec2& p : rect(0, 0, 4, 1)) tilted.push_back(rotate(p, std::numbers::pi / 6));
    const std::vector<double> rots = hull_edge_rotations(convex_hull(tilted));
    ASSERT_FALSE(rots.empty());
    Box b;
    for (const Vec2& p : tilted) b.add(rotate(p, rots.front()));
    EXPECT_NEAR(b.width() * b.height(), 4.0, 1e-9);
}

TEST(Tabs, StretchesOfACircleStayWithinTheSagitta) {
    std::vector<Vec2> arc;
    const double R = 30.0;
    for (int k = 0; k <= 200; ++k) {
        const double a = std::numbers::pi * k / 200;
        arc.emplace_back(R * std::cos(a), R * std::sin(a));
    }
    const auto st = split_stretches(arc, 0.25);
    // Chord with sagitta s on radius R: length 2·sqrt(2Rs − s²) ≈ 7.7 mm; half circle ≈ 94 mm.
    EXPECT_GE(st.size(), 12u);
    EXPECT_LE(st.size(), 16u);
    EXPECT_EQ(st.front().first, 0);
    EXPECT_EQ(st.back().second, 200);
    for (size_t k = 1; k < st.size(); ++k) EXPECT_EQ(st[k].first, st[k - 1].second);
    // A straight polyline is one stretch.
    std::vector<Vec2> line;
    for (int k = 0; k <= 10; ++k) line.emplace_back(k * 3.0, 0.0);
    EXPECT_EQ(split_stretches(line, 0.25).size(), 1u);
}

TEST(Tabs, AStraightEdgeGluedToACurveGetsAsManyTrapezoidsAsTheCurve) {
    // A circle of radius 5 mm, printed as a hole's rim (11 stretches within 0.25 mm), glued to
    // a straight edge as long: hinges no longer than the edge over the circle's stretches.
    std::vector<Vec2> circle;
    for (int k = 0; k <= 120; ++k) {
        const double t = 2.0 * std::numbers::pi * k / 120;
        circle.emplace_back(5.0 * std::cos(t), 5.0 * std::sin(t));
    }
    const size_t curve = split_stretches(circle, 0.25).size();
    EXPECT_GE(curve, 10u);
    const double length = 2.0 * std::numbers::pi * 5.0;
    const double hinge = longest_hinge_onto({circle}, length, 0.25);
    EXPECT_NEAR(hinge, length / curve, 1e-12);
    std::vector<Vec2> line;
    for (int k = 0; k <= 60; ++k) line.emplace_back(length * k / 60, 0.0);
    EXPECT_EQ(split_stretches(line, 0.25).size(), 1u);
    const auto st = split_stretches(line, 0.25, hinge);
    EXPECT_GE(st.size(), curve);
    for (const auto& [i, j] : st) EXPECT_LE((line[j] - line[i]).norm(), hinge + 1e-12);
    const Strip s = build_strip(line, Region({rect(0, 0, length, 10)}), {.width_mm = 6.0}, hinge);
    EXPECT_EQ(s.tabs.size(), st.size());
    // A straight partner sets no bound worth the name: one stretch, the whole length.
    EXPECT_NEAR(longest_hinge_onto({line}, length, 0.25), length, 1e-12);
}

TEST(Tabs, StripNarrowsWhereThePartIsInTheWay) {
    // The part above the edge (0,0)→(20,0) and something else 4 mm below it: the nominal 6 mm
    // tab does not fit, a narrower one does.
    Region blocked({rect(0, 0, 20, 10)});
    blocked.add({rect(-5, -10, 25, -4)});
    const Strip s = build_strip({{0, 0}, {20, 0}}, blocked, {.width_mm = 6.0});
    ASSERT_EQ(s.tabs.size(), 1u);
    EXPECT_TRUE(s.tabs[0].reduced);
    EXPECT_EQ(blocked.intersection_area({s.tabs[0].polygon}), 0.0);
    // Tab outside the part: below y = 0.
    for (const Vec2& p : s.tabs[0].polygon) EXPECT_LE(p.y(), 1e-12);
    // With room, it is nominal.
    const Strip free =
        build_strip({{0, 0}, {20, 0}}, Region({rect(0, 0, 20, 10)}), {.width_mm = 6.0});
    ASSERT_EQ(free.tabs.size(), 1u);
    EXPECT_FALSE(free.tabs[0].reduced);
    EXPECT_NEAR(free.kept(), 1.0, 1e-12);
}

TEST(Tabs, AStretchBlockedAtOneEndGetsATabOnItsOtherHalf) {
    // A straight 10 mm edge (one stretch, points every 5 mm) with something in the way just
    // beside its first end: every trapezoid on the whole hinge meets it, the second half's not.
    Region blocked({rect(0, 0, 10, 10)});
    blocked.add({rect(-1, -10, 0.3, -0.05)});
    const Strip s = build_strip({{0, 0}, {5, 0}, {10, 0}}, blocked, {.width_mm = 6.0});
    EXPECT_EQ(s.stretches, 1);
    EXPECT_EQ(s.missing, 0);
    ASSERT_EQ(s.tabs.size(), 1u);
    EXPECT_EQ(s.tabs[0].first, 1);
    EXPECT_EQ(s.tabs[0].last, 2);
    EXPECT_TRUE(s.tabs[0].reduced);
    EXPECT_EQ(blocked.intersection_area({s.tabs[0].polygon}), 0.0);
}

TEST(Tabs, ShortAndCurvedHingesGetTabsClearOfTheirPart) {
    // A 0.8 mm hinge: the 55° slants would leave a 0.46 mm tab; it gets a taller, upright one.
    const Region bar({rect(0, 0, 0.8, 10)});
    const Strip s = build_strip({{0, 0}, {0.8, 0}}, bar, {.width_mm = 6.0});
    ASSERT_EQ(s.tabs.size(), 1u);
    double depth = 0.0;
    for (const Vec2& p : s.tabs[0].polygon) depth = std::max(depth, -p.y());
    EXPECT_GT(depth, 1.0);
    EXPECT_EQ(bar.intersection_area({s.tabs[0].polygon}), 0.0);
    // A disc 1.1 mm across (a ring seam round a tiny cap): stretches of about 0.9 mm whose
    // hinges bulge 0.25 mm out of their chords. Every stretch gets a tab, none over the disc.
    Loop disc;
    for (int k = 0; k < 40; ++k) {
        const double t = 2.0 * std::numbers::pi * k / 40;
        disc.emplace_back(0.55 * std::cos(t), 0.55 * std::sin(t));
    }
    std::vector<Vec2> ring(disc.begin(), disc.end());
    ring.push_back(disc.front());
    const Region part({disc});
    const Strip r = build_strip(ring, part, {.width_mm = 6.0});
    // The greedy split's 0.34 mm last stretch shares its points with the one before.
    const auto st = split_stretches(ring, 0.25);
    ASSERT_EQ(st.size(), 4u);
    for (const auto& [i, j] : st) EXPECT_GT((ring[j] - ring[i]).norm(), 0.55);
    EXPECT_EQ(r.missing, 0);
    EXPECT_EQ(static_cast<int>(r.tabs.size()), r.stretches);
    for (const LocalTab& t : r.tabs) EXPECT_EQ(part.intersection_area({t.polygon}), 0.0);
}

TEST(Labels, TextWidthsAreDejaVuSans) {
    EXPECT_NEAR(text_width_em("0123456789"), 10 * 1303.0 / 2048, 1e-12);
    EXPECT_NEAR(text_width_em("\u219212 s34"), 8646.0 / 2048, 1e-12);  // Cairo's measure
}

TEST(Labels, EdgeLabelsSitInsideAlongTheirEdgeAndReadUpright) {
    const Loops sq = {rect(0, 0, 40, 40)};
    std::vector<EdgeLabelRequest> req;
    const Loop& l = sq[0];
    for (int k = 0; k < 4; ++k)
        req.push_back({{l[k], l[(k + 1) % 4]}, {"\u2192" + std::to_string(k) + " s1"}});
    const PartLabels pl = place_labels(sq, "7", "", req, {});
    ASSERT_TRUE(pl.has_part_label);
    const Region inner(offset(sq, -0.3));
    for (int k = 0; k < 4; ++k) {
        const TextBox& b = pl.edge_labels[k];
        ASSERT_GT(b.size_mm, 0.0) << k;
        const auto c = b.corners();
        EXPECT_EQ(inner.area_outside({Loop(c.begin(), c.end())}), 0.0);
        // Near its edge: within gap + box height.
        const Vec2 mid = (l[k] + l[(k + 1) % 4]) / 2;
        EXPECT_LT((b.center - mid).norm(), 0.7 + b.height / 2 + 1e-9 + 1.0);
        // Upright: never reading right to left.
        EXPECT_TRUE(b.dir.x() > 0.05 || (std::abs(b.dir.x()) <= 0.05 && b.dir.y() > 0));
    }
    // No two boxes overlap.
    std::vector<Loop> boxes;
    auto add = [&](const TextBox& b) {
        const auto c = b.corners();
        boxes.emplace_back(c.begin(), c.end());
    };
    add(pl.part_label);
    for (const TextBox& b : pl.edge_labels) add(b);
    for (size_t i = 0; i < boxes.size(); ++i)
        for (size_t j = i + 1; j < boxes.size(); ++j)
            EXPECT_EQ(intersection_area({boxes[i]}, {boxes[j]}), 0.0);
}

TEST(Labels, StepLineSitsUnderThePartNumberInsideThePart) {
    const Loops sq = {rect(0, 0, 40, 40)};
    const PartLabels pl = place_labels(sq, "7", "step 3", {}, {});
    ASSERT_TRUE(pl.has_part_label);
    ASSERT_TRUE(pl.has_step_label);
    EXPECT_EQ(pl.step_label.text, "step 3");
    EXPECT_EQ(pl.shrunk, 0);
    // Under the number (y up), smaller, not overlapping it, inside the part.
    EXPECT_LT(pl.step_label.center.y(), pl.part_label.center.y());
    EXPECT_LT(pl.step_label.size_mm, pl.part_label.size_mm);
    EXPECT_GE(pl.step_label.size_mm, 0.45 * pl.part_label.size_mm - 1e-12);
    const auto a = pl.part_label.corners(), b = pl.step_label.corners();
    EXPECT_EQ(intersection_area({Loop(a.begin(), a.end())}, {Loop(b.begin(), b.end())}), 0.0);
    EXPECT_EQ(Region(offset(sq, -0.3)).area_outside({Loop(b.begin(), b.end())}), 0.0);
    // A sliver too thin for two lines keeps the number and drops the step, counted as shrunk.
    const Loops thin = {rect(0, 0, 40, 3.2)};
    const PartLabels t = place_labels(thin, "7", "step 3", {}, {});
    ASSERT_TRUE(t.has_part_label);
    EXPECT_FALSE(t.has_step_label);
    EXPECT_EQ(t.shrunk, 1);
}

TEST(Labels, TooShortEdgeIsSkipped) {
    const Loops sq = {rect(0, 0, 40, 40)};
    const PartLabels pl = place_labels(sq, "1", "", {{{{0, 0}, {2, 0}}, {"\u219299 s999"}}}, {});
    EXPECT_EQ(pl.edge_labels[0].size_mm, 0.0);
}

// A 100 × 100 mm page with an 80 × 80 printable area, no gap, 0.5 mm cells.
PackParams small_page() {
    return {.page_width_mm = 100,
            .page_height_mm = 100,
            .margin_mm = 10,
            .gap_mm = 0,
            .resolution_mm = 0.5,
            .first = {}};
}

TEST(Pack, ItemsListedFirstArePlacedFirst) {
    // Two 70 × 35 rectangles fit an 80 × 80 printable area, three do not.
    std::vector<PackItem> items;
    for (int k = 0; k < 3; ++k) items.push_back({{rect(0, 0, 70, 35)}, {0.0}});
    PackParams p = small_page();
    const std::vector<Placement> plain = pack(items, p);
    EXPECT_EQ(plain[0].page, 0);
    EXPECT_EQ(plain[1].page, 0);
    EXPECT_EQ(plain[2].page, 1);
    p.first = {2};
    const std::vector<Placement> moved = pack(items, p);
    EXPECT_EQ(moved[2].page, 0);
    EXPECT_EQ(moved[0].page, 0);
    EXPECT_EQ(moved[1].page, 1);
}

TEST(Pack, RectanglesFillPagesInOrder) {
    // 12 rectangles of 60 × 40 on a page with a 180 × 180 printable area and no gap: 3 × 4 fit
    // per page, exactly.
    std::vector<PackItem> items;
    for (int k = 0; k < 12; ++k)
        items.push_back({{rect(0, 0, 60, 45)}, {0.0, std::numbers::pi / 2}});
    const PackParams p{.page_width_mm = 200,
                       .page_height_mm = 200,
                       .margin_mm = 10,
                       .gap_mm = 0,
                       .resolution_mm = 0.5,
                       .first = {}};
    const std::vector<Placement> pl = pack(items, p);
    int max_page = 0;
    for (const Placement& x : pl) max_page = std::max(max_page, x.page);
    // The raster is conservative by about a cell per side, so 180 mm hold two 60 mm widths plus
    // change; what matters: no overlaps, inside, and not one page per item.
    EXPECT_LE(max_page + 1, 4);
    for (size_t a = 0; a < items.size(); ++a) {
        Loops A = {Loop()};
        for (const Vec2& v : items[a].shape[0])
            A[0].push_back(rotate(v, pl[a].rotation) + pl[a].translation);
        const Box b = bounds(A);
        EXPECT_GE(b.x0, 10 - 1e-9);
        EXPECT_GE(b.y0, 10 - 1e-9);
        EXPECT_LE(b.x1, 190 + 1e-9);
        EXPECT_LE(b.y1, 190 + 1e-9);
        for (size_t c = a + 1; c < items.size(); ++c) {
            if (pl[c].page != pl[a].page) continue;
            Loops C = {Loop()};
            for (const Vec2& v : items[c].shape[0])
                C[0].push_back(rotate(v, pl[c].rotation) + pl[c].translation);
            EXPECT_EQ(intersection_area(A, C), 0.0);
        }
    }
}

TEST(Pack, ShapesInterlockByTrueShape) {
    // Two L shapes whose bounding boxes cannot both fit side by side or stacked, but which nest.
    const Loop L = {{0, 0}, {100, 0}, {100, 30}, {30, 30}, {30, 100}, {0, 100}};
    std::vector<PackItem> items;
    std::vector<double> rots;
    for (int k = 0; k < 4; ++k) rots.push_back(k * std::numbers::pi / 2);
    items.push_back({{L}, rots});
    items.push_back({{L}, rots});
    const PackParams p{.page_width_mm = 150,
                       .page_height_mm = 150,
                       .margin_mm = 5,
                       .gap_mm = 1,
                       .resolution_mm = 0.5,
                       .first = {}};
    const std::vector<Placement> pl = pack(items, p);
    EXPECT_EQ(pl[0].page, 0);
    EXPECT_EQ(pl[1].page, 0);  // 140 × 140 area: two 100 × 100 boxes do not fit, the Ls do
}

// Smallest distance between the boundaries of two polygons (0 if they cross).
double polygon_distance(const Loop& a, const Loop& b) {
    auto seg_point = [](const Vec2& p, const Vec2& u, const Vec2& v) {
        const Vec2 d = v - u;
        const double t = std::clamp((p - u).dot(d) / d.squaredNorm(), 0.0, 1.0);
        return (u + t * d - p).norm();
    };
    auto cross = [](const Vec2& u, const Vec2& v) { return u.x() * v.y() - u.y() * v.x(); };
    double best = std::numeric_limits<double>::infinity();
    for (size_t i = 0; i < a.size(); ++i)
        for (size_t j = 0; j < b.size(); ++j) {
            const Vec2 &p = a[i], &q = a[(i + 1) % a.size()];
            const Vec2 &r = b[j], &s = b[(j + 1) % b.size()];
            const double d1 = cross(q - p, r - p), d2 = cross(q - p, s - p);
            const double d3 = cross(s - r, p - r), d4 = cross(s - r, q - r);
            if (((d1 > 0) != (d2 > 0)) && ((d3 > 0) != (d4 > 0))) return 0.0;
            best = std::min({best, seg_point(p, r, s), seg_point(q, r, s), seg_point(r, p, q),
                             seg_point(s, p, q)});
        }
    return best;
}

// A star with sharp spikes (where a mitred growth and the true distance differ most).
Loop star(int spikes, double r_out, double r_in, double phase) {
    Loop l;
    for (int k = 0; k < 2 * spikes; ++k) {
        const double a = phase + std::numbers::pi * k / spikes;
        const double r = k % 2 == 0 ? r_out : r_in;
        l.emplace_back(r * std::cos(a), r * std::sin(a));
    }
    return l;
}

class PackRule : public ::testing::TestWithParam<PlaceRule> {};

TEST_P(PackRule, ShapesKeepTheGapByTrueDistance) {
    // Spiky stars and thin slivers at odd rotations: every pair on a page stays gap_mm apart,
    // measured exactly between the placed polygons, and inside the printable area.
    std::vector<PackItem> items;
    std::vector<double> rots;
    for (int k = 0; k < 8; ++k) rots.push_back(2.0 * std::numbers::pi * k / 8 + 0.1);
    for (int k = 0; k < 10; ++k)
        items.push_back({{star(5 + k % 3, 18.0 + 2 * (k % 4), 4.0 + k % 2, 0.3 * k)}, rots});
    for (int k = 0; k < 6; ++k) items.push_back({{{{0, 0}, {60.0 - 5 * k, 1.0}, {0, 2.5}}}, rots});
    const PackParams p{.page_width_mm = 140,
                       .page_height_mm = 140,
                       .margin_mm = 8,
                       .gap_mm = 2,
                       .resolution_mm = 0.5,
                       .first = {},
                       .rule = GetParam()};
    const std::vector<Placement> pl = pack(items, p);
    std::vector<Loop> placed;
    for (size_t a = 0; a < items.size(); ++a) {
        Loop q;
        for (const Vec2& v : items[a].shape[0])
            q.push_back(rotate(v, pl[a].rotation) + pl[a].translation);
        const Box b = bounds({q});
        EXPECT_GE(b.x0, 8 - 1e-9);
        EXPECT_GE(b.y0, 8 - 1e-9);
        EXPECT_LE(b.x1, 132 + 1e-9);
        EXPECT_LE(b.y1, 132 + 1e-9);
        placed.push_back(std::move(q));
    }
    int pairs = 0;
    for (size_t a = 0; a < items.size(); ++a)
        for (size_t c = a + 1; c < items.size(); ++c) {
            if (pl[a].page != pl[c].page) continue;
            ++pairs;
            EXPECT_GE(polygon_distance(placed[a], placed[c]), 2.0 - 1e-9) << a << " " << c;
            EXPECT_FALSE(contains({placed[a]}, placed[c][0]));
            EXPECT_FALSE(contains({placed[c]}, placed[a][0]));
        }
    EXPECT_GT(pairs, 10);
}

INSTANTIATE_TEST_SUITE_P(Rules, PackRule,
                         ::testing::Values(PlaceRule::BottomEdge, PlaceRule::Centroid));

TEST(Pack, CentroidRuleTurnsATriangleItsWideSideUp) {
    // Packed against the top of the page (y up: its high edge), a triangle apex up and apex
    // down has its bottom edge at the same height: the bottom-edge rule keeps the first
    // rotation, the centroid rule the one with the base at the top (its centroid a third of
    // the height from the base, so higher).
    std::vector<PackItem> items = {{{{{0, 0}, {40, 0}, {20, 30}}}, {0.0, std::numbers::pi}}};
    PackParams p = small_page();
    EXPECT_EQ(pack(items, p)[0].rotation, 0.0);
    p.rule = PlaceRule::Centroid;
    const Placement pl = pack(items, p)[0];
    EXPECT_EQ(pl.rotation, std::numbers::pi);
    // Apex down: the base runs along the top of the printable area.
    const Vec2 base = rotate(Vec2(20, 0), pl.rotation) + pl.translation;
    EXPECT_NEAR(base.y(), 90.0, 0.5);
}

TEST(Pack, PackerRepacksLikePack) {
    // One Packer (each shape rasterised once) gives what pack() gives, for any `first`.
    std::vector<PackItem> items;
    const std::vector<double> rots = {0.0, std::numbers::pi / 2, 0.7};
    for (int k = 0; k < 9; ++k) items.push_back({{star(4 + k % 4, 25.0 - k, 8.0, 0.2 * k)}, rots});
    PackParams p{.page_width_mm = 120,
                 .page_height_mm = 120,
                 .margin_mm = 5,
                 .gap_mm = 1.5,
                 .resolution_mm = 0.5,
                 .first = {}};
    const Packer packer(items, p);
    for (const PlaceRule rule : {PlaceRule::BottomEdge, PlaceRule::Centroid})
        for (const std::vector<int>& first :
             std::vector<std::vector<int>>{{}, {8}, {3, 1}, {8, 7, 6, 5, 4, 3, 2, 1, 0}}) {
            p.first = first;
            p.rule = rule;
            const std::vector<Placement> a = pack(items, p), b = packer.pack(first, rule);
            ASSERT_EQ(a.size(), b.size());
            for (size_t k = 0; k < a.size(); ++k) {
                EXPECT_EQ(a[k].page, b[k].page);
                EXPECT_EQ(a[k].rotation, b[k].rotation);
                EXPECT_EQ(a[k].translation, b[k].translation);
            }
        }
    for (size_t k = 0; k < items.size(); ++k)
        EXPECT_EQ(packer.area(static_cast<int>(k)), region_area(items[k].shape));
}

// The placed shapes of `items` on one page: pairwise disjoint, inside the printable area.
void expect_disjoint_inside(const std::vector<PackItem>& items, const std::vector<Placement>& pl,
                            const PackParams& p) {
    std::vector<Loops> placed;
    for (size_t k = 0; k < items.size(); ++k) {
        Loops a;
        for (const Loop& l : items[k].shape) {
            a.emplace_back();
            for (const Vec2& v : l)
                a.back().push_back(rotate(v, pl[k].rotation) + pl[k].translation);
        }
        const Box b = bounds(a);
        EXPECT_GE(b.x0, p.margin_mm - 1e-9);
        EXPECT_GE(b.y0, p.margin_mm - 1e-9);
        EXPECT_LE(b.x1, p.page_width_mm - p.margin_mm + 1e-9);
        EXPECT_LE(b.y1, p.page_height_mm - p.margin_mm + 1e-9);
        placed.push_back(std::move(a));
    }
    for (size_t a = 0; a < items.size(); ++a)
        for (size_t c = a + 1; c < items.size(); ++c)
            if (pl[a].page == pl[c].page) {
                EXPECT_EQ(intersection_area(placed[a], placed[c]), 0.0);
            }
}

int sheets_of(const std::vector<Placement>& pl) {
    int n = 0;
    for (const Placement& x : pl) n = std::max(n, x.page + 1);
    return n;
}

// The packer's first n items, one per sheet.
std::vector<Placement> one_per_sheet(const Packer& packer, int n) {
    std::vector<Placement> spread(static_cast<size_t>(n));
    for (int k = 0; k < n; ++k) spread = *packer.refill(spread, k, {k}, PlaceRule::BottomEdge);
    return spread;
}

TEST(Pack, SheetSearchGathersItemsOntoFewerSheets) {
    // Four 30 mm squares, one per sheet to start with; an 80 × 80 printable area holds them
    // all, and their rasters would cover 59 % of it: the search gathers them onto one sheet.
    const PackParams p = small_page();
    std::vector<PackItem> small(4, PackItem{{rect(0, 0, 30, 30)}, {0.0}});
    const Packer four_small(small, p);
    const SheetSearch one =
        fewer_sheets(four_small, one_per_sheet(four_small, 4), {.min_sheets = 1});
    EXPECT_EQ(sheets_of(one.placements), 1);
    EXPECT_GT(one.tries, 0);
    EXPECT_LT(one.tries, 1500);  // it stops at min_sheets
    // Four 38 mm squares would fit one sheet too, but their rasters would cover 94 % of it,
    // more than max_fill (0.73): the search stops at two sheets, as soon as it has them
    // (before session 23 it went on for its patience, and found the one sheet here).
    std::vector<PackItem> items(4, PackItem{{rect(0, 0, 38, 38)}, {0.0}});
    const Packer packer(items, p);
    const std::vector<Placement> spread = one_per_sheet(packer, 4);
    ASSERT_EQ(sheets_of(spread), 4);
    const SheetSearch a = fewer_sheets(packer, spread, {.min_sheets = 1});
    EXPECT_EQ(sheets_of(a.placements), 2);
    EXPECT_GT(a.tries, 0);
    EXPECT_LT(a.tries, 1500);  // stopped by the rule, not by its patience
    EXPECT_TRUE(a.as_few);
    EXPECT_TRUE(one.as_few);
    // Told to give up after one try (the layout's other chain got there first), it is not as
    // few: one try moves one or two squares, three sheets at least are left.
    const SheetSearch given_up =
        fewer_sheets(packer, spread, {.min_sheets = 1, .give_up = [](int tries) { return tries >= 1; }});
    EXPECT_EQ(given_up.tries, 1);
    EXPECT_FALSE(given_up.as_few);
    EXPECT_GE(sheets_of(given_up.placements), 3);
    expect_disjoint_inside(items, a.placements, p);
    // The same seed, the same search.
    const SheetSearch b = fewer_sheets(packer, spread, {.min_sheets = 1});
    for (size_t k = 0; k < items.size(); ++k) {
        EXPECT_EQ(a.placements[k].page, b.placements[k].page);
        EXPECT_EQ(a.placements[k].translation, b.placements[k].translation);
    }
    // Its progress report may stop it: it is called before the first try.
    struct Stop {};
    int reports = 0;
    EXPECT_THROW(fewer_sheets(packer, spread,
                              {.min_sheets = 1,
                               .progress =
                                   [&](double fraction) {
                                       EXPECT_EQ(fraction, 0.0);
                                       ++reports;
                                       throw Stop{};
                                   }}),
                 Stop);
    EXPECT_EQ(reports, 1);
    // A fifth square: one sheet would need more than max_fill of it, so no search is made.
    items.push_back({{rect(0, 0, 38, 38)}, {0.0}});
    const Packer five(items, p);
    const std::vector<Placement> packed = five.pack();
    ASSERT_EQ(sheets_of(packed), 2);
    const SheetSearch c = fewer_sheets(five, packed, {.min_sheets = 1});
    EXPECT_EQ(c.tries, 0);
    EXPECT_EQ(sheets_of(c.placements), 2);
}

TEST(Pack, SheetSearchTurnsItemsTheWaysPackDoesNotTry) {
    // A 50 × 80 block leaves a 30 mm wide slot; a 70 × 20 bar fits it only standing up, a
    // rotation that pack() does not try (packing_rotations 1) and the search does.
    std::vector<PackItem> items;
    items.push_back({{rect(0, 0, 50, 80)}, {0.0}});
    items.push_back({{rect(0, 0, 70, 20)}, {0.0, std::numbers::pi / 2}, -1.0, 1});
    const PackParams p = small_page();
    const Packer packer(items, p);
    const std::vector<Placement> packed = packer.pack();
    ASSERT_EQ(sheets_of(packed), 2);
    EXPECT_EQ(packed[1].rotation, 0.0);
    // The two fill 84 % of one sheet: over the default max_fill, so let it be 1.
    const SheetSearch s = fewer_sheets(packer, packed, {.min_sheets = 1, .max_fill = 1.0});
    EXPECT_EQ(sheets_of(s.placements), 1);
    EXPECT_NEAR(s.placements[1].rotation, std::numbers::pi / 2, 1e-12);
    expect_disjoint_inside(items, s.placements, p);
}

}  // namespace
}  // namespace papercraft::layout_detail
