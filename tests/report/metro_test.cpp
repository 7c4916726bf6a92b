#include "papercraft/report/metro.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <map>

#include "papercraft/core/error.hpp"
#include "papercraft/core/geometry.hpp"

namespace papercraft {
namespace {

// An icosphere-like sphere of radius r: a subdivided octahedron projected onto the sphere.
TriMesh sphere(double r, int subdivisions) {
    TriMesh m;
    m.V = {Vec3(1, 0, 0), Vec3(-1, 0, 0), Vec3(0, 1, 0), Vec3(0, -1, 0), Vec3(0, 0, 1), Vec3(0, 0, -1)};
    m.F = {{0, 2, 4}, {2, 1, 4}, {1, 3, 4}, {3, 0, 4}, {2, 0, 5}, {1, 2, 5}, {3, 1, 5}, {0, 3, 5}};
    for (int s = 0; s < subdivisions; ++s) {
        std::vector<Face> next;
        std::map<std::pair<int, int>, int> mid;
        auto midpoint = [&](int a, int b) {
            const auto key = std::minmax(a, b);
            auto it = mid.find(key);
            if (it != mid.end()) return it->second;
            m.V.push_back((m.V[a] + m.V[b]).normalized());
            return mid[key] = m.num_vertices() - 1;
        };
        for (const Face& t : m.F) {
            const int ab = midpoint(t[0], t[1]), bc = midpoint(t[1], t[2]), ca = midpoint(t[2], t[0]);
            next.push_back({t[0], ab, ca});
            next.push_back({ab, t[1], bc});
            next.push_back({ca, bc, t[2]});
            next.push_back({ab, bc, ca});
        }
        m.F = next;
    }
    for (Vec3& v : m.V) v *= r;
    return m;
}

// Exact distance from a point to a triangle, for the brute-force oracle.
double point_triangle_distance(const Vec3& p, const Vec3& a, const Vec3& b, const Vec3& c) {
    // Ericson, Real-Time Collision Detection, 5.1.5.
    const Vec3 ab = b - a, ac = c - a, ap = p - a;
    const double d1 = ab.dot(ap), d2 = ac.dot(ap);
    if (d1 <= 0 && d2 <= 0) return (p - a).norm();
    const Vec3 bp = p - b;
    const double d3 = ab.dot(bp), d4 = ac.dot(bp);
    if (d3 >= 0 && d4 <= d3) return (p - b).norm();
    const double vc = d1 * d4 - d3 * d2;
    if (vc <= 0 && d1 >= 0 && d3 <= 0) return (p - (a + d1 / (d1 - d3) * ab)).norm();
    const Vec3 cp = p - c;
    const double d5 = ab.dot(cp), d6 = ac.dot(cp);
    if (d6 >= 0 && d5 <= d6) return (p - c).norm();
    const double vb = d5 * d2 - d1 * d6;
    if (vb <= 0 && d2 >= 0 && d6 <= 0) return (p - (a + d2 / (d2 - d6) * ac)).norm();
    const double va = d3 * d6 - d5 * d4;
    if (va <= 0 && (d4 - d3) >= 0 && (d5 - d6) >= 0)
        return (p - (b + (d4 - d3) / ((d4 - d3) + (d5 - d6)) * (c - b))).norm();
    const double denom = 1.0 / (va + vb + vc);
    return (p - (a + ab * (vb * denom) + ac * (vc * denom))).norm();
}

TEST(Metro, IdenticalSurfacesAreAtZero) {
    const TriMesh s = sphere(1.0, 2);
    const SurfaceDistance d = metro_distance(s, s, {.samples = 5000});
    EXPECT_LT(d.hausdorff, 1e-12);
    EXPECT_LT(d.rms, 1e-12);
}

TEST(Metro, OffsetSphereIsAtTheOffset) {
    // Two finely tessellated spheres of radii 1 and 1.01: every distance is close to 0.01, up to
    // the chordal error of the tessellation (~r(1-cos(edge/2))).
    const TriMesh inner = sphere(1.0, 5);
    const TriMesh outer = sphere(1.01, 5);
    const SurfaceDistance d = metro_distance(inner, outer, {.samples = 20000});
    EXPECT_NEAR(d.rms, 0.01, 1e-3);
    EXPECT_NEAR(d.mean, 0.01, 1e-3);
    EXPECT_NEAR(d.hausdorff, 0.01, 1.5e-3);
    EXPECT_NEAR(static_cast<double>(d.a_to_b.samples), 20000.0, 1.0);
    EXPECT_EQ(d.a_to_b.vertices, inner.num_vertices());
}

TEST(Metro, MatchesBruteForceOnSmallMeshes) {
    const TriMesh a = sphere(1.0, 1);
    TriMesh b = sphere(1.0, 2);
    for (Vec3& v : b.V) v = Vec3(1.1 * v.x(), 0.9 * v.y(), v.z() + 0.05);
    const MetroOptions options{.samples = 2000};
    const OneSidedDistance d = one_sided_distance(a, b, options);
    double brute_max = 0.0, brute_sum = 0.0, brute_sq = 0.0;
    const std::vector<Vec3> samples = sample_surface(a, options.samples);
    // The first a.num_vertices() samples are the vertices: in the maximum only.
    for (size_t i = 0; i < samples.size(); ++i) {
        double best = 1e300;
        for (const Face& t : b.F)
            best = std::min(best,
                            point_triangle_distance(samples[i], b.V[t[0]], b.V[t[1]], b.V[t[2]]));
        brute_max = std::max(brute_max, best);
        if (i < static_cast<size_t>(a.num_vertices())) continue;
        brute_sum += best;
        brute_sq += best * best;
    }
    const double n = static_cast<double>(samples.size() - a.num_vertices());
    EXPECT_EQ(d.samples + a.num_vertices(), static_cast<long long>(samples.size()));
    EXPECT_NEAR(d.max, brute_max, 1e-12);
    EXPECT_NEAR(d.mean, brute_sum / n, 1e-12);
    EXPECT_NEAR(d.rms, std::sqrt(brute_sq / n), 1e-12);
}

TEST(Metro, GroupMaximaMatchBruteForceVerticesIncluded) {
    // Faces grouped by the side of z = 0.3 their first vertex is on; every sample (vertices
    // too, with the group of the first face using them) measured by brute force.
    const TriMesh a = sphere(1.0, 1);
    TriMesh b = sphere(1.0, 2);
    for (Vec3& v : b.V) v = Vec3(1.1 * v.x(), 0.9 * v.y(), v.z() + 0.05 * v.x() * v.x());
    std::vector<int> group(a.F.size());
    for (size_t f = 0; f < a.F.size(); ++f) group[f] = a.V[a.F[f][0]].z() > 0.3 ? 1 : 0;
    const MetroOptions options{.samples = 2000};
    const OneSidedDistance d = one_sided_distance(a, b, options, &group);
    std::vector<int> face_of;
    const std::vector<Vec3> samples = sample_surface(a, options.samples, &face_of);
    std::vector<double> brute(2, 0.0);
    for (size_t i = 0; i < samples.size(); ++i) {
        double best = 1e300;
        for (const Face& t : b.F)
            best = std::min(best,
                            point_triangle_distance(samples[i], b.V[t[0]], b.V[t[1]], b.V[t[2]]));
        brute[group[face_of[i]]] = std::max(brute[group[face_of[i]]], best);
    }
    ASSERT_EQ(d.max_by_group.size(), 2u);
    EXPECT_NEAR(d.max_by_group[0], brute[0], 1e-12);
    EXPECT_NEAR(d.max_by_group[1], brute[1], 1e-12);
    EXPECT_NEAR(d.max, std::max(brute[0], brute[1]), 1e-12);
}

TEST(Metro, RmsIsAnAreaAverageWhereverTheVerticesAre) {
    // The unit square at z = 0, its left tenth finely tessellated (most vertices there), against
    // a large square tilted to z = x: the distance is x / sqrt(2), whose area RMS over the unit
    // square is sqrt(1/6), mean 1 / (2 sqrt(2)), maximum 1 / sqrt(2). Counting the vertices in
    // the RMS would pull it towards the left edge's small distances.
    TriMesh a;
    const int n = 40;
    auto column = [&](double x) {
        const int first = a.num_vertices();
        a.V.push_back(Vec3(x, 0, 0));
        a.V.push_back(Vec3(x, 1, 0));
        return first;
    };
    int prev = column(0.0);
    for (int i = 1; i <= n; ++i) {
        const int next = column(i < n ? 0.1 * i / (n - 1) : 1.0);
        a.F.push_back({prev, next, next + 1});
        a.F.push_back({prev, next + 1, prev + 1});
        prev = next;
    }
    for (int i = 0; i < 2000; ++i) {  // more vertices on the left edge
        const double t = (i + 0.5) / 2000.0;
        a.V.push_back(Vec3(0.0, t, 0.0));
        a.F.push_back({0, 1, a.num_vertices() - 1});  // zero-area, only adds a vertex
    }
    TriMesh b;
    b.V = {Vec3(-5, -5, -5), Vec3(5, -5, 5), Vec3(5, 5, 5), Vec3(-5, 5, -5)};
    b.F = {{0, 1, 2}, {0, 2, 3}};
    const OneSidedDistance d = one_sided_distance(a, b, {.samples = 20000});
    EXPECT_NEAR(d.rms, std::sqrt(1.0 / 6.0), 2e-3);
    EXPECT_NEAR(d.mean, 0.5 / std::sqrt(2.0), 2e-3);
    EXPECT_NEAR(d.max, 1.0 / std::sqrt(2.0), 1e-12);
    EXPECT_GT(d.vertices, 2000);
}

TEST(Metro, SamplesAreSpreadByArea) {
    // Two triangles, one with 9 times the area of the other, get samples in that ratio.
    TriMesh m;
    m.V = {Vec3(0, 0, 0), Vec3(1, 0, 0), Vec3(0, 1, 0), Vec3(5, 0, 0), Vec3(8, 0, 0), Vec3(5, 3, 0)};
    m.F = {{0, 1, 2}, {3, 4, 5}};
    const std::vector<Vec3> s = sample_surface(m, 10000);
    int small = 0, large = 0;
    for (size_t i = 6; i < s.size(); ++i) (s[i].x() < 2 ? small : large)++;
    EXPECT_EQ(small + large, 10000);
    EXPECT_EQ(small, 1000);
    for (size_t i = 6; i < s.size(); ++i) {
        const Vec3& p = s[i];
        const bool in_small = p.x() >= 0 && p.y() >= 0 && p.x() + p.y() <= 1 + 1e-12;
        const bool in_large = p.x() >= 5 && p.y() >= 0 && (p.x() - 5) + p.y() <= 3 + 1e-12;
        EXPECT_TRUE(in_small || in_large) << p.transpose();
    }
}

TEST(Metro, LargestDistancePerGroupOfFaces) {
    // Two unit squares far apart (groups 0 and 1, two triangles each) against a copy where the
    // second is lifted by 0.3: group 0 is at 0, group 1 at 0.3 everywhere, and the groups'
    // maxima make up the one-sided maximum.
    auto squares = [](double lift) {
        TriMesh m;
        for (int k = 0; k < 2; ++k) {
            const double x = 10.0 * k, z = k == 1 ? lift : 0.0;
            const int b = m.num_vertices();
            m.V.insert(m.V.end(), {Vec3(x, 0, z), Vec3(x + 1, 0, z), Vec3(x + 1, 1, z), Vec3(x, 1, z)});
            m.F.push_back({b, b + 1, b + 2});
            m.F.push_back({b, b + 2, b + 3});
        }
        return m;
    };
    const TriMesh a = squares(0.0), b = squares(0.3);
    const std::vector<int> group = {0, 0, 1, 1};
    const OneSidedDistance d = one_sided_distance(a, b, {.samples = 2000}, &group);
    ASSERT_EQ(d.max_by_group.size(), 2u);
    EXPECT_NEAR(d.max_by_group[0], 0.0, 1e-12);
    EXPECT_NEAR(d.max_by_group[1], 0.3, 1e-12);
    EXPECT_EQ(std::max(d.max_by_group[0], d.max_by_group[1]), d.max);
    EXPECT_TRUE(one_sided_distance(a, b, {.samples = 2000}).max_by_group.empty());
    const std::vector<int> short_list = {0, 1};
    EXPECT_THROW(one_sided_distance(a, b, {.samples = 2000}, &short_list), InvalidInputError);
}

}  // namespace
}  // namespace papercraft
