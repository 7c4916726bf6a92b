// The papercraft command line (DESIGN §11). Parses and validates options (CLI11 lives here
// only), runs the pipeline or `info`, draws progress on stderr, and maps every failure to one
// line and an exit code:
//   0 done · 1 internal error · 2 usage error · 3 unreadable or invalid input ·
//   4 the pipeline could not produce a valid result · 130 interrupted (Ctrl-C).
#include <unistd.h>

#include <CLI/CLI.hpp>
#include <atomic>
#include <csignal>
#include <cstdio>
#include <iostream>
#include <string>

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
    // `papercraft info INPUT [--json]`
    if (argc >= 2 && std::string(argv[1]) == "info") {
        CLI::App app{"papercraft info: print what was read from a mesh file and how it was repaired"};
        app.name("papercraft info");
        std::string input;
        bool json = false;
        app.add_option("INPUT", input, "Mesh file (.obj, .off, .ply, .stl)")->required();
        app.add_flag("--json", json, "Print the summary as JSON");
        try {
            app.parse(argc - 1, argv + 1);
        } catch (const CLI::ParseError& e) {
            return app.exit(e) == 0 ? kExitOk : kExitUsage;
        }
        return run_info(input, json);
    }

    CLI::App app{
        "papercraft: turn a triangle mesh into a paper-craft kit of smooth developable parts\n"
        "(planes, cylinders, cones) with glue tabs, printed at a physical scale.\n\n"
        "Usage: papercraft INPUT [-o OUTDIR] [options]\n"
        "       papercraft info INPUT [--json]\n\n"
        "Lengths given as fractions are fractions of L, the longest side of the mesh's bounding\n"
        "box. Physical lengths take mm, cm or in (no unit means mm).\n"
        "Exit codes: 0 done, 1 internal error, 2 usage error, 3 unreadable or invalid input,\n"
        "4 no valid result (the message says what to change), 130 interrupted."};
    app.name("papercraft");
    app.set_version_flag("--version", std::string("papercraft ") + PAPERCRAFT_VERSION);

    PipelineOptions o;
    std::string input, output, size = "200mm", paper = "a4", margin = "10mm", tab = "6mm";
    std::string instructions = "front", symmetry = "off", components = "off";
    std::string formats = "pdf,svg,obj,ply";
    bool quiet = false;
    app.add_option("INPUT", input, "Mesh file to turn into a kit (.obj, .off, .ply, .stl)")
        ->required();
    app.add_option("-o,--output", output, "Output folder (default ./<input stem>-papercraft/)");
    app.add_option("--max-error", o.max_error,
                   "Largest distance of any input vertex from its part's surface, as a fraction "
                   "of L (default 0.05)");
    app.add_option("--lambda", o.lambda,
                   "Weight of normal agreement in the face distance, the paper's lambda (default 5)");
    app.add_option("--parts", o.parts, "Target number of parts; the error bound still holds");
    app.add_option("--size", size,
                   "Printed length of the model's longest side, e.g. 200mm, 20cm, 8in (default 200mm)");
    app.add_option("--paper", paper, "Page size: a4, letter, a3 or WxH in mm, e.g. 210x297 (default a4)");
    app.add_option("--margin", margin, "Page margin, a length (default 10mm)");
    app.add_option("--tab-width", tab, "Width of glue tabs, a length (default 6mm)");
    app.add_option("--instructions", instructions,
                   "Where part and neighbour numbers are printed: front, or back (on the reverse "
                   "of each sheet for duplex printing) (default front)")
        ->check(CLI::IsMember({"front", "back"}));
    app.add_option("--symmetry", symmetry,
                   "Reflection-symmetry preprocessing: auto (find a plane and mirror the parts) "
                   "or off (default off)")
        ->check(CLI::IsMember({"auto", "off"}));
    app.add_option("--symmetry-tolerance", o.symmetry_tolerance,
                   "With --symmetry auto, accept a mirror plane when the surface and its reflection "
                   "are within this fraction of L (Hausdorff distance) (default 0.01)");
    app.add_option("--components", components,
                   "Meaningful-component preprocessing (shape-diameter function): auto, off or a "
                   "component count; parts are cut at component boundaries (default off)");
    app.add_option("--max-faces", o.max_faces,
                   "Refuse meshes with more faces than this (default 5000000)");
    app.add_option("--threads", o.threads, "Worker threads, 0 = all cores (default 0)");
    app.add_option("--seed", o.seed, "Seed for randomised steps; results are deterministic (default 1)");
    app.add_option("--formats", formats,
                   "Comma-separated outputs among pdf,svg,png,obj,glb,ply (default pdf,svg,obj,ply)");
    app.add_option("--weld", o.weld_tolerance,
                   "Merge vertices closer than this fraction of L when repairing (default 1e-6)");
    app.add_flag("-q,--quiet", quiet, "Print nothing but errors");

    try {
        app.parse(argc, argv);
        o.input = input;
        o.output_dir = output;
        o.size_mm = parse_length_mm(size);
        o.paper = parse_paper(paper);
        o.margin_mm = parse_length_mm(margin);
        o.tab_width_mm = parse_length_mm(tab);
        o.instructions = instructions == "back" ? Instructions::Back : Instructions::Front;
        o.symmetry = symmetry == "auto" ? SymmetryMode::Auto : SymmetryMode::Off;
        o.components = parse_components(components);
        o.formats = parse_formats(formats);
        o.validate();
    } catch (const CLI::ParseError& e) {
        return app.exit(e) == 0 ? kExitOk : kExitUsage;
    }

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
