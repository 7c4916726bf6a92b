// STL, ASCII and binary. STL stores every triangle with its own three corner positions; the
// reader welds corners whose coordinates are bit-identical (after mapping -0 to +0), in
// first-seen order, so the mesh is indexed. Tolerance welding is repair()'s job.
//
// Binary or ASCII: many binary files start their 80-byte header with "solid" (the shared
// plate_holes.STL does), so the test is the size: a file of exactly 84 + 50·n bytes, n being
// the triangle count at byte 80, is binary, unless it starts with "solid" and the word
// "vertex" follows within 1 KB after byte 84 (an ASCII file of an unlucky size). Otherwise a
// file starting with "solid" is ASCII (and, should that fail to parse, binary with trailing
// bytes if it is long enough); any other file is binary and must hold its n triangles.
#include <array>
#include <bit>
#include <cmath>
#include <limits>
#include <unordered_map>

#include "papercraft/core/error.hpp"
#include "papercraft/io/detail/parse.hpp"

namespace papercraft::io_detail {

namespace {

bool iequals(std::string_view a, std::string_view b) {
    if (a.size() != b.size()) return false;
    for (size_t i = 0; i < a.size(); ++i) {
        char c = a[i];
        if (c >= 'A' && c <= 'Z') c = static_cast<char>(c - 'A' + 'a');
        if (c != b[i]) return false;
    }
    return true;
}

/// Exact welding: one vertex per distinct position, numbered in first-seen order.
class Welder {
  public:
    explicit Welder(TriMesh& mesh, size_t expected) : mesh_(mesh) { index_.reserve(expected); }

    int add(const Vec3& p) {
        const Key key{std::bit_cast<std::uint64_t>(p.x() + 0.0),
                      std::bit_cast<std::uint64_t>(p.y() + 0.0),
                      std::bit_cast<std::uint64_t>(p.z() + 0.0)};
        const auto [it, inserted] = index_.try_emplace(key, mesh_.num_vertices());
        if (inserted) mesh_.V.push_back(p);
        return it->second;
    }

  private:
    using Key = std::array<std::uint64_t, 3>;
    struct Hash {
        size_t operator()(const Key& k) const {
            std::uint64_t h = 0x9e3779b97f4a7c15ULL;
            for (std::uint64_t v : k) {
                h ^= v + 0x9e3779b97f4a7c15ULL + (h << 6) + (h >> 2);
                h *= 0xff51afd7ed558ccdULL;
            }
            return static_cast<size_t>(h ^ (h >> 33));
        }
    };
    TriMesh& mesh_;
    std::unordered_map<Key, int, Hash> index_;
};

TriMesh read_binary(std::string_view bytes, const std::string& name, ReadStats* stats) {
    const auto* p = reinterpret_cast<const unsigned char*>(bytes.data());
    const std::uint32_t n = load<std::uint32_t>(p + 80, false);
    if (84 + 50 * static_cast<std::uint64_t>(n) > bytes.size())
        fail(name, "truncated binary STL: the header announces " + std::to_string(n) +
                       " triangles (" + std::to_string(84 + 50 * static_cast<std::uint64_t>(n)) +
                       " bytes) but the file has " + std::to_string(bytes.size()) + " bytes");
    if (n > std::numeric_limits<int>::max() / 3)
        fail(name, "binary STL with " + std::to_string(n) + " triangles is too large");
    MeshBuilder builder;
    builder.stats.format = MeshFormat::Stl;
    builder.stats.binary = true;
    builder.mesh.F.reserve(n);
    Welder welder(builder.mesh, n);
    for (std::uint32_t t = 0; t < n; ++t) {
        const unsigned char* q = p + 84 + 50 * static_cast<size_t>(t) + 12;  // skip the normal
        int corners[3];
        for (int k = 0; k < 3; ++k) {
            const Vec3 v(load<float>(q + 12 * k, false), load<float>(q + 12 * k + 4, false),
                         load<float>(q + 12 * k + 8, false));
            if (!v.allFinite())
                fail(name, "triangle " + std::to_string(t) + " has a non-finite coordinate");
            corners[k] = welder.add(v);
        }
        builder.add_polygon(corners);
    }
    return builder.finish(name, stats);
}

TriMesh read_ascii(std::string_view text, const std::string& name, ReadStats* stats) {
    MeshBuilder builder;
    builder.stats.format = MeshFormat::Stl;
    Welder welder(builder.mesh, 0);
    TokenScanner tokens(text);
    auto expect = [&](std::string_view word) {
        const std::string_view t = tokens.next();
        if (!iequals(t, word))
            fail_at(name, tokens.line(),
                    "expected '" + std::string(word) + "', found " +
                        (t.empty() ? std::string("the end of the file") : quote(t)));
    };
    expect("solid");
    tokens.skip_line();  // the solid's name
    bool in_solid = true;
    std::vector<int> corners;
    for (std::string_view t = tokens.next(); !t.empty(); t = tokens.next()) {
        if (!in_solid) {
            if (!iequals(t, "solid"))
                fail_at(name, tokens.line(),
                        "expected 'solid' after 'endsolid', found " + quote(t));
            tokens.skip_line();
            in_solid = true;
            continue;
        }
        if (iequals(t, "endsolid")) {
            tokens.skip_line();
            in_solid = false;
            continue;
        }
        if (!iequals(t, "facet"))
            fail_at(name, tokens.line(), "expected 'facet' or 'endsolid', found " + quote(t));
        const int facet_line = tokens.line();
        expect("normal");
        for (int k = 0; k < 3; ++k) tokens.next();  // the stored normal is not used
        expect("outer");
        expect("loop");
        corners.clear();
        for (t = tokens.next(); !iequals(t, "endloop"); t = tokens.next()) {
            if (!iequals(t, "vertex"))
                fail_at(name, tokens.line(),
                        "expected 'vertex' or 'endloop', found " +
                            (t.empty() ? std::string("the end of the file") : quote(t)));
            double c[3];
            for (double& x : c) {
                const std::string_view token = tokens.next();
                if (!parse_double(token, x))
                    fail_at(name, tokens.line(), "bad coordinate " + quote(token));
                if (!std::isfinite(x))
                    fail_at(name, tokens.line(), "coordinate " + quote(token) + " is not finite");
            }
            corners.push_back(welder.add(Vec3(c[0], c[1], c[2])));
        }
        expect("endfacet");
        if (corners.size() < 3)
            fail_at(
                name, facet_line,
                "facet with " + std::to_string(corners.size()) + " vertices (needs at least 3)");
        builder.add_polygon(corners);
    }
    return builder.finish(name, stats);
}

bool starts_with_solid(std::string_view bytes) {
    size_t i = 0;
    while (i < bytes.size() && (is_space(bytes[i]) || bytes[i] == '\n')) ++i;
    return iequals(bytes.substr(i, 5), "solid");
}

/// True if an ASCII STL keyword follows the 84 bytes a binary header would take: an ASCII
/// file whose size happens to be 84 + 50·n is still read as ASCII.
bool ascii_after_header(std::string_view bytes) {
    const std::string_view window = bytes.substr(84, 1024);
    for (size_t i = 0; i + 6 <= window.size(); ++i)
        if (iequals(window.substr(i, 6), "vertex")) return true;
    return false;
}

}  // namespace

TriMesh read_stl(std::string_view bytes, const std::string& name, ReadStats* stats) {
    const bool long_enough = bytes.size() >= 84;
    const std::uint64_t binary_size =
        long_enough
            ? 84 + 50 * static_cast<std::uint64_t>(load<std::uint32_t>(
                            reinterpret_cast<const unsigned char*>(bytes.data()) + 80, false))
            : 0;
    const bool solid = starts_with_solid(skip_bom(bytes));
    if (long_enough && binary_size == bytes.size() && !(solid && ascii_after_header(bytes)))
        return read_binary(bytes, name, stats);
    if (solid) {
        try {
            return read_ascii(skip_bom(bytes), name, stats);
        } catch (const InvalidInputError&) {
            if (long_enough && binary_size <= bytes.size()) return read_binary(bytes, name, stats);
            throw;
        }
    }
    if (!long_enough)
        fail(name, "not an STL file: too short for binary STL (" + std::to_string(bytes.size()) +
                       " bytes) and does not start with 'solid'");
    return read_binary(bytes, name, stats);
}

}  // namespace papercraft::io_detail
