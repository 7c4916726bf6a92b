// The pipeline driver: each stage is timed, reports progress, and hands a value to the next.
// Outputs are staged in OutputDir and moved into place only when the run succeeded.
#include "papercraft/pipeline/run.hpp"

#include "papercraft/core/error.hpp"
#include "papercraft/core/geometry.hpp"
#include "papercraft/core/output_dir.hpp"
#include "papercraft/core/resources.hpp"
#include "papercraft/core/topology.hpp"
#include "papercraft/render/write_mesh.hpp"
#include "papercraft/seams/refine.hpp"
#include "papercraft/seams/seams.hpp"
#include "papercraft/segment/segmentation.hpp"
#include "papercraft/report/metro.hpp"
#include "papercraft/unfold/unfold.hpp"
#include "papercraft/layout/from_unfold.hpp"
#include "papercraft/layout/layout.hpp"
#include "papercraft/render/pages.hpp"

#include <cstdio>

#include <tbb/global_control.h>
#include <tbb/info.h>

namespace papercraft {

namespace {

// Stages of DESIGN §1 that this build does not have yet, in pipeline order: the optional
// preprocessing (symmetry plane, meaningful components).
const std::vector<std::string>& missing_stages() {
    static const std::vector<std::string> stages = {"preprocess"};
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

nlohmann::json vec_json(const Vec3& v) { return {v.x(), v.y(), v.z()}; }

// The `parts` list of report.json: lengths as fractions of L, conic in input units.
nlohmann::json parts_json(const Segmentation& seg, double L) {
    nlohmann::json parts = nlohmann::json::array();
    for (size_t i = 0; i < seg.parts.size(); ++i) {
        const Part& p = seg.parts[i];
        parts.push_back({
            {"id", i},
            {"surface", to_string(p.kind)},
            {"faces", p.faces.size()},
            {"area_abs", p.area},
            {"max_error", p.max_error / L},
            {"rms_error", p.rms_error / L},
            {"neighbors", p.neighbors},
            {"conic", {{"axis", vec_json(p.conic.axis)},
                       {"center", vec_json(p.conic.center)},
                       {"offset_abs", p.conic.offset},
                       {"angle", p.conic.angle}}},
        });
    }
    return parts;
}

// The `seams` list of report.json.
nlohmann::json seams_json(const SeamGraph& graph, double L) {
    nlohmann::json seams = nlohmann::json::array();
    for (size_t i = 0; i < graph.seams.size(); ++i) {
        const Seam& s = graph.seams[i];
        seams.push_back({
            {"id", i},
            {"parts", s.part_b >= 0 ? nlohmann::json{s.part_a, s.part_b} : nlohmann::json{s.part_a}},
            {"closed", s.closed},
            {"length_abs", s.length},
            {"max_residual", std::max(s.residual_a, s.residual_b) / L},
            {"points", s.points.size()},
        });
    }
    return seams;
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
    try {
        in.repaired = repair(raw, {.weld_tolerance = options.weld_tolerance});
    } catch (const InvalidInputError& e) {
        throw InvalidInputError(options.input.string() + ": " + e.what());
    }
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

    const int threads = options.threads > 0 ? options.threads : tbb::info::default_concurrency();
    const tbb::global_control thread_limit(tbb::global_control::max_allowed_parallelism, threads);

    const TriMesh& mesh = in.repaired.mesh;
    const double L = in.summary.model_size;
    const MeshTopology topology(mesh);
    SegmentResult seg = segment(mesh, topology,
                                {.max_error = options.max_error,
                                 .lambda = options.lambda,
                                 .target_parts = options.parts,
                                 .threads = threads,
                                 .progress = options.progress});
    report.timings_s.emplace_back("initial", seg.initial_seconds);
    report.timings_s.emplace_back("iterative", seg.iterative_seconds);
    {
        std::map<std::string, int> by_kind = {{"plane", 0}, {"cylinder", 0}, {"cone", 0}};
        double max_error = 0.0;
        for (const Part& p : seg.segmentation.parts) {
            ++by_kind[to_string(p.kind)];
            max_error = std::max(max_error, p.max_error);
        }
        report.metrics["parts"] = seg.segmentation.parts.size();
        report.metrics["parts_by_surface"] = by_kind;
        report.metrics["segmentation_rms_error"] = seg.rms_error / L;
        report.metrics["segmentation_max_error"] = max_error / L;
        report.metrics["initial_segments"] = seg.initial_segments;
        report.metrics["segmentation_stats"] = {
            {"levels", seg.levels},           {"merges", seg.merges},
            {"ranking_fits", seg.ranking_fits}, {"plane_shortcuts", seg.plane_shortcuts},
            {"refits", seg.refits},           {"rejected_rounds", seg.rejected_rounds},
            {"assign_s", seg.assign_seconds}, {"fit_s", seg.fit_seconds},
            {"merge_s", seg.merge_seconds}};
    }
    if (seg.status == SegmentStatus::TargetNotReached) report.message = seg.message + ". ";

    // The seam spacing follows the print scale: 0.25 mm on paper.
    const double spacing = std::clamp(0.25 / options.size_mm, 1e-5, 0.1);
    const RefineResult refined =
        refine_boundaries(mesh, topology, seg.segmentation,
                          {.lambda = options.lambda, .progress = options.progress});
    report.timings_s.emplace_back("refine", refined.seconds);
    report.parts = parts_json(refined.segmentation, L);
    report.metrics["boundary_gap_before"] = {{"mean", refined.gap_before.mean / L},
                                             {"max", refined.gap_before.max / L}};
    report.metrics["boundary_gap_after"] = {{"mean", refined.gap_after.mean / L},
                                            {"max", refined.gap_after.max / L}};
    report.metrics["refined_rms_error"] = refined.rms_after / L;
    report.metrics["refine_rounds"] = refined.rounds;

    const SeamResult seams = extract_seams(mesh, topology, refined.segmentation,
                                           {.spacing = spacing, .progress = options.progress});
    report.timings_s.emplace_back("seams", seams.seconds);
    report.seams = seams_json(seams.graph, L);
    report.metrics["seams"] = seams.graph.seams.size();
    report.metrics["branch_points"] = seams.graph.branches.size();
    report.metrics["seam_max_residual"] = seams.max_residual / L;
    report.metrics["seam_points_off_intersection"] = seams.pulled_back;

    const UnfoldResult unfolded =
        unfold(mesh, refined.segmentation, seams.graph, {.progress = options.progress});
    {
        const Stopwatch metro_clock;
        const SurfaceDistance d = metro_distance(mesh, unfolded.model.mesh);
        report.metrics["rms_error"] = d.rms / L;
        report.metrics["mean_error"] = d.mean / L;
        report.metrics["max_error"] = d.hausdorff / L;
        report.metrics["hausdorff"] = d.hausdorff / L;
        report.metrics["distance_input_to_model"] = {{"rms", d.a_to_b.rms / L}, {"max", d.a_to_b.max / L}};
        report.metrics["distance_model_to_input"] = {{"rms", d.b_to_a.rms / L}, {"max", d.b_to_a.max / L}};
        report.metrics["rms_error_abs"] = d.rms;
        report.metrics["hausdorff_abs"] = d.hausdorff;
        report.timings_s.emplace_back("unfold", unfolded.seconds + metro_clock.seconds());
    }
    report.metrics["seam_mismatch_max"] = unfolded.seam_mismatch_max;
    report.metrics["overlaps_in_parts"] = unfolded.overlapping_parts;
    report.metrics["ring_cuts"] = unfolded.ring_cuts;
    report.metrics["unprinted_parts"] = unfolded.empty_parts;
    report.metrics["model_edge_change_max"] = unfolded.model.max_edge_change;
    for (size_t i = 0; i < report.seams.size(); ++i)
        report.seams[i]["flat_length_abs"] = {unfolded.seam_lengths[i][0], unfolded.seam_lengths[i][1]};

    clock = Stopwatch();
    const LayoutResult kit = lay_out(
        layout_input_from(unfolded, seams.graph),
        {.scale_mm_per_unit = options.size_mm / L,
         .size_mm = options.size_mm,
         .paper_name = options.paper.name,
         .page_width_mm = options.paper.width_mm,
         .page_height_mm = options.paper.height_mm,
         .margin_mm = options.margin_mm,
         .tab_width_mm = options.tab_width_mm,
         .instructions = options.instructions == Instructions::Back ? InstructionSide::Back
                                                                    : InstructionSide::Front,
         .progress = options.progress});
    report.timings_s.emplace_back("layout", clock.seconds());
    if (kit.status != LayoutStatus::Ok) {
        result.status = RunStatus::Failed;
        result.message = kit.message;
        return result;
    }
    report.metrics["pages"] = kit.metrics.pages;
    report.metrics["overlaps"] = kit.metrics.overlaps;
    report.metrics["paper_used"] = kit.metrics.paper_used;
    report.metrics["tabs"] = kit.metrics.tabs;
    report.metrics["tabs_shortened"] = kit.metrics.tabs_shortened;
    report.metrics["tabs_dropped"] = kit.metrics.tabs_dropped;
    report.metrics["labels_skipped"] = kit.metrics.labels_skipped;
    report.metrics["outside_margins"] = kit.metrics.outside_margins;
    for (size_t i = 0; i < report.seams.size() && i < kit.seams.size(); ++i)
        report.seams[i]["length_mm"] = kit.seams[i].length_mm;

    report.skipped_stages = missing_stages();
    if (options.symmetry != SymmetryMode::Off || options.components != 0)
        report.message += "--symmetry and --components were recorded but not applied: the "
                          "preprocessing stage is not built yet. ";
    if (unfolded.empty_parts > 0)
        report.message += std::to_string(unfolded.empty_parts) +
                          " part(s) have no printable outline (metrics.unprinted_parts). ";
    // The error bound holds at the input's vertices; on a coarse mesh a part's surface can pass
    // through all of them and still miss the faces between (a tilted cylinder through a
    // polygonal cylinder's corners), or a part can go unprinted. Say so rather than stay quiet.
    if (const double miss = report.metrics["distance_input_to_model"]["max"].get<double>();
        miss > 2.0 * options.max_error) {
        char buf[96];
        std::snprintf(buf, sizeof buf, "%.3g", miss);
        report.message += std::string("the paper model is up to ") + buf +
                          "·L from the input, more than twice --max-error: some of the input "
                          "is not covered (a mesh too coarse for its parts' surfaces, or "
                          "unprinted parts; subdividing the mesh can help). ";
    }
    if (unfolded.overlapping_parts > 0)
        report.message += std::to_string(unfolded.overlapping_parts) +
                          " part(s) unroll onto themselves (metrics.overlaps_in_parts); their "
                          "printed outline overlaps. ";

    result.output_dir = options.effective_output_dir();
    OutputDir out(result.output_dir);
    const std::string stem = options.input.stem().string();
    if (options.formats.count("ply"))
        out.write(stem + "-segments.ply", [&](std::ostream& os) {
            write_segments_ply(os, mesh, seg.segmentation.face_part);
        });
    if (options.formats.count("obj")) {
        out.write(stem + "-model.obj", [&](std::ostream& os) {
            write_parts_obj(os, unfolded.model.mesh, unfolded.model.face_part);
        });
        std::vector<std::vector<Vec3>> lines;
        std::vector<std::string> names;
        for (size_t i = 0; i < seams.graph.seams.size(); ++i) {
            const Seam& sm = seams.graph.seams[i];
            lines.push_back(sm.points);
            names.push_back("seam-" + std::to_string(i) + "-parts-" + std::to_string(sm.part_a) +
                            "-" + (sm.part_b >= 0 ? std::to_string(sm.part_b) : "border"));
        }
        out.write(stem + "-seams.obj",
                  [&](std::ostream& os) { write_polylines_obj(os, lines, names); });
    }
    clock = Stopwatch();
    if (options.formats.count("pdf")) write_pdf(out.staged(stem + ".pdf"), kit);
    for (int k = 0; k < pdf_page_count(kit); ++k) {
        if (options.formats.count("svg"))
            write_page_svg(out.staged(page_file_name(stem, k, "svg")), kit, k);
        if (options.formats.count("png"))
            write_page_png(out.staged(page_file_name(stem, k, "png")), kit, k);
    }
    write_layout_json(out.staged("layout.json"), kit);
    report.timings_s.emplace_back("render", clock.seconds());
    report.timings_s.emplace_back("total", total.seconds());
    report.peak_memory_mb = peak_memory_mb();
    out.write("report.json", [&](std::ostream& os) { os << to_json(report).dump(2) << '\n'; });
    out.commit();
    result.written = out.names();
    return result;
}

}  // namespace papercraft
