#include "support/test_paths.hpp"

#include <unistd.h>

#include <atomic>

namespace fs = std::filesystem;

namespace papercraft::test {

fs::path shared_meshes_dir() {
    const fs::path dir = fs::path(PAPERCRAFT_SHARED_DIR) / "meshes";
    std::error_code ec;
    return fs::is_directory(dir, ec) ? dir : fs::path();
}

fs::path shared_mesh(const std::string& name) { return shared_meshes_dir() / name; }

fs::path papercraft_binary() { return fs::path(PAPERCRAFT_BINARY_DIR) / "bin" / "papercraft"; }

fs::path temp_dir(const std::string& tag) {
    static std::atomic<int> counter{0};
    const fs::path dir = fs::temp_directory_path() /
                         ("papercraft-test-" + std::to_string(::getpid()) + "-" + tag + "-" +
                          std::to_string(counter++));
    fs::remove_all(dir);
    fs::create_directories(dir);
    return dir;
}

}  // namespace papercraft::test
