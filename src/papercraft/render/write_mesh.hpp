#pragma once
/// Writers of 3D outputs: the coloured segmentation PLY and polyline OBJ files.

#include <array>
#include <string>
#include <iosfwd>
#include <vector>

#include "papercraft/core/mesh.hpp"

namespace papercraft {

/// A distinct, deterministic colour for part `id` (golden-ratio hues), RGB 0–255.
std::array<unsigned char, 3> part_color(int id);

/// Writes `<stem>-segments.ply`: the mesh with a colour and a `part` index per face
/// (ASCII PLY, faces as `vertex_indices`). face_part has #F entries.
void write_segments_ply(std::ostream& out, const TriMesh& mesh, const std::vector<int>& face_part);

/// Writes a mesh as OBJ with one `g part-N` group per part (face_part has #F entries; faces of
/// a part are written together, parts in increasing order).
void write_parts_obj(std::ostream& out, const TriMesh& mesh, const std::vector<int>& face_part);

/// Writes polylines as OBJ `l` elements, one `g` group per entry of `names`.
void write_polylines_obj(std::ostream& out, const std::vector<std::vector<Vec3>>& lines,
                         const std::vector<std::string>& names);

}  // namespace papercraft
