#pragma once
/// Reading triangle meshes from OBJ, OFF, PLY and STL files (the only place that knows these
/// formats). Polygons are triangulated; attributes other than positions and faces are ignored.

#include <filesystem>
#include <string>
#include <string_view>

#include "papercraft/core/mesh.hpp"

namespace papercraft {

enum class MeshFormat { Obj, Off, Ply, Stl };

/// What a reader saw besides the mesh, for `papercraft info` and the report.
struct ReadStats {
    MeshFormat format = MeshFormat::Obj;
    bool binary = false;
    int polygons_triangulated = 0;  ///< input faces with more than three corners
    int faces_in_file = 0;          ///< faces (or strip triangles) as stored
};

/// Format from the file extension (case-insensitive: .obj .off .ply .stl).
/// Throws InvalidInputError for any other extension.
MeshFormat format_from_extension(const std::filesystem::path& path);

/// Reads a mesh file. Throws InvalidInputError with one line naming the file, the problem and
/// the line number where the format has lines: missing or unreadable file, unknown extension,
/// malformed content, truncated binary data, NaN/Inf coordinates, face indices out of range,
/// no faces. Never crashes or hangs on any byte sequence.
TriMesh read_mesh(const std::filesystem::path& path, ReadStats* stats = nullptr);

/// Reads a mesh from bytes already in memory; `name` is used in error messages.
TriMesh read_mesh_bytes(std::string_view bytes, MeshFormat format, const std::string& name,
                        ReadStats* stats = nullptr);

}  // namespace papercraft
