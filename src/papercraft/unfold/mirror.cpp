// Loop reversal: the new loop's point k is the reflection of the old point (n − k) mod n, so
// point 0 stays point 0 and a piece over old points b … b+c−1 covers new points
// (n − b − c + 1) … (n − b), running the other way.
#include "papercraft/unfold/mirror.hpp"

#include <algorithm>
#include <map>

#include "papercraft/core/error.hpp"
#include "papercraft/seams/mirror.hpp"

namespace papercraft {

void mirror_unfold(UnfoldResult& result, const SeamGraph& graph, const SymmetryPlane& plane,
                   const std::vector<int>& part_mirror, const std::vector<int>& seam_mirror,
                   const std::vector<bool>& primary) {
    const int np = static_cast<int>(result.parts.size());
    PAPERCRAFT_ASSERT(static_cast<int>(part_mirror.size()) == np, "mirror_unfold: one mirror per part");
    std::vector<bool> replaced(np, false);
    for (int p = 0; p < np; ++p) {
        const int q = part_mirror[p];
        if (q == p || primary[p]) continue;
        PAPERCRAFT_ASSERT(primary[q], "mirror_unfold: the twin of a mirrored part must be primary");
        const FlatPart& src = result.parts[q];
        FlatPart fp = src;
        fp.part = p;
        for (auto& loop : fp.loops) {
            const size_t n = loop.size();
            std::vector<Vec2> out(n);
            for (size_t k = 0; k < n; ++k) {
                const Vec2& x = loop[(n - k) % n];
                out[k] = Vec2(-x.x(), x.y());
            }
            loop = std::move(out);
        }
        for (FlatSeamPiece& piece : fp.pieces) {
            const int n = static_cast<int>(fp.loops[piece.loop].size());
            piece.begin = ((n - piece.begin - piece.count + 1) % n + n) % n;
            if (piece.seam >= 0) {
                const bool flip = mirror_reverses(graph, part_mirror, seam_mirror, piece.seam);
                piece.seam = seam_mirror[piece.seam];
                piece.reversed = !piece.reversed != flip;
            } else {
                piece.reversed = !piece.reversed;
            }
        }
        result.parts[p] = std::move(fp);
        replaced[p] = true;
    }

    // Paper model: per part, its own triangles or its twin's reflected.
    const PaperModel old = std::move(result.model);
    PaperModel& model = result.model;
    model = PaperModel{};
    model.max_edge_change = old.max_edge_change;
    std::vector<std::vector<int>> faces_of(np);
    for (int f = 0; f < old.mesh.num_faces(); ++f) faces_of[old.face_part[f]].push_back(f);
    for (int p = 0; p < np; ++p) {
        const bool mirror = replaced[p];
        const int src = mirror ? part_mirror[p] : p;
        std::map<int, int> local;
        for (int f : faces_of[src]) {
            Face t = old.mesh.F[f];
            for (int& v : t) {
                auto [it, fresh] = local.emplace(v, model.mesh.num_vertices());
                if (fresh) {
                    const Vec3& x = old.mesh.V[v];
                    const Vec2& u = old.flat_vertices[v];
                    model.mesh.V.push_back(mirror ? plane.reflect(x) : x);
                    model.flat_vertices.push_back(mirror ? Vec2(-u.x(), u.y()) : u);
                }
                v = it->second;
            }
            if (mirror) std::swap(t[1], t[2]);
            model.mesh.F.push_back(t);
            model.face_part.push_back(p);
        }
    }

    tally_flat_parts(result, graph);
}

}  // namespace papercraft
