#pragma once
/// Helpers shared by the mesh readers: one-line error messages, number parsing with
/// `std::from_chars`, a line scanner and a token scanner over bytes in memory, endian loads,
/// and the mesh builder that triangulates polygons.

#include <cstdint>
#include <cstring>
#include <span>
#include <string>
#include <string_view>
#include <vector>

#include "papercraft/core/mesh.hpp"
#include "papercraft/io/read_mesh.hpp"

namespace papercraft::io_detail {

/// Throws InvalidInputError "<name>: <problem>".
[[noreturn]] void fail(const std::string& name, const std::string& problem);
/// Throws InvalidInputError "<name>:<line>: <problem>".
[[noreturn]] void fail_at(const std::string& name, int line, const std::string& problem);
/// `token` in single quotes, control and non-ASCII bytes escaped, cut after 40 characters, so
/// that a message quoting the file stays one short line.
std::string quote(std::string_view token);

/// Parses all of `s` as a decimal floating-point number (a leading '+' is allowed; values that
/// underflow become 0 or subnormal, values that overflow become ±inf). False if `s` is not a
/// number. NaN and inf are parsed; the caller decides whether they are allowed.
bool parse_double(std::string_view s, double& out);
/// Parses all of `s` as a decimal integer (a leading '+' is allowed). False if `s` is not an
/// integer or does not fit in 64 bits.
bool parse_int(std::string_view s, std::int64_t& out);

inline bool is_space(char c) {
    return c == ' ' || c == '\t' || c == '\r' || c == '\f' || c == '\v';
}

/// Removes leading and trailing blanks (not newlines: lines have none).
std::string_view trim(std::string_view s);
/// The part of a line before '#', trimmed.
std::string_view strip_comment(std::string_view line);

/// Splits the next blank-separated token off the front of `rest`; empty at the end.
inline std::string_view next_token(std::string_view& rest) {
    size_t i = 0;
    while (i < rest.size() && is_space(rest[i])) ++i;
    size_t j = i;
    while (j < rest.size() && !is_space(rest[j])) ++j;
    const std::string_view token = rest.substr(i, j - i);
    rest.remove_prefix(j);
    return token;
}

/// Skips a UTF-8 byte order mark at the start of a text file.
std::string_view skip_bom(std::string_view bytes);

/// Reads text line by line; lines end at '\n', a trailing '\r' is dropped (CRLF files).
class LineScanner {
  public:
    explicit LineScanner(std::string_view text) : rest_(text) {}

    /// The next line and its 1-based number; false at the end of the text.
    bool next(std::string_view& line) {
        if (done_) return false;
        const size_t nl = rest_.find('\n');
        if (nl == std::string_view::npos) {
            line = rest_;
            rest_ = {};
            done_ = true;
            if (line.empty()) return false;  // text ended with a newline
        } else {
            line = rest_.substr(0, nl);
            rest_.remove_prefix(nl + 1);
        }
        if (!line.empty() && line.back() == '\r') line.remove_suffix(1);
        ++line_;
        return true;
    }
    /// Number of the line last returned (0 before the first).
    int line() const { return line_; }
    /// What follows the last line returned.
    std::string_view rest() const { return rest_; }

  private:
    std::string_view rest_;
    int line_ = 0;
    bool done_ = false;
};

/// Reads blank-separated tokens across lines, counting lines.
class TokenScanner {
  public:
    /// `first_line` is the number of the text's first line in its file.
    explicit TokenScanner(std::string_view text, int first_line = 1)
        : text_(text), line_(first_line), token_line_(first_line) {}

    /// The next token, or empty at the end of the text.
    std::string_view next() {
        while (pos_ < text_.size() && (is_space(text_[pos_]) || text_[pos_] == '\n')) {
            if (text_[pos_] == '\n') ++line_;
            ++pos_;
        }
        const size_t start = pos_;
        while (pos_ < text_.size() && !is_space(text_[pos_]) && text_[pos_] != '\n') ++pos_;
        token_line_ = line_;
        return text_.substr(start, pos_ - start);
    }
    /// Skips the rest of the current line.
    void skip_line() {
        while (pos_ < text_.size() && text_[pos_] != '\n') ++pos_;
    }
    /// Line of the token last returned (1-based).
    int line() const { return token_line_; }
    /// Bytes not yet read.
    size_t remaining() const { return text_.size() - pos_; }

  private:
    std::string_view text_;
    size_t pos_ = 0;
    int line_;
    int token_line_;
};

/// Loads a T stored little- or big-endian at `p` (no alignment needed).
template <class T>
T load(const unsigned char* p, bool big_endian) {
    unsigned char b[sizeof(T)];
    std::memcpy(b, p, sizeof(T));
    if (big_endian) {
        for (size_t i = 0; i < sizeof(T) / 2; ++i) std::swap(b[i], b[sizeof(T) - 1 - i]);
    }
    T value;
    std::memcpy(&value, b, sizeof(T));
    return value;
}

/// A capacity to reserve for `count` records of at least `min_bytes` each when only
/// `remaining` bytes are left: never more than the bytes can hold, whatever a header says.
inline size_t safe_reserve(std::int64_t count, size_t remaining, size_t min_bytes) {
    if (count <= 0) return 0;
    const size_t most = remaining / (min_bytes == 0 ? 1 : min_bytes);
    return static_cast<size_t>(count) < most ? static_cast<size_t>(count) : most;
}

/// Collects vertices and faces; polygons with more than three corners are triangulated.
struct MeshBuilder {
    TriMesh mesh;
    ReadStats stats;

    /// Adds a face whose corners are valid indices into mesh.V (at least three).
    void add_polygon(std::span<const int> corners);
    /// Throws "no faces" when nothing was read; otherwise hands over the mesh.
    TriMesh finish(const std::string& name, ReadStats* out_stats);
};

/// Appends triangles covering the polygon `corners` (indices into `V`, ≥ 3 of them) to `out`,
/// keeping its winding: ear clipping in the polygon's best-fit plane (Newell normal), so
/// concave polygons come out right; a fan for degenerate polygons and for polygons with more
/// than `kMaxEarClippingCorners` corners (ear clipping is quadratic).
void triangulate_polygon(const std::vector<Vec3>& V, std::span<const int> corners,
                         std::vector<Face>& out);
inline constexpr int kMaxEarClippingCorners = 256;

TriMesh read_obj(std::string_view bytes, const std::string& name, ReadStats* stats);
TriMesh read_off(std::string_view bytes, const std::string& name, ReadStats* stats);
TriMesh read_ply(std::string_view bytes, const std::string& name, ReadStats* stats);
TriMesh read_stl(std::string_view bytes, const std::string& name, ReadStats* stats);

}  // namespace papercraft::io_detail
