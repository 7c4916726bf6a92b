// Stanford PLY: ascii, binary_little_endian and binary_big_endian.
//
// The header declares elements in order, each with a count and scalar or list properties of
// any PLY type (char/int8, uchar/uint8, short/int16, ushort/uint16, int/int32, uint/uint32,
// float/float32, double/float64). Used: `vertex` x, y, z; `face` vertex_indices (or
// vertex_index); `tristrips` vertex_indices, where -1 ends a strip and triangle k of a strip is
// (s[k], s[k+1], s[k+2]) with the first two swapped for odd k (strip triangles with a repeated
// index are the strip's degenerate joints and are skipped). Every other property and element
// is read past. Values are read as doubles (exact for every PLY integer type); an index must
// be a whole number in range. Faces are collected first and triangulated once all vertices
// are known, because nothing in the format puts the vertex element first. Counts from the
// header are never trusted for allocation: a binary list is checked against the bytes left.
#include <cmath>
#include <cstdio>
#include <limits>
#include <optional>

#include "papercraft/io/detail/parse.hpp"

namespace papercraft::io_detail {

namespace {

enum class PlyType { Int8, UInt8, Int16, UInt16, Int32, UInt32, Float32, Float64 };

std::optional<PlyType> parse_type(std::string_view s) {
    if (s == "char" || s == "int8") return PlyType::Int8;
    if (s == "uchar" || s == "uint8") return PlyType::UInt8;
    if (s == "short" || s == "int16") return PlyType::Int16;
    if (s == "ushort" || s == "uint16") return PlyType::UInt16;
    if (s == "int" || s == "int32") return PlyType::Int32;
    if (s == "uint" || s == "uint32") return PlyType::UInt32;
    if (s == "float" || s == "float32") return PlyType::Float32;
    if (s == "double" || s == "float64") return PlyType::Float64;
    return std::nullopt;
}

size_t type_size(PlyType t) {
    switch (t) {
        case PlyType::Int8:
        case PlyType::UInt8:
            return 1;
        case PlyType::Int16:
        case PlyType::UInt16:
            return 2;
        case PlyType::Int32:
        case PlyType::UInt32:
        case PlyType::Float32:
            return 4;
        case PlyType::Float64:
            return 8;
    }
    return 1;
}

bool is_integer_type(PlyType t) { return t != PlyType::Float32 && t != PlyType::Float64; }

struct PlyProperty {
    std::string name;
    bool list = false;
    PlyType count_type = PlyType::UInt8;
    PlyType type = PlyType::Float32;
};

struct PlyElement {
    std::string name;
    std::int64_t count = 0;
    std::vector<PlyProperty> properties;
    int line = 0;  // header line that declares it
};

enum class Encoding { Ascii, LittleEndian, BigEndian };

/// ASCII body: one token per value.
class AsciiSource {
  public:
    AsciiSource(std::string_view text, int first_line, const std::string& name)
        : tokens_(text, first_line), name_(name) {}

    double value(PlyType, const char* element) {
        const std::string_view token = tokens_.next();
        if (token.empty())
            fail_at(name_, tokens_.line(), std::string("file ends in element '") + element + "'");
        double v = 0;
        if (!parse_double(token, v)) error("bad number " + quote(token));
        return v;
    }
    /// Items a list may still hold (each needs at least one character).
    size_t max_items(PlyType) const { return tokens_.remaining(); }
    [[noreturn]] void error(const std::string& problem) const {
        fail_at(name_, tokens_.line(), problem);
    }

  private:
    TokenScanner tokens_;
    const std::string& name_;
};

/// Binary body of either byte order.
class BinarySource {
  public:
    BinarySource(std::string_view data, bool big_endian, const std::string& name)
        : p_(reinterpret_cast<const unsigned char*>(data.data())),
          size_(data.size()),
          big_(big_endian),
          name_(name) {}

    double value(PlyType t, const char* element) {
        const size_t n = type_size(t);
        if (size_ - pos_ < n)
            fail(name_,
                 std::string("truncated binary PLY: file ends in element '") + element + "'");
        const unsigned char* q = p_ + pos_;
        pos_ += n;
        switch (t) {
            case PlyType::Int8:
                return static_cast<std::int8_t>(*q);
            case PlyType::UInt8:
                return *q;
            case PlyType::Int16:
                return load<std::int16_t>(q, big_);
            case PlyType::UInt16:
                return load<std::uint16_t>(q, big_);
            case PlyType::Int32:
                return load<std::int32_t>(q, big_);
            case PlyType::UInt32:
                return load<std::uint32_t>(q, big_);
            case PlyType::Float32:
                return load<float>(q, big_);
            case PlyType::Float64:
                return load<double>(q, big_);
        }
        return 0;
    }
    size_t max_items(PlyType t) const { return (size_ - pos_) / type_size(t); }
    /// Skips `count` records of `bytes` each, or fails when the file is shorter.
    bool skip(std::int64_t count, size_t bytes) {
        if (count > 0 && static_cast<size_t>(count) > (size_ - pos_) / bytes) return false;
        pos_ += static_cast<size_t>(count) * bytes;
        return true;
    }
    [[noreturn]] void error(const std::string& problem) const { fail(name_, problem); }

  private:
    const unsigned char* p_;
    size_t size_;
    size_t pos_ = 0;
    bool big_;
    const std::string& name_;
};

/// A value read from the file, for a message: whole numbers without a decimal point, and no
/// conversion to an integer type that could overflow.
std::string format_number(double v) {
    char buffer[32];
    std::snprintf(buffer, sizeof buffer, "%.17g", v);
    return buffer;
}

/// Faces as read: flat corner lists, triangulated once the vertices are known.
struct Polygons {
    std::vector<int> corners;
    std::vector<size_t> ends;

    void close() { ends.push_back(corners.size()); }
};

/// Appends the triangles of a `tristrips` list (strips separated by -1): triangle k of a strip
/// is (s[k], s[k+1], s[k+2]) with the first two swapped for odd k, so that all keep the
/// strip's winding; triangles with a repeated index (the joints of a strip) are skipped.
void append_strips(const std::vector<int>& list, Polygons& polygons) {
    size_t start = 0;
    for (size_t end = 0; end <= list.size(); ++end) {
        if (end < list.size() && list[end] != -1) continue;
        for (size_t k = start; k + 2 < end; ++k) {
            int a = list[k], b = list[k + 1];
            const int c = list[k + 2];
            if ((k - start) % 2 == 1) std::swap(a, b);
            if (a == b || b == c || a == c) continue;
            polygons.corners.insert(polygons.corners.end(), {a, b, c});
            polygons.close();
        }
        start = end + 1;
    }
}

struct Roles {
    int x = -1, y = -1, z = -1;  // vertex property indices
    int indices = -1;            // face / tristrips list property index
};

template <class Source>
void read_body(Source& src, const std::vector<PlyElement>& elements, std::int64_t nv, TriMesh& mesh,
               Polygons& polygons) {
    std::vector<int> list;  // the index list being read
    for (const PlyElement& element : elements) {
        const char* ename = element.name.c_str();
        const bool is_vertex = element.name == "vertex";
        const bool is_face = element.name == "face";
        const bool is_strips = element.name == "tristrips";
        Roles roles;
        for (int k = 0; k < static_cast<int>(element.properties.size()); ++k) {
            const std::string& pname = element.properties[k].name;
            if (is_vertex && pname == "x" && roles.x < 0) roles.x = k;
            if (is_vertex && pname == "y" && roles.y < 0) roles.y = k;
            if (is_vertex && pname == "z" && roles.z < 0) roles.z = k;
            const bool index_list =
                (is_face && (pname == "vertex_indices" || pname == "vertex_index")) ||
                (is_strips && pname == "vertex_indices");
            if (index_list && roles.indices < 0) roles.indices = k;
        }

        if constexpr (std::is_same_v<Source, BinarySource>) {
            // Elements that are read past and hold no lists: one bounds check, one skip.
            bool all_scalar = true;
            size_t bytes = 0;
            for (const PlyProperty& p : element.properties) {
                all_scalar = all_scalar && !p.list;
                bytes += type_size(p.type);
            }
            if (!is_vertex && roles.indices < 0 && all_scalar) {
                if (bytes > 0 && !src.skip(element.count, bytes))
                    src.error("truncated binary PLY: file ends in element '" + element.name + "'");
                continue;
            }
        }
        if (element.properties.empty()) continue;

        if (is_vertex)
            mesh.V.reserve(safe_reserve(element.count, src.max_items(PlyType::Int8),
                                        element.properties.size()));
        for (std::int64_t r = 0; r < element.count; ++r) {
            double xyz[3] = {0, 0, 0};
            for (int k = 0; k < static_cast<int>(element.properties.size()); ++k) {
                const PlyProperty& prop = element.properties[k];
                if (!prop.list) {
                    const double v = src.value(prop.type, ename);
                    if (k == roles.x) xyz[0] = v;
                    if (k == roles.y) xyz[1] = v;
                    if (k == roles.z) xyz[2] = v;
                    continue;
                }
                const double count = src.value(prop.count_type, ename);
                if (!(count >= 0) || count != std::floor(count))
                    src.error("bad list length " + format_number(count) + " in element '" +
                              element.name + "'");
                if (count > static_cast<double>(src.max_items(prop.type)))
                    src.error("truncated PLY: a list of " + format_number(count) +
                              " items in element '" + element.name + "' runs past the end");
                const auto n = static_cast<std::int64_t>(count);
                if (k != roles.indices) {
                    for (std::int64_t i = 0; i < n; ++i) src.value(prop.type, ename);
                    continue;
                }
                if (is_face && n < 3)
                    src.error("face " + std::to_string(r) + " with " + std::to_string(n) +
                              " corners (needs at least 3)");
                list.clear();
                for (std::int64_t i = 0; i < n; ++i) {
                    const double v = src.value(prop.type, ename);
                    if (is_strips && v == -1.0) {
                        list.push_back(-1);
                        continue;
                    }
                    if (!(v >= 0 && v < static_cast<double>(nv)) || v != std::floor(v))
                        src.error("vertex index " + format_number(v) + " in element '" +
                                  element.name + "' out of range (" + std::to_string(nv) +
                                  " vertices)");
                    list.push_back(static_cast<int>(v));
                }
                if (is_face) {
                    polygons.corners.insert(polygons.corners.end(), list.begin(), list.end());
                    polygons.close();
                    continue;
                }
                append_strips(list, polygons);
            }
            if (is_vertex) {
                const Vec3 p(xyz[0], xyz[1], xyz[2]);
                if (!p.allFinite())
                    src.error("vertex " + std::to_string(r) + " has a non-finite coordinate");
                mesh.V.push_back(p);
            }
        }
    }
}

}  // namespace

TriMesh read_ply(std::string_view bytes, const std::string& name, ReadStats* stats) {
    LineScanner lines(skip_bom(bytes));
    std::string_view line;
    if (!lines.next(line) || trim(line) != "ply")
        fail_at(name, 1, "not a PLY file (the first line must be 'ply')");

    std::optional<Encoding> encoding;
    std::vector<PlyElement> elements;
    bool ended = false;
    while (!ended && lines.next(line)) {
        const int ln = lines.line();
        std::string_view rest = line;
        const std::string_view keyword = next_token(rest);
        if (keyword.empty() || keyword == "comment" || keyword == "obj_info") continue;
        if (keyword == "end_header") {
            ended = true;
        } else if (keyword == "format") {
            const std::string_view enc = next_token(rest);
            if (enc == "ascii")
                encoding = Encoding::Ascii;
            else if (enc == "binary_little_endian")
                encoding = Encoding::LittleEndian;
            else if (enc == "binary_big_endian")
                encoding = Encoding::BigEndian;
            else
                fail_at(name, ln, "unknown PLY format " + quote(enc));
        } else if (keyword == "element") {
            PlyElement e;
            e.name = std::string(next_token(rest));
            e.line = ln;
            const std::string_view count = next_token(rest);
            if (e.name.empty() || !parse_int(count, e.count) || e.count < 0 ||
                e.count > std::numeric_limits<int>::max())
                fail_at(name, ln, "bad element line (expected 'element <name> <count>')");
            for (const PlyElement& other : elements)
                if (e.name == "vertex" && other.name == "vertex")
                    fail_at(name, ln, "a second 'vertex' element");
            elements.push_back(std::move(e));
        } else if (keyword == "property") {
            if (elements.empty()) fail_at(name, ln, "property before any element");
            PlyProperty p;
            std::string_view type = next_token(rest);
            if (type == "list") {
                p.list = true;
                const std::string_view ct = next_token(rest);
                const auto count_type = parse_type(ct);
                if (!count_type || !is_integer_type(*count_type))
                    fail_at(name, ln, "bad list count type " + quote(ct));
                p.count_type = *count_type;
                type = next_token(rest);
            }
            const auto t = parse_type(type);
            if (!t) fail_at(name, ln, "unknown property type " + quote(type));
            p.type = *t;
            p.name = std::string(next_token(rest));
            if (p.name.empty()) fail_at(name, ln, "property without a name");
            elements.back().properties.push_back(std::move(p));
        } else {
            fail_at(name, ln, "unknown header line starting with " + quote(keyword));
        }
    }
    if (!ended) fail(name, "the PLY header has no end_header line");
    if (!encoding) fail(name, "the PLY header has no format line");

    std::int64_t nv = 0;
    for (const PlyElement& e : elements) {
        const bool is_vertex = e.name == "vertex";
        for (const PlyProperty& p : e.properties) {
            if (is_vertex && (p.name == "x" || p.name == "y" || p.name == "z") && p.list)
                fail_at(name, e.line, "vertex property '" + p.name + "' is a list");
            const bool index_list =
                (e.name == "face" && (p.name == "vertex_indices" || p.name == "vertex_index")) ||
                (e.name == "tristrips" && p.name == "vertex_indices");
            if (index_list && (!p.list || !is_integer_type(p.type)))
                fail_at(name, e.line,
                        "'" + e.name + "' property '" + p.name + "' must be a list of integers");
        }
        if (is_vertex) {
            nv = e.count;
            for (const char* axis : {"x", "y", "z"}) {
                bool found = false;
                for (const PlyProperty& p : e.properties) found = found || p.name == axis;
                if (!found)
                    fail_at(name, e.line,
                            std::string("vertex element has no '") + axis + "' property");
            }
        }
    }

    MeshBuilder builder;
    builder.stats.format = MeshFormat::Ply;
    builder.stats.binary = *encoding != Encoding::Ascii;
    Polygons polygons;
    if (*encoding == Encoding::Ascii) {
        AsciiSource src(lines.rest(), lines.line() + 1, name);
        read_body(src, elements, nv, builder.mesh, polygons);
    } else {
        BinarySource src(lines.rest(), *encoding == Encoding::BigEndian, name);
        read_body(src, elements, nv, builder.mesh, polygons);
    }
    size_t start = 0;
    for (size_t end : polygons.ends) {
        builder.add_polygon(std::span<const int>(polygons.corners.data() + start, end - start));
        start = end;
    }
    return builder.finish(name, stats);
}

}  // namespace papercraft::io_detail
