#include "papercraft/layout/from_unfold.hpp"

namespace papercraft {

LayoutInput layout_input_from(const UnfoldResult& unfolded, const SeamGraph& graph) {
    LayoutInput in;
    in.seams.reserve(graph.seams.size());
    for (size_t s = 0; s < graph.seams.size(); ++s)
        in.seams.push_back({.id = static_cast<int>(s),
                            .part_a = graph.seams[s].part_a,
                            .part_b = graph.seams[s].part_b});
    in.parts.reserve(unfolded.parts.size());
    for (const FlatPart& fp : unfolded.parts) {
        // A part whose every loop collapsed has nothing to print; unfold counts it
        // (UnfoldResult::empty_parts) and the report says so.
        if (fp.loops.empty()) continue;
        FlatOutline out;
        out.id = fp.part;
        out.loops = fp.loops;
        out.pieces.reserve(fp.pieces.size());
        for (const FlatSeamPiece& p : fp.pieces) {
            OutlinePiece q;
            q.seam = p.seam;
            q.loop = p.loop;
            q.begin = p.begin;
            q.count = p.count;
            q.reversed = p.reversed;
            q.cut_twin = p.cut_twin;
            if (p.seam < 0) {
                q.neighbor = p.cut_twin < 0 ? -1 : fp.part;  // a free edge has no neighbour
            } else {
                const Seam& s = graph.seams[p.seam];
                q.neighbor = s.part_b < 0 ? -1 : (s.part_a == fp.part ? s.part_b : s.part_a);
            }
            out.pieces.push_back(q);
        }
        in.parts.push_back(std::move(out));
    }
    return in;
}

}  // namespace papercraft
