// Runs the real papercraft binary: exit codes, one-line messages, report.json keys, and the
// all-or-nothing output rule.
#include <gtest/gtest.h>

#include <fcntl.h>
#include <poll.h>
#include <signal.h>
#include <sys/wait.h>
#include <unistd.h>

#include <array>
#include <chrono>
#include <csignal>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <set>
#include <nlohmann/json.hpp>
#include <string>
#include <vector>

#include "support/shapes.hpp"
#include "support/test_paths.hpp"

namespace fs = std::filesystem;

namespace papercraft {
namespace {

struct CliRun {
    int exit_code = -1;
    std::string out;  // stdout and stderr together
};

CliRun run(const std::string& args) {
    const std::string cmd = test::papercraft_binary().string() + " " + args + " 2>&1";
    CliRun r;
    FILE* pipe = ::popen(cmd.c_str(), "r");
    if (!pipe) return r;
    std::array<char, 4096> buf{};
    size_t n;
    while ((n = std::fread(buf.data(), 1, buf.size(), pipe)) > 0) r.out.append(buf.data(), n);
    const int status = ::pclose(pipe);
    r.exit_code = WIFEXITED(status) ? WEXITSTATUS(status) : -1;
    return r;
}

// Runs the program with exactly these arguments (no shell), stdout and stderr together.
CliRun run_argv(const std::vector<std::string>& args) {
    CliRun r;
    int fd[2];
    if (::pipe(fd) != 0) return r;
    const std::string binary = test::papercraft_binary().string();
    std::vector<char*> argv = {const_cast<char*>(binary.c_str())};
    for (const std::string& a : args) argv.push_back(const_cast<char*>(a.c_str()));
    argv.push_back(nullptr);
    const pid_t pid = ::fork();
    if (pid == 0) {
        ::dup2(fd[1], STDOUT_FILENO);
        ::dup2(fd[1], STDERR_FILENO);
        ::close(fd[0]);
        ::close(fd[1]);
        ::execv(binary.c_str(), argv.data());
        ::_exit(127);
    }
    ::close(fd[1]);
    std::array<char, 4096> buf{};
    ssize_t n;
    while ((n = ::read(fd[0], buf.data(), buf.size())) > 0) r.out.append(buf.data(), static_cast<size_t>(n));
    ::close(fd[0]);
    int status = 0;
    ::waitpid(pid, &status, 0);
    r.exit_code = WIFEXITED(status) ? WEXITSTATUS(status) : -1;
    return r;
}

fs::path write_file(const fs::path& dir, const std::string& name, const std::string& text) {
    const fs::path p = dir / name;
    std::ofstream(p, std::ios::binary) << text;
    return p;
}

const char* kTetraObj =
    "v 0 0 0\nv 1 0 0\nv 0 1 0\nv 0 0 1\n"
    "f 1 3 2\nf 1 2 4\nf 2 3 4\nf 1 4 3\n";

int count_lines(const std::string& s) {
    int n = 0;
    for (char c : s) n += c == '\n';
    return n;
}

TEST(Cli, HelpAndVersionExitZero) {
    const CliRun help = run("--help");
    EXPECT_EQ(help.exit_code, 0);
    EXPECT_NE(help.out.find("--max-error"), std::string::npos);
    EXPECT_NE(help.out.find("fraction"), std::string::npos);
    const CliRun version = run("--version");
    EXPECT_EQ(version.exit_code, 0);
    EXPECT_NE(version.out.find("papercraft"), std::string::npos);
}

TEST(Cli, UsageErrorsExitTwo) {
    const fs::path dir = test::temp_dir("cli-usage");
    const fs::path mesh = write_file(dir, "t.obj", kTetraObj);
    for (const std::string args :
         {std::string(""), std::string("''"), "--no-such-option " + mesh.string(),
          mesh.string() + " --max-error -1", mesh.string() + " --size 20furlongs",
          mesh.string() + " --paper a9x", mesh.string() + " --formats pdf,docx",
          mesh.string() + " --instructions sideways", mesh.string() + " --components -3",
          mesh.string() + " --threads -1", mesh.string() + " --min-component -1mm",
          mesh.string() + " --min-component 2m", mesh.string() + " --gap 3cm",
          mesh.string() + " --gap -1mm"}) {
        const CliRun r = run(args + " -o " + (dir / "out").string());
        EXPECT_EQ(r.exit_code, 2) << args << "\n" << r.out;
        EXPECT_FALSE(fs::exists(dir / "out" / "report.json")) << args;
    }
}

TEST(Cli, BadInputExitsThreeWithOneLineNamingTheFile) {
    const fs::path dir = test::temp_dir("cli-input");
    struct Case {
        std::string name, content, expect;
    };
    const std::vector<Case> cases = {
        {"missing.obj", "", "missing.obj"},
        {"mesh.xyz", "1 2 3\n", "mesh.xyz"},
        {"bad.obj", "v 0 0 0\nv 1 0 zero\nv 0 1 0\nf 1 2 3\n", "bad.obj:2"},
        {"nan.obj", "v 0 0 0\nv 1 0 nan\nv 0 1 0\nf 1 2 3\n", "nan.obj"},
        {"range.obj", "v 0 0 0\nv 1 0 0\nv 0 1 0\nf 1 2 7\n", "range.obj:4"},
        {"empty.obj", "# nothing\n", "empty.obj"},
        {"flat.obj", "v 0 0 0\nv 1 0 0\nv 2 0 0\nf 1 2 3\n", "flat.obj"},
        {"short.stl", std::string(84, '\0').replace(80, 1, "\x05"), "short.stl"},
    };
    for (const Case& c : cases) {
        if (c.name != "missing.obj") write_file(dir, c.name, c.content);
        const CliRun r = run((dir / c.name).string() + " -o " + (dir / "out").string());
        EXPECT_EQ(r.exit_code, 3) << c.name << "\n" << r.out;
        EXPECT_NE(r.out.find(c.expect), std::string::npos) << c.name << "\n" << r.out;
        EXPECT_EQ(count_lines(r.out), 1) << c.name << "\n" << r.out;
        EXPECT_FALSE(fs::exists(dir / "out" / "report.json")) << c.name;
        const CliRun info = run("info " + (dir / c.name).string());
        EXPECT_EQ(info.exit_code, 3) << c.name << "\n" << info.out;
    }
}

TEST(Cli, TooManyFacesIsRefusedWithAdvice) {
    const fs::path dir = test::temp_dir("cli-maxfaces");
    const fs::path mesh = write_file(dir, "t.obj", kTetraObj);
    const CliRun r = run(mesh.string() + " --max-faces 3 -o " + (dir / "out").string());
    EXPECT_EQ(r.exit_code, 3) << r.out;
    EXPECT_NE(r.out.find("decimate"), std::string::npos) << r.out;
}

TEST(Cli, InfoPrintsWhatWasRead) {
    const fs::path dir = test::temp_dir("cli-info");
    const fs::path mesh = write_file(dir, "t.obj", kTetraObj);
    const CliRun text = run("info " + mesh.string());
    EXPECT_EQ(text.exit_code, 0) << text.out;
    EXPECT_NE(text.out.find("4 faces"), std::string::npos) << text.out;
    EXPECT_NE(text.out.find("1 component"), std::string::npos) << text.out;
    EXPECT_NE(text.out.find("model size L"), std::string::npos) << text.out;

    const CliRun js = run("info --json " + mesh.string());
    ASSERT_EQ(js.exit_code, 0) << js.out;
    const auto j = nlohmann::json::parse(js.out);
    EXPECT_EQ(j["faces"], 4);
    EXPECT_EQ(j["vertices"], 4);
    EXPECT_EQ(j["components"], 1);
    EXPECT_EQ(j["boundary_loops"], 0);
    EXPECT_DOUBLE_EQ(j["model_size_abs"].get<double>(), 1.0);
}

TEST(Cli, RunWritesReportWithDocumentedKeysAndNoTemporaries) {
    const fs::path dir = test::temp_dir("cli-run");
    const fs::path mesh = write_file(dir, "t.obj", kTetraObj);
    const fs::path out = dir / "kit";
    const CliRun r =
        run(mesh.string() + " -o " + out.string() +
            " --quiet --size 15cm --paper letter --split-large --min-component 0.5cm --gap 3mm");
    ASSERT_EQ(r.exit_code, 0) << r.out;
    EXPECT_TRUE(r.out.empty()) << r.out;
    std::ifstream in(out / "report.json");
    const auto j = nlohmann::json::parse(in);
    for (const char* key : {"version", "status", "message", "input", "options", "metrics",
                            "timings_s", "peak_memory_mb"})
        EXPECT_TRUE(j.contains(key)) << key;
    EXPECT_EQ(j["version"], 1);
    EXPECT_EQ(j["status"], "ok");
    for (const char* key : {"path", "faces", "vertices", "components", "model_size_abs", "repairs"})
        EXPECT_TRUE(j["input"].contains(key)) << key;
    EXPECT_DOUBLE_EQ(j["options"]["size_mm"].get<double>(), 150.0);
    EXPECT_EQ(j["options"]["paper"]["name"], "letter");
    EXPECT_EQ(j["options"]["split_large"], true);
    EXPECT_DOUBLE_EQ(j["options"]["min_component_mm"].get<double>(), 5.0);
    EXPECT_DOUBLE_EQ(j["options"]["gap_mm"].get<double>(), 3.0);
    EXPECT_EQ(j["metrics"]["components_left_out"], 0);  // one piece: it stays
    EXPECT_TRUE(j["timings_s"].contains("load"));
    EXPECT_TRUE(j["timings_s"].contains("total"));
    EXPECT_GT(j["peak_memory_mb"].get<double>(), 0.0);
    // The assembly order: every printed part once, each step after the first glued to an earlier
    // part, parts[].step agreeing; the guide page written beside the PDF.
    ASSERT_TRUE(j.contains("assembly"));
    const auto& steps = j["assembly"]["steps"];
    ASSERT_EQ(steps.size(), j["parts"].size());
    std::set<int> built;
    for (size_t k = 0; k < steps.size(); ++k) {
        const int part = steps[k]["part"].get<int>();
        EXPECT_EQ(steps[k]["step"].get<int>(), static_cast<int>(k) + 1);
        EXPECT_EQ(j["parts"][part]["step"].get<int>(), static_cast<int>(k) + 1);
        EXPECT_EQ(j["assembly"]["order"][k].get<int>(), part);
        if (k > 0 && !steps[k]["starts_piece"].get<bool>()) {
            bool glued = false;
            for (const auto& q : steps[k]["glue_to"]) glued = glued || built.count(q.get<int>());
            EXPECT_TRUE(glued) << "step " << k + 1;
        }
        built.insert(part);
    }
    EXPECT_TRUE(fs::exists(out / "t-guide.png"));
    EXPECT_EQ(j["metrics"]["seams_without_tab"].get<int>(), 0);
    for (const auto& e : fs::directory_iterator(out))
        EXPECT_EQ(e.path().filename().string().rfind(".papercraft-tmp", 0), std::string::npos)
            << e.path();
}

TEST(Cli, FailedRunKeepsEarlierOutputs) {
    const fs::path dir = test::temp_dir("cli-keep");
    const fs::path out = dir / "kit";
    fs::create_directories(out);
    write_file(out, "report.json", "{\"earlier\": true}\n");
    const fs::path bad = write_file(dir, "bad.off", "OFF\n3 1 0\n0 0 0\n1 0 0\n");
    const CliRun r = run(bad.string() + " -o " + out.string());
    EXPECT_EQ(r.exit_code, 3) << r.out;
    std::ifstream in(out / "report.json");
    EXPECT_EQ(nlohmann::json::parse(in)["earlier"], true);
    int entries = 0;
    for ([[maybe_unused]] const auto& e : fs::directory_iterator(out)) ++entries;
    EXPECT_EQ(entries, 1);
}

TEST(Cli, CtrlCExits130AndWritesNothing) {
    // A mesh big enough that segmentation runs for a while; SIGINT arrives once the program
    // says loading is done (stderr is not a terminal: one line per finished stage).
    const fs::path dir = test::temp_dir("cli-sigint");
    const test::Shape s =
        test::capped_cylinder(0.5, 2.0, {.n_around = 200, .n_along = 80, .n_radial = 20});
    {
        std::ofstream obj(dir / "big.obj");
        for (const Vec3& p : s.mesh.V) obj << "v " << p.x() << ' ' << p.y() << ' ' << p.z() << '\n';
        for (const Face& f : s.mesh.F) obj << "f " << f[0] + 1 << ' ' << f[1] + 1 << ' ' << f[2] + 1 << '\n';
    }
    const fs::path out = dir / "kit";
    fs::create_directories(out);
    write_file(out, "report.json", "{\"earlier\": true}\n");

    int pipe_fd[2];
    ASSERT_EQ(::pipe(pipe_fd), 0);
    const std::string binary = test::papercraft_binary().string();
    const std::string input = (dir / "big.obj").string(), outdir = out.string();
    const pid_t pid = ::fork();
    ASSERT_GE(pid, 0);
    if (pid == 0) {
        ::dup2(pipe_fd[1], STDERR_FILENO);
        ::close(pipe_fd[0]);
        ::close(pipe_fd[1]);
        ::execl(binary.c_str(), binary.c_str(), input.c_str(), "-o", outdir.c_str(), "--threads",
                "1", static_cast<char*>(nullptr));
        ::_exit(127);
    }
    ::close(pipe_fd[1]);
    std::string err;
    const auto deadline = std::chrono::steady_clock::now() + std::chrono::seconds(60);
    bool sent = false;
    std::array<char, 1024> buf{};
    while (std::chrono::steady_clock::now() < deadline) {
        pollfd p{pipe_fd[0], POLLIN, 0};
        if (::poll(&p, 1, 100) <= 0) continue;
        const ssize_t n = ::read(pipe_fd[0], buf.data(), buf.size());
        if (n <= 0) break;
        err.append(buf.data(), static_cast<size_t>(n));
        if (!sent && err.find("papercraft: load") != std::string::npos) {
            ::kill(pid, SIGINT);
            sent = true;
        }
    }
    ::close(pipe_fd[0]);
    int status = 0;
    ::waitpid(pid, &status, 0);
    ASSERT_TRUE(sent) << err;
    ASSERT_TRUE(WIFEXITED(status)) << err;
    EXPECT_EQ(WEXITSTATUS(status), 130) << err;
    EXPECT_NE(err.find("interrupted"), std::string::npos) << err;
    std::vector<std::string> left;
    for (const auto& e : fs::directory_iterator(out)) left.push_back(e.path().filename().string());
    EXPECT_EQ(left, std::vector<std::string>{"report.json"});
    std::ifstream in(out / "report.json");
    EXPECT_EQ(nlohmann::json::parse(in)["earlier"], true);
}

TEST(Cli, FuzzRegressions) {
    // Every command line kept in tests/data/fuzz-regressions/cli/ (NUL-separated arguments:
    // crashers of fuzz_command_line and hand-made hostile ones) ends with exit 0, 2 or 3 and,
    // when refused, one line (CLI11 adds its "Run with --help" hint).
    const fs::path root = fs::path(PAPERCRAFT_FUZZ_REGRESSIONS_DIR) / "cli";
    ASSERT_TRUE(fs::is_directory(root)) << root;
    int inputs = 0;
    for (const auto& entry : fs::directory_iterator(root)) {
        if (!entry.is_regular_file() || entry.path().filename() == "README.md") continue;
        std::ifstream in(entry.path(), std::ios::binary);
        const std::string bytes((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
        std::vector<std::string> args(1);
        for (char c : bytes) {
            if (c == '\0')
                args.emplace_back();
            else
                args.back().push_back(c);
        }
        if (args.back().empty()) args.pop_back();
        ++inputs;
        const CliRun r = run_argv(args);
        EXPECT_TRUE(r.exit_code == 0 || r.exit_code == 2 || r.exit_code == 3)
            << entry.path() << ": exit " << r.exit_code << "\n" << r.out;
        if (r.exit_code != 0) {
            std::string text = r.out;
            const std::string hint = "Run with --help for more information.\n";
            if (const auto at = text.find(hint); at != std::string::npos) text.erase(at, hint.size());
            EXPECT_EQ(count_lines(text), 1) << entry.path() << "\n" << r.out;
        }
    }
    EXPECT_GT(inputs, 0);
}

}  // namespace
}  // namespace papercraft
