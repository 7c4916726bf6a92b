// The papercraft command line (DESIGN §11). Parses and validates options (command_line.cpp),
// runs the pipeline or `info`, draws progress on stderr, and maps every failure to one line
// and an exit code:
//   0 done · 1 internal error · 2 usage error · 3 unreadable or invalid input ·
//   4 the pipeline could not produce a valid result · 130 interrupted (Ctrl-C).
#include <unistd.h>

#include <atomic>
#include <csignal>
#include <cstdio>
#include <iostream>
#include <string>

#include "command_line.hpp"
#include "papercraft/core/error.hpp"
#include "papercraft/core/resources.hpp"
#include "papercraft/pipeline/run.hpp"

namespace {

using namespace papercraft;

constexpr int kExitOk = 0, kExitInternal = 1, kExitUsage = 2, kExitInput = 3, kExitFailed = 4,
              kExitInterrupted = 130;

std::atomic<bool> g_interrupted{false};

extern "C" void on_sigint(int) {
    if (g_interrupted.exchange(true)) _exit(kExitInterrupted);  // second Ctrl-C: stop now
}

// Progress on stderr: a bar redrawn in place on a terminal, one line per finished stage
// otherwise, nothing when quiet.
class ProgressPrinter {
public:
    ProgressPrinter(bool quiet) : quiet_(quiet), tty_(::isatty(STDERR_FILENO) == 1) {}

    bool operator()(std::string_view stage, double fraction) {
        if (g_interrupted) return false;
        if (quiet_) return true;
        if (stage != stage_) {
            finish();
            stage_ = std::string(stage);
            clock_ = Stopwatch();
        }
        if (tty_) {
            const int width = 30;
            const int filled = static_cast<int>(fraction * width + 0.5);
            std::fprintf(stderr, "\r  %-10s [%s%s] %3d%%", stage_.c_str(),
                         std::string(filled, '#').c_str(), std::string(width - filled, '.').c_str(),
                         static_cast<int>(fraction * 100 + 0.5));
            std::fflush(stderr);
        }
        return true;
    }

    void finish() {
        if (quiet_ || stage_.empty()) return;
        if (tty_) std::fprintf(stderr, "\r\033[K");
        std::fprintf(stderr, "papercraft: %-10s done in %.2f s\n", stage_.c_str(), clock_.seconds());
        stage_.clear();
    }

    void note(const std::string& line) {
        if (!quiet_) std::fprintf(stderr, "papercraft: %s\n", line.c_str());
    }

private:
    bool quiet_;
    bool tty_;
    std::string stage_;
    Stopwatch clock_;
};

std::string fmt_vec(const Vec3& v) {
    char buf[128];
    std::snprintf(buf, sizeof buf, "(%.6g, %.6g, %.6g)", v.x(), v.y(), v.z());
    return buf;
}

int run_info(const std::string& input, bool json) {
    PipelineOptions options;
    options.input = input;
    const LoadedInput in = load_input(options);
    const InputSummary& s = in.summary;
    if (json) {
        std::cout << to_json(s).dump(2) << '\n';
        return kExitOk;
    }
    std::cout << "file:           " << s.path << " (" << s.format << ")\n"
              << "as read:        " << s.vertices_in_file << " vertices, " << s.faces_in_file
              << " faces\n"
              << "after repair:   " << s.vertices << " vertices, " << s.faces << " faces, "
              << s.components << (s.components == 1 ? " component, " : " components, ")
              << s.boundary_loops << (s.boundary_loops == 1 ? " boundary loop\n" : " boundary loops\n")
              << "non-manifold:   " << s.nonmanifold_edges_found << " edges, "
              << s.nonmanifold_vertices_found << " vertices (cut apart)\n"
              << "repairs:        ";
    bool any = false;
    for (const auto& [kind, count] : s.repairs) {
        if (count == 0) continue;
        std::cout << (any ? ", " : "") << kind << " " << count;
        any = true;
    }
    std::cout << (any ? "" : "none") << '\n'
              << "bounding box:   " << fmt_vec(s.bbox.min) << " to " << fmt_vec(s.bbox.max) << '\n'
              << "model size L:   " << s.model_size << " (longest bounding-box side)\n";
    return kExitOk;
}

int run_main(int argc, char** argv) {
    cli::Command command = cli::parse_command_line(argc, argv, std::cout, std::cerr);
    switch (command.action) {
        case cli::Command::Action::Exit: return command.exit_code;
        case cli::Command::Action::Info:
            return run_info(command.options.input.string(), command.json);
        case cli::Command::Action::Run: break;
    }
    PipelineOptions& o = command.options;
    const bool quiet = command.quiet;

    ProgressPrinter printer(quiet);
    o.progress = [&printer](std::string_view stage, double fraction) {
        return printer(stage, fraction);
    };
    const RunResult result = run_pipeline(o);
    printer.finish();
    if (result.status == RunStatus::Failed) {
        std::cerr << "papercraft: " << result.message << '\n';
        return kExitFailed;
    }
    if (!result.report.message.empty()) printer.note(result.report.message);
    printer.note("wrote " + std::to_string(result.written.size()) + " file(s) to " +
                 result.output_dir.string());
    return kExitOk;
}

}  // namespace

int main(int argc, char** argv) {
    std::signal(SIGINT, on_sigint);
    try {
        return run_main(argc, argv);
    } catch (const InvalidOptionError& e) {
        std::cerr << "papercraft: " << e.what() << '\n';
        return kExitUsage;
    } catch (const InvalidInputError& e) {
        std::cerr << "papercraft: " << e.what() << '\n';
        return kExitInput;
    } catch (const CancelledError& e) {
        std::cerr << "papercraft: interrupted (" << e.what() << "); no output written\n";
        return kExitInterrupted;
    } catch (const std::bad_alloc&) {
        std::cerr << "papercraft: out of memory; try a smaller mesh (decimate it) or --max-faces\n";
        return kExitInternal;
    } catch (const std::exception& e) {
        std::cerr << "papercraft: " << e.what() << '\n';
        return kExitInternal;
    }
}
