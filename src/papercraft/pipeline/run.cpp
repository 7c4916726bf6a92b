// The pipeline driver: each stage is timed, reports progress, and hands a value to the next.
// Outputs are staged in OutputDir and moved into place only when the run succeeded.
#include "papercraft/pipeline/run.hpp"

#include "papercraft/core/error.hpp"
#include "papercraft/core/geometry.hpp"
#include "papercraft/core/output_dir.hpp"
#include "papercraft/core/resources.hpp"
#include "papercraft/core/topology.hpp"

namespace papercraft {

namespace {

// Stages of DESIGN §1 that this build does not have yet, in pipeline order.
const std::vector<std::string>& missing_stages() {
    static const std::vector<std::string> stages = {"preprocess", "initial", "iterative",
                                                    "refine",     "seams",   "unfold",
                                                    "layout",     "render"};
    return stages;
}

std::string format_name(MeshFormat f) {
    switch (f) {
        case MeshFormat::Obj: return "obj";
        case MeshFormat::Off: return "off";
        case MeshFormat::Ply: return "ply";
        case MeshFormat::Stl: return "stl";
    }
    return "?";
}

}  // namespace

LoadedInput load_input(const PipelineOptions& options) {
    LoadedInput in;
    const TriMesh raw = read_mesh(options.input, &in.read);
    report_progress(options.progress, "load", 0.5);
    if (raw.num_faces() > options.max_faces)
        throw InvalidInputError(options.input.string() + ": " + std::to_string(raw.num_faces()) +
                                " faces is more than --max-faces " +
                                std::to_string(options.max_faces) +
                                "; decimate the mesh first or raise --max-faces");
    in.repaired = repair(raw, {.weld_tolerance = options.weld_tolerance});
    report_progress(options.progress, "load", 1.0);

    const TriMesh& mesh = in.repaired.mesh;
    InputSummary& s = in.summary;
    s.path = options.input.string();
    s.format = format_name(in.read.format) + (in.read.binary ? " binary" : " ascii");
    s.faces = mesh.num_faces();
    s.vertices = mesh.num_vertices();
    s.faces_in_file = raw.num_faces();
    s.vertices_in_file = raw.num_vertices();
    s.components = in.repaired.num_components;
    s.boundary_loops = in.repaired.num_boundary_loops;
    s.nonmanifold_edges_found = in.repaired.nonmanifold_edges_found;
    s.nonmanifold_vertices_found = in.repaired.nonmanifold_vertices_found;
    s.bbox = bounding_box(mesh);
    s.model_size = s.bbox.longest_side();
    s.repairs = in.repaired.repairs;
    s.repairs["polygons_triangulated"] = in.read.polygons_triangulated;
    return in;
}

nlohmann::json options_to_json(const PipelineOptions& o) {
    std::string components = o.components == 0    ? "off"
                             : o.components < 0    ? "auto"
                                                   : std::to_string(o.components);
    return {
        {"output_dir", o.effective_output_dir().string()},
        {"max_error", o.max_error},
        {"lambda", o.lambda},
        {"parts", o.parts},
        {"size_mm", o.size_mm},
        {"paper", {{"name", o.paper.name}, {"width_mm", o.paper.width_mm},
                   {"height_mm", o.paper.height_mm}}},
        {"margin_mm", o.margin_mm},
        {"tab_width_mm", o.tab_width_mm},
        {"instructions", o.instructions == Instructions::Front ? "front" : "back"},
        {"symmetry", o.symmetry == SymmetryMode::Auto ? "auto" : "off"},
        {"components", components},
        {"max_faces", o.max_faces},
        {"threads", o.threads},
        {"seed", o.seed},
        {"formats", o.formats},
        {"weld_tolerance", o.weld_tolerance},
    };
}

RunResult run_pipeline(const PipelineOptions& options) {
    options.validate();
    const Stopwatch total;
    RunResult result;
    RunReport& report = result.report;
    report.options = options_to_json(options);

    Stopwatch clock;
    report_progress(options.progress, "load", 0.0);
    LoadedInput in = load_input(options);
    report.timings_s.emplace_back("load", clock.seconds());
    report.input = in.summary;

    report.skipped_stages = missing_stages();
    report.timings_s.emplace_back("total", total.seconds());
    report.peak_memory_mb = peak_memory_mb();
    report.message = "stages not built yet, skipped: ";
    for (size_t i = 0; i < report.skipped_stages.size(); ++i)
        report.message += (i ? ", " : "") + report.skipped_stages[i];

    result.output_dir = options.effective_output_dir();
    OutputDir out(result.output_dir);
    out.write("report.json", [&](std::ostream& os) { os << to_json(report).dump(2) << '\n'; });
    out.commit();
    result.written = out.names();
    return result;
}

}  // namespace papercraft
