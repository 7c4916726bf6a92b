// The pipeline driver: each stage is timed, reports progress, and hands a value to the next.
// Outputs are staged in OutputDir and moved into place only when the run succeeded.
#include "papercraft/pipeline/run.hpp"

#include <tbb/global_control.h>
#include <tbb/info.h>
#include <tbb/parallel_for.h>
#include <tbb/task_group.h>

#include <cstdio>
#include <functional>
#include <limits>
#include <map>
#include <memory>
#include <mutex>
#include <numbers>
#include <optional>

#include "papercraft/assembly/assembly.hpp"
#include "papercraft/core/closest_point.hpp"
#include "papercraft/core/error.hpp"
#include "papercraft/core/geometry.hpp"
#include "papercraft/core/output_dir.hpp"
#include "papercraft/core/resources.hpp"
#include "papercraft/core/topology.hpp"
#include "papercraft/layout/detail/polygon.hpp"
#include "papercraft/layout/from_unfold.hpp"
#include "papercraft/layout/layout.hpp"
#include "papercraft/preprocess/components.hpp"
#include "papercraft/preprocess/symmetry.hpp"
#include "papercraft/render/pages.hpp"
#include "papercraft/render/write_mesh.hpp"
#include "papercraft/report/metro.hpp"
#include "papercraft/seams/mirror.hpp"
#include "papercraft/seams/refine.hpp"
#include "papercraft/seams/seams.hpp"
#include "papercraft/segment/constrained.hpp"
#include "papercraft/segment/segmentation.hpp"
#include "papercraft/unfold/mirror.hpp"
#include "papercraft/unfold/unfold.hpp"

namespace papercraft {

namespace {

std::string format_name(MeshFormat f) {
    switch (f) {
        case MeshFormat::Obj:
            return "obj";
        case MeshFormat::Off:
            return "off";
        case MeshFormat::Ply:
            return "ply";
        case MeshFormat::Stl:
            return "stl";
    }
    return "?";
}

nlohmann::json vec_json(const Vec3& v) { return {v.x(), v.y(), v.z()}; }

// What the preprocessing decided, for report.json's `preprocess`.
struct Preprocessed {
    std::optional<MirroredMesh> mirrored;  // the mesh the stages work on, when symmetric
    MirrorSegmentation mirror;             // part_mirror etc., when symmetric
    std::optional<ComponentsResult> components;
};

nlohmann::json symmetry_search_json(const SymmetryResult& sym) {
    nlohmann::json cands = nlohmann::json::array();
    for (const SymmetryCandidate& c : sym.candidates)
        cands.push_back(
            {{"axis", vec_json(c.axis)},
             {"normal", vec_json(c.plane.normal)},
             {"offset_abs", c.plane.offset},
             {"quick_pca", c.quick_pca},
             {"quick", c.quick},
             {"hausdorff", c.hausdorff >= 0.0 ? nlohmann::json(c.hausdorff) : nlohmann::json()},
             {"turned_deg", c.turned * 180.0 / std::numbers::pi},
             {"iterations", c.iterations}});
    return {{"found", sym.found},  {"chosen", sym.chosen},   {"hausdorff", sym.hausdorff},
            {"candidates", cands}, {"message", sym.message}, {"seconds", sym.seconds}};
}

// The first `most` items joined by ", ", then ", …" if there were more.
std::string first_few(const std::vector<std::string>& items, size_t most) {
    std::string out;
    for (size_t k = 0; k < items.size() && k < most; ++k) out += (k ? ", " : "") + items[k];
    if (items.size() > most) out += ", …";
    return out;
}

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
            {"conic",
             {{"axis", vec_json(p.conic.axis)},
              {"center", vec_json(p.conic.center)},
              {"offset_abs", p.conic.offset},
              {"angle", p.conic.angle}}},
        });
    }
    return parts;
}

// Where each face of the given parts lies along its part's print: the place on the flat outline
// (that of the nearest corner of the paper-model triangle nearest the face's centroid)
// along the outline's long direction (that of its smallest bounding rectangle). Halving a
// part by these (split_halves) cuts its print across its length. Other faces get 0.
std::vector<double> print_length_positions(const TriMesh& mesh, const Segmentation& seg,
                                         const PaperModel& model, const std::vector<int>& parts) {
    std::vector<double> out(mesh.F.size(), 0.0);
    for (int p : parts) {
        TriMesh paper;  // the part's paper-model triangles, and their corners' model vertices
        std::vector<int> corner;
        for (size_t t = 0; t < model.mesh.F.size(); ++t) {
            if (model.face_part[t] != p) continue;
            Face f;
            for (int i = 0; i < 3; ++i) {
                f[i] = static_cast<int>(paper.V.size());
                paper.V.push_back(model.mesh.V[model.mesh.F[t][i]]);
                corner.push_back(model.mesh.F[t][i]);
            }
            paper.F.push_back(f);
        }
        if (!(surface_area(paper) > 0.0)) continue;
        const TriangleTree tree(paper);
        int hint = 0;
        std::vector<Vec2> flat;
        for (int f : seg.parts[p].faces) {
            const Vec3 c = face_centroid(mesh, f);
            const TriangleTree::Hit hit = tree.closest(c, hint);
            int nearest = paper.F[hit.face][0];
            for (int v : paper.F[hit.face])
                if ((paper.V[v] - c).squaredNorm() < (paper.V[nearest] - c).squaredNorm()) nearest = v;
            flat.push_back(model.flat_vertices[corner[nearest]]);
        }
        // The long side of the smallest bounding rectangle of those places (the layout's: one
        // of its sides lies along a hull edge; a square's along one of the square's sides, so
        // it is cut into two rectangles).
        using namespace layout_detail;
        const std::vector<double> turns = hull_edge_rotations(convex_hull(flat));
        const double turn = turns.empty() ? 0.0 : turns.front();
        Box box;
        for (const Vec2& x : flat) box.add(rotate(x, turn));
        const bool wide = box.width() >= box.height();
        for (size_t k = 0; k < flat.size(); ++k) {
            const Vec2 x = rotate(flat[k], turn);
            out[seg.parts[p].faces[k]] = wide ? x.x() : x.y();
        }
    }
    return out;
}

// The `seams` list of report.json.
nlohmann::json seams_json(const SeamGraph& graph, double L) {
    nlohmann::json seams = nlohmann::json::array();
    for (size_t i = 0; i < graph.seams.size(); ++i) {
        const Seam& s = graph.seams[i];
        seams.push_back({
            {"id", i},
            {"parts",
             s.part_b >= 0 ? nlohmann::json{s.part_a, s.part_b} : nlohmann::json{s.part_a}},
            {"closed", s.closed},
            {"length_abs", s.length},
            {"max_residual", std::max(s.residual_a, s.residual_b) / L},
            {"points", s.points.size()},
            {"replaced", s.replaced},
        });
        // The parts whose print of the seam was reshaped to even out the two (Seam::prints).
        nlohmann::json reshaped = nlohmann::json::array();
        for (int side = 0; side < 2; ++side)
            if (!s.prints[side].empty()) reshaped.push_back(side == 0 ? s.part_a : s.part_b);
        if (!reshaped.empty()) {
            seams.back()["print_reshaped_on"] = reshaped;
            seams.back()["print_reshape_move"] = s.print_moved / L;
        }
    }
    return seams;
}

// Why seams between two parts have flat edges more than kSeamEdgeTolerance apart (0.1 %):
// the seam's curve prints differently on the two surfaces (it lies off one or both: they miss
// each other there), or the unfolding cut a stretch of it off one part's outline where that
// crossed itself (its flat edge is shorter than its curve's print there by more than half the
// bound). Every such seam's entry gets the curve's print lengths (`curve_print_length_abs`, on
// a and b) and its cause.
nlohmann::json seam_mismatch_causes(const Segmentation& seg, const SeamGraph& graph,
                                    const UnfoldResult& unfolded, nlohmann::json& seams_out) {
    constexpr double kBound = kSeamEdgeTolerance;
    int apart = 0, cut = 0;
    for (size_t i = 0; i < graph.seams.size(); ++i) {
        const Seam& s = graph.seams[i];
        const auto [flat_a, flat_b] = unfolded.seam_lengths[i];
        const double longer = std::max(flat_a, flat_b);
        if (s.part_b < 0 || s.part_b == s.part_a || s.points.size() < 2 || !(longer > 0.0) ||
            std::abs(flat_a - flat_b) <= kBound * longer)
            continue;
        const double print_a = print_length(seg.parts[s.part_a].conic, s.printed_by(s.part_a));
        const double print_b = print_length(seg.parts[s.part_b].conic, s.printed_by(s.part_b));
        const bool was_cut = std::abs(flat_a - print_a) > 0.5 * kBound * print_a ||
                             std::abs(flat_b - print_b) > 0.5 * kBound * print_b;
        ++(was_cut ? cut : apart);
        seams_out[i]["curve_print_length_abs"] = {print_a, print_b};
        seams_out[i]["mismatch_cause"] = was_cut ? "cut_by_unfolding" : "surfaces_apart";
    }
    return {{"total", apart + cut}, {"surfaces_apart", apart}, {"cut_by_unfolding", cut}};
}

// The assembly order's input: the printed parts (area and centroid on the input mesh) and the
// seams between two of them.
AssemblyInput assembly_input(const TriMesh& mesh, const Segmentation& seg, const SeamGraph& graph,
                             const UnfoldResult& unfolded) {
    const size_t np = seg.parts.size();
    std::vector<char> printed(np, 0);
    for (const FlatPart& fp : unfolded.parts)
        if (fp.part >= 0 && static_cast<size_t>(fp.part) < np && !fp.loops.empty())
            printed[fp.part] = 1;
    std::vector<Vec3> centroid(np, Vec3::Zero());
    std::vector<double> area(np, 0.0);
    for (int f = 0; f < mesh.num_faces(); ++f) {
        const Face& F = mesh.F[f];
        const Vec3 &a = mesh.V[F[0]], &b = mesh.V[F[1]], &c = mesh.V[F[2]];
        const double A = 0.5 * (b - a).cross(c - a).norm();
        const int p = seg.face_part[f];
        area[p] += A;
        centroid[p] += A * (a + b + c) / 3.0;
    }
    AssemblyInput in;
    for (size_t p = 0; p < np; ++p)
        if (printed[p])
            in.parts.push_back(
                {.id = static_cast<int>(p),
                 .area = seg.parts[p].area,
                 .centroid = area[p] > 0.0 ? Vec3(centroid[p] / area[p]) : Vec3::Zero()});
    for (size_t s = 0; s < graph.seams.size(); ++s) {
        const Seam& sm = graph.seams[s];
        if (sm.part_b < 0 || !printed[sm.part_a] || !printed[sm.part_b]) continue;
        in.seams.push_back({.id = static_cast<int>(s),
                            .part_a = sm.part_a,
                            .part_b = sm.part_b,
                            .length = sm.length});
    }
    return in;
}

nlohmann::json assembly_json(const AssemblyOrder& order) {
    nlohmann::json steps = nlohmann::json::array();
    for (const AssemblyStep& st : order.steps)
        steps.push_back({{"step", st.step},
                         {"part", st.part},
                         {"glue_to", st.glue_to},
                         {"seams", st.seams},
                         {"glued_length_abs", st.glued_length},
                         {"starts_piece", st.starts_piece},
                         {"closes", st.closes}});
    nlohmann::json order_ids = nlohmann::json::array();
    for (const AssemblyStep& st : order.steps) order_ids.push_back(st.part);
    return {{"order", order_ids}, {"pieces", order.pieces}, {"steps", steps}};
}

// The connected components of a repaired mesh too small to build: those whose bounding box's
// longest side is under `min_size` (model units), unless that is all of them (the largest
// then stays, the first on ties).
struct LeftOut {
    int components = 0;
    int faces = 0;
    double area = 0.0;      // model units²
    double largest = 0.0;   // longest bounding-box side of a component left out, model units
    std::vector<int> kept;  // the faces kept, in order (all of them when none is left out)
};

LeftOut small_components(const RepairedMesh& r, double min_size) {
    const TriMesh& mesh = r.mesh;
    const int nc = r.num_components;
    // Every component has a face: its box starts empty and grows over its faces' corners.
    BoundingBox empty;
    empty.min = Vec3::Constant(std::numeric_limits<double>::infinity());
    empty.max = -empty.min;
    std::vector<BoundingBox> box(nc, empty);
    for (int f = 0; f < mesh.num_faces(); ++f) {
        BoundingBox& b = box[r.face_component[f]];
        for (int v : mesh.F[f]) {
            b.min = b.min.cwiseMin(mesh.V[v]);
            b.max = b.max.cwiseMax(mesh.V[v]);
        }
    }
    std::vector<double> size(nc);
    for (int c = 0; c < nc; ++c) size[c] = box[c].longest_side();
    std::vector<bool> small(nc);
    for (int c = 0; c < nc; ++c) small[c] = size[c] < min_size;
    if (std::all_of(small.begin(), small.end(), [](bool b) { return b; }))
        small[std::max_element(size.begin(), size.end()) - size.begin()] = false;
    LeftOut out;
    for (int c = 0; c < nc; ++c)
        if (small[c]) {
            ++out.components;
            out.largest = std::max(out.largest, size[c]);
        }
    for (int f = 0; f < mesh.num_faces(); ++f)
        if (small[r.face_component[f]]) {
            ++out.faces;
            out.area += face_area(mesh, f);
        } else {
            out.kept.push_back(f);
        }
    return out;
}

std::string paper_display_name(const std::string& name) {
    // (Not "A" + name.substr(1): GCC 12 warns of an overlapping memcpy there, -Wrestrict,
    // a false positive of its inlining.)
    if (name == "a4" || name == "a3") return std::string("A").append(name, 1);
    if (name == "letter") return "Letter";
    return name;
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
    std::string components = o.components == 0  ? "off"
                             : o.components < 0 ? "auto"
                                                : std::to_string(o.components);
    return {
        {"output_dir", o.effective_output_dir().string()},
        {"max_error", o.max_error},
        {"lambda", o.lambda},
        {"parts", o.parts},
        {"size_mm", o.size_mm},
        {"paper",
         {{"name", o.paper.name},
          {"width_mm", o.paper.width_mm},
          {"height_mm", o.paper.height_mm}}},
        {"margin_mm", o.margin_mm},
        {"tab_width_mm", o.tab_width_mm},
        {"gap_mm", o.gap_mm},
        {"min_component_mm", o.min_component_mm},
        {"split_large", o.split_large},
        {"instructions", o.instructions == Instructions::Front ? "front" : "back"},
        {"symmetry", o.symmetry == SymmetryMode::Auto ? "auto" : "off"},
        {"symmetry_tolerance", o.effective_symmetry_tolerance()},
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

    // Preprocessing (paper §2): a mirror plane, then meaningful components (of the half when
    // symmetric). The stages after it work on the mirrored mesh when a plane was accepted; the
    // distance of the kit is measured against the input.
    const TriMesh& input_mesh = in.repaired.mesh;
    const double L = in.summary.model_size;
    // Pieces of the mesh too small to build at this size are left out: every stage works on
    // the rest (`work_mesh`); the distance is still measured against the whole input.
    const LeftOut left_out =
        small_components(in.repaired, options.min_component_mm * L / options.size_mm);
    const TriMesh kept_mesh =
        left_out.components > 0 ? sub_mesh(input_mesh, left_out.kept) : TriMesh{};
    const TriMesh& work_mesh = left_out.components > 0 ? kept_mesh : input_mesh;
    report.metrics["components_left_out"] = left_out.components;
    clock = Stopwatch();
    Preprocessed pre;
    report.preprocess = {{"symmetry", nullptr}, {"components", 1}};
    if (left_out.components > 0) {
        report.preprocess["left_out"] = {
            {"components", left_out.components},
            {"faces", left_out.faces},
            {"area_fraction", left_out.area / surface_area(input_mesh)},
            {"largest_mm", left_out.largest * options.size_mm / L},
            {"min_component_mm", options.min_component_mm}};
        char buf[160];
        std::snprintf(buf, sizeof buf,
                      "left out %d piece(s) of the mesh under %g mm at this size (%d faces; "
                      "--min-component 0 keeps them). ",
                      left_out.components, options.min_component_mm, left_out.faces);
        report.message += buf;
    }
    const SegmentOptions seg_options{.max_error = options.max_error,
                                     .lambda = options.lambda,
                                     .target_parts = options.parts,
                                     .threads = threads,
                                     .progress = options.progress};
    // Meaningful components of a mesh (of the half when symmetric), if asked for.
    auto components_of = [&](const TriMesh& m) -> std::optional<ComponentsResult> {
        if (options.components == 0) return std::nullopt;
        return find_components(m, {.count = options.components});
    };
    auto has_cuts = [](const std::optional<ComponentsResult>& c) {
        return c && c->num_components > 1;
    };
    // The halves tried: side (+1, −1), stage-1 segments, parts (−1: not segmented).
    struct HalfTried {
        int side, initial_segments, parts;
    };
    std::vector<HalfTried> halves_tried;
    if (options.symmetry == SymmetryMode::Auto) {
        const SymmetryResult sym =
            find_symmetry(work_mesh, {.max_hausdorff = options.effective_symmetry_tolerance()});
        report.preprocess["symmetry_search"] = symmetry_search_json(sym);
        std::string why = sym.message;
        if (sym.found) {
            // Either half can be segmented and mirrored; their segmentations need not need as
            // many parts (beetle: its plain segmentation has 11 parts on one side of the plane
            // and 22 on the other). The half whose stage 1 leaves fewer segments is segmented
            // (HalfStart: that predicts the half with fewer parts); on a tie both
            // are, side by side, and the one with fewer parts is kept (the first on a tie).
            // Each segmentation is the same for any number of threads; progress reports are
            // taken one at a time.
            struct Half {
                int side = 1;
                MirroredMesh mm;
                std::optional<MeshTopology> topology;
                std::optional<ComponentsResult> comps;
                MirrorSegmentation ms;
                std::unique_ptr<HalfStart>
                    start;                 // its stage 1, which the segmentation goes on from
                int initial_segments = 0;  // stage 1 of the half alone
            };
            std::vector<std::unique_ptr<Half>> halves;
            for (const int side : {1, -1}) {
                auto h = std::make_unique<Half>();
                h->side = side;
                try {
                    h->mm =
                        mirror_half(work_mesh, {side * sym.plane.normal, side * sym.plane.offset});
                } catch (const InvalidInputError&) {
                    continue;  // nothing on this side
                }
                h->topology.emplace(h->mm.mesh);
                if (h->topology->num_nonmanifold_edges() != 0 ||
                    h->topology->num_misoriented_edges() != 0)
                    continue;
                h->comps = components_of(h->mm.half());
                halves.push_back(std::move(h));
            }
            // Progress reports from the halves side by side are taken one at a time.
            std::mutex progress_lock;
            SegmentOptions half_options = seg_options;
            if (seg_options.progress)
                half_options.progress = [&](std::string_view stage, double fraction) {
                    const std::lock_guard<std::mutex> hold(progress_lock);
                    return seg_options.progress(stage, fraction);
                };
            // Stage 1 of each half, to choose between two, and for the segmentation to go on
            // from where it has no fixed cuts (those run stage 1 within each component).
            tbb::parallel_for(0, static_cast<int>(halves.size()), [&](int i) {
                Half& h = *halves[i];
                if (halves.size() == 2 || !has_cuts(h.comps)) {
                    h.start = std::make_unique<HalfStart>(h.mm, half_options);
                    h.initial_segments = h.start->initial_segments();
                    if (has_cuts(h.comps)) h.start.reset();
                }
            });
            if (halves.size() == 2) {
                const int a = halves[0]->initial_segments, b = halves[1]->initial_segments;
                if (a != b) {
                    const int dropped = a < b ? 1 : 0;
                    halves_tried.push_back({halves[dropped]->side, halves[dropped]->initial_segments, -1});
                    halves.erase(halves.begin() + dropped);
                }
            }
            tbb::task_group segmenting;
            for (const auto& h : halves)
                segmenting.run([&h, &half_options, &has_cuts] {
                    const bool cuts = has_cuts(h->comps);
                    h->ms = segment_mirrored(
                        h->mm, *h->topology, cuts ? &h->comps->face_component : nullptr,
                        cuts ? h->comps->num_components : 1, half_options, h->start.get());
                    h->start.reset();
                });
            segmenting.wait();
            for (const auto& h : halves) {
                const int parts = static_cast<int>(h->ms.result.segmentation.parts.size());
                halves_tried.push_back({h->side, h->initial_segments, parts});
                if (!pre.mirrored ||
                    parts < static_cast<int>(pre.mirror.result.segmentation.parts.size())) {
                    pre.mirrored = std::move(h->mm);
                    pre.mirror = std::move(h->ms);
                    pre.components = std::move(h->comps);
                }
            }
            const bool clean = !halves.empty();
            if (!clean)
                why += "; not used: the mirrored halves do not join into a clean 2-manifold";
        }
        report.message += "--symmetry auto: " + why + ". ";
    }
    const TriMesh& mesh = pre.mirrored ? pre.mirrored->mesh : work_mesh;
    const MeshTopology topology(mesh);
    if (!pre.mirrored) pre.components = components_of(mesh);
    if (pre.components)
        report.message += "--components: " + pre.components->message +
                          (pre.mirrored ? " (of the half, mirrored)" : "") + ". ";
    const bool cuts = has_cuts(pre.components);
    SegmentResult seg;
    std::vector<int> face_component(mesh.num_faces(), 0);
    if (pre.mirrored) {
        seg = pre.mirror.result;
        face_component = pre.mirror.face_label;
    } else if (cuts) {
        seg = segment_within(mesh, topology, pre.components->face_component,
                             pre.components->num_components, seg_options);
        face_component = pre.components->face_component;
    } else {
        seg = segment(mesh, topology, seg_options);
    }
    if (pre.mirrored) {
        const MirroredMesh& mm = *pre.mirrored;
        report.preprocess["symmetry"] = {
            {"normal", vec_json(mm.plane.normal)},
            {"offset_abs", mm.plane.offset},
            {"hausdorff", report.preprocess["symmetry_search"]["hausdorff"]},
            {"half_faces", mm.half_faces},
            {"split_faces", mm.split_faces},
            {"half_parts", pre.mirror.half_parts},
            {"crossing_whole", pre.mirror.crossing_whole},
            {"crossing_split", pre.mirror.crossing_split}};
        nlohmann::json tried = nlohmann::json::array();
        for (const HalfTried& h : halves_tried)
            tried.push_back({{"side", h.side},
                             {"initial_segments", h.initial_segments},
                             {"parts", h.parts >= 0 ? nlohmann::json(h.parts) : nlohmann::json(nullptr)}});
        report.preprocess["symmetry"]["halves_tried"] = tried;
    }
    if (pre.components) {
        int n = 0;
        for (int c : face_component) n = std::max(n, c + 1);
        report.preprocess["components"] = n;
        report.preprocess["components_search"] = {{"sdf_segments", pre.components->sdf_segments},
                                                  {"components", pre.components->num_components},
                                                  {"area_fraction", pre.components->area_fraction},
                                                  {"mean_sdf", pre.components->mean_sdf},
                                                  {"message", pre.components->message},
                                                  {"seconds", pre.components->seconds}};
    }
    // Segmentation time is the stages' own; the preprocess time is the search and the mirror.
    report.timings_s.emplace_back("preprocess",
                                  clock.seconds() - seg.initial_seconds - seg.iterative_seconds);
    report.timings_s.emplace_back("initial", seg.initial_seconds);
    report.timings_s.emplace_back("iterative", seg.iterative_seconds);
    {
        double max_error = 0.0;
        for (const Part& p : seg.segmentation.parts) max_error = std::max(max_error, p.max_error);
        report.metrics["segmentation_rms_error"] = seg.rms_error / L;
        report.metrics["segmentation_max_error"] = max_error / L;
        report.metrics["initial_segments"] = seg.initial_segments;
        report.metrics["segmentation_stats"] = {{"levels", seg.levels},
                                                {"merges", seg.merges},
                                                {"ranking_fits", seg.ranking_fits},
                                                {"plane_shortcuts", seg.plane_shortcuts},
                                                {"refits", seg.refits},
                                                {"rejected_rounds", seg.rejected_rounds},
                                                {"assign_s", seg.assign_seconds},
                                                {"fit_s", seg.fit_seconds},
                                                {"merge_s", seg.merge_seconds}};
    }
    if (seg.status == SegmentStatus::TargetNotReached) report.message = seg.message + ". ";

    // The seam spacing follows the print scale: 0.25 mm on paper.
    const double spacing = std::clamp(0.25 / options.size_mm, 1e-5, 0.1);
    // With a mirror, the other half's parts are held to their twins' reflections throughout.
    std::optional<RefineMirror> refine_mirror;
    if (pre.mirrored)
        refine_mirror = RefineMirror{
            .plane = pre.mirrored->plane,
            .twin = mirror_sources(*pre.mirrored, pre.mirror.part_mirror, seg.segmentation)};
    RefineResult refined = refine_boundaries(
        mesh, topology, seg.segmentation, {.lambda = options.lambda, .progress = options.progress},
        refine_mirror ? &*refine_mirror : nullptr);
    if (pre.mirrored) enforce_symmetry(*pre.mirrored, pre.mirror.part_mirror, refined.segmentation);
    report.timings_s.emplace_back("refine", refined.seconds);
    auto gap_json = [&](const BoundaryGap& g) {
        return nlohmann::json{{"mean", g.mean / L},
                              {"max", g.max / L},
                              {"to_intersection_mean", g.to_intersection_mean / L},
                              {"to_intersection_max", g.to_intersection_max / L}};
    };
    report.metrics["boundary_gap_before"] = gap_json(refined.gap_before);
    report.metrics["boundary_gap_after"] = gap_json(refined.gap_after);
    report.metrics["refined_rms_error"] = refined.rms_after / L;
    report.metrics["refine_rounds"] = refined.rounds;
    report.metrics["refine_lambda"] = refined.lambda;

    // Seams under 1 mm on paper are contracted to a point: no tab fits there.
    // Each split round solves again only the seams, and develops again only the parts, whose
    // inputs changed.
    SeamCache seam_cache;
    UnfoldCache unfold_cache;
    SeamOptions seam_options{.spacing = spacing,
                             .progress = options.progress,
                             .min_length = std::clamp(1.0 / options.size_mm, 0.0, 0.1),
                             .mirror = {},
                             .cache = &seam_cache};
    if (pre.mirrored)
        seam_options.mirror = SeamOptions::Mirror{.plane = pre.mirrored->plane,
                                                  .vertex = pre.mirrored->mirror_vertex,
                                                  .part = {}};  // set every round below
    const LayoutOptions layout_options{.scale_mm_per_unit = options.size_mm / L,
                                       .size_mm = options.size_mm,
                                       .paper_name = options.paper.name,
                                       .page_width_mm = options.paper.width_mm,
                                       .page_height_mm = options.paper.height_mm,
                                       .margin_mm = options.margin_mm,
                                       .tab_width_mm = options.tab_width_mm,
                                       .gap_mm = options.gap_mm,
                                       .instructions = options.instructions == Instructions::Back
                                                           ? InstructionSide::Back
                                                           : InstructionSide::Front,
                                       .progress = options.progress};
    // Seams and unfolding; then a part whose development still overlaps itself (or runs
    // clockwise as a whole) is split in two on its own surface (split_part) and both run again,
    // up to kSplitRounds times (paper: split until no piece does), keeping the round with the
    // fewest such parts (the first on ties: a split moves its neighbours' junctions, and their
    // outlines may then cross). A small part its seams squeeze off the paper is merged into a
    // neighbour instead (absorb_parts), in rounds of their own before the splits. With a
    // mirror, a part and its mirror image are split (or merged) alike.
    // With --split-large, a part too big for the page (the layout's own fit test, tabs
    // included) is halved along its print the same way, for up to kFitRounds rounds, and a
    // round where every part fits is preferred to one where some does not.
    constexpr int kSplitRounds = 3, kFitRounds = 8, kAbsorbRounds = 3;
    const double surface = surface_area(mesh);
    int absorb_rounds = 0;
    SeamResult seams;
    UnfoldResult unfolded;
    std::vector<int> seam_mirror;
    double seams_s = 0.0, unfold_s = 0.0;
    int parts_split = 0, split_to_fit = 0, parts_absorbed = 0;
    struct Round {
        Segmentation segmentation;
        SeamResult seams;
        UnfoldResult unfolded;
        std::vector<int> seam_mirror, part_mirror;
        int parts_split = 0, split_to_fit = 0, parts_absorbed = 0;
        size_t bad = 0;       // parts that cannot be printed as they are
        size_t squeezed = 0;  // parts squeezed off the paper
        bool fits = true;     // every part fits the page
    };
    // Over itself, or turned inside out as a whole (FlatPart::inside_out).
    auto cannot_print = [](const FlatPart& fp) { return fp.overlaps || fp.inside_out(); };
    std::optional<Round> best;
    for (int round = 0;;) {  // a round of merges does not count: `round` counts splits
        if (pre.mirrored) seam_options.mirror->part = pre.mirror.part_mirror;
        seams = extract_seams(mesh, topology, refined.segmentation, seam_options);
        seams_s += seams.seconds;
        seam_mirror.clear();
        if (pre.mirrored) seam_mirror = mirror_seams(seams.graph, pre.mirrored->plane, pre.mirror.part_mirror);
        // With a mirror, the parts of the half (and those across the plane) are developed, and
        // the others get their twins' outlines reflected.
        const bool mirror_parts = pre.mirrored && !seam_mirror.empty();
        std::vector<bool> primary, develop;
        if (mirror_parts) {
            const std::vector<int> source =
                mirror_sources(*pre.mirrored, pre.mirror.part_mirror, refined.segmentation);
            for (size_t i = 0; i < refined.segmentation.parts.size(); ++i) {
                primary.push_back(pre.mirrored->in_half(refined.segmentation.parts[i].faces.front()));
                develop.push_back(source[i] == static_cast<int>(i));
            }
        }
        unfolded = unfold(mesh, refined.segmentation, seams.graph,
                          {.develop = develop, .progress = options.progress, .cache = &unfold_cache});
        if (mirror_parts)
            mirror_unfold(unfolded, seams.graph, pre.mirrored->plane, pre.mirror.part_mirror,
                          seam_mirror, primary);
        unfold_s += unfolded.seconds;
        // Parts by smallest face, which splitting keeps. A small part (under 1 % of the
        // surface) squeezed off the paper (its seams leave it under 1 % of its faces' area, or
        // nothing) goes into a neighbour, whose paper covers it already; one that cannot print
        // otherwise is split. (A large part with that little paper is one turned inside out
        // round a nearly closed surface, whose only loop is a small hole: it is split.)
        std::vector<int> over, too_big, squeezed;
        for (size_t i = 0; i < unfolded.parts.size(); ++i) {
            const FlatPart& fp = unfolded.parts[i];
            const Part& part = refined.segmentation.parts[i];
            const int face = part.faces.front();
            if ((fp.loops.empty() || std::abs(fp.area) < 0.01 * part.area) &&
                part.area < 0.01 * surface)
                squeezed.push_back(face);
            else if (cannot_print(fp))
                over.push_back(face);
        }
        std::vector<int> too_big_parts;
        if (options.split_large) {
            LayoutOptions fit = layout_options;
            fit.fit_test_only = true;
            fit.progress = {};
            for (int id : lay_out(layout_input_from(unfolded, seams.graph), fit).too_big)
                if (!cannot_print(unfolded.parts[id])) {
                    too_big.push_back(refined.segmentation.parts[id].faces.front());
                    too_big_parts.push_back(id);
                }
        }
        const size_t bad = over.size() + too_big.size();
        if (bad == 0 && squeezed.empty()) {  // none better: this round, without a copy
            best.reset();
            break;
        }
        const bool fits = too_big.empty();
        // Squeezed parts print nothing (their neighbours cover them): they only break ties.
        if (!best || fits > best->fits ||
            (fits == best->fits &&
             (bad < best->bad || (bad == best->bad && squeezed.size() < best->squeezed))))
            best = Round{refined.segmentation,
                         seams,
                         unfolded,
                         seam_mirror,
                         pre.mirror.part_mirror,
                         parts_split,
                         split_to_fit,
                         parts_absorbed,
                         bad,
                         squeezed.size(),
                         fits};
        const MirroredMesh* mirror = pre.mirrored ? &*pre.mirrored : nullptr;
        // Squeezed parts are merged first, in a round of their own (up to kAbsorbRounds, not
        // counted as split rounds, and after the last split round too): the merges move seams,
        // and splits are chosen on the outlines that follow. nullopt: the mirror table is lost,
        // the best round stays.
        if (!squeezed.empty() && absorb_rounds < kAbsorbRounds) {
            const std::optional<int> absorbed =
                absorb_parts(mesh, topology, refined.segmentation, squeezed, options.max_error * L,
                             mirror, &pre.mirror.part_mirror);
            if (!absorbed) break;
            if (*absorbed > 0) {
                parts_absorbed += *absorbed;
                ++absorb_rounds;
                continue;
            }
        }
        if (round >= kSplitRounds && (fits || round == kFitRounds)) break;
        if (round >= kSplitRounds) over.clear();  // only the parts too big are split further
        // A part too big for the page is halved along the length of its print.
        const std::vector<double> flat =
            print_length_positions(mesh, refined.segmentation, unfolded.model, too_big_parts);
        // The parts are named by their smallest face, which splitting keeps, so the second call
        // finds its parts after the first has renumbered them. nullopt: the mirror table is
        // lost, and the best round so far stays.
        const std::optional<int> for_print = split_parts(mesh, topology, refined.segmentation, over,
                                                         mirror, &pre.mirror.part_mirror);
        const std::optional<int> to_fit =
            for_print ? split_parts(mesh, topology, refined.segmentation, too_big, mirror,
                                    &pre.mirror.part_mirror, &flat)
                      : std::nullopt;
        if (!to_fit || *for_print + *to_fit == 0) break;
        parts_split += *for_print + *to_fit;
        split_to_fit += *to_fit;
        ++round;
    }
    if (best) {
        refined.segmentation = std::move(best->segmentation);
        seams = std::move(best->seams);
        unfolded = std::move(best->unfolded);
        seam_mirror = std::move(best->seam_mirror);
        parts_split = best->parts_split;
        split_to_fit = best->split_to_fit;
        parts_absorbed = best->parts_absorbed;
        if (pre.mirrored) pre.mirror.part_mirror = std::move(best->part_mirror);
    }
    if (pre.mirrored) {
        report.preprocess["symmetry"]["seams_mirrored"] = !seam_mirror.empty();
        if (seam_mirror.empty())
            report.message +=
                "The seams could not be paired with their mirror images; the two "
                "halves' outlines are developed independently. ";
    }
    report.parts = parts_json(refined.segmentation, L);
    for (size_t i = 0; i < report.parts.size(); ++i) {
        if (pre.components)
            report.parts[i]["component"] =
                face_component[refined.segmentation.parts[i].faces.front()];
        if (pre.mirrored) report.parts[i]["mirror"] = pre.mirror.part_mirror[i];
    }
    {  // the kit's parts (the refinement keeps every part's kind; splits add parts)
        std::map<std::string, int> by_kind = {{"plane", 0}, {"cylinder", 0}, {"cone", 0}};
        for (const Part& p : refined.segmentation.parts) ++by_kind[to_string(p.kind)];
        report.metrics["parts"] = refined.segmentation.parts.size();
        report.metrics["parts_by_surface"] = by_kind;
        report.metrics["parts_split"] = parts_split;
        report.metrics["parts_split_to_fit"] = split_to_fit;
        report.metrics["parts_absorbed"] = parts_absorbed;
    }
    report.timings_s.emplace_back("seams", seams_s);
    report.seams = seams_json(seams.graph, L);
    report.metrics["seams"] = seams.graph.seams.size();
    report.metrics["branch_points"] = seams.graph.branches.size();
    report.metrics["seam_max_residual"] = seams.max_residual / L;
    report.metrics["seam_points_off_intersection"] = seams.pulled_back;
    report.metrics["seams_replaced"] = seams.replaced;
    report.metrics["branch_lenses_removed"] = seams.lenses;
    report.metrics["seam_loops_cut"] = seams.loops;
    report.metrics["seams_contracted"] = seams.contracted;
    report.metrics["seam_tips_contracted"] = seams.tips;
    report.metrics["seams_prints_reshaped"] = seams.reshaped;
    report.metrics["seam_reshape_max"] = seams.reshaped_max_move / L;
    // The distance measure needs only the input and the paper model: it runs beside the
    // assembly order and the layout (on the other core when there is one). It writes only
    // `distance` and `metric_s`; the report gets them after the layout.
    SurfaceDistance distance;
    double metric_s = 0.0;
    double left_out_distance = -1.0;  // the faces left out from the paper model, when measured
    tbb::task_group measuring;  // waited for below; on an exception its destructor waits
    measuring.run([&] {
        const Stopwatch metro_clock;
        // Per part of the input, its faces' largest distance from the paper model (the stage
        // mesh is the input unless it was mirrored); the faces left out are one more group.
        const int np = static_cast<int>(refined.segmentation.parts.size());
        std::vector<int> group;
        if (!pre.mirrored && left_out.components > 0) {
            group.assign(input_mesh.F.size(), np);
            for (size_t k = 0; k < left_out.kept.size(); ++k)
                group[left_out.kept[k]] = refined.segmentation.face_part[k];
        }
        distance = metro_distance(input_mesh, unfolded.model.mesh, {},
                                  pre.mirrored    ? nullptr
                                  : group.empty() ? &refined.segmentation.face_part
                                                  : &group);
        std::vector<double>& by_group = distance.a_to_b.max_by_group;
        if (!group.empty() && static_cast<int>(by_group.size()) > np) {
            left_out_distance = by_group[np];
            by_group.resize(np);
        }
        metric_s = metro_clock.seconds();
    });
    report.metrics["seam_mismatch_max"] = unfolded.seam_mismatch_max;
    // The paper's area against the faces': a thin part modelled by one plane (paper §6) has
    // well under half; an outline running clockwise, against unfold's rule, a negative ratio.
    // It means nothing for an outline that crosses itself or an unprinted part.
    for (size_t i = 0; i < unfolded.parts.size() && i < report.parts.size(); ++i) {
        const FlatPart& fp = unfolded.parts[i];
        report.parts[i]["unrolls_onto_itself"] = fp.overlaps;
        if (fp.overlaps) report.parts[i]["overlap_reason"] = fp.overlap_reason;
        report.parts[i]["ring_cut"] = fp.ring_cut;
        const double faces_area = refined.segmentation.parts[i].area;
        report.parts[i]["paper_area_abs"] = fp.area;
        if (!fp.overlaps && !fp.loops.empty() && faces_area > 0.0)
            report.parts[i]["paper_area_ratio"] = fp.area / faces_area;
    }
    // A part whose paper fell apart where its outline turned inside out prints in pieces.
    std::vector<std::string> in_pieces;
    for (size_t i = 0; i < unfolded.parts.size() && i < report.parts.size(); ++i) {
        const size_t pieces = printed_pieces(unfolded.parts[i].loops).size();
        report.parts[i]["paper_pieces"] = pieces;
        if (pieces > 1) in_pieces.push_back(std::to_string(unfolded.parts[i].part));
    }
    report.metrics["parts_in_pieces"] = in_pieces.size();
    report.metrics["overlaps_in_parts"] = unfolded.overlapping_parts;
    report.metrics["parts_inside_out"] = unfolded.inside_out_parts;
    report.metrics["ring_cuts"] = unfolded.ring_cuts;
    report.metrics["unprinted_parts"] = unfolded.empty_parts;
    report.metrics["model_edge_change_max"] = unfolded.model.max_edge_change;
    report.metrics["model_edge_change_max_off_apex"] = unfolded.model.max_edge_change_off_apex;
    report.metrics["local_crossings_removed"] = unfolded.local_crossings_removed;
    for (size_t i = 0; i < report.seams.size(); ++i)
        report.seams[i]["flat_length_abs"] = {unfolded.seam_lengths[i][0],
                                              unfolded.seam_lengths[i][1]};
    report.metrics["seams_mismatched"] =
        seam_mismatch_causes(refined.segmentation, seams.graph, unfolded, report.seams);

    // The assembly order, printed under every part number.
    const AssemblyOrder order =
        plan_assembly(assembly_input(mesh, refined.segmentation, seams.graph, unfolded));
    report.assembly = assembly_json(order);
    for (size_t i = 0; i < report.parts.size(); ++i)
        report.parts[i]["step"] = order.step_of(static_cast<int>(i));

    clock = Stopwatch();
    LayoutInput kit_input = layout_input_from(unfolded, seams.graph);
    for (FlatOutline& p : kit_input.parts) p.step = order.step_of(p.id);
    const LayoutResult kit = lay_out(kit_input, layout_options);
    const double layout_s = clock.seconds();
    measuring.wait();
    {
        const SurfaceDistance& d = distance;
        report.metrics["rms_error"] = d.rms / L;
        report.metrics["mean_error"] = d.mean / L;
        report.metrics["max_error"] = d.hausdorff / L;
        report.metrics["hausdorff"] = d.hausdorff / L;
        report.metrics["distance_input_to_model"] = {{"rms", d.a_to_b.rms / L},
                                                     {"max", d.a_to_b.max / L}};
        report.metrics["distance_model_to_input"] = {{"rms", d.b_to_a.rms / L},
                                                     {"max", d.b_to_a.max / L}};
        report.metrics["rms_error_abs"] = d.rms;
        report.metrics["hausdorff_abs"] = d.hausdorff;
        const std::vector<double>& by_part = d.a_to_b.max_by_group;
        for (size_t i = 0; i < by_part.size() && i < report.parts.size(); ++i)
            report.parts[i]["distance_to_model_max"] = by_part[i] / L;
        if (left_out_distance >= 0.0)
            report.preprocess["left_out"]["distance_max"] = left_out_distance / L;
        report.timings_s.emplace_back("unfold", unfold_s);
        report.timings_s.emplace_back("metric", metric_s);
    }
    report.timings_s.emplace_back("layout", layout_s);
    if (kit.status != LayoutStatus::Ok) {
        result.status = RunStatus::Failed;
        result.message = kit.message;
        if (kit.status == LayoutStatus::PartTooBig)
            result.message += options.split_large
                                  ? " (--split-large: still too big after " +
                                        std::to_string(kFitRounds) + " rounds of halving.)"
                                  : " Or --split-large, to cut such parts into pieces that fit.";
        return result;
    }
    if (split_to_fit > 0)
        report.message += std::to_string(split_to_fit) +
                          " part(s) too big for the page were cut into pieces that fit "
                          "(--split-large; metrics.parts_split_to_fit). ";
    report.metrics["pages"] = kit.metrics.pages;
    report.metrics["overlaps"] = kit.metrics.overlaps;
    report.metrics["paper_used"] = kit.metrics.paper_used;
    report.metrics["tabs"] = kit.metrics.tabs;
    report.metrics["tabs_shortened"] = kit.metrics.tabs_shortened;
    report.metrics["tabs_dropped"] = kit.metrics.tabs_dropped;
    report.metrics["labels_skipped"] = kit.metrics.labels_skipped;
    report.metrics["edges_without_label"] = kit.metrics.edges_without_label;
    report.metrics["outside_margins"] = kit.metrics.outside_margins;
    report.metrics["seam_print_mismatch_max"] = kit.metrics.seam_print_mismatch_max;
    report.metrics["seams_without_tab"] = kit.metrics.seams_without_tab;
    report.metrics["labels_shrunk"] = kit.metrics.labels_shrunk;
    for (size_t i = 0; i < report.seams.size() && i < kit.seams.size(); ++i)
        report.seams[i]["length_mm"] = kit.seams[i].length_mm;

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
        // Where: the parts whose faces are that far, farthest first.
        std::vector<std::pair<double, int>> far;
        const std::vector<double>& by_part = distance.a_to_b.max_by_group;
        for (size_t i = 0; i < by_part.size(); ++i)
            if (by_part[i] > 2.0 * options.max_error * L)
                far.emplace_back(-by_part[i], static_cast<int>(i));
        std::sort(far.begin(), far.end());
        std::vector<std::string> named;
        for (const auto& [d, part] : far) {
            char item[64];
            std::snprintf(item, sizeof item, "%d (%.3g·L)", part, -d / L);
            named.push_back(item);
        }
        std::vector<std::string> where;
        if (!named.empty())
            where.push_back("at the faces of part(s) " + first_few(named, 5) +
                            "; parts[].distance_to_model_max");
        if (left_out_distance > 2.0 * options.max_error * L) {
            char item[96];
            std::snprintf(item, sizeof item, "at the %d piece(s) left out, %.3g·L",
                          left_out.components, left_out_distance / L);
            where.push_back(item);
        }
        report.message += std::string("the paper model is up to ") + buf +
                          "·L from the input, more than twice --max-error" +
                          (where.empty() ? "" : " (" + first_few(where, 2) + ")") +
                          ": some of the input is not covered (a mesh too coarse for its parts' "
                          "surfaces, unprinted parts, or seams that cut a part down; "
                          "subdividing the mesh can help). ";
    }
    // The flat parts `bad` holds, counted and named in the message.
    auto tell_parts = [&](auto bad, const std::string& what, const std::string& where) {
        std::vector<std::string> named;
        for (const FlatPart& fp : unfolded.parts)
            if (bad(fp)) named.push_back(std::to_string(fp.part));
        if (!named.empty())
            report.message += std::to_string(named.size()) + " part(s) " + what + " (parts " +
                              first_few(named, 8) + "; " + where + ". ";
    };
    tell_parts([](const FlatPart& fp) { return fp.overlaps; }, "unroll onto themselves",
               "metrics.overlaps_in_parts, parts[].overlap_reason); their printed outline "
               "overlaps");
    tell_parts([](const FlatPart& fp) { return fp.inside_out(); }, "unroll turned inside out",
               "metrics.parts_inside_out, parts[].paper_area_abs < 0): their outline runs the "
               "wrong way round as a whole, and the paper it bounds is not the part's");
    if (!in_pieces.empty()) {
        std::ostringstream m;
        m << in_pieces.size() << " part(s) print in several pieces (parts "
          << first_few(in_pieces, 8)
          << "; parts[].paper_pieces): their paper falls apart where the developed outline "
             "turned inside out; each piece carries the part's number where it fits. ";
        report.message += m.str();
    }

    result.output_dir = options.effective_output_dir();
    OutputDir out(result.output_dir);
    const std::string stem = options.input.stem().string();
    clock = Stopwatch();
    Guide guide;
    guide.title = stem;
    guide.model = unfolded.model.mesh;
    guide.face_part = unfolded.model.face_part;
    for (const Seam& sm : seams.graph.seams) guide.seams.push_back(sm.points);
    {
        std::map<int, int> sheet_of;
        for (const PlacedPart& p : kit.parts) sheet_of[p.id] = p.page + 1;
        for (const AssemblyStep& st : order.steps)
            guide.steps.push_back({.step = st.step,
                                   .part = st.part,
                                   .sheet = sheet_of.count(st.part) ? sheet_of[st.part] : 0,
                                   .glue_to = st.glue_to,
                                   .starts_piece = st.starts_piece,
                                   .closes = st.closes,
                                   .ring_cut = unfolded.parts[st.part].ring_cut});
    }
    guide.size_mm = options.size_mm;
    guide.scale_mm_per_unit = options.size_mm / L;
    guide.paper_name = paper_display_name(options.paper.name);
    guide.page_width_mm = options.paper.width_mm;
    guide.page_height_mm = options.paper.height_mm;
    guide.margin_mm = options.margin_mm;
    guide.parts = static_cast<int>(kit.parts.size());
    guide.sheets = kit.metrics.pages;
    guide.rms_error = report.metrics["rms_error"].get<double>();
    guide.max_error = report.metrics["hausdorff"].get<double>();
    guide.instructions_on_back = options.instructions == Instructions::Back;

    // The output files do not depend on one another: their names are staged here, in a fixed
    // order, and they are written concurrently, the PDF (the longest) started first. Each
    // writer is deterministic on its own, so the bytes are the same for any thread count.
    std::vector<std::function<void()>> writers;
    size_t longest = 0;
    auto add = [&](const std::string& name, std::function<void(const std::filesystem::path&)> w) {
        if (name == stem + ".pdf") longest = writers.size();
        writers.push_back([path = out.staged(name), w = std::move(w)] { w(path); });
    };
    if (options.formats.count("ply"))
        add(stem + "-segments.ply", [&](const std::filesystem::path&) {
            out.write_staged(stem + "-segments.ply", [&](std::ostream& os) {
                write_segments_ply(os, mesh, refined.segmentation.face_part);
            });
        });
    std::vector<std::vector<Vec3>> seam_lines;
    std::vector<std::string> seam_names;
    if (options.formats.count("obj")) {
        add(stem + "-model.obj", [&](const std::filesystem::path&) {
            out.write_staged(stem + "-model.obj", [&](std::ostream& os) {
                write_parts_obj(os, unfolded.model.mesh, unfolded.model.face_part);
            });
        });
        for (size_t i = 0; i < seams.graph.seams.size(); ++i) {
            const Seam& sm = seams.graph.seams[i];
            seam_lines.push_back(sm.points);
            seam_names.push_back("seam-" + std::to_string(i) + "-parts-" +
                                 std::to_string(sm.part_a) + "-" +
                                 (sm.part_b >= 0 ? std::to_string(sm.part_b) : "border"));
        }
        add(stem + "-seams.obj", [&](const std::filesystem::path&) {
            out.write_staged(stem + "-seams.obj", [&](std::ostream& os) {
                write_polylines_obj(os, seam_lines, seam_names);
            });
        });
    }
    if (options.formats.count("pdf"))
        add(stem + ".pdf", [&](const std::filesystem::path& p) { write_pdf(p, kit, {}, &guide); });
    add(stem + "-guide.png", [&](const std::filesystem::path& p) { write_guide_png(p, guide); });
    for (int k = 0; k < pdf_page_count(kit); ++k) {
        if (options.formats.count("svg"))
            add(page_file_name(stem, k, "svg"),
                [&kit, k](const std::filesystem::path& p) { write_page_svg(p, kit, k); });
        if (options.formats.count("png"))
            add(page_file_name(stem, k, "png"),
                [&kit, k](const std::filesystem::path& p) { write_page_png(p, kit, k); });
    }
    add("layout.json", [&](const std::filesystem::path& p) { write_layout_json(p, kit); });
    tbb::task_group writing;
    writing.run(writers[longest]);
    for (size_t i = 0; i < writers.size(); ++i)
        if (i != longest) writing.run(writers[i]);
    writing.wait();
    report.timings_s.emplace_back("render", clock.seconds());
    report.timings_s.emplace_back("total", total.seconds());
    report.peak_memory_mb = peak_memory_mb();
    out.write("report.json", [&](std::ostream& os) { os << to_json(report).dump(2) << '\n'; });
    out.commit();
    result.written = out.names();
    return result;
}

}  // namespace papercraft
