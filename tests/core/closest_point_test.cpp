// TriangleTree against brute force: the closest point over every face, whatever the hint.
#include "papercraft/core/closest_point.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <limits>

#include "papercraft/core/error.hpp"
#include "papercraft/core/geometry.hpp"

namespace papercraft {
namespace {

// A bumpy sphere-like mesh: a lat-long grid of radius 1 + 0.2 sin(3θ) cos(2φ).
TriMesh bumpy(int n) {
    TriMesh m;
    for (int i = 0; i <= n; ++i)
        for (int j = 0; j < 2 * n; ++j) {
            const double th = M_PI * i / n, ph = M_PI * j / n;
            const double r = 1.0 + 0.2 * std::sin(3 * th) * std::cos(2 * ph);
            m.V.emplace_back(r * std::sin(th) * std::cos(ph), r * std::sin(th) * std::sin(ph), r * std::cos(th));
        }
    auto id = [&](int i, int j) { return i * 2 * n + (j % (2 * n)); };
    for (int i = 0; i < n; ++i)
        for (int j = 0; j < 2 * n; ++j) {
            m.F.push_back({id(i, j), id(i + 1, j), id(i + 1, j + 1)});
            m.F.push_back({id(i, j), id(i + 1, j + 1), id(i, j + 1)});  // zero area at the poles
        }
    return m;
}

TEST(TriangleTree, ClosestPointsAreTheBruteForceOnes) {
    const TriMesh m = bumpy(24);
    const TriangleTree tree(m);
    int hint = 0;
    for (int k = 0; k < 400; ++k) {
        // Points inside, near and far from the surface (a fixed low-discrepancy walk).
        const double t = 0.6180339887 * k;
        const Vec3 p((t - std::floor(t)) * 6 - 3, std::fmod(0.7548776662 * k, 1.0) * 6 - 3,
                     std::fmod(0.5698402910 * k, 1.0) * 6 - 3);
        double best = std::numeric_limits<double>::infinity();
        for (const Face& f : m.F)
            best = std::min(best, (p - closest_point_on_triangle(p, m.V[f[0]], m.V[f[1]], m.V[f[2]])).squaredNorm());
        const TriangleTree::Hit h = tree.closest(p, hint);
        EXPECT_NEAR(h.distance2, best, 1e-12);
        EXPECT_NEAR((h.point - p).squaredNorm(), h.distance2, 1e-12);
        ASSERT_GE(h.face, 0);
        const Face& f = m.F[h.face];
        EXPECT_GT(face_area(m, h.face), 0.0);
        EXPECT_NEAR((p - closest_point_on_triangle(p, m.V[f[0]], m.V[f[1]], m.V[f[2]])).squaredNorm(), best, 1e-12);
        // Without the hint: the same distance.
        EXPECT_NEAR(tree.closest(p).distance2, best, 1e-12);
    }
}

TEST(TriangleTree, TiesGoToTheLowestFaceWhateverTheTree) {
    // A flat grid, queried right above its vertices and edge midpoints: up to six faces share
    // the closest point there, at exactly the same distance. The hit is the lowest of them,
    // with every leaf size (trees of different shapes and visiting orders) and every hint.
    TriMesh m;
    constexpr int n = 12;
    for (int i = 0; i <= n; ++i)
        for (int j = 0; j <= n; ++j) m.V.emplace_back(0.25 * i, 0.25 * j, 0.0);
    auto id = [&](int i, int j) { return i * (n + 1) + j; };
    // Faces listed in a scrambled order, so that the lowest index is not the first in space.
    std::vector<Face> faces;
    for (int i = 0; i < n; ++i)
        for (int j = 0; j < n; ++j) {
            faces.push_back({id(i, j), id(i + 1, j), id(i + 1, j + 1)});
            faces.push_back({id(i, j), id(i + 1, j + 1), id(i, j + 1)});
        }
    for (size_t k = 0; k < faces.size(); ++k) m.F.push_back(faces[(k * 37) % faces.size()]);
    std::vector<Vec3> queries;
    for (int i = 0; i <= n; ++i)
        for (int j = 0; j <= n; ++j) {
            queries.emplace_back(0.25 * i, 0.25 * j, 0.1);
            queries.emplace_back(0.25 * i + 0.125, 0.25 * j, -0.3);
        }
    int ties = 0;
    std::vector<TriangleTree::Hit> first;
    for (int leaf : {1, 2, 3, 4, 8}) {
        const TriangleTree tree(m, leaf);
        int hint = 0;
        for (size_t k = 0; k < queries.size(); ++k) {
            const Vec3& p = queries[k];
            double best = std::numeric_limits<double>::infinity();
            int lowest = -1, at_best = 0;
            for (int f = 0; f < m.num_faces(); ++f) {
                const Face& t = m.F[f];
                const double d = (p - closest_point_on_triangle(p, m.V[t[0]], m.V[t[1]], m.V[t[2]]))
                                     .squaredNorm();
                if (d < best)
                    best = d, lowest = f, at_best = 1;
                else if (d == best)
                    ++at_best;
            }
            const TriangleTree::Hit h = tree.closest(p, hint);
            EXPECT_EQ(h.distance2, best);
            EXPECT_EQ(h.face, lowest) << "leaf size " << leaf << ", query " << k;
            EXPECT_EQ(tree.closest(p).face, lowest);
            if (leaf == 1) {
                ties += at_best > 1 ? 1 : 0;
                first.push_back(h);
            } else {
                EXPECT_EQ(h.point, first[k].point);
            }
        }
    }
    EXPECT_GT(ties, static_cast<int>(queries.size()) / 2);
    EXPECT_THROW(TriangleTree(m, 0), InvalidInputError);
}

TEST(TriangleTree, WithinSaysWhetherTheClosestPointIsThatNear) {
    const TriMesh m = bumpy(24);
    const TriangleTree tree(m);
    int hint = 0, yes = 0;
    for (int k = 0; k < 400; ++k) {
        const double t = 0.6180339887 * k;
        const Vec3 p((t - std::floor(t)) * 6 - 3, std::fmod(0.7548776662 * k, 1.0) * 6 - 3,
                     std::fmod(0.5698402910 * k, 1.0) * 6 - 3);
        const double d2 = tree.closest(p).distance2;
        // At the distance itself (the same squared value), a little under and a little over.
        EXPECT_TRUE(tree.within(p, d2, hint));
        EXPECT_FALSE(tree.within(p, 0.99 * d2, hint));
        EXPECT_TRUE(tree.within(p, 1.01 * d2, hint));
        // A threshold of 1 (squared): half the points or so are that near.
        const bool near = tree.within(p, 1.0, hint);
        EXPECT_EQ(near, d2 <= 1.0);
        yes += near;
    }
    EXPECT_GT(yes, 40);
    EXPECT_LT(yes, 360);
}

TEST(TriangleTree, ClosestPointOnATriangleInEveryVoronoiRegion) {
    const Vec3 a(0, 0, 0), b(2, 0, 0), c(0, 2, 0);
    EXPECT_LT((closest_point_on_triangle({-1, -1, 1}, a, b, c) - a).norm(), 1e-15);
    EXPECT_LT((closest_point_on_triangle({3, -1, 0}, a, b, c) - b).norm(), 1e-15);
    EXPECT_LT((closest_point_on_triangle({-1, 3, 0}, a, b, c) - c).norm(), 1e-15);
    EXPECT_LT((closest_point_on_triangle({1, -1, 0}, a, b, c) - Vec3(1, 0, 0)).norm(), 1e-15);
    EXPECT_LT((closest_point_on_triangle({-1, 1, 0}, a, b, c) - Vec3(0, 1, 0)).norm(), 1e-15);
    EXPECT_LT((closest_point_on_triangle({2, 2, 5}, a, b, c) - Vec3(1, 1, 0)).norm(), 1e-15);
    EXPECT_LT((closest_point_on_triangle({0.5, 0.5, -3}, a, b, c) - Vec3(0.5, 0.5, 0)).norm(), 1e-15);
}

TEST(TriangleTree, RefusesAMeshWithoutArea) {
    TriMesh flat;
    flat.V = {Vec3(0, 0, 0), Vec3(1, 0, 0), Vec3(2, 0, 0)};
    flat.F = {{0, 1, 2}};
    EXPECT_THROW(TriangleTree{flat}, InvalidInputError);
}

}  // namespace
}  // namespace papercraft
