// Every mesh in ../shared/meshes loads and repairs to an oriented manifold. The expected
// figures are the ones its README states for the file as stored (V, F, components, holes,
// genus); genus g of a closed connected surface means Euler characteristic V − E + F = 2 − 2g.
#include <gtest/gtest.h>

#include <cstdio>
#include <optional>
#include <ostream>

#include "papercraft/core/resources.hpp"
#include "papercraft/core/topology.hpp"
#include "papercraft/io/read_mesh.hpp"
#include "papercraft/preprocess/repair.hpp"
#include "support/mesh_checks.hpp"
#include "support/test_paths.hpp"

namespace papercraft {
namespace {

struct Expected {
    const char* file;
    int vertices;  // as read (STL: distinct positions)
    int faces;     // triangles as read
    bool closed;   // after repair
    std::optional<int> genus;
    std::optional<int> components;
    std::optional<int> boundary_loops;
};

const Expected kMeshes[] = {
    {"stanford-bunny.obj", 35947, 69451, false, {}, 1, 5},
    {"bunny.obj", 3301, 6598, true, 0, 1, 0},
    {"fandisk.obj", 6475, 12946, true, 0, 1, 0},
    {"featuretype.STL", 2010, 3476, true, 9, 1, 0},
    {"plate_holes.STL", 618, 1252, true, 5, 1, 0},
    {"hand_closed.obj", 7993, 15982, true, 0, 1, 0},
    {"armadillo.obj", 14587, 29170, true, 0, 1, 0},
    {"decimated-knight.off", 502, 1000, true, 0, 1, 0},
    {"spot_low_resolution.obj", 829, 1654, true, 0, 1, 0},
    {"cone.off", 1153, 2302, true, 0, 1, 0},
    {"xcylinder.obj", 42, 80, true, 0, 1, 0},
    {"sphere.obj", 642, 1280, true, 0, 1, 0},
    {"cube.obj", 26, 48, true, 0, 1, 0},
    {"cube_no_bottom.obj", 25, 40, false, {}, 1, 1},
    {"igea.ply", 134345, 268686, true, 0, 1, 0},
    {"amo.off", 90112, 180220, true, 0, 1, 0},
    {"teapot.obj", 3644, 6320, false, {}, {}, {}},
    {"truck.obj", 2956, 4770, false, {}, {}, {}},
    {"beetle.obj", 1148, 2053, false, {}, {}, {}},
    {"ogre.obj", 62194, 124008, false, {}, {}, {}},
};

/// Names the mesh in test listings (instead of a byte dump).
void PrintTo(const Expected& e, std::ostream* os) { *os << e.file; }

class SharedMesh : public ::testing::TestWithParam<Expected> {};

TEST_P(SharedMesh, LoadsAndRepairsToAManifold) {
    PAPERCRAFT_REQUIRE_SHARED_MESHES();
    const Expected& e = GetParam();
    Stopwatch load_time;
    ReadStats stats;
    const TriMesh mesh = read_mesh(test::shared_mesh(e.file), &stats);
    const double load_s = load_time.seconds();
    EXPECT_EQ(mesh.num_vertices(), e.vertices);
    EXPECT_EQ(mesh.num_faces(), e.faces);
    EXPECT_EQ(stats.faces_in_file, e.faces);
    EXPECT_EQ(stats.polygons_triangulated, 0);

    Stopwatch repair_time;
    const RepairedMesh r = repair(mesh);
    const double repair_s = repair_time.seconds();
    EXPECT_EQ(test::manifold_problem(r.mesh), "");
    const MeshTopology topo(r.mesh);
    EXPECT_EQ(r.num_components, topo.num_components());
    EXPECT_EQ(r.num_boundary_loops, topo.num_boundary_loops());
    if (e.closed) {
        EXPECT_EQ(topo.num_border_edges(), 0);
    }
    if (e.components) {
        EXPECT_EQ(r.num_components, *e.components);
    }
    if (e.boundary_loops) {
        EXPECT_EQ(r.num_boundary_loops, *e.boundary_loops);
    }
    if (e.genus) {
        const int edges = 3 * r.mesh.num_faces() / 2;
        EXPECT_EQ(r.mesh.num_vertices() - edges + r.mesh.num_faces(), 2 - 2 * *e.genus);
    }
    std::string repairs;
    for (const auto& [key, count] : r.repairs)
        if (count) repairs += " " + key + "=" + std::to_string(count);
    std::printf(
        "%-24s read %6d V %6d F in %.3fs | repaired %6d V %6d F, %d comps, %d loops, "
        "nm edges %d, nm vertices %d in %.3fs |%s\n",
        e.file, mesh.num_vertices(), mesh.num_faces(), load_s, r.mesh.num_vertices(),
        r.mesh.num_faces(), r.num_components, r.num_boundary_loops, r.nonmanifold_edges_found,
        r.nonmanifold_vertices_found, repair_s, repairs.c_str());
}

INSTANTIATE_TEST_SUITE_P(All, SharedMesh, ::testing::ValuesIn(kMeshes),
                         [](const ::testing::TestParamInfo<Expected>& param) {
                             std::string name = param.param.file;
                             for (char& c : name)
                                 if (!std::isalnum(static_cast<unsigned char>(c))) c = '_';
                             return name;
                         });

TEST(SharedMeshFacts, StanfordBunnyHas1113UnreferencedVertices) {
    PAPERCRAFT_REQUIRE_SHARED_MESHES();
    const RepairedMesh r = repair(read_mesh(test::shared_mesh("stanford-bunny.obj")));
    EXPECT_EQ(r.repairs.at("unreferenced_vertices"), 1113);
}

TEST(SharedMeshFacts, FeaturetypeIsOpenAsReadAndClosedAfterTheWeld) {
    PAPERCRAFT_REQUIRE_SHARED_MESHES();
    const TriMesh mesh = read_mesh(test::shared_mesh("featuretype.STL"));
    const MeshTopology as_read(mesh);
    EXPECT_EQ(as_read.num_border_edges(), 576);
    EXPECT_EQ(as_read.num_boundary_loops(), 16);
    const RepairedMesh exact = repair(mesh, {.weld_tolerance = 0});
    EXPECT_GT(exact.num_boundary_loops, 0);
    const RepairedMesh welded = repair(mesh);
    EXPECT_EQ(welded.mesh.num_vertices(), 1722);
    EXPECT_EQ(MeshTopology(welded.mesh).num_border_edges(), 0);
}

TEST(SharedMeshFacts, TeapotDuplicatesAreMerged) {
    PAPERCRAFT_REQUIRE_SHARED_MESHES();
    const RepairedMesh r = repair(read_mesh(test::shared_mesh("teapot.obj")));
    EXPECT_EQ(r.repairs.at("merged_vertices_exact"), 403);
}

TEST(SharedMeshFacts, BinaryFormatsAreDetected) {
    PAPERCRAFT_REQUIRE_SHARED_MESHES();
    for (const char* file : {"plate_holes.STL", "featuretype.STL", "igea.ply", "amo.off"}) {
        ReadStats stats;
        read_mesh(test::shared_mesh(file), &stats);
        EXPECT_TRUE(stats.binary) << file;
    }
    ReadStats stats;
    read_mesh(test::shared_mesh("cone.off"), &stats);
    EXPECT_FALSE(stats.binary);
}

}  // namespace
}  // namespace papercraft
