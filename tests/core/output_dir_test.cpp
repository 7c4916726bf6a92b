#include "papercraft/core/output_dir.hpp"

#include <gtest/gtest.h>

#include <fstream>

#include "support/test_paths.hpp"

namespace fs = std::filesystem;

namespace papercraft {
namespace {

std::string read_all(const fs::path& p) {
    std::ifstream in(p);
    return std::string(std::istreambuf_iterator<char>(in), {});
}

TEST(OutputDir, CommitMovesFilesAndRemovesStaging) {
    const fs::path dir = test::temp_dir("outdir") / "out";
    {
        OutputDir out(dir);
        out.write("a.txt", [](std::ostream& os) { os << "hello"; });
        EXPECT_FALSE(fs::exists(dir / "a.txt"));
        out.commit();
    }
    EXPECT_EQ(read_all(dir / "a.txt"), "hello");
    int entries = 0;
    for ([[maybe_unused]] const auto& e : fs::directory_iterator(dir)) ++entries;
    EXPECT_EQ(entries, 1);
}

TEST(OutputDir, WithoutCommitNothingIsLeftAndOldFilesSurvive) {
    const fs::path dir = test::temp_dir("outdir");
    { std::ofstream(dir / "a.txt") << "old"; }
    {
        OutputDir out(dir);
        out.write("a.txt", [](std::ostream& os) { os << "new"; });
    }
    EXPECT_EQ(read_all(dir / "a.txt"), "old");
    int entries = 0;
    for ([[maybe_unused]] const auto& e : fs::directory_iterator(dir)) ++entries;
    EXPECT_EQ(entries, 1);
}

}  // namespace
}  // namespace papercraft
