// File access and format dispatch. A file is read into memory in one piece and parsed from
// there (the formats' own readers live in read_<format>.cpp).
#include "papercraft/io/read_mesh.hpp"

#include <cerrno>
#include <cstring>
#include <fstream>

#include "papercraft/core/error.hpp"
#include "papercraft/io/detail/parse.hpp"

namespace papercraft {

namespace fs = std::filesystem;

MeshFormat format_from_extension(const fs::path& path) {
    std::string ext = path.extension().string();
    for (char& c : ext) c = static_cast<char>(std::tolower(static_cast<unsigned char>(c)));
    if (ext == ".obj") return MeshFormat::Obj;
    if (ext == ".off") return MeshFormat::Off;
    if (ext == ".ply") return MeshFormat::Ply;
    if (ext == ".stl") return MeshFormat::Stl;
    io_detail::fail(path.string(), ext.empty()
                                       ? "no file extension (expected .obj, .off, .ply or .stl)"
                                       : "unknown file extension " + io_detail::quote(ext) +
                                             " (expected .obj, .off, .ply or .stl)");
}

TriMesh read_mesh(const fs::path& path, ReadStats* stats) {
    const std::string name = path.string();
    const MeshFormat format = format_from_extension(path);
    std::error_code ec;
    const fs::file_status status = fs::status(path, ec);
    if (ec && ec != std::errc::no_such_file_or_directory)
        io_detail::fail(name, "cannot access: " + ec.message());
    if (!fs::exists(status)) io_detail::fail(name, "no such file");
    if (fs::is_directory(status)) io_detail::fail(name, "is a directory, not a mesh file");
    std::ifstream in(path, std::ios::binary);
    if (!in) io_detail::fail(name, std::string("cannot open: ") + std::strerror(errno));
    std::string bytes;
    in.seekg(0, std::ios::end);
    const std::streamoff size = in.tellg();
    if (size > 0) {
        bytes.resize(static_cast<size_t>(size));
        in.seekg(0, std::ios::beg);
        in.read(bytes.data(), size);
        bytes.resize(static_cast<size_t>(in.gcount()));
    } else {
        in.clear();  // not seekable (a pipe): read to the end
        in.seekg(0, std::ios::beg);
        in.clear();
        bytes.assign(std::istreambuf_iterator<char>(in), {});
    }
    if (in.bad()) io_detail::fail(name, std::string("read error: ") + std::strerror(errno));
    return read_mesh_bytes(bytes, format, name, stats);
}

TriMesh read_mesh_bytes(std::string_view bytes, MeshFormat format, const std::string& name,
                        ReadStats* stats) {
    switch (format) {
        case MeshFormat::Obj:
            return io_detail::read_obj(bytes, name, stats);
        case MeshFormat::Off:
            return io_detail::read_off(bytes, name, stats);
        case MeshFormat::Ply:
            return io_detail::read_ply(bytes, name, stats);
        case MeshFormat::Stl:
            return io_detail::read_stl(bytes, name, stats);
    }
    io_detail::fail(name, "unknown mesh format");
}

}  // namespace papercraft
