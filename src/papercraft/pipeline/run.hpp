#pragma once
/// Runs the stages in order (DESIGN §1) and writes the outputs all-or-nothing.

#include <filesystem>
#include <string>
#include <vector>

#include "papercraft/io/read_mesh.hpp"
#include "papercraft/pipeline/options.hpp"
#include "papercraft/preprocess/repair.hpp"
#include "papercraft/report/report.hpp"

namespace papercraft {

/// The input after reading and repair, with its summary for the report.
struct LoadedInput {
    ReadStats read;
    RepairedMesh repaired;
    InputSummary summary;
};

/// Reads and repairs options.input. Throws InvalidInputError (unreadable or unusable mesh,
/// more faces than options.max_faces).
LoadedInput load_input(const PipelineOptions& options);

enum class RunStatus {
    Ok,      ///< every stage that exists ran; outputs written
    Failed,  ///< the pipeline could not produce a valid result; nothing written (exit 4)
};

struct RunResult {
    RunStatus status = RunStatus::Ok;
    std::string message;                 ///< why it failed and what to change
    RunReport report;                    ///< what report.json holds
    std::filesystem::path output_dir;    ///< where the files went
    std::vector<std::string> written;    ///< file names written into output_dir
};

/// Every effective option, as report.json records it.
nlohmann::json options_to_json(const PipelineOptions& options);

/// Runs the whole pipeline. Throws InvalidOptionError, InvalidInputError, IoError,
/// CancelledError; algorithmic failures are RunStatus::Failed.
RunResult run_pipeline(const PipelineOptions& options);

}  // namespace papercraft
