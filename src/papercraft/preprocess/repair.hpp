#pragma once
/// Mesh repair: turns what a reader produced into oriented manifold components, counting every
/// change, or refuses the mesh.

#include <map>
#include <string>
#include <vector>

#include "papercraft/core/mesh.hpp"

namespace papercraft {

struct RepairOptions {
    /// Vertices closer than this are merged, as a fraction of the model size L; 0 merges only
    /// exact duplicates. Range [0, 1e-2].
    double weld_tolerance = 1e-6;
    /// Faces with area below this fraction of L² are degenerate and dropped. Range [0, 1e-6].
    double degenerate_area = 1e-14;

    /// Throws InvalidOptionError when a field is out of range.
    void validate() const;
};

/// Counts of every repair made. Keys (all present, possibly 0): "merged_vertices_exact",
/// "merged_vertices_tolerance", "degenerate_faces", "duplicate_faces",
/// "unreferenced_vertices", "flipped_faces", "nonmanifold_edges_cut",
/// "nonmanifold_vertices_split".
/// - merged_vertices_*: input vertices that became another one (first exact, then within the
///   tolerance). Only vertices some face uses are merged.
/// - degenerate_faces: faces with a repeated vertex after welding, or below the area bound.
/// - duplicate_faces: faces with the vertex set of an earlier face (either winding).
/// - unreferenced_vertices: input vertices neither merged nor used by a kept face.
/// - flipped_faces: output faces whose winding is the reverse of their input face.
/// - nonmanifold_edges_cut: edges cut apart, i.e. edges with three or more faces plus edges
///   cut because their two faces could not be oriented alike (Möbius-like).
/// - nonmanifold_vertices_split: vertices given more than one copy, one per fan of faces.
using RepairCounts = std::map<std::string, int>;

struct RepairedMesh {
    TriMesh mesh;                     ///< oriented, manifold, no unreferenced vertices
    RepairCounts repairs;             ///< what was changed
    std::vector<int> face_component;  ///< #F component id of each face
    int num_components = 0;
    int num_boundary_loops = 0;  ///< after repair
    /// Edges used by three or more faces once the vertices were welded.
    int nonmanifold_edges_found = 0;
    /// Vertices whose faces, once welded, do not form one fan through edges shared by exactly
    /// two faces (bow-ties, ends of non-manifold edges).
    int nonmanifold_vertices_found = 0;
};

/// Repairs `input`: merges duplicate vertices (exact, then within the tolerance), drops
/// degenerate and duplicate faces and unreferenced vertices, orients each component
/// consistently (outward for closed components), and cuts non-manifold edges and vertices apart
/// so that each component is a manifold surface.
/// Output faces keep the input order (minus dropped faces); output vertices are the kept input
/// vertices in input order, then the copies made by splitting. Deterministic.
/// Throws InvalidOptionError for bad options; InvalidInputError for face indices out of range,
/// non-finite positions, a model larger than 1e100, or when nothing usable is left: no faces,
/// or zero total area.
RepairedMesh repair(const TriMesh& input, const RepairOptions& options = {});

}  // namespace papercraft
