// Object File Format (Geomview), ASCII and binary.
//
// Header keyword [ST][C][N][4][n]OFF, optionally followed by BINARY on the same line; the
// vertex and face counts (and an edge count, which is ignored) may follow on the header line
// or on the next content line. ASCII files are read line by line: a vertex line starts with
// its coordinates (x y z, or x y z w for 4OFF, which is divided out), anything after them
// (normals, colours, texture coordinates) is ignored; a face line is `n i_1 .. i_n` followed
// by an optional colour, which is ignored. '#' starts a comment.
//
// Binary: right after the header line come int32 counts (vertices, faces, edges), the vertex
// records as float32 and, per face, int32 n and n int32 indices. Geomview's own flavour is
// big-endian and stores after each face an int32 colour count and that many float32s; other
// writers (pmp-library, e.g. the shared amo.off) write little-endian with no colour count.
// The header does not say which, so every interpretation is tried and the first one that
// parses with valid counts and indices and consumes the file exactly is taken (trailing
// blanks allowed); failing that, one that parses with bytes left over; failing that, the
// error of the interpretation that got furthest is reported.
#include <cmath>
#include <limits>
#include <optional>

#include "papercraft/core/error.hpp"
#include "papercraft/io/detail/parse.hpp"

namespace papercraft::io_detail {

namespace {

struct OffHeader {
    bool texture = false;      // ST
    bool colour = false;       // C
    bool normals = false;      // N
    bool homogeneous = false;  // 4
    bool dimension = false;    // n
};

std::optional<OffHeader> parse_keyword(std::string_view kw) {
    OffHeader h;
    auto take = [&](std::string_view prefix) {
        if (kw.substr(0, prefix.size()) != prefix) return false;
        kw.remove_prefix(prefix.size());
        return true;
    };
    h.texture = take("ST");
    h.colour = take("C");
    h.normals = take("N");
    h.homogeneous = take("4");
    h.dimension = take("n");
    if (kw != "OFF") return std::nullopt;
    return h;
}

/// The next line with content, comments and blanks removed; false at the end.
bool next_content(LineScanner& lines, std::string_view& line) {
    std::string_view raw;
    while (lines.next(raw)) {
        line = strip_comment(raw);
        if (!line.empty()) return true;
    }
    return false;
}

void check_count(const std::string& name, int line, std::int64_t n, const char* what) {
    if (n < 0 || n > std::numeric_limits<int>::max())
        fail_at(name, line, std::string("bad ") + what + " count " + std::to_string(n));
}

Vec3 to_point(const std::string& name, int line, const double* c, bool homogeneous) {
    Vec3 p(c[0], c[1], c[2]);
    if (homogeneous) {
        if (c[3] == 0.0) fail_at(name, line, "homogeneous coordinate w = 0");
        p /= c[3];
    }
    if (!p.allFinite()) fail_at(name, line, "coordinate is not finite");
    return p;
}

TriMesh read_ascii(LineScanner& lines, std::string_view header_rest, const OffHeader& header,
                   const std::string& name, ReadStats* stats) {
    // Header numbers: from the rest of the header line, then from the following lines.
    std::string_view rest = header_rest;
    int rest_line = lines.line();
    auto next_number = [&](bool same_line_only, const char* what) -> std::optional<std::int64_t> {
        std::string_view token = next_token(rest);
        while (token.empty()) {
            if (same_line_only) return std::nullopt;
            if (!next_content(lines, rest))
                fail_at(name, lines.line(), std::string("file ends before the ") + what);
            rest_line = lines.line();
            token = next_token(rest);
        }
        std::int64_t n = 0;
        if (!parse_int(token, n))
            fail_at(name, rest_line, std::string("bad ") + what + " " + quote(token));
        return n;
    };
    if (header.dimension) {
        const std::int64_t dim = *next_number(false, "dimension");
        if (dim != 3)
            fail_at(name, rest_line,
                    "only 3-dimensional OFF is supported (dimension " + std::to_string(dim) + ")");
    }
    const std::int64_t nv = *next_number(false, "vertex count");
    check_count(name, rest_line, nv, "vertex");
    const std::int64_t nf = *next_number(false, "face count");
    check_count(name, rest_line, nf, "face");
    next_number(true, "edge count");  // optional, ignored
    if (!next_token(rest).empty())
        fail_at(name, rest_line, "unexpected text after the vertex, face and edge counts");

    MeshBuilder builder;
    builder.stats.format = MeshFormat::Off;
    TriMesh& mesh = builder.mesh;
    mesh.V.reserve(safe_reserve(nv, lines.rest().size(), 6));
    const int ncoords = header.homogeneous ? 4 : 3;
    std::string_view line;
    for (std::int64_t i = 0; i < nv; ++i) {
        if (!next_content(lines, line))
            fail_at(
                name, lines.line(),
                "file ends after " + std::to_string(i) + " of " + std::to_string(nv) + " vertices");
        double c[4] = {0, 0, 0, 1};
        for (int k = 0; k < ncoords; ++k) {
            const std::string_view token = next_token(line);
            if (token.empty())
                fail_at(name, lines.line(),
                        "vertex with fewer than " + std::to_string(ncoords) + " coordinates");
            if (!parse_double(token, c[k]))
                fail_at(name, lines.line(), "bad coordinate " + quote(token));
        }
        mesh.V.push_back(to_point(name, lines.line(), c, header.homogeneous));
    }
    std::vector<int> corners;
    for (std::int64_t i = 0; i < nf; ++i) {
        if (!next_content(lines, line))
            fail_at(
                name, lines.line(),
                "file ends after " + std::to_string(i) + " of " + std::to_string(nf) + " faces");
        std::int64_t n = 0;
        const std::string_view count = next_token(line);
        if (!parse_int(count, n)) fail_at(name, lines.line(), "bad corner count " + quote(count));
        if (n < 3)
            fail_at(name, lines.line(),
                    "face with " + std::to_string(n) + " corners (needs at least 3)");
        corners.clear();
        for (std::int64_t k = 0; k < n; ++k) {
            const std::string_view token = next_token(line);
            std::int64_t index = 0;
            if (token.empty())
                fail_at(name, lines.line(),
                        "face has fewer than the " + std::to_string(n) + " indices it announces");
            if (!parse_int(token, index))
                fail_at(name, lines.line(), "bad vertex index " + quote(token));
            if (index < 0 || index >= nv)
                fail_at(name, lines.line(),
                        "vertex index " + std::to_string(index) + " out of range (" +
                            std::to_string(nv) + " vertices)");
            corners.push_back(static_cast<int>(index));
        }
        builder.add_polygon(corners);  // a colour may follow: ignored
    }
    return builder.finish(name, stats);
}

/// One interpretation of binary OFF data; throws InvalidInputError, recording how far it got.
struct BinaryLayout {
    bool big_endian;
    bool colour_count;  // an int32 colour count (and colours) after each face
};

TriMesh parse_binary(std::string_view data, const OffHeader& header, BinaryLayout layout,
                     const std::string& name, size_t& progress, bool& exact, ReadStats& stats) {
    const auto* p = reinterpret_cast<const unsigned char*>(data.data());
    const size_t size = data.size();
    size_t pos = 0;
    std::int32_t nf = 0;
    // Where reading is, for messages: the header (face < 0) or a face.
    auto where = [&](std::int32_t face) {
        return face < 0 ? std::string("the header")
                        : "face " + std::to_string(face) + " of " + std::to_string(nf);
    };
    auto read_int = [&](std::int32_t face) {
        if (size - pos < 4) fail(name, "truncated binary OFF: file ends in " + where(face));
        const auto v = load<std::int32_t>(p + pos, layout.big_endian);
        pos += 4;
        progress = pos;
        return v;
    };
    const std::int32_t nv = read_int(-1);
    nf = read_int(-1);
    read_int(-1);  // edges
    if (nv < 0 || nf < 0) fail(name, "bad vertex or face count in binary OFF header");
    const size_t floats = (header.homogeneous ? 4 : 3) + (header.normals ? 3 : 0) +
                          (header.colour ? 4 : 0) + (header.texture ? 2 : 0);
    const size_t vertex_bytes = 4 * floats;
    if (static_cast<size_t>(nv) > (size - pos) / vertex_bytes)
        fail(name, "truncated binary OFF: " + std::to_string(nv) +
                       " vertices announced but the file is too short for them");
    if (static_cast<size_t>(nf) > (size - pos - nv * vertex_bytes) / 16)
        fail(name, "truncated binary OFF: " + std::to_string(nf) +
                       " faces announced but the file is too short for them");

    MeshBuilder builder;
    builder.stats.format = MeshFormat::Off;
    builder.stats.binary = true;
    TriMesh& mesh = builder.mesh;
    mesh.V.reserve(nv);
    for (std::int32_t i = 0; i < nv; ++i) {
        double c[4] = {0, 0, 0, 1};
        for (int k = 0; k < (header.homogeneous ? 4 : 3); ++k)
            c[k] = load<float>(p + pos + 4 * k, layout.big_endian);
        pos += vertex_bytes;
        Vec3 q(c[0], c[1], c[2]);
        if (header.homogeneous) q /= c[3];
        if (!q.allFinite())
            fail(name, "vertex " + std::to_string(i) + " has a non-finite coordinate");
        mesh.V.push_back(q);
    }
    progress = pos;
    std::vector<int> corners;
    for (std::int32_t i = 0; i < nf; ++i) {
        const std::int32_t n = read_int(i);
        if (n < 3)
            fail(name, where(i) + " has " + std::to_string(n) + " corners (needs at least 3)");
        if (static_cast<size_t>(n) > (size - pos) / 4)
            fail(name, "truncated binary OFF: file ends in " + where(i));
        corners.clear();
        for (std::int32_t k = 0; k < n; ++k) {
            const std::int32_t index = read_int(i);
            if (index < 0 || index >= nv)
                fail(name, where(i) + ": vertex index " + std::to_string(index) +
                               " out of range (" + std::to_string(nv) + " vertices)");
            corners.push_back(index);
        }
        if (layout.colour_count) {
            const std::int32_t ncolours = read_int(i);
            if (ncolours < 0 || ncolours > 4)
                fail(name, where(i) + ": bad colour count " + std::to_string(ncolours));
            if (static_cast<size_t>(ncolours) * 4 > size - pos)
                fail(name, "truncated binary OFF: file ends in " + where(i));
            pos += 4 * static_cast<size_t>(ncolours);
        }
        builder.add_polygon(corners);
        progress = pos;
    }
    exact = true;
    for (size_t k = pos; k < size; ++k)
        if (!is_space(static_cast<char>(p[k])) && p[k] != '\n') exact = false;
    return builder.finish(name, &stats);
}

TriMesh read_binary(std::string_view data, const OffHeader& header, const std::string& name,
                    ReadStats* stats) {
    static constexpr BinaryLayout kLayouts[] = {
        {false, false}, {true, true}, {false, true}, {true, false}};
    std::optional<TriMesh> fallback;
    ReadStats fallback_stats;
    std::optional<InvalidInputError> furthest_error;
    size_t furthest = 0;
    for (const BinaryLayout& layout : kLayouts) {
        size_t progress = 0;
        bool exact = false;
        ReadStats attempt_stats;
        try {
            TriMesh mesh = parse_binary(data, header, layout, name, progress, exact, attempt_stats);
            if (exact || !fallback) {
                fallback = std::move(mesh);
                fallback_stats = attempt_stats;
            }
            if (exact) break;
        } catch (const InvalidInputError& e) {
            if (!furthest_error || progress > furthest) {
                furthest_error = e;
                furthest = progress;
            }
        }
    }
    if (!fallback) throw *furthest_error;
    if (stats) *stats = fallback_stats;
    return std::move(*fallback);
}

}  // namespace

TriMesh read_off(std::string_view bytes, const std::string& name, ReadStats* stats) {
    LineScanner lines(skip_bom(bytes));
    std::string_view line;
    if (!next_content(lines, line)) fail(name, "empty file (no OFF header)");
    std::string_view rest = line;
    const std::string_view keyword = next_token(rest);
    OffHeader header;
    if (const auto parsed = parse_keyword(keyword)) {
        header = *parsed;
    } else {
        std::int64_t n = 0;
        if (!parse_int(keyword, n))
            fail_at(name, lines.line(), "not an OFF file: starts with " + quote(keyword));
        rest = line;  // no keyword: the counts start the file
    }
    std::string_view probe = rest;
    if (next_token(probe) == "BINARY") {
        if (header.dimension) fail_at(name, lines.line(), "binary nOFF is not supported");
        if (!next_token(probe).empty())
            fail_at(name, lines.line(), "unexpected text after OFF BINARY");
        return read_binary(lines.rest(), header, name, stats);
    }
    return read_ascii(lines, rest, header, name, stats);
}

}  // namespace papercraft::io_detail
