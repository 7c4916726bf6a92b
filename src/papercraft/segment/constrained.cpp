// The segmentation under preprocessing constraints.
//
// Fixed cuts: each label's faces become their own sub-mesh (a MeshTopology of the sub-mesh joins
// faces only inside it, so no part crosses a cut), are segmented with the same absolute bound,
// and the parts are mapped back. Adjacency across the cuts is restored afterwards, for the seams.
//
// Symmetry: the positive half of a MirroredMesh is a prefix of its faces and vertices, so it is
// segmented as a mesh of its own (with fixed cuts if components are on), and every half part P
// gets its mirror m(P) with the reflected conic (reflection is an isometry: s'(R x) = s(x), so
// the errors are the same). A half part that meets the plane along an edge would leave a seam on
// the plane between P and m(P); where a symmetric surface (axis in the plane, or orthogonal to
// it for a cylinder) fits P ∪ m(P) within the bound, the two are one part instead — the paper's
// "parts crossing the plane are kept whole". A union that would be a whole closed component is
// not made (it could not be unrolled).
#include "papercraft/segment/constrained.hpp"

#include <tbb/parallel_for.h>

#include <algorithm>
#include <cmath>
#include <limits>
#include <map>
#include <numeric>
#include <optional>
#include <queue>
#include <span>
#include <utility>

#include "papercraft/core/error.hpp"
#include "papercraft/core/geometry.hpp"
#include "papercraft/surface/fit.hpp"

namespace papercraft {

SegmentOptions rescale_options(const SegmentOptions& options, double L_from, double L_to) {
    SegmentOptions o = options;
    if (!(L_to > 0.0) || !(L_from > 0.0)) return o;
    const double k = L_from / L_to;
    o.max_error = std::min(1.0, options.max_error * k);
    o.initial_error = std::min(o.max_error, options.effective_initial_error() * k);
    return o;
}

void update_neighbors(const MeshTopology& topology, Segmentation& seg) {
    for (Part& p : seg.parts) {
        p.neighbors.clear();
        for (int f : p.faces)
            for (int g : topology.neighbors(f))
                if (g >= 0 && seg.face_part[g] != seg.face_part[f]) p.neighbors.push_back(seg.face_part[g]);
        std::sort(p.neighbors.begin(), p.neighbors.end());
        p.neighbors.erase(std::unique(p.neighbors.begin(), p.neighbors.end()), p.neighbors.end());
    }
}

std::vector<int> split_halves(const TriMesh& mesh, const MeshTopology& topology,
                              const Segmentation& seg, int index,
                              const std::vector<double>* along) {
    PAPERCRAFT_ASSERT(index >= 0 && index < static_cast<int>(seg.parts.size()),
                      "split_halves: no such part");
    const std::vector<int>& faces = seg.parts[index].faces;
    if (faces.size() < 2) return {};
    // Distances from `seeds` across edges inside the part (between face centroids, Dijkstra),
    // each face owned by the nearest seed; returns the farthest face.
    if (along) {
        // The straight cut: above the area-weighted median, if both sides are connected.
        std::vector<int> order = faces;
        std::sort(order.begin(), order.end(), [&](int a, int b) {
            return (*along)[a] < (*along)[b] || ((*along)[a] == (*along)[b] && a < b);
        });
        double total = 0.0, below = 0.0;
        for (int f : order) total += face_area(mesh, f);
        size_t cut = 0;
        while (cut + 1 < order.size() && below + face_area(mesh, order[cut]) <= 0.5 * total)
            below += face_area(mesh, order[cut++]);
        cut = std::max<size_t>(cut, 1);
        const std::vector<int> first(order.begin(), order.begin() + static_cast<long>(cut));
        std::vector<int> second(order.begin() + static_cast<long>(cut), order.end());
        if (topology.connected(first) && topology.connected(second)) {
            std::sort(second.begin(), second.end());
            return second;
        }
    }
    std::vector<int> owner(mesh.num_faces(), -1);
    std::vector<double> dist(mesh.num_faces(), 0.0);
    auto at = [&](int f) { return along ? Vec3((*along)[f], 0.0, 0.0) : face_centroid(mesh, f); };
    auto grow = [&](const std::vector<int>& seeds) {
        for (int f : faces) owner[f] = -1, dist[f] = std::numeric_limits<double>::infinity();
        using Item = std::pair<double, int>;
        std::priority_queue<Item, std::vector<Item>, std::greater<Item>> queue;
        for (size_t k = 0; k < seeds.size(); ++k) {
            owner[seeds[k]] = static_cast<int>(k);
            dist[seeds[k]] = 0.0;
            queue.push({0.0, seeds[k]});
        }
        int farthest = seeds.front();
        while (!queue.empty()) {
            const auto [d, f] = queue.top();
            queue.pop();
            if (d > dist[f]) continue;
            if (d > dist[farthest]) farthest = f;
            for (int g : topology.neighbors(f)) {
                if (g < 0 || seg.face_part[g] != index) continue;
                const double dg = d + (at(g) - at(f)).norm();
                if (dg < dist[g]) dist[g] = dg, owner[g] = owner[f], queue.push({dg, g});
            }
        }
        return farthest;
    };
    const int a = grow({faces.front()});
    const int b = grow({a});
    if (a == b) return {};
    grow({a, b});
    std::vector<int> second;
    for (int f : faces)
        if (owner[f] == 1) second.push_back(f);  // unreached faces stay in the first half
    return second;
}

namespace {

// A part's area and errors after its faces changed.
void remeasure(const TriMesh& mesh, Part& part) {
    part.area = 0.0;
    for (int f : part.faces) part.area += face_area(mesh, f);
    measure_part(mesh, part);
}

// Parts ordered by smallest face id again, face_part and neighbours read off them.
void renumber(const MeshTopology& topology, Segmentation& seg) {
    std::sort(seg.parts.begin(), seg.parts.end(),
              [](const Part& x, const Part& y) { return x.faces.front() < y.faces.front(); });
    for (size_t p = 0; p < seg.parts.size(); ++p)
        for (int f : seg.parts[p].faces) seg.face_part[f] = static_cast<int>(p);
    update_neighbors(topology, seg);
}

// The mirror of every part read off its faces, into `part_mirror`; false, changing nothing,
// where a part's faces do not all mirror into one part.
bool mirror_table(const MirroredMesh& mirrored, const Segmentation& seg,
                  std::vector<int>& part_mirror) {
    std::vector<int> pm(seg.parts.size());
    for (size_t i = 0; i < seg.parts.size(); ++i) {
        pm[i] = seg.face_part[mirrored.mirror_face(seg.parts[i].faces.front())];
        for (int g : seg.parts[i].faces)
            if (seg.face_part[mirrored.mirror_face(g)] != pm[i]) return false;
    }
    part_mirror = std::move(pm);
    return true;
}

}  // namespace

bool split_part(const TriMesh& mesh, const MeshTopology& topology, Segmentation& seg, int index,
                const std::vector<int>* given) {
    const std::vector<int> second_faces = given ? *given : split_halves(mesh, topology, seg, index);
    std::vector<int> first;
    for (int f : seg.parts[index].faces)
        if (!std::binary_search(second_faces.begin(), second_faces.end(), f)) first.push_back(f);
    if (first.empty() || second_faces.empty() ||
        first.size() + second_faces.size() != seg.parts[index].faces.size())
        return false;
    Part second;
    second.conic = seg.parts[index].conic;
    second.kind = seg.parts[index].kind;
    second.faces = second_faces;
    seg.parts[index].faces = std::move(first);
    seg.parts.push_back(std::move(second));
    remeasure(mesh, seg.parts[index]);
    remeasure(mesh, seg.parts.back());
    renumber(topology, seg);
    return true;
}

std::optional<int> split_parts(const TriMesh& mesh, const MeshTopology& topology,
                               Segmentation& seg, const std::vector<int>& faces,
                               const MirroredMesh* mirrored, std::vector<int>* part_mirror,
                               const std::vector<double>* along) {
    PAPERCRAFT_ASSERT(!mirrored || part_mirror, "split_parts: a mirror needs its table");
    std::vector<char> done(seg.face_part.size(), 0);
    auto mark = [&](int part) {
        for (int g : seg.parts[part].faces) done[g] = 1;
    };
    auto remirror = [&] { return mirror_table(*mirrored, seg, *part_mirror); };
    int added = 0;
    for (int f : faces) {
        if (done[f]) continue;
        const int i = seg.face_part[f];
        mark(i);
        if (!mirrored) {
            const std::vector<int> second = split_halves(mesh, topology, seg, i, along);
            added += split_part(mesh, topology, seg, i, &second) ? 1 : 0;
            continue;
        }
        const int j = (*part_mirror)[i];
        if (j == i) {
            std::vector<int> other;
            for (int g : seg.parts[i].faces)
                if (!mirrored->in_half(g)) other.push_back(g);
            added += split_part(mesh, topology, seg, i, &other) ? 1 : 0;
        } else {
            mark(j);
            const std::vector<int> second = split_halves(mesh, topology, seg, i, along);
            std::vector<int> twin;
            for (int g : second) twin.push_back(mirrored->mirror_face(g));
            std::sort(twin.begin(), twin.end());
            if (!second.empty() && split_part(mesh, topology, seg, i, &second))
                added += 1 + (split_part(mesh, topology, seg, seg.face_part[twin.front()], &twin) ? 1 : 0);
        }
        if (!remirror()) return std::nullopt;
    }
    return added;
}

std::optional<int> absorb_parts(const TriMesh& mesh, const MeshTopology& topology,
                                Segmentation& seg, const std::vector<int>& faces, double bound,
                                const MirroredMesh* mirrored, std::vector<int>* part_mirror) {
    PAPERCRAFT_ASSERT(!mirrored || part_mirror, "absorb_parts: a mirror needs its table");
    const int np = static_cast<int>(seg.parts.size());
    std::vector<char> going(np, 0);
    for (int f : faces) going[seg.face_part[f]] = 1;
    if (mirrored)
        for (int i = 0; i < np; ++i)
            if (going[i]) going[(*part_mirror)[i]] = 1;
    std::vector<int> into(np, -1);
    // The kept neighbour whose surface passes nearest part i's vertices (largest distance),
    // within `bound`, the one sharing more mesh edges with it on ties: its paper is the one
    // covering part i.
    auto choose = [&](int i) {
        std::map<int, int> shared;
        for (int f : seg.parts[i].faces)
            for (int g : topology.neighbors(f))
                if (g >= 0 && !going[seg.face_part[g]]) ++shared[seg.face_part[g]];
        int best = -1;
        double best_far = 0.0;
        for (const auto& [j, n] : shared) {
            double far = 0.0;
            for (int f : seg.parts[i].faces)
                for (int v : mesh.F[f])
                    far = std::max(far, std::abs(seg.parts[j].conic.signed_distance(mesh.V[v])));
            if (far > bound) continue;
            if (best < 0 || far < best_far || (far == best_far && n > shared[best])) {
                best = j;
                best_far = far;
            }
        }
        return best;
    };
    // A part must keep an edge to cut along: a seam with another part, or the mesh border.
    // (The last two parts of a closed component merged would print nothing.)
    auto open_after = [&](int i, int j) {
        for (int k : seg.parts[j].neighbors)
            if (!going[k]) return true;
        for (int part : {i, j})
            for (int f : seg.parts[part].faces)
                for (int g : topology.neighbors(f))
                    if (g < 0) return true;
        return false;
    };
    for (int i = 0; i < np; ++i) {
        if (!going[i] || into[i] >= 0) continue;
        const int j = choose(i);
        if (j < 0 || !open_after(i, j)) continue;
        if (!mirrored) {
            into[i] = j;
            continue;
        }
        const int ti = (*part_mirror)[i], tj = (*part_mirror)[j];
        if (ti == i && tj != j) continue;  // on the plane: only into a part on the plane
        into[i] = j;
        into[ti] = tj;
    }
    const int merged = static_cast<int>(np - std::count(into.begin(), into.end(), -1));
    if (merged == 0) return 0;
    // The parts kept, each with the faces of the parts merged into it (ascending: every face
    // is visited in order).
    std::vector<int> kept_index(np, -1);
    std::vector<Part> kept;
    for (int i = 0; i < np; ++i)
        if (into[i] < 0) {
            kept_index[i] = static_cast<int>(kept.size());
            kept.push_back(std::move(seg.parts[i]));
            kept.back().faces.clear();
        }
    for (int f = 0; f < static_cast<int>(seg.face_part.size()); ++f) {
        const int i = seg.face_part[f];
        kept[kept_index[into[i] >= 0 ? into[i] : i]].faces.push_back(f);
    }
    for (Part& p : kept) remeasure(mesh, p);
    seg.parts = std::move(kept);
    renumber(topology, seg);
    if (mirrored && !mirror_table(*mirrored, seg, *part_mirror)) return std::nullopt;
    return merged;
}

namespace {

// Orders parts by (label of their first face, smallest face id), rebuilds face_part, neighbors
// and the summary errors of `result`.
void finish(const TriMesh& mesh, const MeshTopology& topology, const std::vector<int>& face_label,
            std::vector<Part> parts, SegmentResult& result, std::vector<int>* order_out = nullptr) {
    for (Part& p : parts) std::sort(p.faces.begin(), p.faces.end());
    std::vector<int> order(parts.size());
    std::iota(order.begin(), order.end(), 0);
    std::sort(order.begin(), order.end(), [&](int a, int b) {
        const int la = face_label[parts[a].faces.front()], lb = face_label[parts[b].faces.front()];
        if (la != lb) return la < lb;
        return parts[a].faces.front() < parts[b].faces.front();
    });
    Segmentation& seg = result.segmentation;
    seg.parts.clear();
    seg.face_part.assign(mesh.num_faces(), -1);
    long long incidences = 0;
    result.total_sq_error = 0.0;
    for (int i : order) {
        Part p = std::move(parts[i]);
        p.area = 0.0;
        for (int f : p.faces) {
            seg.face_part[f] = static_cast<int>(seg.parts.size());
            p.area += face_area(mesh, f);
        }
        incidences += measure_part(mesh, p);
        result.total_sq_error += p.sq_error;
        seg.parts.push_back(std::move(p));
    }
    update_neighbors(topology, seg);
    result.rms_error = incidences > 0 ? std::sqrt(result.total_sq_error / static_cast<double>(incidences)) : 0.0;
    if (order_out) *order_out = order;
}

void add_stats(SegmentResult& total, const SegmentResult& r) {
    total.initial_segments += r.initial_segments;
    total.levels = std::max(total.levels, r.levels);
    total.merges += r.merges;
    total.rejected_rounds += r.rejected_rounds;
    total.initial_seconds += r.initial_seconds;
    total.iterative_seconds += r.iterative_seconds;
    total.ranking_fits += r.ranking_fits;
    total.plane_shortcuts += r.plane_shortcuts;
    total.refits += r.refits;
    total.assign_seconds += r.assign_seconds;
    total.fit_seconds += r.fit_seconds;
    total.merge_seconds += r.merge_seconds;
}

}  // namespace

SegmentResult segment_within(const TriMesh& mesh, const MeshTopology& topology,
                             const std::vector<int>& face_label, int num_labels,
                             const SegmentOptions& options) {
    options.validate();
    PAPERCRAFT_ASSERT(static_cast<int>(face_label.size()) == mesh.num_faces(),
                      "segment_within: one label per face");
    const double L = bounding_box(mesh).longest_side();
    std::vector<std::vector<int>> faces(num_labels);
    for (int f = 0; f < mesh.num_faces(); ++f) {
        PAPERCRAFT_ASSERT(face_label[f] >= 0 && face_label[f] < num_labels, "label out of range");
        faces[face_label[f]].push_back(f);
    }
    const double total_area = surface_area(mesh);
    SegmentResult result;
    std::vector<Part> parts;
    int target_sum = 0;
    for (int l = 0; l < num_labels; ++l) {
        if (faces[l].empty()) continue;
        const TriMesh sub = sub_mesh(mesh, faces[l]);
        const MeshTopology sub_topo(sub);
        SegmentOptions o = rescale_options(options, L, bounding_box(sub).longest_side());
        if (options.target_parts > 0) {
            o.target_parts = std::max(
                1, static_cast<int>(std::lround(options.target_parts * surface_area(sub) / total_area)));
            target_sum += o.target_parts;
        }
        const SegmentResult r = segment(sub, sub_topo, o);
        add_stats(result, r);
        for (const Part& sp : r.segmentation.parts) {
            Part p = sp;
            for (int& f : p.faces) f = faces[l][f];  // sub faces keep the order of `faces[l]`
            parts.push_back(std::move(p));
        }
    }
    finish(mesh, topology, face_label, std::move(parts), result);
    if (options.target_parts > 0 && static_cast<int>(result.segmentation.parts.size()) > options.target_parts) {
        result.status = SegmentStatus::TargetNotReached;
        result.message = std::to_string(result.segmentation.parts.size()) +
                         " parts: the error bound and the component cuts allow no fewer than "
                         "that (asked " + std::to_string(options.target_parts) +
                         "); raise --max-error or use fewer components";
    }
    (void)target_sum;
    return result;
}

Conic reflect(const Conic& conic, const SymmetryPlane& plane) {
    Conic c = conic;
    c.axis = plane.reflect_direction(conic.axis);
    c.center = plane.reflect(conic.center);
    return c;
}

Conic symmetric_conic(const Conic& conic, const SymmetryPlane& plane) {
    Conic c = conic;
    const Vec3& p = plane.normal;
    const double along = c.axis.dot(p);
    const bool cylinder = conic.kind() == SurfaceKind::Cylinder;
    if (cylinder && std::abs(along) > std::sqrt(0.5)) {
        // Axis orthogonal to the plane: any centre on the axis; the surface is symmetric.
        c.axis = along > 0 ? p : Vec3(-p);
        return c;
    }
    Vec3 a = c.axis - along * p;
    if (a.norm() < 1e-12) a = conic.reference_direction();
    c.axis = a.normalized();
    if (conic.kind() == SurfaceKind::Plane) {
        // Keep the plane through the point of the old plane nearest the old centre's foot.
        const Vec3 foot = conic.center + conic.offset * conic.axis;
        c.center = foot - plane.signed_distance(foot) * p;
        c.offset = 0.0;
    } else {
        c.center = c.center - plane.signed_distance(c.center) * p;
    }
    return c;
}

namespace {

// The options the half of `mm` is segmented with: the bound unchanged in absolute terms
// (rescaled to the half's own L), the part count asked for halved.
SegmentOptions half_options(const MirroredMesh& mm, const TriMesh& half, const SegmentOptions& options) {
    SegmentOptions o = options;
    if (options.target_parts > 0) o.target_parts = (options.target_parts + 1) / 2;
    return rescale_options(o, bounding_box(mm.mesh).longest_side(), bounding_box(half).longest_side());
}

}  // namespace

// The half, its topology and a segmenter of it (which refers to both: declared after them).
struct HalfStart::Impl {
    const MirroredMesh* mirrored;
    TriMesh half;
    MeshTopology topology;
    Segmenter segmenter;
    int initial_segments = 0;
    Impl(const MirroredMesh& mm, const SegmentOptions& o)
        : mirrored(&mm),
          half(mm.half()),
          topology(half),
          segmenter(half, topology, half_options(mm, half, o)) {}
};

HalfStart::HalfStart(const MirroredMesh& mirrored, const SegmentOptions& options) {
    options.validate();
    impl_ = std::make_unique<Impl>(mirrored, options);
    impl_->segmenter.initial();
    impl_->initial_segments = impl_->segmenter.num_parts();
}

HalfStart::~HalfStart() = default;

int HalfStart::initial_segments() const { return impl_->initial_segments; }

std::optional<Conic> symmetric_surface(const TriMesh& mesh, std::span<const int> faces,
                                       const Conic& guess, const SymmetryPlane& plane,
                                       double lambda, double bound) {
    FitOptions fo{.lambda = lambda, .warm_start = &guess, .accept_error = bound};
    std::vector<Conic> starts{symmetric_conic(guess, plane),
                              symmetric_conic(fit_surface(mesh, faces, fo).conic, plane)};
    const DevelopmentCheck develops(mesh, faces);
    double best = std::numeric_limits<double>::infinity();
    std::optional<Conic> chosen;
    auto consider = [&](const Conic& c) {
        const double e = vertex_error(c, mesh, faces).max;
        if (e < best && e <= bound && develops(c)) best = e, chosen = c;
    };
    for (const Conic& c : starts) consider(c);
    if (chosen) return chosen;
    // Every kind's fit, not only the simplest within the bound.
    fo.accept_error = 0.0;
    for (const FitCandidate& c : fit_surface(mesh, faces, fo).candidates)
        starts.push_back(symmetric_conic(c.conic, plane));
    for (Conic c : starts) {
        for (int k = 0; k < 3; ++k)
            c = symmetric_conic(solve_surface(mesh, faces, c, fo).conic, plane);
        consider(c);
    }
    return chosen;
}

MirrorSegmentation segment_mirrored(const MirroredMesh& mm, const MeshTopology& topology,
                                    const std::vector<int>* half_labels, int num_labels,
                                    const SegmentOptions& options, HalfStart* start) {
    options.validate();
    const TriMesh& mesh = mm.mesh;
    const double L = bounding_box(mesh).longest_side();
    const double bound = options.max_error * L;
    PAPERCRAFT_ASSERT(!start || (!half_labels && start->impl_->mirrored == &mm),
                      "segment_mirrored: a start from another half, or with fixed cuts");
    SegmentResult hr;
    if (start) {
        hr = start->impl_->segmenter.run();
    } else {
        const TriMesh half = mm.half();
        const MeshTopology half_topo(half);
        // segment_within rescales by its own L: pass the bound relative to the half.
        hr = half_labels ? segment_within(half, half_topo, *half_labels, num_labels,
                                          half_options(mm, half, options))
                         : segment(half, half_topo, half_options(mm, half, options));
    }

    MirrorSegmentation out;
    out.half_parts = static_cast<int>(hr.segmentation.parts.size());
    // Labels on the whole mesh: a half label that meets the plane spans both sides; the others
    // get a mirror label.
    std::vector<int> label_half(mm.half_faces, 0);
    if (half_labels) label_half = *half_labels;
    const int nl = half_labels ? num_labels : 1;
    std::vector<bool> label_crosses(nl, false);
    for (int f = 0; f < mm.half_faces; ++f)
        for (int g : topology.neighbors(f))
            if (g >= mm.half_faces) label_crosses[label_half[f]] = true;  // across the plane
    std::vector<int> mirror_label(nl);
    int next_label = nl;
    for (int l = 0; l < nl; ++l) mirror_label[l] = label_crosses[l] ? l : next_label++;
    out.face_label.resize(mesh.num_faces());
    for (int f = 0; f < mm.half_faces; ++f) {
        out.face_label[f] = label_half[f];
        out.face_label[mm.mirror_face(f)] = mirror_label[label_half[f]];
    }

    // Closed components of the whole mesh, by face count, to refuse whole-component unions.
    std::vector<int> comp_faces(topology.num_components(), 0);
    for (int c : topology.face_component()) ++comp_faces[c];
    std::vector<bool> comp_closed(topology.num_components(), true);
    for (int f = 0; f < mesh.num_faces(); ++f)
        for (int g : topology.neighbors(f))
            if (g < 0) comp_closed[topology.face_component()[f]] = false;

    std::vector<Part> parts;
    std::vector<int> mirror_of;  // index into parts
    // A half part meeting the plane (a neighbour across the plane edge of f is f's own mirror)
    // is joined with its mirror image where a symmetric surface fits the union (in parallel:
    // each is fitted on its own).
    const std::vector<Part>& half_parts = hr.segmentation.parts;
    std::vector<char> touches(half_parts.size(), 0);
    std::vector<std::optional<Part>> whole(half_parts.size());
    tbb::parallel_for(size_t{0}, half_parts.size(), [&](size_t i) {
        const Part& hp = half_parts[i];
        for (int f : hp.faces)
            for (int g : topology.neighbors(f)) touches[i] |= g >= mm.half_faces;
        if (!touches[i]) return;
        Part u;
        u.faces = hp.faces;
        for (int f : hp.faces) u.faces.push_back(mm.mirror_face(f));
        std::sort(u.faces.begin(), u.faces.end());
        const int comp = topology.face_component()[u.faces.front()];
        if (comp_closed[comp] && static_cast<int>(u.faces.size()) == comp_faces[comp]) return;
        const std::optional<Conic> c =
            symmetric_surface(mesh, u.faces, hp.conic, mm.plane, options.lambda, bound);
        if (!c) return;
        u.conic = *c;
        u.kind = c->kind();
        whole[i] = std::move(u);
    });
    for (size_t k = 0; k < half_parts.size(); ++k) {
        const Part& hp = half_parts[k];
        if (whole[k]) {
            parts.push_back(std::move(*whole[k]));
            mirror_of.push_back(static_cast<int>(parts.size()) - 1);
            ++out.crossing_whole;
            continue;
        }
        if (touches[k]) ++out.crossing_split;
        Part m = hp;
        for (int& f : m.faces) f = mm.mirror_face(f);
        m.conic = reflect(hp.conic, mm.plane);
        const int i = static_cast<int>(parts.size());
        parts.push_back(hp);
        parts.push_back(std::move(m));
        mirror_of.push_back(i + 1);
        mirror_of.push_back(i);
    }

    out.result = hr;
    std::vector<int> order;
    finish(mesh, topology, out.face_label, std::move(parts), out.result, &order);
    std::vector<int> new_id(order.size());
    for (size_t k = 0; k < order.size(); ++k) new_id[order[k]] = static_cast<int>(k);
    out.part_mirror.resize(order.size());
    for (size_t k = 0; k < order.size(); ++k) out.part_mirror[k] = new_id[mirror_of[order[k]]];
    const int np = static_cast<int>(out.result.segmentation.parts.size());
    out.result.status = SegmentStatus::Ok;
    out.result.message.clear();
    if (options.target_parts > 0 && np > options.target_parts) {
        out.result.status = SegmentStatus::TargetNotReached;
        out.result.message = std::to_string(np) + " parts: the error bound allows no fewer than "
                             "that with the symmetry (asked " + std::to_string(options.target_parts) +
                             "); raise --max-error for fewer";
    }
    return out;
}

std::vector<int> mirror_sources(const MirroredMesh& mm, const std::vector<int>& part_mirror,
                                const Segmentation& seg) {
    std::vector<int> source(seg.parts.size());
    for (size_t i = 0; i < seg.parts.size(); ++i) {
        const int j = part_mirror[i];
        source[i] = j == static_cast<int>(i) || mm.in_half(seg.parts[i].faces.front())
                        ? static_cast<int>(i)
                        : j;
    }
    return source;
}

void enforce_symmetry(const MirroredMesh& mm, const std::vector<int>& part_mirror,
                      Segmentation& seg) {
    const std::vector<int> source = mirror_sources(mm, part_mirror, seg);
    for (size_t i = 0; i < seg.parts.size(); ++i) {
        Part& p = seg.parts[i];
        if (part_mirror[i] == static_cast<int>(i)) {
            p.conic = symmetric_conic(p.conic, mm.plane);
        } else if (source[i] != static_cast<int>(i)) {
            p.conic = reflect(seg.parts[source[i]].conic, mm.plane);
            p.kind = seg.parts[source[i]].kind;
        }
    }
    for (Part& p : seg.parts) measure_part(mm.mesh, p);
}

}  // namespace papercraft
