#pragma once
/// Face adjacency of a triangle mesh: which face lies across each edge, boundary loops and
/// edge-connected components. Built once per mesh and passed by const reference.

#include <vector>

#include "papercraft/core/mesh.hpp"

namespace papercraft {

/// Face adjacency. Edge slot i of face f is the directed edge F[f][i] → F[f][(i+1)%3].
/// Two faces are adjacent across an edge only when exactly two faces use that edge and they
/// traverse it in opposite directions (a consistently oriented manifold edge); every other
/// edge slot is a border (neighbor −1).
class MeshTopology {
public:
    explicit MeshTopology(const TriMesh& mesh);

    int num_faces() const { return static_cast<int>(neighbor_.size()); }
    /// Face across edge slot i of face f, or −1 on a border.
    int neighbor(int f, int i) const { return neighbor_[f][i]; }
    const std::array<int, 3>& neighbors(int f) const { return neighbor_[f]; }

    /// Edge slots used by three or more faces.
    int num_nonmanifold_edges() const { return nonmanifold_edges_; }
    /// Undirected edges used by two faces in the same direction (inconsistent orientation).
    int num_misoriented_edges() const { return misoriented_edges_; }
    /// Edge slots with no neighbor.
    int num_border_edges() const { return border_edges_; }
    /// Closed loops formed by border edges that are used by exactly one face.
    int num_boundary_loops() const { return boundary_loops_; }

    /// Component id of every face (edge-connected through adjacent faces), numbered in order of
    /// their first face.
    const std::vector<int>& face_component() const { return component_; }
    int num_components() const { return num_components_; }

    /// Whether `faces` (distinct face ids) form one edge-connected piece: every one reached
    /// from the first across edges between two of them. True for none.
    bool connected(const std::vector<int>& faces) const;

private:
    std::vector<std::array<int, 3>> neighbor_;
    std::vector<int> component_;
    int num_components_ = 0;
    int nonmanifold_edges_ = 0;
    int misoriented_edges_ = 0;
    int border_edges_ = 0;
    int boundary_loops_ = 0;
};

}  // namespace papercraft
