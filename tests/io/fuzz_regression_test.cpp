// Every input kept under tests/data/fuzz-regressions/<format>/ (crashers the fuzzers found,
// and hand-made hostile inputs) must either load and repair or be refused with
// InvalidInputError: no crash, no other exception, no hang.
#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>
#include <sstream>

#include "papercraft/core/error.hpp"
#include "papercraft/io/read_mesh.hpp"
#include "papercraft/preprocess/repair.hpp"

namespace papercraft {
namespace {

namespace fs = std::filesystem;

TEST(FuzzRegressions, EveryInputLoadsOrIsRefused) {
    const fs::path root = PAPERCRAFT_FUZZ_REGRESSIONS_DIR;
    ASSERT_TRUE(fs::is_directory(root)) << root;
    const std::pair<const char*, MeshFormat> formats[] = {{"obj", MeshFormat::Obj},
                                                          {"off", MeshFormat::Off},
                                                          {"ply", MeshFormat::Ply},
                                                          {"stl", MeshFormat::Stl}};
    int inputs = 0;
    for (const auto& [dir, format] : formats) {
        if (!fs::is_directory(root / dir)) continue;
        std::vector<fs::path> files;
        for (const auto& entry : fs::directory_iterator(root / dir))
            if (entry.is_regular_file() && entry.path().filename() != "README.md")
                files.push_back(entry.path());
        std::sort(files.begin(), files.end());
        for (const fs::path& file : files) {
            std::ifstream in(file, std::ios::binary);
            std::stringstream buffer;
            buffer << in.rdbuf();
            const std::string bytes = buffer.str();
            ++inputs;
            try {
                const RepairedMesh r = repair(read_mesh_bytes(bytes, format, file.string()));
                EXPECT_GT(r.mesh.num_faces(), 0) << file;
            } catch (const InvalidInputError& e) {
                const std::string what = e.what();
                EXPECT_EQ(what.find('\n'), std::string::npos) << file << ": " << what;
            } catch (const std::exception& e) {
                ADD_FAILURE() << file << ": unexpected " << typeid(e).name() << ": " << e.what();
            }
        }
    }
    EXPECT_GT(inputs, 0);
}

}  // namespace
}  // namespace papercraft
