// The adapter from the unfolding's values (built once io/surface are merged: links unfold).
#include "papercraft/layout/from_unfold.hpp"

#include <gtest/gtest.h>

namespace papercraft {
namespace {

LayoutResult lay_out_at(const LayoutInput& in, double scale_mm_per_unit) {
    LayoutOptions o;
    o.scale_mm_per_unit = scale_mm_per_unit;
    return lay_out(in, o);
}

// Two unit squares side by side sharing seam 0; the other edges on the mesh border.
TEST(LayoutFromUnfold, CopiesPartsPiecesAndNeighbours) {
    SeamGraph graph;
    graph.seams.resize(7);
    graph.seams[0].part_a = 0;
    graph.seams[0].part_b = 1;
    for (int s = 1; s < 7; ++s) graph.seams[s].part_a = s <= 3 ? 0 : 1;
    UnfoldResult u;
    for (int p = 0; p < 2; ++p) {
        FlatPart fp;
        fp.part = p;
        fp.loops = {{Vec2(0, 0), Vec2(1, 0), Vec2(1, 1), Vec2(0, 1)}};
        // Square 0: seam 0 is its right edge; square 1: its left edge, reversed.
        const int seams0[4] = {1, 0, 2, 3}, seams1[4] = {4, 5, 6, 0};
        for (int k = 0; k < 4; ++k) {
            FlatSeamPiece piece;
            piece.seam = p == 0 ? seams0[k] : seams1[k];
            piece.loop = 0;
            piece.begin = k;
            piece.count = 2;
            piece.reversed = p == 1 && k == 3;
            fp.pieces.push_back(piece);
        }
        u.parts.push_back(fp);
    }
    const LayoutInput in = layout_input_from(u, graph);
    ASSERT_EQ(in.parts.size(), 2u);
    ASSERT_EQ(in.seams.size(), 7u);
    EXPECT_EQ(in.seams[0].part_b, 1);
    EXPECT_EQ(in.parts[0].pieces[1].neighbor, 1);
    EXPECT_EQ(in.parts[1].pieces[3].neighbor, 0);
    EXPECT_TRUE(in.parts[1].pieces[3].reversed);
    EXPECT_EQ(in.parts[0].pieces[0].neighbor, -1);

    const LayoutResult L = lay_out_at(in, 50.0);
    ASSERT_EQ(L.status, LayoutStatus::Ok) << L.message;
    EXPECT_EQ(L.metrics.tabs, 1);
    EXPECT_EQ(L.metrics.overlaps, 0);
}

// A square whose bottom is the mesh border, whose sides are the two copies of a ring cut and
// whose top is a free edge (seam −1, no twin: a tube's closed end): the cut gets one tab and its
// labels, the free edge and the border neither.
TEST(LayoutFromUnfold, FreeEdgeHasNoNeighbourTabOrLabel) {
    SeamGraph graph;
    graph.seams.resize(1);
    graph.seams[0].part_a = 0;  // the border
    UnfoldResult u;
    FlatPart fp;
    fp.part = 0;
    fp.ring_cut = true;
    fp.loops = {{Vec2(0, 0), Vec2(1, 0), Vec2(1, 1), Vec2(0, 1)}};
    const int seam[4] = {0, -1, -1, -1}, twin[4] = {-1, 3, -1, 1};
    for (int k = 0; k < 4; ++k) {
        FlatSeamPiece piece;
        piece.seam = seam[k];
        piece.loop = 0;
        piece.begin = k;
        piece.count = 2;
        piece.cut_twin = twin[k];
        fp.pieces.push_back(piece);
    }
    u.parts.push_back(fp);
    const LayoutInput in = layout_input_from(u, graph);
    ASSERT_EQ(in.parts.size(), 1u);
    EXPECT_EQ(in.parts[0].pieces[0].neighbor, -1);  // border
    EXPECT_EQ(in.parts[0].pieces[1].neighbor, 0);   // cut: the part itself
    EXPECT_EQ(in.parts[0].pieces[2].neighbor, -1);  // free edge
    const LayoutResult L = lay_out_at(in, 50.0);
    ASSERT_EQ(L.status, LayoutStatus::Ok) << L.message;
    EXPECT_EQ(L.metrics.tabs, 1);
    EXPECT_EQ(L.metrics.overlaps, 0);
    ASSERT_EQ(L.parts.size(), 1u);
    for (const PlacedEdge& e : L.parts[0].edges)
        if (e.piece == 2 || e.piece == 0) {
            EXPECT_EQ(e.neighbor, -1);
            EXPECT_FALSE(e.has_tab);
        }
    int cut_labels = 0;
    for (const Label& l : L.parts[0].labels) cut_labels += l.text.find(" c") != std::string::npos;
    EXPECT_LE(cut_labels, 2);  // one per copy of the cut at most, none on the free edge
    EXPECT_GE(cut_labels, 1);
}

}  // namespace
}  // namespace papercraft
