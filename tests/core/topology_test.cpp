#include "papercraft/core/topology.hpp"

#include <gtest/gtest.h>

namespace papercraft {
namespace {

TriMesh tetrahedron() {
    TriMesh m;
    m.V = {Vec3(0, 0, 0), Vec3(1, 0, 0), Vec3(0, 1, 0), Vec3(0, 0, 1)};
    m.F = {{0, 2, 1}, {0, 1, 3}, {1, 2, 3}, {0, 3, 2}};
    return m;
}

TEST(MeshTopology, ClosedTetrahedronHasNoBorder) {
    const MeshTopology topo(tetrahedron());
    EXPECT_EQ(topo.num_border_edges(), 0);
    EXPECT_EQ(topo.num_boundary_loops(), 0);
    EXPECT_EQ(topo.num_components(), 1);
    for (int f = 0; f < 4; ++f)
        for (int i = 0; i < 3; ++i) EXPECT_GE(topo.neighbor(f, i), 0);
}

TEST(MeshTopology, OpenMeshHasOneLoop) {
    TriMesh m = tetrahedron();
    m.F.pop_back();
    const MeshTopology topo(m);
    EXPECT_EQ(topo.num_border_edges(), 3);
    EXPECT_EQ(topo.num_boundary_loops(), 1);
}

TEST(MeshTopology, MisorientedFaceIsNotAdjacent) {
    TriMesh m = tetrahedron();
    std::swap(m.F[3][1], m.F[3][2]);
    const MeshTopology topo(m);
    EXPECT_EQ(topo.num_misoriented_edges(), 3);
    EXPECT_EQ(topo.num_components(), 2);
}

TEST(MeshTopology, ThreeFacesOnOneEdgeIsNonManifold) {
    TriMesh m;
    m.V = {Vec3(0, 0, 0), Vec3(1, 0, 0), Vec3(0, 1, 0), Vec3(0, -1, 0), Vec3(0, 0, 1)};
    m.F = {{0, 1, 2}, {1, 0, 3}, {0, 1, 4}};
    const MeshTopology topo(m);
    EXPECT_EQ(topo.num_nonmanifold_edges(), 1);
    EXPECT_EQ(topo.num_components(), 3);
}

}  // namespace
}  // namespace papercraft
