// Mesh repair, in this order:
//  1. Check the input (indices in range, finite positions); L = longest bounding-box side.
//  2. Weld: vertices with equal positions first (by sorting), then vertices within
//     weld_tolerance·L. The tolerance weld is greedy in vertex order over a uniform grid
//     (cells of twice the tolerance, 8 searched per vertex): each vertex joins the nearest
//     earlier representative within the tolerance or becomes a representative itself, so
//     clusters never chain further than the tolerance and hash order cannot matter. Only
//     vertices some face uses take part; the others are unreferenced.
//  3. Drop faces with a repeated vertex or an area below degenerate_area·L², then duplicate
//     faces (same vertex set, either winding; the first one is kept), then unused vertices.
//  4. Orient: breadth-first search over faces through edges shared by exactly two faces,
//     flipping a face when its neighbour says so. Edges with three or more faces are never
//     crossed; an edge whose two faces cannot agree (a Möbius-like twist) is cut.
//  5. Split vertices: the corners around a vertex are grouped into fans joined through the
//     edges kept in step 4 (a union-find over face corners); every fan after the first gets
//     its own copy of the vertex. Cut edges thereby come apart, bow-ties separate, and a cut
//     edge whose two faces end up sharing both endpoint copies is consistently oriented (the
//     two ends of one fan around a vertex always are), so the result is an oriented manifold.
//  6. Each component then takes, as a whole, the orientation with positive signed volume if
//     it has no border (outward normals), else that of the majority of its input faces.
// Sorting replaces hashing wherever an order could leak into the output.
#include "papercraft/preprocess/repair.hpp"

#include <algorithm>
#include <array>
#include <cmath>
#include <cstdint>
#include <numeric>
#include <string>

#include "papercraft/core/error.hpp"
#include "papercraft/core/geometry.hpp"
#include "papercraft/core/topology.hpp"

namespace papercraft {

void RepairOptions::validate() const {
    if (!(weld_tolerance >= 0.0 && weld_tolerance <= 1e-2))
        throw InvalidOptionError("repair: weld_tolerance must be in [0, 1e-2], got " +
                                 std::to_string(weld_tolerance));
    if (!(degenerate_area >= 0.0 && degenerate_area <= 1e-6))
        throw InvalidOptionError("repair: degenerate_area must be in [0, 1e-6], got " +
                                 std::to_string(degenerate_area));
}

namespace {

/// Union-find with path halving; the smaller id becomes the root, so roots are deterministic.
class DisjointSets {
  public:
    explicit DisjointSets(size_t n) : parent_(n) { std::iota(parent_.begin(), parent_.end(), 0); }
    int find(int x) {
        while (parent_[x] != x) x = parent_[x] = parent_[parent_[x]];
        return x;
    }
    void unite(int a, int b) {
        a = find(a);
        b = find(b);
        if (a != b) parent_[std::max(a, b)] = std::min(a, b);
    }

  private:
    std::vector<int> parent_;
};

/// Open-addressing hash table from a grid cell to the first vertex in it (the others follow
/// through a per-vertex "next" array). Only looked up, never iterated, so the hash order cannot
/// reach the output.
class CellTable {
  public:
    using Key = std::array<std::int64_t, 3>;

    explicit CellTable(size_t expected) {
        size_t capacity = 16;
        while (capacity < 2 * expected) capacity *= 2;
        keys_.resize(capacity);
        heads_.assign(capacity, -1);
        used_.assign(capacity, 0);
    }
    /// First vertex in cell `k`, or -1.
    int head(const Key& k) const {
        for (size_t i = hash(k);; i = (i + 1) & (keys_.size() - 1)) {
            if (!used_[i]) return -1;
            if (keys_[i] == k) return heads_[i];
        }
    }
    /// The head entry of cell `k`, created (-1) if missing. At most `expected` cells.
    int& head_slot(const Key& k) {
        size_t i = hash(k);
        while (used_[i] && keys_[i] != k) i = (i + 1) & (keys_.size() - 1);
        if (!used_[i]) {
            used_[i] = 1;
            keys_[i] = k;
        }
        return heads_[i];
    }

  private:
    size_t hash(const Key& k) const {
        std::uint64_t h = static_cast<std::uint64_t>(k[0]) * 0x9e3779b97f4a7c15ULL;
        h ^= static_cast<std::uint64_t>(k[1]) * 0xc2b2ae3d27d4eb4fULL + (h >> 29);
        h ^= static_cast<std::uint64_t>(k[2]) * 0x165667b19e3779f9ULL + (h >> 31);
        h ^= h >> 32;
        return static_cast<size_t>(h) & (keys_.size() - 1);
    }
    std::vector<Key> keys_;
    std::vector<int> heads_;
    std::vector<char> used_;
};

/// Maps every used vertex to its representative: exact duplicates, then the tolerance weld.
std::vector<int> weld(const TriMesh& mesh, const std::vector<char>& used, const BoundingBox& box,
                      double tolerance, RepairCounts& counts) {
    const int nv = mesh.num_vertices();
    std::vector<int> rep(nv, -1);
    std::vector<int> order;
    for (int v = 0; v < nv; ++v)
        if (used[v]) order.push_back(v);
    std::sort(order.begin(), order.end(), [&](int a, int b) {
        const Vec3 &p = mesh.V[a], &q = mesh.V[b];
        if (p.x() != q.x()) return p.x() < q.x();
        if (p.y() != q.y()) return p.y() < q.y();
        if (p.z() != q.z()) return p.z() < q.z();
        return a < b;
    });
    for (size_t i = 0; i < order.size(); ++i) {
        const int v = order[i];
        if (i > 0 && mesh.V[v] == mesh.V[order[i - 1]]) {
            rep[v] = rep[order[i - 1]];
            ++counts["merged_vertices_exact"];
        } else {
            rep[v] = v;
        }
    }
    if (!(tolerance > 0.0)) return rep;

    // Cells of twice the tolerance: a point within the tolerance of p lies in p's cell or in
    // the neighbour on the side of the nearer cell face, per axis, so 8 cells are searched.
    // At least 1e-15·L so that cell coordinates stay far inside int64.
    const double cell = std::max(2.0 * tolerance, 1e-15 * box.longest_side());
    CellTable cells(order.size());
    std::vector<int> next_in_cell(nv, -1);
    const double tol2 = tolerance * tolerance;
    std::vector<int> target(nv, -1);
    for (int v = 0; v < nv; ++v) {
        if (!used[v] || rep[v] != v) continue;
        const Vec3 rel = (mesh.V[v] - box.min) / cell;
        const Vec3 base = rel.array().floor();
        const CellTable::Key key{static_cast<std::int64_t>(base.x()),
                                 static_cast<std::int64_t>(base.y()),
                                 static_cast<std::int64_t>(base.z())};
        int step[3];
        for (int a = 0; a < 3; ++a) step[a] = rel[a] - base[a] < 0.5 ? -1 : 1;
        int best = -1;  // nearest representative within the tolerance, smallest id on ties
        double best_d2 = 0.0;
        for (int corner = 0; corner < 8; ++corner) {
            const CellTable::Key k{key[0] + ((corner & 1) ? step[0] : 0),
                                   key[1] + ((corner & 2) ? step[1] : 0),
                                   key[2] + ((corner & 4) ? step[2] : 0)};
            for (int r = cells.head(k); r >= 0; r = next_in_cell[r]) {
                const double d2 = (mesh.V[r] - mesh.V[v]).squaredNorm();
                if (d2 <= tol2 && (best < 0 || d2 < best_d2 || (d2 == best_d2 && r < best))) {
                    best = r;
                    best_d2 = d2;
                }
            }
        }
        if (best >= 0) {
            target[v] = best;
            ++counts["merged_vertices_tolerance"];
        } else {
            target[v] = v;
            int& head = cells.head_slot(key);
            next_in_cell[v] = head;
            head = v;
        }
    }
    for (int v = 0; v < nv; ++v)
        if (used[v]) rep[v] = target[rep[v]];
    return rep;
}

struct EdgeSlots {
    std::vector<int> mate;   // #3F: the other slot of a two-face edge, or -1
    std::vector<char> same;  // #3F: the mate traverses the edge in the same direction
    std::vector<char> cut;   // #3F: the edge is not crossed (≥ 3 faces, or cut in orientation)
    int nonmanifold = 0;
};

EdgeSlots find_edges(const std::vector<Face>& F) {
    const size_t ns = 3 * F.size();
    std::vector<std::pair<std::uint64_t, int>> keys(ns);
    for (size_t f = 0; f < F.size(); ++f)
        for (int i = 0; i < 3; ++i) {
            const auto a = static_cast<std::uint32_t>(F[f][i]);
            const auto b = static_cast<std::uint32_t>(F[f][(i + 1) % 3]);
            keys[3 * f + i] = {(std::uint64_t{std::min(a, b)} << 32) | std::max(a, b),
                               static_cast<int>(3 * f + i)};
        }
    std::sort(keys.begin(), keys.end());
    EdgeSlots e;
    e.mate.assign(ns, -1);
    e.same.assign(ns, 0);
    e.cut.assign(ns, 0);
    for (size_t i = 0; i < ns;) {
        size_t j = i;
        while (j < ns && keys[j].first == keys[i].first) ++j;
        if (j - i == 2) {
            const int s = keys[i].second, m = keys[i + 1].second;
            e.mate[s] = m;
            e.mate[m] = s;
            e.same[s] = e.same[m] = F[s / 3][s % 3] == F[m / 3][m % 3];
        } else if (j - i > 2) {
            ++e.nonmanifold;
            for (size_t k = i; k < j; ++k) e.cut[keys[k].second] = 1;
        }
        i = j;
    }
    return e;
}

/// Corner (3f + k) of vertex v in face f.
int corner_of(const std::vector<Face>& F, int f, int v) {
    const Face& t = F[f];
    return 3 * f + (t[0] == v ? 0 : t[1] == v ? 1 : 2);
}

/// Joins, for every edge slot that `crossed` allows, the corners of its two endpoints in the
/// two faces of the edge.
template <class Crossed>
DisjointSets fans(const std::vector<Face>& F, const EdgeSlots& e, Crossed crossed) {
    DisjointSets sets(3 * F.size());
    for (size_t s = 0; s < e.mate.size(); ++s) {
        const int m = e.mate[s];
        if (m < static_cast<int>(s) || !crossed(static_cast<int>(s))) continue;
        const int f = static_cast<int>(s / 3), g = m / 3;
        for (int v : {F[f][s % 3], F[f][(s + 1) % 3]})
            sets.unite(corner_of(F, f, v), corner_of(F, g, v));
    }
    return sets;
}

}  // namespace

RepairedMesh repair(const TriMesh& input, const RepairOptions& options) {
    options.validate();
    const int nv = input.num_vertices();
    if (input.F.empty()) throw InvalidInputError("repair: the mesh has no faces");
    std::vector<char> used(nv, 0);
    for (int f = 0; f < input.num_faces(); ++f)
        for (int v : input.F[f]) {
            if (v < 0 || v >= nv)
                throw InvalidInputError("repair: face " + std::to_string(f) +
                                        " uses vertex index " + std::to_string(v) +
                                        ", out of range (" + std::to_string(nv) + " vertices)");
            used[v] = 1;
        }
    for (int v = 0; v < nv; ++v)
        if (used[v] && !input.V[v].allFinite())
            throw InvalidInputError("repair: vertex " + std::to_string(v) +
                                    " has a non-finite coordinate");
    const BoundingBox box = bounding_box(input);
    const double L = box.longest_side();
    if (!(L <= 1e100))
        throw InvalidInputError("repair: the model is too large (longest side " +
                                std::to_string(L) + ")");

    RepairedMesh out;
    RepairCounts& counts = out.repairs;
    for (const char* key : {"merged_vertices_exact", "merged_vertices_tolerance",
                            "degenerate_faces", "duplicate_faces", "unreferenced_vertices",
                            "flipped_faces", "nonmanifold_edges_cut", "nonmanifold_vertices_split"})
        counts[key] = 0;

    // Step 2: weld.
    const std::vector<int> rep = weld(input, used, box, options.weld_tolerance * L, counts);

    // Step 3: degenerate, duplicate, unreferenced.
    const double min_area = options.degenerate_area * L * L;
    std::vector<Face> faces;  // over input vertex ids
    faces.reserve(input.F.size());
    for (const Face& t : input.F) {
        const Face r{rep[t[0]], rep[t[1]], rep[t[2]]};
        const bool repeated = r[0] == r[1] || r[1] == r[2] || r[0] == r[2];
        const double area =
            repeated
                ? 0.0
                : 0.5 * (input.V[r[1]] - input.V[r[0]]).cross(input.V[r[2]] - input.V[r[0]]).norm();
        if (repeated || area < min_area) {
            ++counts["degenerate_faces"];
            continue;
        }
        faces.push_back(r);
    }
    {
        std::vector<std::pair<Face, int>> sorted(faces.size());
        for (size_t f = 0; f < faces.size(); ++f) {
            Face k = faces[f];
            std::sort(k.begin(), k.end());
            sorted[f] = {k, static_cast<int>(f)};
        }
        std::sort(sorted.begin(), sorted.end());
        std::vector<char> keep(faces.size(), 1);
        for (size_t i = 1; i < sorted.size(); ++i)
            if (sorted[i].first == sorted[i - 1].first) keep[sorted[i].second] = 0;
        size_t n = 0;
        for (size_t f = 0; f < faces.size(); ++f)
            if (keep[f]) faces[n++] = faces[f];
        counts["duplicate_faces"] = static_cast<int>(faces.size() - n);
        faces.resize(n);
    }
    if (faces.empty())
        throw InvalidInputError("repair: no faces left: all " + std::to_string(input.F.size()) +
                                " faces are degenerate or duplicates");
    std::vector<char> kept_vertex(nv, 0);
    for (const Face& t : faces)
        for (int v : t) kept_vertex[v] = 1;
    std::vector<int> compact(nv, -1);
    std::vector<Vec3> V;
    for (int v = 0; v < nv; ++v)
        if (kept_vertex[v]) {
            compact[v] = static_cast<int>(V.size());
            V.push_back(input.V[v]);
        }
    for (Face& t : faces)
        for (int& v : t) v = compact[v];
    counts["unreferenced_vertices"] = nv - counts["merged_vertices_exact"] -
                                      counts["merged_vertices_tolerance"] -
                                      static_cast<int>(V.size());

    // Step 4: orient.
    const int nf = static_cast<int>(faces.size());
    EdgeSlots edges = find_edges(faces);
    out.nonmanifold_edges_found = edges.nonmanifold;
    int edges_cut = edges.nonmanifold;
    std::vector<int> flip(nf, -1);  // relative to the seed of the face's component
    std::vector<int> queue;
    for (int seed = 0; seed < nf; ++seed) {
        if (flip[seed] >= 0) continue;
        flip[seed] = 0;
        queue.assign(1, seed);
        for (size_t q = 0; q < queue.size(); ++q) {
            const int f = queue[q];
            for (int s = 3 * f; s < 3 * f + 3; ++s) {
                const int m = edges.mate[s];
                if (m < 0 || edges.cut[s]) continue;
                const int g = m / 3;
                const int want = flip[f] ^ edges.same[s];
                if (flip[g] < 0) {
                    flip[g] = want;
                    queue.push_back(g);
                } else if (flip[g] != want) {
                    edges.cut[s] = edges.cut[m] = 1;
                    ++edges_cut;
                }
            }
        }
    }
    counts["nonmanifold_edges_cut"] = edges_cut;

    // Step 5: split vertices into fans. First the count of vertices that are non-manifold
    // in the mesh as welded (fans through all two-face edges), then the split itself (fans
    // through the edges kept by the orientation).
    const int nu = static_cast<int>(V.size());
    {
        DisjointSets loose = fans(faces, edges, [](int) { return true; });
        std::vector<int> root_of(nu, -1);
        std::vector<char> counted(nu, 0);
        for (int k = 0; k < 3 * nf; ++k) {
            const int v = faces[k / 3][k % 3];
            const int r = loose.find(k);
            if (root_of[v] < 0)
                root_of[v] = r;
            else if (root_of[v] != r && !counted[v]) {
                counted[v] = 1;
                ++out.nonmanifold_vertices_found;
            }
        }
    }
    DisjointSets kept = fans(faces, edges, [&](int s) { return !edges.cut[s]; });
    std::vector<int> id_of_root(3 * nf, -1);
    std::vector<char> taken(nu, 0), split(nu, 0);
    std::vector<Face> F(nf);
    for (int k = 0; k < 3 * nf; ++k) {
        const int v = faces[k / 3][k % 3];
        const int r = kept.find(k);
        if (id_of_root[r] < 0) {
            if (!taken[v]) {
                taken[v] = 1;
                id_of_root[r] = v;
            } else {
                id_of_root[r] = static_cast<int>(V.size());
                V.push_back(V[v]);
                split[v] = 1;
            }
        }
        F[k / 3][k % 3] = id_of_root[r];
    }
    counts["nonmanifold_vertices_split"] =
        static_cast<int>(std::count(split.begin(), split.end(), 1));
    for (int f = 0; f < nf; ++f)
        if (flip[f]) std::swap(F[f][1], F[f][2]);
    out.mesh.V = std::move(V);
    out.mesh.F = std::move(F);
    if (!(surface_area(out.mesh) > 0.0))
        throw InvalidInputError("repair: the mesh has zero total area");

    // Step 6: each component's orientation as a whole. Whether it is closed is judged on the
    // split mesh, where a cut edge is a border unless both its sides ended up in one fan.
    // Turning a whole component over keeps every adjacency, so the topology stays valid.
    const MeshTopology topology(out.mesh);
    PAPERCRAFT_ASSERT(
        topology.num_nonmanifold_edges() == 0 && topology.num_misoriented_edges() == 0,
        "repair left a non-manifold or misoriented edge");
    const int nc = topology.num_components();
    const std::vector<int>& comp = topology.face_component();
    std::vector<int> size(nc, 0), flipped(nc, 0);
    std::vector<char> has_border(nc, 0);
    std::vector<double> volume(nc, 0.0);
    const Vec3 origin = 0.5 * (box.min + box.max);
    for (int f = 0; f < nf; ++f) {
        const int c = comp[f];
        ++size[c];
        flipped[c] += flip[f];
        for (int i = 0; i < 3; ++i) has_border[c] |= topology.neighbor(f, i) < 0;
        const Face& t = out.mesh.F[f];
        const std::vector<Vec3>& P = out.mesh.V;
        volume[c] += (P[t[0]] - origin).dot((P[t[1]] - origin).cross(P[t[2]] - origin));
    }
    int total_flipped = 0;
    for (int f = 0; f < nf; ++f) {
        const int c = comp[f];
        const bool closed = !has_border[c] && volume[c] != 0.0;
        const bool turn = closed ? volume[c] < 0.0 : 2 * flipped[c] > size[c];
        if (turn) std::swap(out.mesh.F[f][1], out.mesh.F[f][2]);
        total_flipped += flip[f] != static_cast<int>(turn);
    }
    counts["flipped_faces"] = total_flipped;
    out.face_component = comp;
    out.num_components = nc;
    out.num_boundary_loops = topology.num_boundary_loops();
    return out;
}

}  // namespace papercraft
