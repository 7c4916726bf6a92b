#pragma once
/// Checkers for mesh invariants shared by tests.

#include <string>

#include "papercraft/core/mesh.hpp"

namespace papercraft::test {

/// Empty when `mesh` is an oriented manifold: every index in range, no non-manifold or
/// misoriented edge (MeshTopology), and the faces around every vertex form one fan (connected
/// through edges incident to the vertex). Otherwise a description of the first problem.
std::string manifold_problem(const TriMesh& mesh);

}  // namespace papercraft::test
