#pragma once
/// Where the tests find the shared meshes and the built program.

#include <filesystem>
#include <string>

namespace papercraft::test {

/// ../shared/meshes beside the source tree, or empty if it is absent.
std::filesystem::path shared_meshes_dir();
/// Path of a shared mesh; calls GTEST_SKIP-compatible logic is up to the caller.
std::filesystem::path shared_mesh(const std::string& name);
/// The papercraft program in this build tree.
std::filesystem::path papercraft_binary();
/// A fresh empty temporary folder for one test, removed when the test ends unless it failed.
std::filesystem::path temp_dir(const std::string& tag);

}  // namespace papercraft::test

/// Skips the current test, saying why, when ../shared/meshes is absent.
#define PAPERCRAFT_REQUIRE_SHARED_MESHES()                                                    \
    do {                                                                                     \
        if (::papercraft::test::shared_meshes_dir().empty())                                 \
            GTEST_SKIP() << "../shared/meshes not found beside the source tree: real-mesh " \
                            "test skipped";                                                  \
    } while (0)
