// Wavefront OBJ: only `v` and `f` lines matter. Everything after '#' is a comment; a line
// ending in '\' continues on the next one. Face corners are `v`, `v/vt`, `v//vn` or `v/vt/vn`;
// only the position index is used. Positive indices count from 1, negative ones back from the
// last vertex defined so far; a face may only use vertices defined above it (this is what the
// format's relative indices assume and what every exporter writes).
#include <cmath>
#include <limits>
#include <string>

#include "papercraft/io/detail/parse.hpp"

namespace papercraft::io_detail {

namespace {

/// The position index at the front of a corner token such as "12/3/4" or "-1//2".
bool parse_corner(std::string_view token, std::int64_t& index) {
    const size_t slash = token.find('/');
    return parse_int(token.substr(0, slash), index);
}

}  // namespace

TriMesh read_obj(std::string_view bytes, const std::string& name, ReadStats* stats) {
    MeshBuilder builder;
    builder.stats.format = MeshFormat::Obj;
    TriMesh& mesh = builder.mesh;
    LineScanner lines(skip_bom(bytes));
    std::string joined;  // a line with continuations, rarely used
    std::vector<int> corners;
    std::string_view raw;
    while (lines.next(raw)) {
        const int line_no = lines.line();
        std::string_view line = strip_comment(raw);
        if (!line.empty() && line.back() == '\\') {
            joined.assign(line.substr(0, line.size() - 1));
            std::string_view more;
            bool continues = true;
            while (continues && lines.next(more)) {
                more = strip_comment(more);
                continues = !more.empty() && more.back() == '\\';
                joined += ' ';
                joined.append(continues ? more.substr(0, more.size() - 1) : more);
            }
            line = joined;
        }

        std::string_view rest = line;
        const std::string_view keyword = next_token(rest);
        if (keyword == "v") {
            double xyz[3];
            for (double& x : xyz) {
                const std::string_view token = next_token(rest);
                if (token.empty()) fail_at(name, line_no, "vertex with fewer than 3 coordinates");
                if (!parse_double(token, x))
                    fail_at(name, line_no, "bad coordinate " + quote(token));
                if (!std::isfinite(x))
                    fail_at(name, line_no, "coordinate " + quote(token) + " is not finite");
            }
            if (mesh.V.size() >= static_cast<size_t>(std::numeric_limits<int>::max()))
                fail_at(name, line_no, "too many vertices");
            mesh.V.emplace_back(xyz[0], xyz[1], xyz[2]);
        } else if (keyword == "f" || keyword == "fo") {
            corners.clear();
            const auto nv = static_cast<std::int64_t>(mesh.V.size());
            for (std::string_view token = next_token(rest); !token.empty();
                 token = next_token(rest)) {
                std::int64_t index = 0;
                if (!parse_corner(token, index))
                    fail_at(name, line_no, "bad face corner " + quote(token));
                const std::int64_t resolved = index < 0 ? nv + index : index - 1;
                if (index == 0) fail_at(name, line_no, "vertex index 0 (OBJ indices start at 1)");
                if (resolved < 0 || resolved >= nv)
                    fail_at(name, line_no,
                            "vertex index " + std::to_string(index) + " out of range (" +
                                std::to_string(nv) + " vertices defined above this line)");
                corners.push_back(static_cast<int>(resolved));
            }
            if (corners.size() < 3)
                fail_at(
                    name, line_no,
                    "face with " + std::to_string(corners.size()) + " corners (needs at least 3)");
            builder.add_polygon(corners);
        }
        // vt vn vp mtllib usemtl o g s l p and anything unknown: ignored.
    }
    return builder.finish(name, stats);
}

}  // namespace papercraft::io_detail
