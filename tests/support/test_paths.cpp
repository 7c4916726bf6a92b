#include "support/test_paths.hpp"

#include <gtest/gtest.h>
#include <unistd.h>

#include <atomic>
#include <iostream>
#include <mutex>
#include <vector>

namespace fs = std::filesystem;

namespace papercraft::test {

namespace {

/// Removes the folders temp_dir() made for a test when the test ends, unless it failed: then
/// they are kept, and named, for whoever debugs it.
class TempDirCleaner : public ::testing::EmptyTestEventListener {
public:
    void add(const fs::path& dir) {
        const std::lock_guard lock(mutex_);
        dirs_.push_back(dir);
    }

    void OnTestEnd(const ::testing::TestInfo& info) override {
        const std::lock_guard lock(mutex_);
        for (const fs::path& dir : dirs_) {
            if (info.result()->Failed()) {
                std::cerr << "kept the test's folder " << dir.string() << "\n";
            } else {
                std::error_code ec;
                fs::remove_all(dir, ec);
            }
        }
        dirs_.clear();
    }

private:
    std::mutex mutex_;
    std::vector<fs::path> dirs_;
};

TempDirCleaner& cleaner() {
    // Owned by GoogleTest's listener list once appended, which deletes it at exit.
    static TempDirCleaner* const instance = [] {
        auto* c = new TempDirCleaner;
        ::testing::UnitTest::GetInstance()->listeners().Append(c);
        return c;
    }();
    return *instance;
}

}  // namespace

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
    cleaner().add(dir);
    return dir;
}

}  // namespace papercraft::test
