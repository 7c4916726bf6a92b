#include "papercraft/pipeline/options.hpp"

#include <algorithm>
#include <cctype>
#include <charconv>
#include <cmath>
#include <sstream>

#include "papercraft/core/error.hpp"

namespace papercraft {

namespace {

std::string lower(std::string s) {
    std::transform(s.begin(), s.end(), s.begin(),
                   [](unsigned char c) { return static_cast<char>(std::tolower(c)); });
    return s;
}

std::string trim(const std::string& s) {
    const auto b = s.find_first_not_of(" \t");
    const auto e = s.find_last_not_of(" \t");
    return b == std::string::npos ? std::string() : s.substr(b, e - b + 1);
}

// The user's text in quotes for an error message: control characters (a newline would break
// the one-line rule) shown as '?', and at most 40 characters.
std::string shown(const std::string& text) {
    std::string q = text.size() > 40 ? text.substr(0, 40) + "..." : text;
    for (char& c : q)
        if (static_cast<unsigned char>(c) < 0x20 || c == 0x7f) c = '?';
    return "'" + q + "'";
}

// Number followed by an optional unit; `what` names the option in errors.
double length_mm(const std::string& raw, const std::string& what) {
    const std::string text = lower(trim(raw));
    double value = 0.0;
    const char* begin = text.data();
    const char* end = text.data() + text.size();
    auto [ptr, ec] = std::from_chars(begin, end, value);
    if (ec != std::errc() || ptr == begin || !std::isfinite(value))
        throw InvalidOptionError(what + ": " + shown(raw) +
                                 " is not a length (e.g. 200mm, 20cm, 8in)");
    const std::string unit = trim(std::string(ptr, end));
    if (unit.empty() || unit == "mm") return value;
    if (unit == "cm") return value * 10.0;
    if (unit == "in" || unit == "\"") return value * 25.4;
    throw InvalidOptionError(what + ": unknown unit " + shown(unit) + " in " + shown(raw) +
                             " (use mm, cm or in)");
}

}  // namespace

double parse_length_mm(const std::string& text, const std::string& option) {
    return length_mm(text, option);
}

PaperSize parse_paper(const std::string& text) {
    const std::string t = lower(trim(text));
    if (t == "a4") return {"a4", 210.0, 297.0};
    if (t == "a3") return {"a3", 297.0, 420.0};
    if (t == "letter") return {"letter", 215.9, 279.4};
    const auto x = t.find('x');
    if (x == std::string::npos || x == 0 || x + 1 == t.size())
        throw InvalidOptionError("--paper: " + shown(text) +
                                 " is not a paper size (a4, a3, letter or WxH in mm, e.g. 210x297)");
    PaperSize p;
    p.name = t;
    p.width_mm = length_mm(t.substr(0, x), "--paper");
    p.height_mm = length_mm(t.substr(x + 1), "--paper");
    return p;
}

int parse_components(const std::string& text) {
    const std::string t = lower(trim(text));
    if (t == "auto") return -1;
    if (t == "off") return 0;
    int n = 0;
    auto [ptr, ec] = std::from_chars(t.data(), t.data() + t.size(), n);
    if (ec != std::errc() || ptr != t.data() + t.size() || n <= 0)
        throw InvalidOptionError("--components: " + shown(text) +
                                 " must be auto, off or a count ≥ 1");
    return n;
}

std::set<std::string> parse_formats(const std::string& text) {
    std::set<std::string> formats;
    std::stringstream ss(text);
    std::string item;
    while (std::getline(ss, item, ',')) {
        item = lower(trim(item));
        if (item.empty()) continue;
        if (!known_formats().count(item))
            throw InvalidOptionError("--formats: unknown format " + shown(item) +
                                     " (choose from pdf,svg,png,obj,glb,ply)");
        formats.insert(item);
    }
    return formats;
}

void PipelineOptions::validate() const {
    auto fail = [](const std::string& m) { throw InvalidOptionError(m); };
    if (!(max_error > 0.0 && max_error <= 1.0))
        fail("--max-error must be in (0, 1] (a fraction of the model size)");
    if (!(lambda >= 0.0 && lambda <= 1000.0)) fail("--lambda must be in [0, 1000]");
    if (parts < 0) fail("--parts must be ≥ 1 (or omitted)");
    if (!(size_mm > 0.0 && size_mm <= 100000.0)) fail("--size must be a positive length up to 100 m");
    if (!(paper.width_mm >= 50.0 && paper.height_mm >= 50.0 && paper.width_mm <= 5000.0 &&
          paper.height_mm <= 5000.0))
        fail("--paper: each side must be between 50 mm and 5000 mm");
    if (!(margin_mm >= 0.0 && 2.0 * margin_mm < std::min(paper.width_mm, paper.height_mm) - 20.0))
        fail("--margin must be ≥ 0 and leave at least 20 mm of printable page");
    if (!(tab_width_mm > 0.0 && tab_width_mm <= 50.0)) fail("--tab-width must be in (0, 50] mm");
    if (!(gap_mm >= 0.0 && gap_mm <= 20.0)) fail("--gap must be in [0, 20] mm");
    if (!(min_component_mm >= 0.0 && min_component_mm <= 1000.0))
        fail("--min-component must be in [0, 1000] mm");
    if (symmetry_tolerance && !(*symmetry_tolerance > 0.0 && *symmetry_tolerance <= 1.0))
        fail("--symmetry-tolerance must be in (0, 1] (a fraction of the model size)");
    if (components < -1) fail("--components must be auto, off or a count ≥ 1");
    if (max_faces <= 0) fail("--max-faces must be ≥ 1");
    if (threads < 0 || threads > 1024) fail("--threads must be in [0, 1024] (0 = all cores)");
    if (!(weld_tolerance >= 0.0 && weld_tolerance <= 1e-2)) fail("--weld must be in [0, 0.01]");
    for (const std::string& f : formats)
        if (!known_formats().count(f)) fail("--formats: unknown format " + shown(f));
    if (formats.empty()) fail("--formats: no format given (choose from pdf,svg,png,obj,glb,ply)");
}

std::filesystem::path PipelineOptions::effective_output_dir() const {
    if (!output_dir.empty()) return output_dir;
    return std::filesystem::path(input.stem().string() + "-papercraft");
}

}  // namespace papercraft
