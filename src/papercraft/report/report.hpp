#pragma once
/// report.json (DESIGN §11, documented in docs/report.md): what a run read, did and measured.
/// Lengths are fractions of the model size L unless the key ends in _abs or _mm.

#include <map>
#include <string>
#include <utility>
#include <vector>

#include <nlohmann/json.hpp>

#include "papercraft/core/mesh.hpp"

namespace papercraft {

/// What was read and how it was repaired.
struct InputSummary {
    std::string path;
    std::string format;  ///< e.g. "ply binary"
    int faces = 0;     ///< after repair
    int vertices = 0;  ///< after repair
    int faces_in_file = 0;
    int vertices_in_file = 0;
    int components = 0;
    int boundary_loops = 0;
    int nonmanifold_edges_found = 0;
    int nonmanifold_vertices_found = 0;
    BoundingBox bbox;
    double model_size = 0.0;  ///< L, input units
    std::map<std::string, int> repairs;
};

/// Everything report.json holds. Stages fill their own part; absent stages leave theirs empty
/// and are listed in `skipped_stages`.
struct RunReport {
    std::string status = "ok";
    std::string message;
    InputSummary input;
    nlohmann::json options = nlohmann::json::object();
    nlohmann::json preprocess = nlohmann::json::object();
    nlohmann::json parts = nlohmann::json::array();
    nlohmann::json seams = nlohmann::json::array();
    /// The gluing order: {order: [part ids], pieces, steps: [{step, part, glue_to, ...}]}.
    nlohmann::json assembly = nlohmann::json::object();
    nlohmann::json metrics = nlohmann::json::object();
    std::vector<std::pair<std::string, double>> timings_s;  ///< stage name, seconds, in order
    std::vector<std::string> skipped_stages;
    double peak_memory_mb = 0.0;
};

nlohmann::json to_json(const InputSummary& input);
nlohmann::json to_json(const RunReport& report);

}  // namespace papercraft
