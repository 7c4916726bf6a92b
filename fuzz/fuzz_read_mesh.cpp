// libFuzzer entry point for one mesh format (PAPERCRAFT_FUZZ_FORMAT = OBJ, OFF, PLY or STL).
// Any byte sequence must either be refused with InvalidInputError or read and then repaired
// into an oriented manifold; anything else (a crash, a sanitizer report, an AssertionError or
// another exception, a broken invariant) aborts so that libFuzzer keeps the input.
#include <cstdint>
#include <cstdio>
#include <cstdlib>
#include <string_view>

#include "papercraft/core/error.hpp"
#include "papercraft/io/read_mesh.hpp"
#include "papercraft/preprocess/repair.hpp"
#include "support/mesh_checks.hpp"

namespace {

#define PAPERCRAFT_FORMAT_OBJ papercraft::MeshFormat::Obj
#define PAPERCRAFT_FORMAT_OFF papercraft::MeshFormat::Off
#define PAPERCRAFT_FORMAT_PLY papercraft::MeshFormat::Ply
#define PAPERCRAFT_FORMAT_STL papercraft::MeshFormat::Stl
#define PAPERCRAFT_FORMAT_(f) PAPERCRAFT_FORMAT_##f
#define PAPERCRAFT_FORMAT(f) PAPERCRAFT_FORMAT_(f)
constexpr papercraft::MeshFormat kFormat = PAPERCRAFT_FORMAT(PAPERCRAFT_FUZZ_FORMAT);

[[noreturn]] void die(const char* what, const std::string& detail) {
    std::fprintf(stderr, "fuzz: %s: %s\n", what, detail.c_str());
    std::abort();
}

}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, size_t size) {
    const std::string_view bytes(reinterpret_cast<const char*>(data), size);
    papercraft::TriMesh mesh;
    try {
        mesh = papercraft::read_mesh_bytes(bytes, kFormat, "fuzz-input");
    } catch (const papercraft::InvalidInputError& e) {
        if (std::string_view(e.what()).find('\n') != std::string_view::npos)
            die("multi-line message", e.what());
        return 0;
    } catch (const std::exception& e) {
        die("reader threw something other than InvalidInputError", e.what());
    }
    if (mesh.F.empty()) die("reader returned no faces", "");
    for (const papercraft::Face& t : mesh.F)
        for (int v : t)
            if (v < 0 || v >= mesh.num_vertices()) die("reader index out of range", "");
    for (const papercraft::Vec3& p : mesh.V)
        if (!p.allFinite()) die("reader returned a non-finite position", "");

    try {
        const papercraft::RepairedMesh r = papercraft::repair(mesh);
        const std::string problem = papercraft::test::manifold_problem(r.mesh);
        if (!problem.empty()) die("repair output is not manifold", problem);
        if (r.face_component.size() != r.mesh.F.size()) die("face_component size", "");
    } catch (const papercraft::InvalidInputError&) {
        // No face left, zero area, or coordinates too large: a valid refusal.
    } catch (const std::exception& e) {
        die("repair threw something other than InvalidInputError", e.what());
    }
    return 0;
}
