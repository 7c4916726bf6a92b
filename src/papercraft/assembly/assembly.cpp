// The assembly order: a greedy growth over the part adjacency graph.
//
// Why greedy by glued length: a part held by a long seam to what is built is held firmly and
// positioned without guessing, so the next part is the candidate with the longest seam length
// shared with the built parts (summed over its seams with them). Ties go to the larger part (it
// gives the following parts more to hold on to), then to the lower id, so that the order is the
// same on every run and every machine (no hashing, no threads, exact comparisons).
//
// Two kinds of candidates are held back while any other candidate remains:
// - closing parts: two or more built neighbours and no unbuilt one. Gluing one means fitting it
//   into a gap along several seams at once, the hardest step; leaving them for last keeps the
//   model open (a hand fits inside to press the seams) as long as possible. A part with a single
//   neighbour (a cap, a leaf) is not closing: it goes on when its seam is the longest.
// - small parts (under `small_part` of the total area): fiddly, and they give little to hold.
// Holding back never strands a part: it only reorders candidates that are already glueable.
//
// The start: among the parts of the piece with at least half the largest part's area, the one
// whose centroid is nearest the piece's area-weighted centroid — a large part in the middle,
// which the rest grows around. Several connected pieces (separate shells, or parts without a
// glued seam) are built one after the other, the piece holding the largest remaining part first.
#include "papercraft/assembly/assembly.hpp"

#include <algorithm>
#include <cmath>
#include <map>
#include <string>

#include "papercraft/core/error.hpp"

namespace papercraft {

void AssemblyOptions::validate() const {
    if (!(small_part >= 0.0 && small_part < 1.0))
        throw InvalidOptionError("assembly: small_part must be in [0, 1)");
}

int AssemblyOrder::step_of(int part) const {
    return part >= 0 && part < static_cast<int>(step_by_id.size()) ? step_by_id[part] : 0;
}

AssemblyOrder plan_assembly(const AssemblyInput& in, const AssemblyOptions& options) {
    options.validate();
    const int n = static_cast<int>(in.parts.size());
    std::map<int, int> index;  // part id → index in in.parts
    double total_area = 0.0;
    for (int i = 0; i < n; ++i) {
        const AssemblyPart& p = in.parts[i];
        if (p.id < 0) throw InvalidInputError("assembly: negative part id");
        if (!index.emplace(p.id, i).second)
            throw InvalidInputError("assembly: duplicate part id " + std::to_string(p.id));
        if (!(p.area >= 0.0) || !p.centroid.allFinite())
            throw InvalidInputError("assembly: part " + std::to_string(p.id) +
                                    " has a negative or non-finite area or centroid");
        total_area += p.area;
    }
    // Adjacency: per part, neighbour index → (shared length, seam ids).
    struct Link {
        double length = 0.0;
        std::vector<int> seams;
    };
    std::vector<std::map<int, Link>> adj(n);
    for (const AssemblySeam& s : in.seams) {
        const auto a = index.find(s.part_a);
        if (a == index.end())
            throw InvalidInputError("assembly: seam " + std::to_string(s.id) +
                                    " names unknown part " + std::to_string(s.part_a));
        if (!(s.length >= 0.0))
            throw InvalidInputError("assembly: seam " + std::to_string(s.id) +
                                    " has a negative length");
        if (s.part_b < 0 || s.part_b == s.part_a) continue;
        const auto b = index.find(s.part_b);
        if (b == index.end())
            throw InvalidInputError("assembly: seam " + std::to_string(s.id) +
                                    " names unknown part " + std::to_string(s.part_b));
        for (const auto& [u, v] :
             {std::pair{a->second, b->second}, std::pair{b->second, a->second}}) {
            Link& l = adj[u][v];
            l.length += s.length;
            l.seams.push_back(s.id);
        }
    }
    for (auto& m : adj)
        for (auto& [v, l] : m) std::sort(l.seams.begin(), l.seams.end());

    AssemblyOrder out;
    int max_id = -1;
    for (const AssemblyPart& p : in.parts) max_id = std::max(max_id, p.id);
    out.step_by_id.assign(max_id + 1, 0);
    std::vector<char> built(n, 0);
    std::vector<double> glued(n, 0.0);  // length shared with built parts
    std::vector<int> built_neighbors(n, 0);
    int done = 0;

    auto small = [&](int i) { return in.parts[i].area < options.small_part * total_area; };
    auto closes = [&](int i) {
        return built_neighbors[i] >= 2 && built_neighbors[i] == static_cast<int>(adj[i].size());
    };
    auto add = [&](int i, bool starts) {
        AssemblyStep st;
        st.step = done + 1;
        st.part = in.parts[i].id;
        st.starts_piece = starts;
        st.closes = !starts && closes(i);
        for (const auto& [v, l] : adj[i])
            if (built[v]) {
                st.glue_to.push_back(in.parts[v].id);
                st.seams.insert(st.seams.end(), l.seams.begin(), l.seams.end());
                st.glued_length += l.length;
            }
        std::sort(st.glue_to.begin(), st.glue_to.end());
        std::sort(st.seams.begin(), st.seams.end());
        built[i] = 1;
        ++done;
        out.step_by_id[st.part] = st.step;
        out.steps.push_back(std::move(st));
        for (const auto& [v, l] : adj[i]) {
            glued[v] += l.length;
            ++built_neighbors[v];
        }
    };

    while (done < n) {
        // A new piece: the one holding the largest unbuilt part (lower id on ties).
        int seed = -1;
        for (int i = 0; i < n; ++i)
            if (!built[i] &&
                (seed < 0 || in.parts[i].area > in.parts[seed].area ||
                 (in.parts[i].area == in.parts[seed].area && in.parts[i].id < in.parts[seed].id)))
                seed = i;
        std::vector<int> piece = {seed};
        std::vector<char> in_piece(n, 0);
        in_piece[seed] = 1;
        for (size_t k = 0; k < piece.size(); ++k)
            for (const auto& [v, l] : adj[piece[k]])
                if (!built[v] && !in_piece[v]) {
                    in_piece[v] = 1;
                    piece.push_back(v);
                }
        double area = 0.0;
        Vec3 center = Vec3::Zero();
        for (int i : piece) {
            area += in.parts[i].area;
            center += in.parts[i].area * in.parts[i].centroid;
        }
        if (area > 0.0) {
            center /= area;
        } else {
            for (int i : piece) center += in.parts[i].centroid;
            center /= static_cast<double>(piece.size());
        }
        int start = -1;
        double best_d = 0.0;
        for (int i : piece) {
            if (in.parts[i].area < 0.5 * in.parts[seed].area) continue;
            const double d = (in.parts[i].centroid - center).squaredNorm();
            if (start < 0 || d < best_d ||
                (d == best_d && (in.parts[i].area > in.parts[start].area ||
                                 (in.parts[i].area == in.parts[start].area &&
                                  in.parts[i].id < in.parts[start].id)))) {
                start = i;
                best_d = d;
            }
        }
        add(start, true);
        ++out.pieces;

        // Grow over the piece.
        for (;;) {
            int next = -1;
            bool next_held = false;
            for (int i : piece) {
                if (built[i] || built_neighbors[i] == 0) continue;  // not glueable yet
                const bool held = closes(i) || small(i);
                bool better = false;
                if (next < 0 || held != next_held) {
                    better = next < 0 || !held;
                } else if (glued[i] != glued[next]) {
                    better = glued[i] > glued[next];
                } else if (in.parts[i].area != in.parts[next].area) {
                    better = in.parts[i].area > in.parts[next].area;
                } else {
                    better = in.parts[i].id < in.parts[next].id;
                }
                if (better) {
                    next = i;
                    next_held = held;
                }
            }
            if (next < 0) break;
            add(next, false);
        }
    }
    return out;
}

}  // namespace papercraft
