// CLI11 setup of every option of DESIGN §11 and the conversion of the user's words ("200mm",
// "a4") into PipelineOptions through the parsers of pipeline/options.
#include "command_line.hpp"

#include <CLI/CLI.hpp>
#include <string>

#include "papercraft/core/error.hpp"

namespace papercraft::cli {

namespace {

Command exit_with(const CLI::App& app, const CLI::ParseError& e, std::ostream& out,
                  std::ostream& err) {
    Command c;
    c.action = Command::Action::Exit;
    c.exit_code = app.exit(e, out, err) == 0 ? 0 : 2;
    return c;
}

Command parse_info(int argc, const char* const* argv, std::ostream& out, std::ostream& err) {
    CLI::App app{"papercraft info: print what was read from a mesh file and how it was repaired"};
    app.name("papercraft info");
    std::string input;
    Command c;
    app.add_option("INPUT", input, "Mesh file (.obj, .off, .ply, .stl)")->required();
    app.add_flag("--json", c.json, "Print the summary as JSON");
    try {
        app.parse(argc, argv);
    } catch (const CLI::ParseError& e) {
        return exit_with(app, e, out, err);
    }
    if (input.empty()) throw InvalidOptionError("INPUT is an empty file name");
    c.action = Command::Action::Info;
    c.options.input = input;
    return c;
}

}  // namespace

Command parse_command_line(int argc, const char* const* argv, std::ostream& out,
                           std::ostream& err) {
    // `papercraft info INPUT [--json]`
    if (argc >= 2 && std::string(argv[1]) == "info") return parse_info(argc - 1, argv + 1, out, err);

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

    Command c;
    PipelineOptions& o = c.options;
    std::string input, output, size = "200mm", paper = "a4", margin = "10mm", tab = "6mm";
    std::string gap = "1mm";
    std::string min_component = "3mm";
    std::string instructions = "front", symmetry = "off", components = "off";
    std::string formats = "pdf,svg,obj,ply";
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
    app.add_option("--gap", gap,
                   "Space left between parts (with their tabs) on a page, a length (default 1mm)");
    app.add_option("--min-component", min_component,
                   "Leave out pieces of the mesh (connected components) that print smaller than "
                   "this, a length; 0 keeps all (default 3mm)");
    app.add_flag("--split-large", o.split_large,
                 "Cut a part too big for the page into pieces that fit (a seam between them) "
                 "instead of failing with exit 4");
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
                   "are within this fraction of L (Hausdorff distance) (default half of --max-error)");
    app.add_option("--components", components,
                   "Meaningful-component preprocessing: auto, off or a component count (default off)");
    app.add_option("--max-faces", o.max_faces,
                   "Refuse meshes with more faces than this; decimate bigger ones first (default " +
                       std::to_string(PipelineOptions{}.max_faces) + ")");
    app.add_option("--threads", o.threads, "Worker threads, 0 = all cores (default 0)");
    app.add_option("--seed", o.seed, "Seed for randomised steps; results are deterministic (default 1)");
    app.add_option("--formats", formats,
                   "Comma-separated outputs among pdf,svg,png,obj,glb,ply (default pdf,svg,obj,ply)");
    app.add_option("--weld", o.weld_tolerance,
                   "Merge vertices closer than this fraction of L when repairing (default 1e-6)");
    app.add_flag("-q,--quiet", c.quiet, "Print nothing but errors");

    try {
        app.parse(argc, argv);
    } catch (const CLI::ParseError& e) {
        return exit_with(app, e, out, err);
    }
    if (input.empty()) throw InvalidOptionError("INPUT is an empty file name");
    o.input = input;
    o.output_dir = output;
    o.size_mm = parse_length_mm(size, "--size");
    o.paper = parse_paper(paper);
    o.margin_mm = parse_length_mm(margin, "--margin");
    o.tab_width_mm = parse_length_mm(tab, "--tab-width");
    o.gap_mm = parse_length_mm(gap, "--gap");
    o.min_component_mm = parse_length_mm(min_component, "--min-component");
    o.instructions = instructions == "back" ? Instructions::Back : Instructions::Front;
    o.symmetry = symmetry == "auto" ? SymmetryMode::Auto : SymmetryMode::Off;
    o.components = parse_components(components);
    o.formats = parse_formats(formats);
    o.validate();
    c.action = Command::Action::Run;
    return c;
}

}  // namespace papercraft::cli
