#include "papercraft/core/geometry.hpp"

#include <gtest/gtest.h>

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

}  // namespace
}  // namespace papercraft
