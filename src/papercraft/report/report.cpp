#include "papercraft/report/report.hpp"

namespace papercraft {

namespace {

nlohmann::json vec(const Vec3& v) { return {v.x(), v.y(), v.z()}; }

}  // namespace

nlohmann::json to_json(const InputSummary& in) {
    return {
        {"path", in.path},
        {"format", in.format},
        {"faces", in.faces},
        {"vertices", in.vertices},
        {"faces_in_file", in.faces_in_file},
        {"vertices_in_file", in.vertices_in_file},
        {"components", in.components},
        {"boundary_loops", in.boundary_loops},
        {"nonmanifold_edges_found", in.nonmanifold_edges_found},
        {"nonmanifold_vertices_found", in.nonmanifold_vertices_found},
        {"bbox_min_abs", vec(in.bbox.min)},
        {"bbox_max_abs", vec(in.bbox.max)},
        {"model_size_abs", in.model_size},
        {"repairs", in.repairs},
    };
}

nlohmann::json to_json(const RunReport& r) {
    nlohmann::json timings = nlohmann::json::object();
    double total = 0.0;
    for (const auto& [name, seconds] : r.timings_s) {
        timings[name] = seconds;
        if (name != "total") total += seconds;
    }
    if (!timings.contains("total")) timings["total"] = total;
    return {
        {"version", 1},
        {"status", r.status},
        {"message", r.message},
        {"input", to_json(r.input)},
        {"options", r.options},
        {"preprocess", r.preprocess},
        {"parts", r.parts},
        {"seams", r.seams},
        {"assembly", r.assembly},
        {"metrics", r.metrics},
        {"timings_s", timings},
        {"skipped_stages", r.skipped_stages},
        {"peak_memory_mb", r.peak_memory_mb},
    };
}

}  // namespace papercraft
