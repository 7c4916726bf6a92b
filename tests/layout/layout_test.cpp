// Layout: known answers on generated nets, the oracles (no overlaps, inside the margins, both
// printed edges of a seam equally long, every glued seam has a tab or is counted), determinism,
// the part-too-big failure and bad input.
#include "papercraft/layout/layout.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <numbers>
#include <set>

#include "papercraft/core/error.hpp"
#include "papercraft/layout/detail/polygon.hpp"
#include "support/flat_shapes.hpp"

namespace papercraft {
namespace {

using layout_detail::bounds;
using layout_detail::Box;

// Every oracle that holds for any successful layout.
void expect_valid(const LayoutInput& in, const LayoutResult& L) {
    ASSERT_EQ(L.status, LayoutStatus::Ok) << L.message;
    const LayoutCheck c = check_layout(L);
    EXPECT_EQ(c.overlaps, 0);
    EXPECT_EQ(c.outside_margins, 0);
    EXPECT_EQ(c.labels_outside, 0);
    for (const std::string& p : c.problems) ADD_FAILURE() << p;
    EXPECT_EQ(L.metrics.overlaps, 0);
    EXPECT_EQ(L.metrics.outside_margins, 0);

    // Every part placed once, on an existing page.
    ASSERT_EQ(L.parts.size(), in.parts.size());
    for (const PlacedPart& p : L.parts) {
        EXPECT_GE(p.page, 0);
        EXPECT_LT(p.page, L.metrics.pages);
    }
    // Both printed edges of each seam have the same length (rigid motions only).
    for (const SeamEdges& s : L.seams) {
        if (s.part_b < 0) continue;
        EXPECT_NEAR(s.length_mm[0], s.length_mm[1], 1e-3 * std::max(s.length_mm[0], s.length_mm[1]))
            << "seam " << s.id;
        EXPECT_GT(s.length_mm[0], 0.0);
    }
    // Every glued seam has a tab, or is counted as dropped with a reason.
    int glued = 0, with_tab = 0;
    std::set<int> dropped;
    for (const TabIssue& t : L.tab_issues)
        if (t.dropped) {
            EXPECT_FALSE(t.reason.empty());
            dropped.insert(t.seam);
        }
    for (const SeamEdges& s : L.seams) {
        if (s.part_b < 0) {
            EXPECT_EQ(s.tab_part, -1);
            continue;
        }
        ++glued;
        if (s.tab_part >= 0) {
            ++with_tab;
            EXPECT_TRUE(s.tab_part == s.part_a || s.tab_part == s.part_b);
            // That part really carries tabs on this seam, the other none.
            int on_tab_part = 0, on_other = 0;
            for (const PlacedPart& p : L.parts)
                for (const Tab& t : p.tabs)
                    if (t.seam == s.id) (p.id == s.tab_part ? on_tab_part : on_other)++;
            EXPECT_GT(on_tab_part, 0) << "seam " << s.id;
            EXPECT_EQ(on_other, 0) << "seam " << s.id;
        } else {
            EXPECT_TRUE(dropped.count(s.id)) << "seam " << s.id << " has no tab and no reason";
        }
    }
    const int dropped_seams =
        static_cast<int>(dropped.size()) - static_cast<int>(dropped.count(-1));
    EXPECT_EQ(with_tab + dropped_seams, glued);
    EXPECT_EQ(c.seams_without_tab, dropped_seams);
    EXPECT_LE(c.seam_print_mismatch_max, 1e-3);
    EXPECT_EQ(L.metrics.seams_without_tab, c.seams_without_tab);
    // Counts agree with what is there.
    int trapezoids = 0;
    for (const PlacedPart& p : L.parts) trapezoids += static_cast<int>(p.tabs.size());
    EXPECT_EQ(trapezoids, L.metrics.tab_pieces);
    int labels = 0;
    for (const PlacedPart& p : L.parts)
        for (const Label& l : p.labels) labels += l.kind != LabelKind::Step;  // with its number
    EXPECT_EQ(labels, L.metrics.labels_placed);
    EXPECT_GT(L.metrics.paper_used, 0.0);
    EXPECT_LE(L.metrics.paper_used, 1.0);
}

LayoutOptions options(double scale) {
    LayoutOptions o;
    o.scale_mm_per_unit = scale;
    o.size_mm = 200.0;
    return o;
}

TEST(Layout, LoneSquareHasOnlyItsNumberAndOneCutLine) {
    const LayoutInput in = test::lone_square();
    const LayoutResult L = lay_out(in, options(50.0));
    expect_valid(in, L);
    EXPECT_EQ(L.metrics.pages, 1);
    EXPECT_EQ(L.metrics.tabs, 0);
    EXPECT_EQ(L.metrics.tab_pieces, 0);
    const PlacedPart& p = L.parts[0];
    ASSERT_EQ(p.labels.size(), 1u);
    EXPECT_EQ(p.labels[0].kind, LabelKind::Part);
    EXPECT_EQ(p.labels[0].text, "0");
    EXPECT_NEAR(p.labels[0].size_mm, 12.0, 1e-9);  // a 50 mm square takes the largest number
    ASSERT_EQ(p.cut_contours.size(), 1u);
    EXPECT_EQ(p.cut_contours[0].size(), 4u);
    EXPECT_TRUE(p.fold_lines.empty());
    // The number sits in the middle of the square, horizontally.
    const Box b = bounds(p.loops);
    EXPECT_NEAR(p.labels[0].center.x(), (b.x0 + b.x1) / 2, 0.2);
    EXPECT_NEAR(p.labels[0].center.y(), (b.y0 + b.y1) / 2, 0.2);
    EXPECT_NEAR(std::sin(p.labels[0].angle), 0.0, 1e-9);
    EXPECT_GT(std::cos(p.labels[0].angle), 0.0);
    // Square stays square: 50 mm sides.
    EXPECT_NEAR(b.width(), 50.0, 1e-6);
    EXPECT_NEAR(b.height(), 50.0, 1e-6);
}

// Part 0, step 1, of the given four-point loops, every edge a border seam.
LayoutInput part_of_quads(const std::vector<std::vector<Vec2>>& loops) {
    LayoutInput in;
    FlatOutline p;
    p.id = 0;
    p.step = 1;
    p.loops = loops;
    for (int l = 0; l < static_cast<int>(loops.size()); ++l)
        for (int k = 0; k < 4; ++k) {
            in.seams.push_back({4 * l + k, 0, -1});
            p.pieces.push_back({.seam = 4 * l + k, .loop = l, .begin = k, .count = 2, .neighbor = -1});
        }
    in.parts.push_back(p);
    return in;
}

TEST(Layout, PartInTwoPiecesHasItsNumberInEach) {
    // A part whose paper is two squares (unfold splits a part so where its outline turns
    // inside out): each piece shows the part number, the step only the first (larger) one.
    const LayoutInput in =
        part_of_quads({{{0, 0}, {1, 0}, {1, 1}, {0, 1}}, {{1.5, 0}, {2.2, 0}, {2.2, 0.7}, {1.5, 0.7}}});
    const LayoutResult L = lay_out(in, options(50.0));
    expect_valid(in, L);
    const PlacedPart& placed = L.parts[0];
    std::vector<Vec2> numbers;
    int steps = 0;
    for (const Label& label : placed.labels) {
        if (label.kind == LabelKind::Part) {
            EXPECT_EQ(label.text, "0");
            numbers.push_back(label.center);
        }
        steps += label.kind == LabelKind::Step ? 1 : 0;
    }
    ASSERT_EQ(numbers.size(), 2u);
    EXPECT_EQ(steps, 1);
    for (int l = 0; l < 2; ++l)
        EXPECT_EQ(std::count_if(numbers.begin(), numbers.end(),
                                [&](const Vec2& c) { return layout_detail::contains({placed.loops[l]}, c); }),
                  1);
}

TEST(Layout, OutlineStillOverItselfIsLabelledAsPrinted) {
    // Two counter-clockwise squares over each other (an outline unfold could not settle): as
    // printed, even-odd, their overlap is not paper, and no label may go there.
    const LayoutInput in = part_of_quads(
        {{{0, 0}, {1, 0}, {1, 1}, {0, 1}}, {{0.5, 0.2}, {1.5, 0.2}, {1.5, 0.8}, {0.5, 0.8}}});
    const LayoutResult L = lay_out(in, options(50.0));
    EXPECT_EQ(check_layout(L).labels_outside, 0);
    int numbers = 0;
    for (const Label& label : L.parts[0].labels) numbers += label.kind == LabelKind::Part ? 1 : 0;
    EXPECT_EQ(numbers, 1);
}

TEST(Layout, LoopInsideTheOutlineTheSameWayRoundIsLabelledAsPrinted) {
    // A counter-clockwise square inside another (a hole whose development turned inside out:
    // paper twice over, camel.off's part 13): printed and checked even-odd, the inner square
    // is a hole, and no label may go there (paper_pieces alone would make it a second piece).
    const LayoutInput in = part_of_quads(
        {{{0, 0}, {2, 0}, {2, 2}, {0, 2}}, {{0.2, 0.2}, {1.0, 0.2}, {1.0, 1.0}, {0.2, 1.0}}});
    const LayoutResult L = lay_out(in, options(50.0));
    EXPECT_EQ(check_layout(L).labels_outside, 0);
    EXPECT_EQ(L.metrics.overlaps, 0);
    int numbers = 0;
    for (const Label& label : L.parts[0].labels) numbers += label.kind == LabelKind::Part ? 1 : 0;
    EXPECT_EQ(numbers, 1);
}

TEST(Layout, CubeNetGetsTwelveTabsAndAllLabels) {
    const LayoutInput in = test::cube_net();
    const LayoutResult L = lay_out(in, options(40.0));
    expect_valid(in, L);
    EXPECT_EQ(L.metrics.pages, 1);
    EXPECT_EQ(L.metrics.tabs, 12);
    EXPECT_EQ(L.metrics.tab_pieces, 12);  // straight edges: one trapezoid each
    EXPECT_EQ(L.metrics.tabs_dropped, 0);
    EXPECT_EQ(L.metrics.labels_placed, 6 + 24);
    EXPECT_EQ(L.metrics.labels_skipped, 0);
    int folds = 0, cuts = 0;
    for (const PlacedPart& p : L.parts) {
        folds += static_cast<int>(p.fold_lines.size());
        cuts += static_cast<int>(p.cut_contours.size());
        // The seam labels name the neighbour and the seam, the same seam id on both edges.
        for (const Label& l : p.labels) {
            if (l.kind != LabelKind::Seam) continue;
            const LayoutSeam& s = in.seams[l.seam];
            const int other = s.part_a == p.id ? s.part_b : s.part_a;
            EXPECT_EQ(l.text, "\u2192" + std::to_string(other) + " s" + std::to_string(l.seam));
        }
    }
    EXPECT_EQ(folds, 12);
    EXPECT_EQ(cuts, 6);
    // Tab geometry: the nominal tab is 6 mm high with 55° sides.
    for (const PlacedPart& p : L.parts)
        for (const Tab& t : p.tabs) {
            ASSERT_EQ(t.polygon.size(), 4u);
            ASSERT_EQ(t.hinge_points, 2);
            if (t.reduced) continue;
            const Vec2 a = t.polygon[0], b = t.polygon[1];
            const Vec2 d = (b - a).normalized();
            const double h =
                std::abs(d.x() * (t.polygon[2] - a).y() - d.y() * (t.polygon[2] - a).x());
            EXPECT_NEAR(h, 6.0, 1e-6);
            const double top = (t.polygon[2] - t.polygon[3]).norm();
            EXPECT_NEAR(top, 40.0 - 2 * 6.0 / std::tan(0.96), 1e-6);
        }
}

TEST(Layout, ASeamPrintedOnOnePartOnlyGetsNoTabAndNoLabel) {
    // The unfolding can cut a seam's piece out of one part's outline (crossing removal); the
    // other part still prints its edge, which has nothing to meet: it gets no tab and no
    // "→N sK" label that would send the builder looking for sK on part N. The cube net with
    // seam 0 gone from its second part (a free edge there).
    LayoutInput in = test::cube_net();
    const int b = in.seams[0].part_b;
    for (FlatOutline& p : in.parts)
        if (p.id == b)
            for (OutlinePiece& pc : p.pieces)
                if (pc.seam == 0) pc.seam = -1, pc.neighbor = -1;
    const LayoutResult L = lay_out(in, options(40.0));
    ASSERT_EQ(L.status, LayoutStatus::Ok) << L.message;
    EXPECT_EQ(L.metrics.tabs, 11);
    EXPECT_EQ(L.metrics.labels_placed, 6 + 22);
    bool said = false;
    for (const TabIssue& t : L.tab_issues) said |= t.seam == 0 && t.dropped;
    EXPECT_TRUE(said);
    for (const PlacedPart& p : L.parts)
        for (const Label& l : p.labels) EXPECT_FALSE(l.kind == LabelKind::Seam && l.seam == 0) << l.text;
}

TEST(Layout, TabsAlternateBetweenPartsWhenBothSidesHaveRoom) {
    const LayoutInput in = test::cube_net();
    const LayoutResult L = lay_out(in, options(40.0));
    std::vector<int> per_part(6, 0);
    for (const SeamEdges& s : L.seams) {
        ASSERT_GE(s.tab_part, 0);
        per_part[s.tab_part]++;
    }
    // 12 tabs over 6 faces, roughly balanced (the choice is greedy, in seam order).
    for (int n : per_part) {
        EXPECT_GE(n, 1);
        EXPECT_LE(n, 3);
    }
}

TEST(Layout, LPrismInnerCornerTabsAreReducedNotOverlapping) {
    const LayoutInput in = test::l_prism_net(0.5);
    const LayoutResult L = lay_out(in, options(40.0));
    expect_valid(in, L);
    EXPECT_EQ(L.metrics.tabs + L.metrics.tabs_dropped, 18);
    EXPECT_EQ(L.metrics.tabs_dropped, 0);
}

TEST(Layout, NarrowLPartReducesTabsAtItsInnerCorner) {
    // An L with arms 6 mm wide at scale: tabs on the inner edges meet in the corner.
    LayoutInput in;
    FlatOutline p;
    p.id = 0;
    p.loops = {{{0, 0}, {5, 0}, {5, 1}, {1, 1}, {1, 5}, {0, 5}}};
    for (int k = 0; k < 6; ++k) {
        in.seams.push_back({k, 0, 1 + k});
        p.pieces.push_back({.seam = k, .loop = 0, .begin = k, .count = 2, .neighbor = 1 + k});
    }
    in.parts.push_back(p);
    // Neighbours: rectangles with the matching edge, 1 unit deep, every other edge border.
    for (int k = 0; k < 6; ++k) {
        const Vec2 a = p.loops[0][k], b = p.loops[0][(k + 1) % 6];
        const double len = (b - a).norm();
        FlatOutline r;
        r.id = 1 + k;
        r.loops = {{{0, 0}, {len, 0}, {len, 1}, {0, 1}}};
        const int base = static_cast<int>(in.seams.size());
        r.pieces.push_back(
            {.seam = k, .loop = 0, .begin = 0, .count = 2, .neighbor = 0, .reversed = true});
        for (int e = 1; e < 4; ++e) {
            in.seams.push_back({base + e - 1, 1 + k, -1});
            r.pieces.push_back(
                {.seam = base + e - 1, .loop = 0, .begin = e, .count = 2, .neighbor = -1});
        }
        in.parts.push_back(r);
    }
    LayoutOptions o = options(10.0);
    o.tab_width_mm = 8.0;
    const LayoutResult L = lay_out(in, o);
    expect_valid(in, L);
    EXPECT_EQ(L.metrics.tabs + L.metrics.tabs_dropped, 6);
}

TEST(Layout, RingCutGetsOneTabOnOneCopy) {
    const LayoutInput in = test::cut_cylinder(1.0, 1.5, 48);
    const LayoutResult L = lay_out(in, options(15.0));
    expect_valid(in, L);
    EXPECT_EQ(L.metrics.tabs, 3);  // bottom ring, top ring, the cut
    int cut_tabs = 0;
    std::set<int> pieces;
    for (const Tab& t : L.parts[0].tabs)
        if (t.seam < 0) {
            ++cut_tabs;
            pieces.insert(t.piece);
        }
    EXPECT_EQ(cut_tabs, 1);
    ASSERT_EQ(pieces.size(), 1u);
    EXPECT_TRUE(*pieces.begin() == 1 || *pieces.begin() == 3);
    // Both copies of the cut carry the cut label.
    int cut_labels = 0;
    for (const Label& l : L.parts[0].labels)
        if (l.text == "\u21920 c") ++cut_labels;
    EXPECT_EQ(cut_labels, 2);
    // A tab on a cap's curved edge is a row of short trapezoids; on the straight edge, one.
    for (const SeamEdges& s : L.seams) {
        int n = 0;
        for (const PlacedPart& p : L.parts)
            for (const Tab& t : p.tabs) n += t.seam == s.id;
        if (s.tab_part == 0)
            EXPECT_EQ(n, 1);
        else
            EXPECT_GT(n, 8);
    }
}

// A cone's band rolled out: an annulus sector of 350° between radii 0.1 and 4, its two radial
// edges the copies of the ring cut, each sampled at `cut_points` points; both rims on the mesh
// border.
LayoutInput cut_band(int cut_points) {
    const double r0 = 0.1, r1 = 4.0, sector = 350.0 * std::numbers::pi / 180.0;
    constexpr int kArc = 120;
    auto at = [](double r, double a) { return Vec2(r * std::cos(a), r * std::sin(a)); };
    LayoutInput in;
    in.seams = {{0, 0, -1}, {1, 0, -1}};
    FlatOutline band;
    band.id = 0;
    std::vector<Vec2> loop;
    auto piece = [&](int seam, int count, int twin) {
        band.pieces.push_back({.seam = seam, .loop = 0, .begin = static_cast<int>(loop.size()),
                               .count = count, .neighbor = seam < 0 ? 0 : -1, .cut_twin = twin});
    };
    piece(0, kArc + 1, -1);  // the outer rim, counter-clockwise
    for (int k = 0; k < kArc; ++k) loop.push_back(at(r1, sector * k / kArc));
    piece(-1, cut_points, 3);  // the cut at the sector's end, inwards
    for (int k = 0; k + 1 < cut_points; ++k)
        loop.push_back(at(r1 + (r0 - r1) * k / (cut_points - 1), sector));
    piece(1, kArc + 1, -1);  // the inner rim, back
    for (int k = 0; k < kArc; ++k) loop.push_back(at(r0, sector * (kArc - k) / kArc));
    piece(-1, cut_points, 1);  // the cut at angle 0, outwards
    for (int k = 0; k + 1 < cut_points; ++k)
        loop.push_back(at(r0 + (r1 - r0) * k / (cut_points - 1), 0.0));
    band.loops = {loop};
    in.parts.push_back(band);
    return in;
}

TEST(Layout, ABlockedTabOnARingCutIsHalvedWhereTheCutHasPointsBetweenItsEnds) {
    // The two copies of the cut are 10° apart: near the inner rim the gap between them is far
    // too narrow for a tab, so a tab along the whole cut overlaps the part on either copy.
    // With its two ends alone the cut gets none; with points between them (as the unfolding
    // gives it) the tab is halved, and the outer halves find room.
    const LayoutResult bare = lay_out(cut_band(2), options(15.0));
    expect_valid(cut_band(2), bare);
    EXPECT_EQ(bare.metrics.tabs, 0);
    EXPECT_EQ(bare.metrics.tabs_dropped, 1);

    const LayoutResult L = lay_out(cut_band(9), options(15.0));
    expect_valid(cut_band(9), L);
    EXPECT_EQ(L.metrics.tabs_dropped, 0);
    ASSERT_GE(L.metrics.tabs, 1);
    for (const Tab& t : L.parts[0].tabs) {
        EXPECT_LT(t.seam, 0);
        EXPECT_LT(t.hinge_points, 9);  // part of the cut, not all of it
    }
}

TEST(Layout, RimTabsGoOnTheCurvedEdgeTheyCanFollow) {
    // The cylinder's rims print straight on its side and round on its caps. A tab folds onto
    // its partner's paper: one long trapezoid on the side could not lie flat on a cap, the row
    // of short ones on the cap's round edge can. Both rims' tabs go on the caps.
    const LayoutInput in = test::cut_cylinder(1.0, 1.5, 48);
    const LayoutResult L = lay_out(in, options(15.0));
    expect_valid(in, L);
    for (const SeamEdges& s : L.seams) {
        EXPECT_EQ(s.tab_part, s.id + 1) << "seam " << s.id;
        int n = 0;
        for (const Tab& t : L.parts[s.id + 1].tabs) n += t.seam == s.id;
        EXPECT_GT(n, 8) << "seam " << s.id;
    }
    for (const Tab& t : L.parts[0].tabs) EXPECT_LT(t.seam, 0);  // the side: its cut's only
}

TEST(Layout, SeamSplitByTheRingCutIsOneSeam) {
    // The cut crosses the bottom ring: seam 0 is two pieces on the cylinder, one on its cap.
    LayoutInput in = test::cut_cylinder(1.0, 1.5, 48);
    FlatOutline& side = in.parts[0];
    OutlinePiece head = side.pieces[0], tail = side.pieces[0];
    head.count = 21;  // points 0..20
    tail.begin = 20;
    tail.count = 48 + 1 - 20;  // points 20..48
    side.pieces.erase(side.pieces.begin());
    side.pieces.insert(side.pieces.begin(), {head, tail});
    for (OutlinePiece& pc : side.pieces)
        if (pc.cut_twin >= 0) pc.cut_twin += 1;
    const LayoutResult L = lay_out(in, options(15.0));
    expect_valid(in, L);
    EXPECT_EQ(L.metrics.tabs, 3);
    EXPECT_NEAR(L.seams[0].length_mm[0], 2 * std::numbers::pi * 15.0, 1e-9);
}

TEST(Layout, CurvedSeamTrapezoidsFollowTheCurve) {
    // Force the tabs onto the caps by giving the side no room (tabs wider than... no: just check
    // any cap tab): each cap trapezoid's hinge is within the sagitta of its chord.
    const LayoutInput in = test::cut_cylinder(1.0, 1.5, 96);
    const LayoutResult L = lay_out(in, options(20.0));
    expect_valid(in, L);
    for (const PlacedPart& p : L.parts)
        for (const Tab& t : p.tabs) {
            const Vec2 a = t.polygon[0], b = t.polygon[t.hinge_points - 1];
            const Vec2 d = (b - a).normalized();
            for (int k = 0; k < t.hinge_points; ++k) {
                const Vec2 q = t.polygon[k] - a;
                EXPECT_LE(std::abs(d.x() * q.y() - d.y() * q.x()), 0.25 + 1e-9);
            }
        }
}

TEST(Layout, FrameHoleTabsGoIntoTheHole) {
    const LayoutInput in = test::frame_and_plug();
    const LayoutResult L = lay_out(in, options(30.0));
    expect_valid(in, L);
    EXPECT_EQ(L.metrics.tabs, 4);
}

TEST(Layout, ManyPartsFillSeveralPagesWithoutOverlap) {
    // 12 nets of cubes (72 squares of 45 mm): more than a page.
    LayoutInput in;
    for (int c = 0; c < 12; ++c) {
        LayoutInput cube = test::cube_net();
        const int part_base = static_cast<int>(in.parts.size());
        const int seam_base = static_cast<int>(in.seams.size());
        for (LayoutSeam s : cube.seams) {
            s.id += seam_base;
            s.part_a += part_base;
            if (s.part_b >= 0) s.part_b += part_base;
            in.seams.push_back(s);
        }
        for (FlatOutline p : cube.parts) {
            p.id += part_base;
            for (OutlinePiece& pc : p.pieces) {
                pc.seam += seam_base;
                if (pc.neighbor >= 0) pc.neighbor += part_base;
            }
            in.parts.push_back(p);
        }
    }
    const LayoutResult L = lay_out(in, options(45.0));
    expect_valid(in, L);
    // Lower bound from area: 72 squares with tabs of about 45×45 + 2×(6×(45−8.4)) mm².
    const double area = 72 * (45.0 * 45.0 + 2 * 6.0 * (45.0 - 6.0 / std::tan(0.96)));
    const double printable = 190.0 * 277.0;
    EXPECT_GE(L.metrics.pages, static_cast<int>(std::ceil(area / printable)));
    EXPECT_LE(L.metrics.pages, static_cast<int>(std::ceil(area / printable)) + 3);
    EXPECT_GT(L.metrics.paper_used, 0.35);
}

TEST(Layout, LampAndIcosahedronKit) {
    // Curved seams against straight and polygonal edges, two ring cuts, 24 parts.
    LayoutInput in = test::lamp_kit();
    test::append_input(in, test::icosahedron_net(0.6));
    for (double scale : {60.0, 25.0}) {
        const LayoutResult L = lay_out(in, options(scale));
        expect_valid(in, L);
        EXPECT_EQ(L.metrics.tabs, 3 + 2 + 30);
        EXPECT_EQ(L.metrics.tabs_dropped, 0);
        // Every label is placed or counted.
        int wanted = static_cast<int>(in.parts.size());
        for (const FlatOutline& p : in.parts)
            for (const OutlinePiece& pc : p.pieces) wanted += pc.neighbor >= 0;
        EXPECT_EQ(L.metrics.labels_placed + L.metrics.labels_skipped, wanted);
        // Labels never read right to left.
        for (const PlacedPart& p : L.parts)
            for (const Label& l : p.labels) {
                const double c = std::cos(l.angle), s = std::sin(l.angle);
                EXPECT_TRUE(c > 0.05 || (std::abs(c) <= 0.05 && s < 0.0)) << l.text;
            }
    }
}

TEST(Layout, StepNumbersGoUnderThePartNumbers) {
    LayoutInput in = test::lamp_kit();
    test::append_input(in, test::icosahedron_net(0.6));
    for (size_t k = 0; k < in.parts.size(); ++k) in.parts[k].step = static_cast<int>(k) + 1;
    const LayoutResult L = lay_out(in, options(60.0));
    expect_valid(in, L);
    int steps = 0;
    for (size_t k = 0; k < L.parts.size(); ++k) {
        const PlacedPart& p = L.parts[k];
        ASSERT_GE(p.labels.size(), 2u);
        ASSERT_EQ(p.labels[0].kind, LabelKind::Part);
        if (p.labels[1].kind != LabelKind::Step) continue;
        ++steps;
        EXPECT_EQ(p.labels[1].text, "step " + std::to_string(k + 1));
        // Under the number on the page (y down), horizontal.
        EXPECT_GT(p.labels[1].center.y(), p.labels[0].center.y());
        EXPECT_EQ(p.labels[1].angle, 0.0);
    }
    // At 60 mm per unit every part of this kit has room for both lines.
    EXPECT_EQ(steps, static_cast<int>(L.parts.size()));
    // Without steps there are no step labels and the same number of labels placed.
    LayoutInput plain = in;
    for (FlatOutline& p : plain.parts) p.step = 0;
    const LayoutResult P = lay_out(plain, options(60.0));
    for (const PlacedPart& p : P.parts)
        for (const Label& l : p.labels) EXPECT_NE(l.kind, LabelKind::Step);
    EXPECT_EQ(P.metrics.labels_placed + P.metrics.labels_skipped,
              L.metrics.labels_placed + L.metrics.labels_skipped);
}

TEST(Layout, JigsawWavySeams) {
    // Concave and convex curved seams sampled every 0.45 mm on paper.
    const LayoutInput in = test::jigsaw(4, 3, 1.0, 0.12, 0.01);
    const LayoutResult L = lay_out(in, options(45.0));
    expect_valid(in, L);
    EXPECT_EQ(L.metrics.tabs + L.metrics.tabs_dropped, 3 * 3 + 4 * 2);
    EXPECT_EQ(L.metrics.tabs_dropped, 0);
    EXPECT_GT(L.metrics.tab_pieces, 5 * L.metrics.tabs);  // rows of short trapezoids
    EXPECT_EQ(L.metrics.labels_skipped, 0);
    EXPECT_EQ(L.metrics.edges_without_label, 0);
}

TEST(Layout, TinyPartsSkipLabelsAndCountThem) {
    const LayoutInput in = test::icosahedron_net(0.6);
    const LayoutResult L = lay_out(in, options(8.0));  // 8 mm triangles
    expect_valid(in, L);
    EXPECT_GT(L.metrics.labels_skipped, 0);
    EXPECT_EQ(L.metrics.labels_placed + L.metrics.labels_skipped, 20 + 60);
    // Every edge of the net is one piece: the edges without a label are the seam labels
    // skipped, 60 less those placed.
    int seam_labels = 0;
    for (const PlacedPart& p : L.parts)
        for (const Label& l : p.labels) seam_labels += l.kind == LabelKind::Seam ? 1 : 0;
    EXPECT_GT(L.metrics.edges_without_label, 0);
    EXPECT_EQ(L.metrics.edges_without_label, 60 - seam_labels);
}

TEST(Layout, SameInputSameLayout) {
    const LayoutInput in = test::l_prism_net(0.7);
    const LayoutResult a = lay_out(in, options(35.0));
    const LayoutResult b = lay_out(in, options(35.0));
    ASSERT_EQ(a.parts.size(), b.parts.size());
    for (size_t i = 0; i < a.parts.size(); ++i) {
        EXPECT_EQ(a.parts[i].page, b.parts[i].page);
        EXPECT_EQ(a.parts[i].rotation, b.parts[i].rotation);
        ASSERT_EQ(a.parts[i].loops, b.parts[i].loops);
        ASSERT_EQ(a.parts[i].tabs.size(), b.parts[i].tabs.size());
        for (size_t t = 0; t < a.parts[i].tabs.size(); ++t)
            EXPECT_EQ(a.parts[i].tabs[t].polygon, b.parts[i].tabs[t].polygon);
        ASSERT_EQ(a.parts[i].labels.size(), b.parts[i].labels.size());
        for (size_t l = 0; l < a.parts[i].labels.size(); ++l)
            EXPECT_EQ(a.parts[i].labels[l].center, b.parts[i].labels[l].center);
    }
}

// 101 consecutive outline points (mm) of a part of stanford-bunny.obj's kit, round a place where
// the unfolded outline doubles back on itself: points 33 → 34 → 35 run one way and 35 → 36 comes
// back within 0.2–0.4 µm of them, finer than the 1 µm grid of the overlap tests.
const std::vector<Vec2> kFoldedOutline = {
    {0.000000, 0.000000},   {0.218546, 0.049545},   {0.436250, 0.099465},   {0.653116, 0.149761},
    {0.869149, 0.200434},   {1.080939, 0.254358},   {1.291144, 0.309415},   {1.500607, 0.364914},
    {1.709334, 0.420855},   {1.917330, 0.477238},   {2.124601, 0.534065},   {2.331842, 0.558124},
    {2.538786, 0.550883},   {2.744706, 0.543912},   {2.949605, 0.537215},   {3.153486, 0.530795},
    {3.356353, 0.524653},   {3.558210, 0.518794},   {3.759044, 0.513121},   {3.952935, 0.473699},
    {4.145756, 0.434415},   {4.337512, 0.395270},   {4.528206, 0.356266},   {4.717842, 0.317405},
    {4.906422, 0.278689},   {5.093952, 0.240118},   {5.243329, 0.169662},   {5.366596, 0.076990},
    {5.494515, -0.014946},  {5.666605, -0.097335},  {5.837666, -0.179814},  {6.007703, -0.262386},
    {6.176719, -0.345051},  {6.677793, -0.502327},  {6.653737, -0.643711},  {6.649804, -0.667840},
    {6.689629, -0.434767},  {6.734625, -0.188586},  {6.782471, 0.057108},   {6.833146, 0.302216},
    {6.886625, 0.546647},   {6.942922, 0.790486},   {7.002032, 1.033728},   {7.063927, 1.276279},
    {7.128574, 1.518046},   {7.195959, 1.759021},   {7.266101, 1.999297},   {7.338965, 2.238790},
    {7.414512, 2.477412},   {7.492702, 2.715089},   {7.573556, 2.951922},   {7.657053, 3.187896},
    {7.743150, 3.422929},   {7.831799, 3.656940},   {7.922976, 3.889915},   {8.016701, 4.121958},
    {8.112933, 4.353003},   {8.211620, 4.582978},   {8.312710, 4.811812},   {8.416207, 5.039568},
    {8.522109, 5.266285},   {8.630364, 5.491895},   {8.740916, 5.716335},   {8.853717, 5.939557},
    {8.968795, 6.161663},   {9.086118, 6.382637},   {9.205633, 6.602424},   {9.327284, 6.820967},
    {9.451035, 7.038252},   {9.576917, 7.254376},   {9.704885, 7.469303},   {9.834883, 7.682983},
    {9.966857, 7.895370},   {10.100791, 8.106483},  {10.236706, 8.316395},  {10.374549, 8.525062},
    {10.514267, 8.732443},  {10.655806, 8.938500},  {10.799176, 9.143285},  {10.944377, 9.346834},
    {11.091356, 9.549107},  {11.240062, 9.750071},  {11.390447, 9.949695},  {11.542541, 10.148055},
    {11.696323, 10.345153}, {11.851742, 10.540956}, {12.008751, 10.735436}, {12.167313, 10.928580},
    {12.327465, 11.120462}, {12.489172, 11.311066}, {12.652387, 11.500366}, {12.817065, 11.688337},
    {12.983187, 11.874985}, {13.150784, 12.060369}, {13.319815, 12.244469}, {13.490236, 12.427261},
    {13.662004, 12.608721}, {13.835122, 12.788878}, {14.009607, 12.967770}, {14.185415, 13.145374},
    {14.362506, 13.321668},
};

// The folded run closed into a band-shaped part, turned by `turn`; the page's frame moved by
// `margin_shift` through the margin. The tab goes on the ring-cut copy that starts at point 34
// (its twin is too short for one), so a trapezoid on its first stretch would have its hinge
// start on the fold, its near side cross the way back a fraction of a micrometre from point
// 34, and a speck of the part's fold inside it. `squeeze` scales how far points 33 and 34 lie
// from the way back (1: as on the mesh, 0.2–0.4 µm).
LayoutInput folded_part(double turn, double squeeze) {
    std::vector<Vec2> pts = kFoldedOutline;
    const Vec2 a0 = pts[35], d = (pts[36] - pts[35]).normalized();
    for (int k : {33, 34}) {
        const Vec2 r = pts[k] - a0;
        const Vec2 along = d * r.dot(d);
        pts[k] = a0 + along + (r - along) * squeeze;
    }
    const Vec2 chord = pts.back() - pts.front();
    const Vec2 inward = Vec2(-chord.y(), chord.x()).normalized() * 25.0;
    const Vec2 a = pts.back() + inward, b = pts.front() + inward;
    pts.push_back(a);
    pts.push_back(a + (b - a).normalized() * 0.4);  // under the 0.5 mm hinge: no tab
    pts.push_back(b);
    LayoutInput in;
    in.seams = {{0, 0, -1}, {1, 0, -1}, {2, 0, -1}};
    FlatOutline p;
    p.id = 0;
    std::vector<Vec2> loop;
    for (const Vec2& v : pts) loop.push_back(layout_detail::rotate(v, turn));
    p.loops = {loop};
    p.pieces = {{.seam = 0, .loop = 0, .begin = 0, .count = 35, .neighbor = -1},
                {.seam = -1, .loop = 0, .begin = 34, .count = 67, .neighbor = 0, .cut_twin = 3},
                {.seam = 1, .loop = 0, .begin = 100, .count = 2, .neighbor = -1},
                {.seam = -1, .loop = 0, .begin = 101, .count = 2, .neighbor = 0, .cut_twin = 1},
                {.seam = 2, .loop = 0, .begin = 102, .count = 3, .neighbor = -1}};
    in.parts.push_back(p);
    return in;
}

// The folded part in one of 40 frames (turn and margin vary with `variant`), laid out and
// checked; it must get tabs.
LayoutResult lay_out_folded(int variant, double squeeze) {
    const LayoutInput in = folded_part(0.37 * variant, squeeze);
    LayoutOptions o = options(1.0);
    o.margin_mm = 10.0 + 0.000173 * variant;
    LayoutResult L = lay_out(in, o);
    expect_valid(in, L);
    EXPECT_GT(L.metrics.tab_pieces, 0) << variant;
    return L;
}

TEST(Layout, TabOverAFoldFinerThanTheGridIsRefused) {
    // The tab candidates are tested on the 10 nm grid, which sees the fold: no trapezoid over
    // it, in any frame, and no overlap on the page (where the 1 µm grid rounds differently).
    for (int variant = 0; variant < 40; ++variant) {
        const LayoutResult L = lay_out_folded(variant, 1.0);
        ASSERT_EQ(L.parts.size(), 1u);
        const Vec2 tip = L.parts[0].loops[0][35];
        for (const Tab& t : L.parts[0].tabs) {
            EXPECT_EQ(t.piece, 1) << variant;
            for (const Vec2& v : t.polygon) EXPECT_NE(v, tip) << variant;
        }
    }
}

TEST(Layout, TabOverAFoldFinerThanEvenTheFineGridIsTestedAgainWherePrinted) {
    // Squeezed to about 3 nm the fold is below the 10 nm grid too, so the part's frame may let
    // the trapezoid over it through; on the page the 1 µm grid can then show an overlap, and the
    // tab test made again there (check_layout's own) leaves that trapezoid out, counted and said.
    int left_out = 0;
    for (int variant = 0; variant < 40; ++variant) {
        const LayoutResult L = lay_out_folded(variant, 0.01);
        ASSERT_EQ(L.parts.size(), 1u);
        for (const Tab& t : L.parts[0].tabs) EXPECT_EQ(t.piece, 1) << variant;
        for (const TabIssue& t : L.tab_issues)
            if (t.reason.find("where printed") != std::string::npos) {
                ++left_out;
                EXPECT_EQ(L.metrics.tabs_shortened, 1) << variant;
                EXPECT_FALSE(t.dropped) << variant;
            }
    }
    EXPECT_GT(left_out, 0);  // the page's grid bit in some variants (else this tests nothing)
}

TEST(Layout, PartTooBigFailsNamingThePartAndASizeThatFits) {
    const LayoutInput in = test::lone_square();
    LayoutOptions o = options(400.0);
    o.size_mm = 400.0;
    const LayoutResult L = lay_out(in, o);
    EXPECT_EQ(L.status, LayoutStatus::PartTooBig);
    EXPECT_NE(L.message.find("part 0"), std::string::npos) << L.message;
    EXPECT_NE(L.message.find("400 × 400 mm"), std::string::npos) << L.message;
    EXPECT_NE(L.message.find("--size "), std::string::npos) << L.message;
    EXPECT_NE(L.message.find("--paper"), std::string::npos) << L.message;
    // The suggested size works.
    const size_t at = L.message.find("Use --size ");
    ASSERT_NE(at, std::string::npos);
    const double suggested = std::stod(L.message.substr(at + 11));
    LayoutOptions o2 = options(suggested);  // L = 1 unit: size = scale
    o2.size_mm = suggested;
    EXPECT_EQ(lay_out(in, o2).status, LayoutStatus::Ok) << "suggested " << suggested;
}

TEST(Layout, DiagonalFitIsFound) {
    // A 300 × 20 mm strip only fits an A4 page (190 × 277 printable) diagonally.
    LayoutInput in;
    FlatOutline p;
    p.id = 0;
    p.loops = {{{0, 0}, {300, 0}, {300, 12}, {0, 12}}};
    for (int k = 0; k < 4; ++k) {
        in.seams.push_back({k, 0, -1});
        p.pieces.push_back({.seam = k, .loop = 0, .begin = k, .count = 2, .neighbor = -1});
    }
    in.parts.push_back(p);
    const LayoutResult L = lay_out(in, options(1.0));
    expect_valid(in, L);
}

TEST(Layout, BadInputIsRejected) {
    LayoutInput in = test::cube_net();
    in.parts[2].pieces.pop_back();
    EXPECT_THROW(lay_out(in, options(40.0)), InvalidInputError);
    in = test::cube_net();
    in.parts[1].id = 0;
    EXPECT_THROW(lay_out(in, options(40.0)), InvalidInputError);
    in = test::cube_net();
    in.parts[0].pieces[0].neighbor = 5;
    EXPECT_THROW(lay_out(in, options(40.0)), InvalidInputError);
    EXPECT_THROW(lay_out(test::cube_net(), options(0.0)), InvalidOptionError);
    LayoutOptions o = options(40.0);
    o.margin_mm = 200.0;
    EXPECT_THROW(lay_out(test::cube_net(), o), InvalidOptionError);
}

TEST(Layout, EmptyInputGivesNoPages) {
    const LayoutResult L = lay_out({}, options(1.0));
    EXPECT_EQ(L.status, LayoutStatus::Ok);
    EXPECT_EQ(L.metrics.pages, 0);
}

TEST(Layout, OrdersNearLargestFirstFillFewerSheets) {
    // Eight strips as tall as the sheet, 19·w − 4 mm wide for w = 7, 5, 4, 4, 3, 3, 2, 2: three
    // sheets hold them exactly ({7, 3}, {5, 3, 2}, {4, 4, 2}), but largest first and the
    // repacks of the last sheet's parts fill four; an order with a few neighbours swapped
    // fills three.
    LayoutInput in;
    const int widths[] = {7, 5, 4, 4, 3, 3, 2, 2};
    for (int i = 0; i < 8; ++i) {
        const double w = 19.0 * widths[i] - 4.0, h = 250.0;
        FlatOutline p;
        p.id = i;
        p.loops = {{{0, 0}, {w, 0}, {w, h}, {0, h}}};
        for (int k = 0; k < 4; ++k) {
            const int seam = static_cast<int>(in.seams.size());
            in.seams.push_back({seam, i, -1});
            p.pieces.push_back({.seam = seam, .loop = 0, .begin = k, .count = 2, .neighbor = -1});
        }
        in.parts.push_back(p);
    }
    const LayoutResult L = lay_out(in, options(1.0));
    expect_valid(in, L);
    EXPECT_EQ(L.metrics.pages, 3);
}

}  // namespace
}  // namespace papercraft
