// Stages 1 and 2 of the paper (DESIGN §4–§5).
//
// Stage 1 is a dual-edge collapse: every face starts as its own planar segment; the pair of
// adjacent segments whose union's plane fit (from summed area moments, O(1)) raises the
// integrated squared distance least is merged, while the union's RMS plane distance stays under
// the initial bound and its faces stay within an angle of the plane. Stale queue entries are
// re-evaluated when popped (lazy), so a merge costs O(log F) and the stage O(F log F).
//
// Stage 2 runs error levels ε_1 < ε_2 < … ≤ ε_max (doubling). At each level the faces are
// redistributed by a flood from one seed per part, in order of eq. 5 distance, preferring
// parts whose surface holds the face's vertices within the bound; every part is refit; a round
// that leaves any part outside the bound is undone. Then adjacent parts are merged, cheapest rise
// of eq. 4 first, while the merged part's largest vertex distance stays within the bound.
// Candidate fits use a deterministic subsample of the faces and warm-start from the larger
// part's surface; the accepted surface is checked on every vertex. Fits run in parallel (TBB)
// into fixed slots, so results do not depend on the thread count.
#include "papercraft/segment/segmentation.hpp"

#include <tbb/parallel_for.h>

#include <algorithm>
#include <atomic>
#include <cmath>
#include <limits>
#include <numeric>
#include <queue>
#include <span>
#include <unordered_map>

#include "papercraft/core/error.hpp"
#include "papercraft/core/geometry.hpp"
#include "papercraft/core/resources.hpp"
#include "papercraft/surface/fit.hpp"
#include "papercraft/surface/plane_moments.hpp"

namespace papercraft {

void SegmentOptions::validate() const {
    auto fail = [](const std::string& m) { throw InvalidOptionError(m); };
    if (!(max_error > 0.0 && max_error <= 1.0)) fail("max_error must be in (0, 1]");
    if (!(lambda >= 0.0 && lambda <= 1000.0)) fail("lambda must be in [0, 1000]");
    if (target_parts < 0) fail("target_parts must be ≥ 0");
    if (!(initial_error >= 0.0 && initial_error <= max_error))
        fail("initial_error must be in [0, max_error]");
    if (!(initial_max_angle > 0.0 && initial_max_angle <= M_PI / 2))
        fail("initial_max_angle must be in (0, π/2]");
    if (max_rounds < 0 || max_rounds > 100) fail("max_rounds must be in [0, 100]");
    if (ranking_sample_faces < 16) fail("ranking_sample_faces must be ≥ 16");
    if (!(plane_shortcut >= 0.0 && plane_shortcut <= 1.0)) fail("plane_shortcut must be in [0, 1]");
    if (!(settle_tolerance > 0.0 && settle_tolerance < 1.0)) fail("settle_tolerance must be in (0, 1)");
    if (threads < 0) fail("threads must be ≥ 0");
}

namespace {

// Working state of one part.
struct Seg {
    std::vector<int> faces;
    PlaneMoments moments;  // of the faces, for O(1) plane fits of unions
    Conic conic;
    SurfaceKind kind = SurfaceKind::Plane;
    double sq_error = 0.0;
    double max_error = 0.0;
    // Identifies the (faces, conic) contents: a new one whenever either changes, so a candidate
    // merge evaluated for two uids stays valid for as long as both parts keep them.
    long long uid = 0;
    long long fitted_uid = -1;  // the uid its last refit left it with
    bool alive = true;
};

struct ErrorStats {
    double sq = 0.0;
    double max = 0.0;
    int vertices = 0;
};

// Sorted unique vertex ids of a face set.
std::vector<int> unique_vertices(const TriMesh& mesh, std::span<const int> faces) {
    std::vector<int> vs;
    vs.reserve(faces.size() * 3);
    for (int f : faces)
        for (int v : mesh.F[f]) vs.push_back(v);
    std::sort(vs.begin(), vs.end());
    vs.erase(std::unique(vs.begin(), vs.end()), vs.end());
    return vs;
}

ErrorStats vertex_errors(const TriMesh& mesh, const Conic& conic, std::span<const int> faces) {
    ErrorStats e;
    for (int v : unique_vertices(mesh, faces)) {
        const double s = conic.signed_distance(mesh.V[v]);
        e.sq += s * s;
        e.max = std::max(e.max, std::abs(s));
        ++e.vertices;
    }
    return e;
}

// The surface of a union of two parts and its vertex errors: what evaluating a candidate merge
// computes, independent of the error bound.
struct UnionFit {
    bool closed = false;        // the union covers a whole closed component: never merged
    bool plane_ok = false;      // the moments' least-squares plane: not degenerate, not folded
    Conic plane;                // that plane
    ErrorStats plane_errors;
    bool fitted = false;        // fit_surface ran on it (the plane was not good enough)
    Conic conic;
    SurfaceKind kind = SurfaceKind::Plane;
    ErrorStats errors;
    bool develops = true;       // has_development(conic) on the union's faces
};

struct Candidate {
    double delta = 0.0;
    int a = -1, b = -1;
    long long ua = 0, ub = 0;
    bool valid = false;
    // false: delta is only a lower bound of the rise (the union is not fitted yet); it is
    // evaluated when it reaches the top of the queue.
    bool exact = true;
    Conic conic;
    SurfaceKind kind = SurfaceKind::Plane;
    double sq = 0.0, max = 0.0;
};

struct PairHash {
    size_t operator()(const std::pair<long long, long long>& p) const {
        return std::hash<long long>()(p.first * 0x9E3779B97F4A7C15LL ^ p.second);
    }
};
// Union fits by the uids of the two parts (smaller first). Merge levels re-rank every adjacent
// pair at a larger bound; pairs whose parts did not change since are not fitted again.
using FitCache = std::unordered_map<std::pair<long long, long long>, UnionFit, PairHash>;

struct CandidateOrder {
    bool operator()(const Candidate& x, const Candidate& y) const {
        if (x.delta != y.delta) return x.delta > y.delta;
        if (x.a != y.a) return x.a > y.a;
        return x.b > y.b;
    }
};

}  // namespace

struct Segmenter::State {
    const TriMesh& mesh;
    const MeshTopology& topo;
    SegmentOptions opt;
    double L = 1.0;
    std::vector<int> face_part;
    std::vector<Seg> segs;
    int initial_segments = 0;
    bool initialized = false;  // initial() ran
    int levels = 0;
    int merges = 0;
    int rejected_rounds = 0;
    double initial_seconds = 0.0;
    long long next_uid = 1;
    FitCache fit_cache;
    Vec3 origin = Vec3::Zero();  // moments are taken about the bounding-box centre
    mutable std::atomic<long long> ranking_fits{0}, plane_shortcuts{0}, refits{0};
    double assign_seconds = 0.0, fit_seconds = 0.0, merge_seconds = 0.0;

    // Faces of every closed component (0 for components with a border): a part may not cover a
    // whole closed component, which could not be unrolled without a cut.
    std::vector<int> closed_component_faces;

    State(const TriMesh& m, const MeshTopology& t, const SegmentOptions& o)
        : mesh(m), topo(t), opt(o) {
        const BoundingBox box = bounding_box(mesh);
        L = box.longest_side();
        if (!(L > 0.0)) L = 1.0;
        origin = 0.5 * (box.min + box.max);
        face_part.assign(mesh.num_faces(), 0);
        const std::vector<int>& comp = topo.face_component();
        closed_component_faces.assign(topo.num_components(), 0);
        std::vector<char> open(topo.num_components(), 0);
        for (int f = 0; f < mesh.num_faces(); ++f) {
            ++closed_component_faces[comp[f]];
            for (int g : topo.neighbors(f)) open[comp[f]] |= g < 0;
        }
        for (int c = 0; c < topo.num_components(); ++c)
            if (open[c]) closed_component_faces[c] = 0;
    }

    // Stage 1's bound, a fraction of L.
    double initial_error() const { return opt.effective_initial_error(); }

    bool covers_closed_component(size_t faces, int any_face) const {
        return closed_component_faces[topo.face_component()[any_face]] == static_cast<int>(faces);
    }

    int alive_count() const {
        int n = 0;
        for (const Seg& s : segs) n += s.alive;
        return n;
    }

    PlaneMoments moments_of(std::span<const int> faces) const {
        PlaneMoments m(origin);
        for (int f : faces) m.add(mesh, f);
        return m;
    }

    FitResult fit_faces(std::span<const int> faces, const Conic* warm, bool subsample) const {
        std::vector<int> sample;
        if (subsample && static_cast<int>(faces.size()) > opt.ranking_sample_faces) {
            const double stride = static_cast<double>(faces.size()) / opt.ranking_sample_faces;
            sample.reserve(opt.ranking_sample_faces);
            for (int i = 0; i < opt.ranking_sample_faces; ++i)
                sample.push_back(faces[static_cast<size_t>(i * stride)]);
            faces = sample;
        }
        FitOptions fo;
        fo.lambda = opt.lambda;
        fo.warm_start = warm;
        if (subsample) {
            fo.check_development = false;  // fit_union checks the union's faces
            // Ranking a candidate needs its error, not the last digit of its parameters.
            fo.axis_candidates = 4;
            fo.max_iterations = 15;
            fo.function_tolerance = 1e-6;
            fo.parameter_tolerance = 1e-8;
        }
        return fit_surface(mesh, faces, fo);
    }

    // Drops dead segments and renumbers the rest by their smallest face (a deterministic order).
    void compact() {
        std::vector<Seg> alive;
        for (Seg& s : segs)
            if (s.alive) {
                std::sort(s.faces.begin(), s.faces.end());
                alive.push_back(std::move(s));
            }
        std::sort(alive.begin(), alive.end(),
                  [](const Seg& x, const Seg& y) { return x.faces.front() < y.faces.front(); });
        segs = std::move(alive);
        for (int i = 0; i < static_cast<int>(segs.size()); ++i)
            for (int f : segs[i].faces) face_part[f] = i;
    }

    // Adjacent part pairs (a < b), sorted.
    std::vector<std::pair<int, int>> adjacent_pairs() const {
        std::vector<std::pair<int, int>> pairs;
        for (int f = 0; f < mesh.num_faces(); ++f)
            for (int g : topo.neighbors(f))
                if (g > f && face_part[g] != face_part[f])
                    pairs.emplace_back(std::min(face_part[f], face_part[g]),
                                       std::max(face_part[f], face_part[g]));
        std::sort(pairs.begin(), pairs.end());
        pairs.erase(std::unique(pairs.begin(), pairs.end()), pairs.end());
        return pairs;
    }

    std::vector<std::vector<int>> neighbor_lists() const {
        std::vector<std::vector<int>> nb(segs.size());
        for (auto [a, b] : adjacent_pairs()) {
            nb[a].push_back(b);
            nb[b].push_back(a);
        }
        for (auto& n : nb) std::sort(n.begin(), n.end());
        return nb;
    }

    // The union's surface: the moments' plane when it keeps every vertex within plane_shortcut
    // of `bound`, otherwise fit_surface on a subsample, warm-started from the larger part.
    // `cached` (may be null) holds what an earlier evaluation of the same two parts computed.
    UnionFit fit_union(int a, int b, double bound, const UnionFit* cached) const {
        const Seg& sa = segs[a];
        const Seg& sb = segs[b];
        UnionFit u = cached ? *cached : UnionFit{};
        std::vector<int> faces;
        auto union_faces = [&]() -> const std::vector<int>& {
            if (faces.empty()) {
                faces.reserve(sa.faces.size() + sb.faces.size());
                faces.insert(faces.end(), sa.faces.begin(), sa.faces.end());
                faces.insert(faces.end(), sb.faces.begin(), sb.faces.end());
                std::sort(faces.begin(), faces.end());
            }
            return faces;
        };
        if (!cached) {
            u.closed = covers_closed_component(sa.faces.size() + sb.faces.size(), sa.faces.front());
            if (u.closed) return u;
            // A union whose least-squares plane (from the summed moments, O(1)) is already far
            // inside the bound stays a plane: no conic could be "clearly better" where it
            // matters, and planes are the easiest parts to build.
            PlaneMoments m = sa.moments;
            m += sb.moments;
            const PlaneFit plane = m.fit();
            if (!plane.degenerate) {
                u.plane = Conic::plane(plane.normal, plane.point);
                u.plane.fix_gauge(plane.point);
                // A plane the union folds over (both sides of a thin plate) is no shortcut. A
                // union whose net area along the normal is ≥ 90 % of its area cannot fold by the
                // 5 % has_development allows (the part facing away is at most (A − net)/2), so
                // only the others pay for the pass over their faces.
                u.plane_ok = std::abs(m.vector_area().dot(plane.normal)) >= 0.9 * m.area() ||
                             has_development(u.plane, mesh, union_faces());
                u.plane_errors = vertex_errors(mesh, u.plane, union_faces());
            }
        }
        if (u.closed || u.fitted || (u.plane_ok && u.plane_errors.max <= opt.plane_shortcut * bound))
            return u;
        ++ranking_fits;
        const Seg& larger = sa.faces.size() >= sb.faces.size() ? sa : sb;
        const FitResult fr = fit_faces(union_faces(), &larger.conic, true);
        u.fitted = true;
        u.conic = fr.conic;
        u.kind = fr.kind;
        u.errors = vertex_errors(mesh, fr.conic, union_faces());
        // The fit saw a subsample, whose boundary says nothing of the union's. A union outside
        // the final bound is never merged, so it needs no check.
        u.develops = u.errors.max > opt.max_error * L || has_development(fr.conic, mesh, union_faces());
        return u;
    }

    bool is_shortcut(const UnionFit& u, double bound) const {
        return u.plane_ok && u.plane_errors.max <= opt.plane_shortcut * bound;
    }

    // The candidate merge of parts a < b at `bound` from their union's fit.
    Candidate candidate(int a, int b, double bound, const UnionFit& u) const {
        const Seg& sa = segs[a];
        const Seg& sb = segs[b];
        Candidate c;
        c.a = a;
        c.b = b;
        c.ua = sa.uid;
        c.ub = sb.uid;
        if (u.closed) return c;  // invalid
        const bool shortcut = is_shortcut(u, bound);
        if (shortcut) ++plane_shortcuts;
        const ErrorStats& e = shortcut ? u.plane_errors : u.errors;
        c.conic = shortcut ? u.plane : u.conic;
        c.kind = shortcut ? SurfaceKind::Plane : u.kind;
        c.sq = e.sq;
        c.max = e.max;
        c.valid = std::isfinite(e.sq) && e.max <= bound && (shortcut || u.develops);
        c.delta = e.sq - sa.sq_error - sb.sq_error;
        return c;
    }

    std::pair<long long, long long> cache_key(int a, int b) const {
        return std::minmax(segs[a].uid, segs[b].uid);
    }

    // Evaluates the candidate merges of `pairs` (a < b) in parallel, through the cache.
    std::vector<Candidate> evaluate(const std::vector<std::pair<int, int>>& pairs, double bound) {
        std::vector<UnionFit> fits(pairs.size());
        std::vector<char> hit(pairs.size(), 0);
        tbb::parallel_for(size_t{0}, pairs.size(), [&](size_t i) {
            const auto [a, b] = pairs[i];
            const auto it = fit_cache.find(cache_key(a, b));
            hit[i] = it != fit_cache.end();
            fits[i] = fit_union(a, b, bound, hit[i] ? &it->second : nullptr);
        });
        std::vector<Candidate> out(pairs.size());
        for (size_t i = 0; i < pairs.size(); ++i) {
            const auto [a, b] = pairs[i];
            out[i] = candidate(a, b, bound, fits[i]);
            fit_cache.insert_or_assign(cache_key(a, b), std::move(fits[i]));
        }
        return out;
    }

    // Keeps only the cached fits of parts that are still alive with the same contents.
    void prune_cache() {
        std::unordered_map<long long, char> live;
        for (const Seg& sg : segs)
            if (sg.alive) live[sg.uid] = 1;
        for (auto it = fit_cache.begin(); it != fit_cache.end();)
            it = live.count(it->first.first) && live.count(it->first.second) ? std::next(it)
                                                                              : fit_cache.erase(it);
    }

    void refresh_errors(Seg& s) const {
        const ErrorStats e = vertex_errors(mesh, s.conic, s.faces);
        s.sq_error = e.sq;
        s.max_error = e.max;
    }

    double total_sq_error() const {
        double t = 0.0;
        for (const Seg& s : segs)
            if (s.alive) t += s.sq_error;
        return t;
    }
};

Segmenter::Segmenter(const TriMesh& mesh, const MeshTopology& topology,
                     const SegmentOptions& options)
    : state_(std::make_unique<State>(mesh, topology, options)) {
    options.validate();
    PAPERCRAFT_ASSERT(topology.num_faces() == mesh.num_faces(), "topology of another mesh");
}

Segmenter::~Segmenter() = default;

int Segmenter::num_parts() const { return state_->alive_count(); }

void Segmenter::initial() {
    State& st = *state_;
    const Stopwatch clock;
    const TriMesh& mesh = st.mesh;
    const int nf = mesh.num_faces();
    const double eps = st.initial_error() * st.L;
    const double min_cos2 = std::pow(std::cos(st.opt.initial_max_angle), 2);

    // Per root: area moments for the plane fit, and Σ A n nᵀ to bound how far the face normals
    // stray from the fitted plane's normal.
    const BoundingBox box = bounding_box(mesh);
    const Vec3 origin = 0.5 * (box.min + box.max);
    std::vector<PlaneMoments> moments(nf, PlaneMoments(origin));
    std::vector<Mat3> normal_moments(nf);
    std::vector<double> sq(nf, 0.0);
    std::vector<int> parent(nf), version(nf, 0), count(nf, 1);
    std::iota(parent.begin(), parent.end(), 0);
    for (int f = 0; f < nf; ++f) {
        moments[f].add(mesh, f);
        const Vec3 n = face_normal(mesh, f);
        normal_moments[f] = face_area(mesh, f) * n * n.transpose();
    }
    auto find = [&](int x) {
        while (parent[x] != x) x = parent[x] = parent[parent[x]];
        return x;
    };

    struct Entry {
        double delta;
        int a, b, va, vb;
        bool operator<(const Entry& o) const {  // min-heap through std::priority_queue
            if (delta != o.delta) return delta > o.delta;
            if (a != o.a) return a > o.a;
            return b > o.b;
        }
    };
    // Evaluates the union of roots a and b: pushes it if it is within the bound.
    std::priority_queue<Entry> heap;
    auto consider = [&](int a, int b) {
        if (a > b) std::swap(a, b);
        if (st.covers_closed_component(count[a] + count[b], a)) return;
        PlaneMoments m = moments[a];
        m += moments[b];
        const PlaneFit plane = m.fit();
        if (!(plane.rms_distance <= eps)) return;
        const double area = m.area();
        if (area > 0.0) {
            const Mat3 nm = normal_moments[a] + normal_moments[b];
            if (plane.normal.dot(nm * plane.normal) < min_cos2 * area) return;
        }
        heap.push({m.area() * plane.eigenvalues[0] - sq[a] - sq[b], a, b, version[a], version[b]});
    };
    for (int f = 0; f < nf; ++f)
        for (int g : st.topo.neighbors(f))
            if (g > f) consider(f, g);

    size_t popped = 0;
    while (!heap.empty()) {
        const Entry e = heap.top();
        heap.pop();
        if ((++popped & 0xffff) == 0) report_progress(st.opt.progress, "initial", 0.5);
        const int ra = find(e.a), rb = find(e.b);
        if (ra == rb) continue;
        if (ra != e.a || rb != e.b || version[ra] != e.va || version[rb] != e.vb) {
            consider(ra, rb);  // stale: re-evaluate the current roots
            continue;
        }
        // Merge rb into ra (keep the smaller index as the root: deterministic).
        const int root = std::min(ra, rb), other = std::max(ra, rb);
        parent[other] = root;
        moments[root] += moments[other];
        count[root] += count[other];
        normal_moments[root] += normal_moments[other];
        sq[root] = moments[root].area() * moments[root].fit().eigenvalues[0];
        ++version[root];
    }

    // Build the segments.
    std::vector<int> seg_of_root(nf, -1);
    st.segs.clear();
    for (int f = 0; f < nf; ++f) {
        const int r = find(f);
        if (seg_of_root[r] < 0) {
            seg_of_root[r] = static_cast<int>(st.segs.size());
            st.segs.emplace_back();
        }
        st.segs[seg_of_root[r]].faces.push_back(f);
    }
    for (int f = 0; f < nf; ++f) st.face_part[f] = seg_of_root[find(f)];
    for (int f = 0; f < nf; ++f) {
        const int r = find(f);
        if (r != f) continue;
        Seg& s = st.segs[seg_of_root[r]];
        s.moments = moments[r];
        const PlaneFit plane = moments[r].fit();
        s.conic = Conic::plane(plane.normal, plane.point);
        s.conic.fix_gauge(plane.point);
        s.kind = SurfaceKind::Plane;
        s.uid = st.next_uid++;
    }
    tbb::parallel_for(size_t{0}, st.segs.size(), [&](size_t i) { st.refresh_errors(st.segs[i]); });
    st.initial_segments = static_cast<int>(st.segs.size());
    st.initial_seconds = clock.seconds();
    st.initialized = true;
    report_progress(st.opt.progress, "initial", 1.0);
}

void Segmenter::assign(double bound) {
    State& st = *state_;
    const TriMesh& mesh = st.mesh;
    const int nf = mesh.num_faces();
    const int ns = static_cast<int>(st.segs.size());
    const double lambda = st.opt.lambda;

    // Seeds: the face of each part nearest its surface.
    std::vector<int> seed(ns, -1);
    tbb::parallel_for(0, ns, [&](int s) {
        double best = std::numeric_limits<double>::infinity();
        for (int f : st.segs[s].faces) {
            const double d = face_distance(st.segs[s].conic, mesh, f, lambda);
            if (d < best || seed[s] < 0) best = d, seed[s] = f;
        }
    });

    // Flood: a global queue ordered by (outside the bound, eq. 5 distance, face, part).
    struct Entry {
        bool outside;
        double cost;
        int face, part;
        bool operator<(const Entry& o) const {
            if (outside != o.outside) return outside;  // false first
            if (cost != o.cost) return cost > o.cost;
            if (face != o.face) return face > o.face;
            return part > o.part;
        }
    };
    auto entry = [&](int f, int s) {
        const Conic& c = st.segs[s].conic;
        bool outside = false;
        for (int v : mesh.F[f]) outside |= std::abs(c.signed_distance(mesh.V[v])) > bound;
        return Entry{outside, face_distance(c, mesh, f, lambda), f, s};
    };
    std::vector<int> assigned(nf, -1);
    std::priority_queue<Entry> heap;
    for (int s = 0; s < ns; ++s) heap.push({false, -1.0, seed[s], s});
    while (!heap.empty()) {
        const Entry e = heap.top();
        heap.pop();
        if (assigned[e.face] >= 0) continue;
        assigned[e.face] = e.part;
        for (int g : st.topo.neighbors(e.face))
            if (g >= 0 && assigned[g] < 0) heap.push(entry(g, e.part));
    }
    std::vector<std::vector<int>> faces(ns);
    for (int f = 0; f < nf; ++f) {
        PAPERCRAFT_ASSERT(assigned[f] >= 0, "flood left a face unassigned");
        st.face_part[f] = assigned[f];
        faces[assigned[f]].push_back(f);
    }
    std::vector<char> changed(ns, 0);
    tbb::parallel_for(0, ns, [&](int i) {
        Seg& s = st.segs[i];
        std::sort(s.faces.begin(), s.faces.end());
        if (s.faces == faces[i]) return;
        changed[i] = 1;
        s.faces = std::move(faces[i]);
        s.moments = st.moments_of(s.faces);
        st.refresh_errors(s);
    });
    for (int i = 0; i < ns; ++i)
        if (changed[i]) st.segs[i].uid = st.next_uid++;
}

void Segmenter::fit(double bound) {
    State& st = *state_;
    std::vector<char> changed(st.segs.size(), 0);
    tbb::parallel_for(size_t{0}, st.segs.size(), [&](size_t i) {
        Seg& s = st.segs[i];
        // A part within the bound whose faces did not move since its last refit keeps its fit.
        if (s.fitted_uid == s.uid && s.max_error <= bound) return;
        ++st.refits;
        const FitResult fr = st.fit_faces(s.faces, &s.conic, false);
        const ErrorStats e = vertex_errors(st.mesh, fr.conic, s.faces);
        // The new surface replaces the old one when the old one no longer develops (the faces
        // moved round its axis: fit_surface's surfaces always do), when it is within the bound
        // and lowers eq. 4, or when the old one is outside the bound and the new one is less so.
        const bool new_ok = e.max <= bound, old_ok = s.max_error <= bound;
        const bool develops = has_development(s.conic, st.mesh, s.faces);  // its faces moved
        const bool better = !develops || (new_ok && (!old_ok || e.sq <= s.sq_error)) ||
                            (!new_ok && !old_ok && e.max < s.max_error);
        if (std::isfinite(e.sq) && better) {
            s.conic = fr.conic;
            s.kind = fr.kind;
            s.sq_error = e.sq;
            s.max_error = e.max;
            changed[i] = 1;
        }
        // A part that no longer develops and has no surface within the bound fails the round,
        // which is undone (round()).
        if (!develops && !new_ok) s.max_error = std::numeric_limits<double>::infinity();
    });
    for (size_t i = 0; i < st.segs.size(); ++i) {
        Seg& s = st.segs[i];
        if (changed[i]) s.uid = st.next_uid++;
        s.fitted_uid = s.uid;
    }
}

int Segmenter::merge(double bound) {
    State& st = *state_;
    const int target = st.opt.target_parts;
    int alive = st.alive_count();
    if (target > 0 && alive <= target) return 0;

    std::vector<std::vector<int>> nb = st.neighbor_lists();
    std::priority_queue<Candidate, std::vector<Candidate>, CandidateOrder> heap;
    for (Candidate& c : st.evaluate(st.adjacent_pairs(), bound))
        if (c.valid) heap.push(std::move(c));

    int merges = 0;
    while (!heap.empty() && (target == 0 || alive > target)) {
        Candidate c = heap.top();
        heap.pop();
        Seg& a = st.segs[c.a];
        Seg& b = st.segs[c.b];
        if (!a.alive || !b.alive) continue;
        // A stale entry is dropped: when a part changes (by a merge) its pairs are queued anew.
        if (a.uid != c.ua || b.uid != c.ub) {
            continue;
        }
        if (!c.exact) {
            for (Candidate& fresh : st.evaluate({{c.a, c.b}}, bound))
                if (fresh.valid) heap.push(std::move(fresh));
            continue;
        }
        const long long old_a = a.uid, old_b = b.uid;
        // a absorbs b.
        a.faces.insert(a.faces.end(), b.faces.begin(), b.faces.end());
        for (int f : b.faces) st.face_part[f] = c.a;
        a.moments += b.moments;
        b.faces.clear();
        b.alive = false;
        a.conic = c.conic;
        a.kind = c.kind;
        a.sq_error = c.sq;
        a.max_error = c.max;
        a.uid = st.next_uid++;
        --alive;
        ++merges;
        // Neighbours of the union; entries naming b are dropped when popped (b is dead), so the
        // union's pairs are evaluated afresh.
        std::vector<int> un;
        std::set_union(nb[c.a].begin(), nb[c.a].end(), nb[c.b].begin(), nb[c.b].end(),
                       std::back_inserter(un));
        un.erase(std::remove_if(un.begin(), un.end(),
                                [&](int n) { return n == c.a || n == c.b || !st.segs[n].alive; }),
                 un.end());
        nb[c.a] = un;
        for (int n : un) {
            auto& l = nb[n];
            l.erase(std::remove(l.begin(), l.end(), c.b), l.end());
            if (!std::binary_search(l.begin(), l.end(), c.a))
                l.insert(std::lower_bound(l.begin(), l.end(), c.a), c.a);
        }
        // Lazy evaluation: a best fit on more faces leaves at least the error of the best fit on
        // fewer, so E(a∪b∪n) ≥ max(E(a∪n), E(b∪n)), and with the fits of those two unions
        // cached the rise is bounded below without fitting. The pair is fitted only when that
        // bound reaches the top of the queue; on bunny.obj about 40 % go stale before.
        std::vector<std::pair<int, int>> pairs;
        for (int n : un) {
            // The fits of a∪n and b∪n (those that were made) bound the rise from below.
            double bound_sq = -1.0;
            for (long long old : {old_a, old_b}) {
                const auto it = st.fit_cache.find(std::minmax(old, st.segs[n].uid));
                if (it == st.fit_cache.end()) continue;
                const UnionFit& u = it->second;
                if (u.closed) continue;
                bound_sq = std::max(bound_sq, st.is_shortcut(u, bound) ? u.plane_errors.sq : u.errors.sq);
            }
            if (bound_sq < 0.0) {
                pairs.emplace_back(std::min(c.a, n), std::max(c.a, n));
                continue;
            }
            Candidate lazy;
            lazy.a = std::min(c.a, n);
            lazy.b = std::max(c.a, n);
            lazy.ua = st.segs[lazy.a].uid;
            lazy.ub = st.segs[lazy.b].uid;
            lazy.valid = true;
            lazy.exact = false;
            lazy.delta = bound_sq - a.sq_error - st.segs[n].sq_error;
            heap.push(std::move(lazy));
        }
        for (Candidate& f : st.evaluate(pairs, bound))
            if (f.valid) heap.push(std::move(f));
        if ((merges & 63) == 0) report_progress(st.opt.progress, "iterative", 0.5);
    }
    st.compact();
    st.prune_cache();
    st.merges += merges;
    return merges;
}

bool Segmenter::round(double bound) {
    State& st = *state_;
    const std::vector<int> saved_part = st.face_part;
    const std::vector<Seg> saved = st.segs;
    Stopwatch phase;
    assign(bound);
    st.assign_seconds += phase.seconds();
    phase = Stopwatch();
    fit(bound);
    st.fit_seconds += phase.seconds();
    // Parts keep their index through a round; one already outside the bound (a stage-1 segment
    // can be) may stay outside, no farther.
    bool within = true;
    for (size_t i = 0; i < st.segs.size(); ++i)
        within &= st.segs[i].max_error <= std::max(bound, saved[i].max_error);
    if (!within) {
        st.face_part = saved_part;
        st.segs = saved;
        ++st.rejected_rounds;
    }
    return within;
}

void Segmenter::step(double bound) {
    State& st = *state_;
    ++st.levels;
    double previous = st.total_sq_error();
    for (int r = 0; r < st.opt.max_rounds; ++r) {
        if (!round(bound)) break;
        const double now = st.total_sq_error();
        const bool settled =
            std::abs(previous - now) <= st.opt.settle_tolerance * std::max(previous, 1e-300);
        previous = now;
        if (settled) break;
    }
    Stopwatch phase;
    merge(bound);
    st.merge_seconds += phase.seconds();
}

SegmentResult Segmenter::run() {
    State& st = *state_;
    SegmentResult result;
    if (!st.initialized) initial();
    const Stopwatch clock;
    const double eps0 = st.initial_error();
    std::vector<double> levels;
    for (double e = 2.0 * eps0; e < st.opt.max_error; e *= 2.0) levels.push_back(e);
    levels.push_back(st.opt.max_error);
    for (size_t i = 0; i < levels.size(); ++i) {
        report_progress(st.opt.progress, "iterative", static_cast<double>(i) / levels.size());
        step(levels[i] * st.L);
        if (st.opt.target_parts > 0 && num_parts() <= st.opt.target_parts) break;
    }
    // A last redistribution and refit at the final bound smooths the boundaries of the merges.
    round(st.opt.max_error * st.L);
    report_progress(st.opt.progress, "iterative", 1.0);

    result.segmentation = segmentation();
    result.initial_segments = st.initial_segments;
    result.levels = st.levels;
    result.merges = st.merges;
    result.rejected_rounds = st.rejected_rounds;
    result.initial_seconds = st.initial_seconds;
    result.ranking_fits = st.ranking_fits;
    result.plane_shortcuts = st.plane_shortcuts;
    result.refits = st.refits;
    result.assign_seconds = st.assign_seconds;
    result.fit_seconds = st.fit_seconds;
    result.merge_seconds = st.merge_seconds;
    result.iterative_seconds = clock.seconds();
    long long incidences = 0;
    for (const Seg& s : st.segs) {
        result.total_sq_error += s.sq_error;
        incidences += static_cast<long long>(unique_vertices(st.mesh, s.faces).size());
    }
    result.rms_error = incidences > 0 ? std::sqrt(result.total_sq_error / incidences) : 0.0;
    if (st.opt.target_parts > 0 && num_parts() > st.opt.target_parts) {
        result.status = SegmentStatus::TargetNotReached;
        result.message = std::to_string(num_parts()) + " parts: the error bound " +
                         std::to_string(st.opt.max_error) + " allows no fewer than that (asked " +
                         std::to_string(st.opt.target_parts) + "); raise --max-error for fewer";
    }
    return result;
}

Segmentation Segmenter::segmentation() const {
    const State& st = *state_;
    Segmentation seg;
    seg.face_part = st.face_part;
    std::vector<std::vector<int>> nb = st.neighbor_lists();
    for (size_t i = 0; i < st.segs.size(); ++i) {
        const Seg& s = st.segs[i];
        Part p;
        p.faces = s.faces;
        std::sort(p.faces.begin(), p.faces.end());
        p.conic = s.conic;
        p.kind = s.kind;
        for (int f : p.faces) p.area += face_area(st.mesh, f);
        measure_part(st.mesh, p);
        p.neighbors = nb[i];
        seg.parts.push_back(std::move(p));
    }
    return seg;
}

int measure_part(const TriMesh& mesh, Part& part) {
    const ErrorStats e = vertex_errors(mesh, part.conic, part.faces);
    part.max_error = e.max;
    part.sq_error = e.sq;
    part.rms_error = e.vertices > 0 ? std::sqrt(e.sq / e.vertices) : 0.0;
    return e.vertices;
}

SegmentResult segment(const TriMesh& mesh, const MeshTopology& topology,
                      const SegmentOptions& options) {
    Segmenter segmenter(mesh, topology, options);
    return segmenter.run();
}

std::string check_segmentation(const TriMesh& mesh, const MeshTopology& topology,
                               const Segmentation& seg, double bound_abs) {
    const int nf = mesh.num_faces();
    if (static_cast<int>(seg.face_part.size()) != nf) return "face_part has the wrong size";
    std::vector<int> seen(nf, 0);
    for (size_t p = 0; p < seg.parts.size(); ++p) {
        const Part& part = seg.parts[p];
        if (part.faces.empty()) return "part " + std::to_string(p) + " is empty";
        for (int f : part.faces) {
            if (f < 0 || f >= nf) return "part " + std::to_string(p) + " has a bad face id";
            if (seg.face_part[f] != static_cast<int>(p))
                return "face " + std::to_string(f) + " is listed in part " + std::to_string(p) +
                       " but face_part says " + std::to_string(seg.face_part[f]);
            ++seen[f];
        }
        if (!topology.connected(part.faces))
            return "part " + std::to_string(p) + " is not connected";
        const ErrorStats e = vertex_errors(mesh, part.conic, part.faces);
        if (e.max > bound_abs * (1.0 + 1e-9))
            return "part " + std::to_string(p) + " has a vertex " + std::to_string(e.max) +
                   " from its surface, over the bound " + std::to_string(bound_abs);
    }
    for (int f = 0; f < nf; ++f)
        if (seen[f] != 1) return "face " + std::to_string(f) + " is in " +
                                 std::to_string(seen[f]) + " parts";
    return {};
}

}  // namespace papercraft
