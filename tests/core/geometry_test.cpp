#include "papercraft/core/geometry.hpp"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>

// The crossing sweep (core/geometry) used by unfolding (closed outlines) and seams (open
// developed curves).
namespace papercraft {
namespace {

TEST(FindCrossing, OpenAndClosedPolylines) {
    const std::vector<Vec2> square = {{0, 0}, {1, 0}, {1, 1}, {0, 1}};
    EXPECT_FALSE(find_crossing({square}, true));
    EXPECT_FALSE(find_crossing({square}, false));
    const std::vector<Vec2> eight = {{0, 0}, {1, 1}, {1, 0}, {0, 1}};
    const auto c = find_crossing({eight}, true);
    ASSERT_TRUE(c);
    EXPECT_EQ(c->line_i, 0);
    EXPECT_EQ(c->i, 0);
    EXPECT_EQ(c->j, 2);
    // A curve that folds back: forward, back and up, forward again across itself.
    const std::vector<Vec2> fold = {{0, 0}, {2, 0}, {1, 1}, {1, -1}};
    EXPECT_TRUE(find_crossing({fold}, false));
    // Open: the missing closing edge cannot cross.
    const std::vector<Vec2> hook = {{0, 0}, {2, 0}, {2, 1}, {1, -1}};
    EXPECT_TRUE(find_crossing({hook}, true) || find_crossing({hook}, false));
    const std::vector<Vec2> bend = {{0, 0}, {1, 0}, {2, 1}, {2, 2}};
    EXPECT_FALSE(find_crossing({bend}, false));
    // Touching at a shared end point is not a crossing; two lines crossing are found.
    EXPECT_FALSE(find_crossing({{{0, 0}, {1, 0}}, {{1, 0}, {1, 1}}}, false));
    const auto x = find_crossing({{{0, 0}, {2, 2}}, {{0, 2}, {2, 0}}}, false);
    ASSERT_TRUE(x);
    EXPECT_EQ(x->line_i, 0);
    EXPECT_EQ(x->line_j, 1);
}

// Every pair of crossing edges between two open lines counted, none within either line, and
// touching at a shared end point not.
TEST(FindCrossing, CrossingsBetweenTwoLinesCounted) {
    const std::vector<Vec2> axis = {{0, 0}, {4, 0}};
    const std::vector<Vec2> zigzag = {{0.5, 1}, {1, -1}, {2, 1}, {3, -1}};
    EXPECT_EQ(polyline_crossings(zigzag, axis), 3);
    EXPECT_EQ(polyline_crossings(axis, zigzag), 3);
    EXPECT_TRUE(polylines_cross(zigzag, axis));
    // A zigzag that crosses itself crosses the axis as often.
    const std::vector<Vec2> knot = {{0.5, 1}, {1, -1}, {2, 1}, {0.7, -1}};
    ASSERT_TRUE(find_crossing({knot}, false));
    EXPECT_EQ(polyline_crossings(knot, axis), 3);
    EXPECT_EQ(polyline_crossings({{4, 0}, {4, 1}, {0, 1}}, axis), 0);
    EXPECT_FALSE(polylines_cross({{4, 0}, {4, 1}, {0, 1}}, axis));
}

TEST(SimplifyPolyline, KeepsEveryPointWithinTheTolerance) {
    // A straight run sampled densely keeps only its ends; a circle of radius 10 sampled every
    // 0.1 keeps a point wherever the chord's sagitta would pass the tolerance, and every
    // dropped point stays within it.
    std::vector<Vec2> straight;
    for (int k = 0; k <= 40; ++k) straight.emplace_back(0.25 * k, 0.5 * 0.25 * k);
    const auto s = simplify_polyline(straight, 1e-3, false);
    ASSERT_EQ(s.size(), 2u);
    EXPECT_EQ(s.front(), straight.front());
    EXPECT_EQ(s.back(), straight.back());

    const double r = 10.0, tol = 1e-3;
    std::vector<Vec2> circle;
    const int n = 629;  // spacing ≈ 0.1
    for (int k = 0; k < n; ++k) {
        const double a = 2.0 * 3.141592653589793 * k / n;
        circle.emplace_back(r * std::cos(a), r * std::sin(a));
    }
    const auto c = simplify_polyline(circle, tol, true);
    // Chords of sagitta ≤ tol span at most 2·sqrt(2·r·tol) ≈ 0.28: two samples each.
    EXPECT_LT(c.size(), circle.size() * 6 / 10);
    EXPECT_GT(c.size(), circle.size() / 3);
    EXPECT_EQ(c.front(), circle.front());
    for (const Vec2& p : circle) {
        double d = 1e9;
        for (size_t k = 0; k < c.size(); ++k) {
            const Vec2 a = c[k], b = c[(k + 1) % c.size()];
            const double t = std::clamp((p - a).dot(b - a) / (b - a).squaredNorm(), 0.0, 1.0);
            d = std::min(d, (a + t * (b - a) - p).norm());
        }
        EXPECT_LE(d, tol);
    }
    // Short lines come back unchanged.
    EXPECT_EQ(simplify_polyline({{0, 0}, {1, 0}, {1, 1}}, 10.0, true).size(), 3u);
    EXPECT_EQ(simplify_polyline({{0, 0}, {1, 0}}, 10.0, false).size(), 2u);
}

TEST(Geometry, PaperCoveredOnceAndThePiecesPrinted) {
    const std::vector<Vec2> outer = {{0, 0}, {4, 0}, {4, 4}, {0, 4}};
    const std::vector<Vec2> inner_ccw = {{1, 1}, {3, 1}, {3, 3}, {1, 3}};
    const std::vector<Vec2> inner_cw(inner_ccw.rbegin(), inner_ccw.rend());
    const std::vector<Vec2> island = {{1.5, 1.5}, {2.5, 1.5}, {2.5, 2.5}, {1.5, 2.5}};
    const std::vector<Vec2> beside = {{5, 0}, {6, 0}, {6, 1}, {5, 1}};
    // A square, a square with a hole, an island in the hole, two squares side by side: once.
    EXPECT_FALSE(paper_not_once({outer}));
    EXPECT_FALSE(paper_not_once({outer, inner_cw}));
    EXPECT_FALSE(paper_not_once({outer, inner_cw, island}));
    EXPECT_FALSE(paper_not_once({outer, beside}));
    // A square inside another the same way round (twice over), a hole alone (−1).
    EXPECT_TRUE(paper_not_once({outer, inner_ccw}));
    EXPECT_TRUE(paper_not_once({inner_cw}));

    EXPECT_EQ(printed_pieces({outer, inner_cw}), (std::vector<std::vector<int>>{{0, 1}}));
    EXPECT_EQ(printed_pieces({outer, inner_cw, island}),
              (std::vector<std::vector<int>>{{0, 1}, {2}}));
    EXPECT_EQ(printed_pieces({outer, beside}), (std::vector<std::vector<int>>{{0}, {1}}));
    // Twice over: one region, even-odd, as printed (paper_pieces would give two).
    EXPECT_EQ(paper_pieces({outer, inner_ccw}).size(), 2u);
    EXPECT_EQ(printed_pieces({outer, inner_ccw}), (std::vector<std::vector<int>>{{0, 1}}));
    // No loop counter-clockwise: one region too.
    EXPECT_EQ(printed_pieces({inner_cw}), (std::vector<std::vector<int>>{{0}}));
}

}  // namespace
}  // namespace papercraft
