#pragma once
/// The papercraft command line (DESIGN §11) parsed into what to do, without doing it: CLI11
/// lives here and in main.cpp only. Split out of main so that the option parser can be fuzzed
/// (fuzz/fuzz_command_line.cpp) without the pipeline.

#include <ostream>
#include <string>

#include "papercraft/pipeline/options.hpp"

namespace papercraft::cli {

/// What the command line asks for.
struct Command {
    enum class Action {
        Run,   ///< make the kit with `options`
        Info,  ///< `papercraft info INPUT [--json]`
        Exit,  ///< --help, --version or a usage error: exit with `exit_code`, text already written
    };
    Action action = Action::Exit;
    PipelineOptions options;  ///< Run: parsed and validated; Info: only `input` is set
    bool quiet = false;       ///< Run: --quiet
    bool json = false;        ///< Info: --json
    int exit_code = 0;        ///< Exit: 0 (help, version) or 2 (usage error)
};

/// Parses argv (argv[0] is the program). Help and version text go to `out`, usage errors (one
/// line naming the option, then a hint) to `err`. Throws InvalidOptionError for values the
/// parsers of pipeline/options.hpp reject, that fail PipelineOptions::validate(), or an empty
/// INPUT.
Command parse_command_line(int argc, const char* const* argv, std::ostream& out,
                           std::ostream& err);

}  // namespace papercraft::cli
