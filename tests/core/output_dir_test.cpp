#include "papercraft/core/output_dir.hpp"

#include <gtest/gtest.h>

#include <unistd.h>

#include <fstream>
#include <string>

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

TEST(OutputDir, StagingOfAGoneRunIsRemovedOthersKept) {
    // A run stopped by a second Ctrl-C (or killed) leaves its staging folder; the next run in
    // the folder removes it. One of a live process (this one's parent), and other hidden
    // folders, stay.
    const fs::path dir = test::temp_dir("outdir-stale");
    const fs::path gone = dir / ".papercraft-tmp-999999999-0";  // above any pid_max
    const fs::path live = dir / (".papercraft-tmp-" + std::to_string(::getppid()) + "-0");
    const fs::path other = dir / ".papercraft-tmp-notapid";
    for (const fs::path& p : {gone, live, other}) {
        fs::create_directories(p);
        std::ofstream(p / "x.pdf") << "partial";
    }
    { OutputDir out(dir); }
    EXPECT_FALSE(fs::exists(gone));
    EXPECT_TRUE(fs::exists(live / "x.pdf"));
    EXPECT_TRUE(fs::exists(other / "x.pdf"));
}

}  // namespace
}  // namespace papercraft
