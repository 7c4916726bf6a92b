// libFuzzer entry point for the command-line parser (apps/papercraft/command_line.cpp and the
// value parsers of pipeline/options.cpp). The input is split at NUL bytes into arguments after
// "papercraft". Acceptable outcomes: a Run or Info command whose options validate, an Exit
// (help, version, usage error) with code 0 or 2, or InvalidOptionError with a one-line message.
// Anything else (a crash, a sanitizer report, another exception, options that parse but do not
// validate, a non-finite length) aborts so that libFuzzer keeps the input.
#include <cmath>
#include <cstdint>
#include <cstdio>
#include <cstdlib>
#include <sstream>
#include <string>
#include <vector>

#include "command_line.hpp"
#include "papercraft/core/error.hpp"

namespace {

[[noreturn]] void die(const char* what, const std::string& detail) {
    std::fprintf(stderr, "fuzz: %s: %s\n", what, detail.c_str());
    std::abort();
}

}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, size_t size) {
    std::vector<std::string> args = {"papercraft"};
    std::string current;
    for (size_t i = 0; i < size; ++i) {
        if (data[i] == '\0') {
            args.push_back(current);
            current.clear();
        } else {
            current.push_back(static_cast<char>(data[i]));
        }
    }
    if (!current.empty()) args.push_back(current);
    if (args.size() > 64) return 0;
    std::vector<const char*> argv;
    for (const std::string& a : args) argv.push_back(a.c_str());

    std::ostringstream out, err;
    papercraft::cli::Command c;
    try {
        c = papercraft::cli::parse_command_line(static_cast<int>(argv.size()), argv.data(), out, err);
    } catch (const papercraft::InvalidOptionError& e) {
        if (std::string(e.what()).find('\n') != std::string::npos)
            die("multi-line InvalidOptionError", e.what());
        return 0;
    } catch (const std::exception& e) {
        die("parser threw something other than InvalidOptionError", e.what());
    }
    using Action = papercraft::cli::Command::Action;
    if (c.action == Action::Exit) {
        if (c.exit_code != 0 && c.exit_code != 2) die("exit code", std::to_string(c.exit_code));
        return 0;
    }
    if (c.options.input.empty()) die("a command without INPUT", "");
    if (c.action == Action::Info) return 0;
    const papercraft::PipelineOptions& o = c.options;
    try {
        o.validate();
    } catch (const std::exception& e) {
        die("parsed options do not validate", e.what());
    }
    for (double v : {o.max_error, o.lambda, o.size_mm, o.paper.width_mm, o.paper.height_mm,
                     o.margin_mm, o.tab_width_mm, o.weld_tolerance})
        if (!std::isfinite(v)) die("non-finite value accepted", std::to_string(v));
    if (o.formats.empty()) die("no output format accepted", "");
    return 0;
}
