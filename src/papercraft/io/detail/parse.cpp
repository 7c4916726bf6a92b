// Number parsing goes through std::from_chars (no locale, no allocation); the rare overflow /
// underflow case falls back to strtod on a copy so that "1e-400" reads as 0 and "1e400" as inf
// (which the readers then refuse as a non-finite coordinate).
#include "papercraft/io/detail/parse.hpp"

#include <charconv>
#include <cstdlib>

#include "papercraft/core/error.hpp"

namespace papercraft::io_detail {

namespace {

/// Drops control characters from a file name so the message stays one line.
std::string printable(const std::string& s) {
    std::string out;
    out.reserve(s.size());
    for (char c : s) out += (static_cast<unsigned char>(c) < 0x20 || c == 0x7f) ? '?' : c;
    return out;
}

}  // namespace

void fail(const std::string& name, const std::string& problem) {
    throw InvalidInputError(printable(name) + ": " + problem);
}

void fail_at(const std::string& name, int line, const std::string& problem) {
    throw InvalidInputError(printable(name) + ":" + std::to_string(line) + ": " + problem);
}

std::string quote(std::string_view token) {
    constexpr size_t kMax = 40;
    std::string out = "'";
    for (size_t i = 0; i < token.size() && i < kMax; ++i) {
        const auto c = static_cast<unsigned char>(token[i]);
        if (c >= 0x20 && c < 0x7f) {
            out += static_cast<char>(c);
        } else {
            static const char* hex = "0123456789abcdef";
            out += "\\x";
            out += hex[c >> 4];
            out += hex[c & 15];
        }
    }
    if (token.size() > kMax) out += "...";
    out += "'";
    return out;
}

bool parse_double(std::string_view s, double& out) {
    const char* b = s.data();
    const char* e = b + s.size();
    if (b != e && *b == '+') {
        ++b;
        if (b != e && *b == '-') return false;
    }
    if (b == e) return false;
    const auto [p, ec] = std::from_chars(b, e, out, std::chars_format::general);
    if (p != e) return false;
    if (ec == std::errc()) return true;
    if (ec != std::errc::result_out_of_range) return false;
    const std::string copy(b, e);
    out = std::strtod(copy.c_str(), nullptr);
    return true;
}

bool parse_int(std::string_view s, std::int64_t& out) {
    const char* b = s.data();
    const char* e = b + s.size();
    if (b != e && *b == '+') {
        ++b;
        if (b != e && *b == '-') return false;
    }
    if (b == e) return false;
    const auto [p, ec] = std::from_chars(b, e, out);
    return ec == std::errc() && p == e;
}

std::string_view trim(std::string_view s) {
    while (!s.empty() && is_space(s.front())) s.remove_prefix(1);
    while (!s.empty() && is_space(s.back())) s.remove_suffix(1);
    return s;
}

std::string_view strip_comment(std::string_view line) {
    return trim(line.substr(0, line.find('#')));
}

std::string_view skip_bom(std::string_view bytes) {
    if (bytes.size() >= 3 && bytes.substr(0, 3) == "\xEF\xBB\xBF") bytes.remove_prefix(3);
    return bytes;
}

void MeshBuilder::add_polygon(std::span<const int> corners) {
    ++stats.faces_in_file;
    if (corners.size() == 3) {
        mesh.F.push_back({corners[0], corners[1], corners[2]});
        return;
    }
    ++stats.polygons_triangulated;
    triangulate_polygon(mesh.V, corners, mesh.F);
}

TriMesh MeshBuilder::finish(const std::string& name, ReadStats* out_stats) {
    if (mesh.F.empty()) {
        fail(name, mesh.V.empty() ? "no vertices and no faces (empty mesh)"
                                  : "no faces (" + std::to_string(mesh.V.size()) +
                                        " vertices but nothing connects them)");
    }
    if (out_stats) *out_stats = stats;
    return std::move(mesh);
}

}  // namespace papercraft::io_detail
