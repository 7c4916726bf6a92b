#include "papercraft/preprocess/repair.hpp"

#include <gtest/gtest.h>

#include "papercraft/core/error.hpp"
#include "papercraft/core/geometry.hpp"
#include "papercraft/core/topology.hpp"
#include "support/mesh_checks.hpp"

namespace papercraft {
namespace {

/// Unit cube, 8 vertices, 12 outward triangles.
TriMesh cube() {
    TriMesh m;
    for (int i = 0; i < 8; ++i) m.V.emplace_back(i & 1, (i >> 1) & 1, (i >> 2) & 1);
    m.F = {{0, 2, 1}, {1, 2, 3}, {4, 5, 6}, {5, 7, 6}, {0, 1, 4}, {1, 5, 4},
           {2, 6, 3}, {3, 6, 7}, {0, 4, 2}, {2, 4, 6}, {1, 3, 5}, {3, 7, 5}};
    return m;
}

double signed_volume(const TriMesh& m) {
    double v = 0;
    for (const Face& t : m.F) v += m.V[t[0]].dot(m.V[t[1]].cross(m.V[t[2]])) / 6;
    return v;
}

/// A cube with every face's corners as separate vertices (a "triangle soup").
TriMesh soup(const TriMesh& m) {
    TriMesh s;
    for (const Face& t : m.F) {
        const int base = s.num_vertices();
        for (int v : t) s.V.push_back(m.V[v]);
        s.F.push_back({base, base + 1, base + 2});
    }
    return s;
}

void expect_manifold(const RepairedMesh& r) {
    EXPECT_EQ(test::manifold_problem(r.mesh), "");
    EXPECT_EQ(static_cast<int>(r.face_component.size()), r.mesh.num_faces());
    const MeshTopology topo(r.mesh);
    EXPECT_EQ(r.num_components, topo.num_components());
    EXPECT_EQ(r.num_boundary_loops, topo.num_boundary_loops());
}

TEST(Repair, CleanCubeIsUnchanged) {
    const RepairedMesh r = repair(cube());
    expect_manifold(r);
    EXPECT_EQ(r.mesh.num_vertices(), 8);
    EXPECT_EQ(r.mesh.num_faces(), 12);
    EXPECT_EQ(r.mesh.F, cube().F);
    EXPECT_EQ(r.num_components, 1);
    EXPECT_EQ(r.num_boundary_loops, 0);
    EXPECT_EQ(r.repairs.size(), 8u);
    for (const auto& [key, count] : r.repairs) EXPECT_EQ(count, 0) << key;
}

TEST(Repair, MergesExactDuplicates) {
    const RepairedMesh r = repair(soup(cube()));
    expect_manifold(r);
    EXPECT_EQ(r.mesh.num_vertices(), 8);
    EXPECT_EQ(r.repairs.at("merged_vertices_exact"), 36 - 8);
    EXPECT_EQ(r.repairs.at("merged_vertices_tolerance"), 0);
    EXPECT_EQ(r.num_boundary_loops, 0);
}

TEST(Repair, MergesNearDuplicatesWithinTolerance) {
    TriMesh m = soup(cube());
    for (int v = 0; v < m.num_vertices(); ++v) m.V[v] += Vec3::Constant(1e-8 * (v % 5));
    const RepairedMesh loose = repair(m);
    expect_manifold(loose);
    EXPECT_EQ(loose.mesh.num_vertices(), 8);
    EXPECT_EQ(
        loose.repairs.at("merged_vertices_tolerance") + loose.repairs.at("merged_vertices_exact"),
        28);
    EXPECT_GT(loose.repairs.at("merged_vertices_tolerance"), 0);
    EXPECT_EQ(loose.num_boundary_loops, 0);
    // Exact only: the noise keeps most corners apart.
    const RepairedMesh exact = repair(m, {.weld_tolerance = 0});
    EXPECT_GT(exact.mesh.num_vertices(), 8);
    EXPECT_EQ(exact.repairs.at("merged_vertices_tolerance"), 0);
}

TEST(Repair, DropsDegenerateDuplicateAndUnreferenced) {
    TriMesh m = cube();
    m.V.emplace_back(5, 5, 5);    // 8: unreferenced
    m.V.emplace_back(0.5, 0, 0);  // 9: on edge 0-1, used only by a zero-area face
    m.F.push_back({0, 0, 1});     // repeated index
    m.F.push_back({0, 9, 1});     // collinear: zero area
    m.F.push_back({1, 2, 3});     // exact duplicate of face 1
    m.F.push_back({3, 2, 1});     // duplicate in the other orientation
    const RepairedMesh r = repair(m);
    expect_manifold(r);
    EXPECT_EQ(r.mesh.num_faces(), 12);
    EXPECT_EQ(r.mesh.num_vertices(), 8);
    EXPECT_EQ(r.repairs.at("degenerate_faces"), 2);
    EXPECT_EQ(r.repairs.at("duplicate_faces"), 2);
    EXPECT_EQ(r.repairs.at("unreferenced_vertices"), 2);
    EXPECT_EQ(r.num_boundary_loops, 0);
}

TEST(Repair, FlipsAMisorientedFace) {
    TriMesh m = cube();
    std::swap(m.F[5][1], m.F[5][2]);
    const RepairedMesh r = repair(m);
    expect_manifold(r);
    EXPECT_EQ(r.repairs.at("flipped_faces"), 1);
    EXPECT_EQ(r.mesh.F, cube().F);
}

TEST(Repair, TurnsAnInwardClosedMeshOutward) {
    TriMesh m = cube();
    for (Face& t : m.F) std::swap(t[1], t[2]);
    EXPECT_LT(signed_volume(m), 0);
    const RepairedMesh r = repair(m);
    expect_manifold(r);
    EXPECT_EQ(r.repairs.at("flipped_faces"), 12);
    EXPECT_NEAR(signed_volume(r.mesh), 1.0, 1e-12);
}

TEST(Repair, OpenMeshKeepsTheMajorityOrientation) {
    TriMesh m = cube();
    m.F.resize(10);                   // open box
    std::swap(m.F[0][1], m.F[0][2]);  // the seed face is the odd one out
    const RepairedMesh r = repair(m);
    expect_manifold(r);
    EXPECT_EQ(r.repairs.at("flipped_faces"), 1);
    EXPECT_EQ(r.num_boundary_loops, 1);
    EXPECT_EQ(r.mesh.F[1], cube().F[1]);
}

TEST(Repair, CutsANonManifoldEdgeOfThreeFaces) {
    // Three triangles on the edge 0-1, plus a fourth making two of them a strip.
    TriMesh m;
    m.V = {Vec3(0, 0, 0), Vec3(1, 0, 0), Vec3(0.5, 1, 0), Vec3(0.5, -1, 0), Vec3(0.5, 0, 1)};
    m.F = {{0, 1, 2}, {1, 0, 3}, {0, 1, 4}};
    const RepairedMesh r = repair(m);
    expect_manifold(r);
    EXPECT_EQ(r.nonmanifold_edges_found, 1);
    EXPECT_EQ(r.repairs.at("nonmanifold_edges_cut"), 1);
    EXPECT_EQ(r.nonmanifold_vertices_found, 2);
    EXPECT_EQ(r.repairs.at("nonmanifold_vertices_split"), 2);
    EXPECT_EQ(r.mesh.num_faces(), 3);
    EXPECT_EQ(r.mesh.num_vertices(), 9);
    EXPECT_EQ(r.num_components, 3);
    EXPECT_EQ(r.num_boundary_loops, 3);
}

TEST(Repair, CubeWithAFinKeepsTheCubeClosed) {
    TriMesh m = cube();
    m.V.emplace_back(0.5, -1, 0.5);
    m.F.push_back({0, 1, 8});  // a fin on the cube edge 0-1
    const RepairedMesh r = repair(m);
    expect_manifold(r);
    EXPECT_EQ(r.nonmanifold_edges_found, 1);
    EXPECT_EQ(r.num_components, 2);
    EXPECT_EQ(r.num_boundary_loops, 1);              // the fin's; the cube's two sides re-join
    EXPECT_NEAR(signed_volume(r.mesh), 1.0, 1e-12);  // the cube faces outward
}

TEST(Repair, SplitsABowTieVertex) {
    // Two triangles touching at vertex 0 only.
    TriMesh m;
    m.V = {Vec3(0, 0, 0), Vec3(1, 0, 0), Vec3(1, 1, 0), Vec3(-1, 0, 0), Vec3(-1, -1, 0)};
    m.F = {{0, 1, 2}, {0, 3, 4}};
    const RepairedMesh r = repair(m);
    expect_manifold(r);
    EXPECT_EQ(r.nonmanifold_edges_found, 0);
    EXPECT_EQ(r.nonmanifold_vertices_found, 1);
    EXPECT_EQ(r.repairs.at("nonmanifold_vertices_split"), 1);
    EXPECT_EQ(r.mesh.num_vertices(), 6);
    EXPECT_EQ(r.mesh.V[5], Vec3(0, 0, 0));
    EXPECT_EQ(r.num_components, 2);
    EXPECT_EQ(r.face_component, (std::vector<int>{0, 1}));
}

TEST(Repair, CutsAMoebiusStrip) {
    // A Möbius strip of 8 quads: its orientation cannot be consistent, so one edge is cut.
    TriMesh m;
    const int n = 8;
    for (int i = 0; i < n; ++i) {
        const double a = 2 * M_PI * i / n, t = a / 2;
        const Vec3 c(std::cos(a), std::sin(a), 0);
        const Vec3 d = 0.3 * (std::cos(t) * c + std::sin(t) * Vec3::UnitZ());
        m.V.push_back(c + d);
        m.V.push_back(c - d);
    }
    for (int i = 0; i < n; ++i) {
        const int a = 2 * i, b = 2 * i + 1;
        int c = 2 * ((i + 1) % n), d = c + 1;
        if (i == n - 1) std::swap(c, d);  // the twist
        m.F.push_back({a, b, c});
        m.F.push_back({b, d, c});
    }
    const RepairedMesh r = repair(m);
    expect_manifold(r);
    EXPECT_EQ(r.nonmanifold_edges_found, 0);
    EXPECT_EQ(r.repairs.at("nonmanifold_edges_cut"), 1);
    EXPECT_EQ(r.num_components, 1);
    EXPECT_EQ(r.num_boundary_loops, 1);
    EXPECT_EQ(r.mesh.num_vertices(), 2 * n + 2);
}

TEST(Repair, TwoComponentsAreNumberedByFirstFace) {
    TriMesh m = cube();
    const TriMesh c = cube();
    for (const Vec3& p : c.V) m.V.push_back(p + Vec3(3, 0, 0));
    for (Face t : c.F) {
        for (int& v : t) v += 8;
        std::swap(t[1], t[2]);  // the second cube is inward
        m.F.insert(m.F.begin(), t);
    }
    const RepairedMesh r = repair(m);
    expect_manifold(r);
    EXPECT_EQ(r.num_components, 2);
    EXPECT_EQ(r.face_component.front(), 0);
    EXPECT_EQ(r.face_component.back(), 1);
    EXPECT_EQ(r.repairs.at("flipped_faces"), 12);
    EXPECT_NEAR(signed_volume(r.mesh), 2.0, 1e-12);
}

TEST(Repair, IsDeterministic) {
    TriMesh m = soup(cube());
    for (int v = 0; v < m.num_vertices(); ++v) m.V[v] += Vec3::Constant(3e-9 * (v % 7));
    m.F.push_back({0, 1, 2});
    const RepairedMesh a = repair(m), b = repair(m);
    EXPECT_EQ(a.mesh.F, b.mesh.F);
    EXPECT_EQ(a.mesh.V, b.mesh.V);
    EXPECT_EQ(a.repairs, b.repairs);
}

TEST(Repair, Refusals) {
    EXPECT_THROW(repair(TriMesh{}), InvalidInputError);
    TriMesh flat;
    flat.V = {Vec3(0, 0, 0), Vec3(1, 0, 0), Vec3(2, 0, 0)};
    flat.F = {{0, 1, 2}};
    try {
        repair(flat);
        ADD_FAILURE() << "no throw";
    } catch (const InvalidInputError& e) {
        EXPECT_NE(std::string(e.what()).find("no faces left"), std::string::npos) << e.what();
    }
    try {
        repair(flat, {.degenerate_area = 0});
        ADD_FAILURE() << "no throw";
    } catch (const InvalidInputError& e) {
        EXPECT_NE(std::string(e.what()).find("zero total area"), std::string::npos) << e.what();
    }
    TriMesh bad = cube();
    bad.F[3][1] = 8;
    EXPECT_THROW(repair(bad), InvalidInputError);
    TriMesh nan = cube();
    nan.V[2].x() = std::nan("");
    EXPECT_THROW(repair(nan), InvalidInputError);
    EXPECT_THROW(repair(cube(), {.weld_tolerance = 0.5}), InvalidOptionError);
    EXPECT_THROW(repair(cube(), {.degenerate_area = -1}), InvalidOptionError);
    EXPECT_THROW(repair(cube(), {.weld_tolerance = std::nan("")}), InvalidOptionError);
}

}  // namespace
}  // namespace papercraft
