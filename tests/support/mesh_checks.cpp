// The fan check is independent of repair(): for each vertex, faces around it are joined when
// MeshTopology says they are neighbours across an edge that has the vertex as an endpoint.
#include "support/mesh_checks.hpp"

#include <numeric>
#include <vector>

#include "papercraft/core/topology.hpp"

namespace papercraft::test {

std::string manifold_problem(const TriMesh& mesh) {
    for (const Face& t : mesh.F)
        for (int v : t)
            if (v < 0 || v >= mesh.num_vertices()) return "vertex index out of range";
    const MeshTopology topo(mesh);
    if (topo.num_nonmanifold_edges() != 0)
        return std::to_string(topo.num_nonmanifold_edges()) + " non-manifold edges";
    if (topo.num_misoriented_edges() != 0)
        return std::to_string(topo.num_misoriented_edges()) + " misoriented edges";

    std::vector<std::vector<int>> faces_of(mesh.V.size());
    for (int f = 0; f < mesh.num_faces(); ++f)
        for (int v : mesh.F[f]) faces_of[v].push_back(f);
    std::vector<int> parent(mesh.F.size());
    std::iota(parent.begin(), parent.end(), 0);
    auto find = [&](int x) {
        while (parent[x] != x) x = parent[x] = parent[parent[x]];
        return x;
    };
    for (int v = 0; v < mesh.num_vertices(); ++v) {
        for (int f : faces_of[v]) {
            for (int i = 0; i < 3; ++i) {
                const int a = mesh.F[f][i], b = mesh.F[f][(i + 1) % 3];
                const int g = topo.neighbor(f, i);
                if (g >= 0 && (a == v || b == v)) parent[find(f)] = find(g);
            }
        }
        int roots = 0;
        for (int f : faces_of[v]) roots += find(f) == f;
        if (roots > 1)
            return "the faces around vertex " + std::to_string(v) + " form " +
                   std::to_string(roots) + " fans";
        for (int f : faces_of[v]) parent[f] = f;
    }
    return {};
}

}  // namespace papercraft::test
