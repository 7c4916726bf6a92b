// Seam extraction (paper §5, DESIGN §7).
//
// 1. Every part's boundary half-edges (an edge of one of its faces whose other side is another
//    part or the mesh border) are chained into closed loops by rotating around each end vertex
//    inside the part, so parts that touch themselves at a vertex still give simple loops.
// 2. A vertex where three or more parts meet, or two parts and the mesh border, is a junction.
//    Junctions are a property of the vertex, so both parts of a seam cut their loops at the same
//    places and each seam is found once and used once from each side.
// 3. Junctions become branch points: s_i(p) = 0 for all parts i there, solved by damped
//    Gauss–Newton from the mesh vertex (a small pull towards the vertex fixes the free
//    directions and keeps nearly tangent surfaces from sending the point away).
// 4. Seam curves: the chain's vertices, iterated (project onto E_a, onto E_b, average with the
//    neighbours), then resampled at the requested spacing and finished with a minimum-norm
//    Gauss–Newton step onto s_a = s_b = 0, so every point lies on both surfaces. Where that
//    exact point lies farther than max_pull from the smoothed one (a flat boundary), the smoothed
//    point is kept and counted.
#include "papercraft/seams/seams.hpp"

#include <Eigen/Dense>
#include <algorithm>
#include <cmath>
#include <map>

#include "papercraft/core/error.hpp"
#include "papercraft/core/geometry.hpp"
#include "papercraft/core/resources.hpp"

namespace papercraft {

namespace {
// How far a seam point may move from its mesh vertex, in units of the larger of its two parts'
// largest vertex errors (the distance a boundary vertex can be from either surface).
constexpr double kSeamReach = 1.5;
}  // namespace

void SeamOptions::validate() const {
    auto fail = [](const std::string& m) { throw InvalidOptionError(m); };
    if (!(spacing > 0.0 && spacing <= 0.1)) fail("seam spacing must be in (0, 0.1]");
    if (smoothing_rounds < 0 || smoothing_rounds > 1000) fail("smoothing_rounds must be in [0, 1000]");
    if (!(max_pull > 0.0 && max_pull <= 1.0)) fail("max_pull must be in (0, 1]");
}

std::vector<Vec3> SeamGraph::loop_points(int part, int loop) const {
    std::vector<Vec3> out;
    for (const SeamUse& use : outlines[part].loops[loop]) {
        const std::vector<Vec3>& pts = seams[use.seam].points;
        const size_t n = pts.size();
        for (size_t k = 0; k < n; ++k) {
            const Vec3& p = use.reversed ? pts[n - 1 - k] : pts[k];
            if (k == 0 && !out.empty()) continue;  // shared with the previous seam's end
            out.push_back(p);
        }
    }
    if (!out.empty() && (out.front() - out.back()).norm() > 0.0) out.push_back(out.front());
    return out;
}

namespace {

struct HalfEdge {
    int face, slot;
    int from, to;
    int label;  // part on the other side, −1 on the mesh border
};

double polyline_length(const std::vector<Vec3>& p) {
    double s = 0.0;
    for (size_t i = 1; i < p.size(); ++i) s += (p[i] - p[i - 1]).norm();
    return s;
}

// Resamples a polyline at equal arc-length steps no longer than h, keeping both ends.
std::vector<Vec3> resample(const std::vector<Vec3>& p, double h) {
    const double total = polyline_length(p);
    if (p.size() < 2 || !(total > 0.0)) return p;
    const int n = std::max(1, static_cast<int>(std::ceil(total / h)));
    std::vector<Vec3> out;
    out.reserve(n + 1);
    out.push_back(p.front());
    size_t seg = 1;
    double seg_start = 0.0;
    for (int k = 1; k < n; ++k) {
        const double target = total * k / n;
        while (seg + 1 < p.size() && seg_start + (p[seg] - p[seg - 1]).norm() < target) {
            seg_start += (p[seg] - p[seg - 1]).norm();
            ++seg;
        }
        const double len = (p[seg] - p[seg - 1]).norm();
        const double t = len > 0.0 ? std::clamp((target - seg_start) / len, 0.0, 1.0) : 0.0;
        out.push_back(p[seg - 1] + t * (p[seg] - p[seg - 1]));
    }
    out.push_back(p.back());
    return out;
}

// Damped Gauss–Newton on s_i(x) = 0 for the given surfaces, pulled weakly towards `anchor`:
// minimises Σ s_i(x)² + μ|x − anchor|². Returns x.
Vec3 solve_on_surfaces(const std::vector<const Conic*>& surfaces, const Vec3& start,
                       const Vec3& anchor, double mu, double tolerance) {
    Vec3 x = start;
    for (int it = 0; it < 60; ++it) {
        Mat3 A = mu * Mat3::Identity();
        Vec3 g = mu * (x - anchor);
        for (const Conic* c : surfaces) {
            const Vec3 n = c->normal_at(x);
            const double s = c->signed_distance(x);
            A += n * n.transpose();
            g += s * n;
        }
        const Vec3 step = A.ldlt().solve(-g);
        if (!step.allFinite()) break;
        x += step;
        if (step.norm() < tolerance) break;
    }
    return x;
}

// Minimum-norm Gauss–Newton onto s_a = s_b = 0 from x (the nearest point of the intersection
// curve, for surfaces that are not tangent there).
Vec3 onto_intersection(const Conic& a, const Conic& b, Vec3 x, double tolerance) {
    for (int it = 0; it < 30; ++it) {
        Eigen::Matrix<double, 2, 3> J;
        J.row(0) = a.normal_at(x).transpose();
        J.row(1) = b.normal_at(x).transpose();
        const Eigen::Vector2d r(a.signed_distance(x), b.signed_distance(x));
        const Eigen::Matrix2d JJ = J * J.transpose() + 1e-12 * Eigen::Matrix2d::Identity();
        const Vec3 step = -J.transpose() * JJ.ldlt().solve(r);
        if (!step.allFinite()) break;
        x += step;
        if (step.norm() < tolerance) break;
    }
    return x;
}

}  // namespace

SeamResult extract_seams(const TriMesh& mesh, const MeshTopology& topo, const Segmentation& seg,
                         const SeamOptions& options) {
    options.validate();
    const Stopwatch clock;
    SeamResult result;
    SeamGraph& graph = result.graph;
    const int np = static_cast<int>(seg.parts.size());
    const double L = std::max(bounding_box(mesh).longest_side(), 1e-300);
    const double tol = 1e-13 * L;
    const double h = options.spacing * L;
    const double max_pull = options.max_pull * L;
    const std::vector<int>& fp = seg.face_part;

    // Parts (and −1 for the border) around every vertex.
    std::vector<std::vector<int>> vertex_parts(mesh.num_vertices());
    for (int f = 0; f < mesh.num_faces(); ++f)
        for (int i = 0; i < 3; ++i) {
            auto& vp = vertex_parts[mesh.F[f][i]];
            vp.push_back(fp[f]);
            if (topo.neighbor(f, i) < 0) {
                vp.push_back(-1);
                vertex_parts[mesh.F[f][(i + 1) % 3]].push_back(-1);
            }
        }
    for (auto& vp : vertex_parts) {
        std::sort(vp.begin(), vp.end());
        vp.erase(std::unique(vp.begin(), vp.end()), vp.end());
    }
    auto is_junction = [&](int v) { return vertex_parts[v].size() >= 3; };

    // 1. Boundary loops of every part.
    auto label_of = [&](int f, int i) {
        const int g = topo.neighbor(f, i);
        return g < 0 ? -1 : fp[g];
    };
    std::vector<std::array<char, 3>> visited(mesh.num_faces(), {0, 0, 0});
    std::vector<std::vector<std::vector<HalfEdge>>> loops(np);
    for (int p = 0; p < np; ++p) {
        for (int f0 : seg.parts[p].faces) {
            for (int i0 = 0; i0 < 3; ++i0) {
                if (visited[f0][i0] || label_of(f0, i0) == p) continue;
                std::vector<HalfEdge> loop;
                int f = f0, i = i0;
                for (size_t guard = 0; guard < 3 * static_cast<size_t>(mesh.num_faces()) + 3; ++guard) {
                    visited[f][i] = 1;
                    loop.push_back({f, i, mesh.F[f][i], mesh.F[f][(i + 1) % 3], label_of(f, i)});
                    // Rotate around the end vertex inside the part to the next boundary edge.
                    const int v = mesh.F[f][(i + 1) % 3];
                    int cf = f, cj = (i + 1) % 3;
                    for (int spin = 0; spin < 4096 && label_of(cf, cj) == p; ++spin) {
                        const int g = topo.neighbor(cf, cj);
                        const int w = mesh.F[cf][(cj + 1) % 3];
                        int k = 0;
                        while (k < 3 && !(mesh.F[g][k] == w && mesh.F[g][(k + 1) % 3] == v)) ++k;
                        PAPERCRAFT_ASSERT(k < 3, "adjacent faces do not share the edge");
                        cf = g;
                        cj = (k + 1) % 3;
                    }
                    f = cf;
                    i = cj;
                    if (f == f0 && i == i0) break;
                }
                loops[p].push_back(std::move(loop));
            }
        }
    }

    // 2. Runs between junctions; each seam once, from its lower-numbered part.
    std::map<int, int> branch_of_vertex;
    auto branch_at = [&](int v) {
        auto it = branch_of_vertex.find(v);
        if (it != branch_of_vertex.end()) return it->second;
        BranchPoint b;
        b.mesh_vertex = v;
        for (int q : vertex_parts[v])
            if (q >= 0) b.parts.push_back(q);
        const int id = static_cast<int>(graph.branches.size());
        graph.branches.push_back(b);
        branch_of_vertex[v] = id;
        return id;
    };
    struct Chain {
        std::vector<int> vertices;
    };
    std::vector<Chain> chains;
    std::map<std::pair<int, int>, int> seam_of_edge;  // directed edge as walked by part_a
    graph.outlines.assign(np, {});
    for (int p = 0; p < np; ++p) {
        for (const std::vector<HalfEdge>& loop : loops[p]) {
            const int n = static_cast<int>(loop.size());
            // Cut positions: half-edge k starts a run if its start vertex is a junction or its
            // label differs from the previous half-edge's.
            std::vector<int> cuts;
            for (int k = 0; k < n; ++k) {
                const HalfEdge& prev = loop[(k + n - 1) % n];
                if (is_junction(loop[k].from) || prev.label != loop[k].label) cuts.push_back(k);
            }
            const bool ring = cuts.empty();
            if (ring) cuts.push_back(0);
            std::vector<SeamUse> uses;
            for (size_t c = 0; c < cuts.size(); ++c) {
                const int begin = cuts[c];
                const int end = c + 1 < cuts.size() ? cuts[c + 1] : cuts[0] + n;
                const HalfEdge& first = loop[begin];
                const int q = first.label;
                if (q >= 0 && q < p) {
                    // Already made from q's side: find it by the edge walked the other way.
                    auto it = seam_of_edge.find({first.to, first.from});
                    PAPERCRAFT_ASSERT(it != seam_of_edge.end(), "seam seen from one side only");
                    uses.push_back({it->second, true});
                    continue;
                }
                Chain chain;
                for (int k = begin; k < end; ++k) chain.vertices.push_back(loop[k % n].from);
                chain.vertices.push_back(loop[(end - 1) % n].to);
                Seam s;
                s.part_a = p;
                s.part_b = q;
                s.closed = ring;
                if (!ring) {
                    s.start = branch_at(chain.vertices.front());
                    s.end = branch_at(chain.vertices.back());
                }
                const int id = static_cast<int>(graph.seams.size());
                for (int k = begin; k < end; ++k) seam_of_edge[{loop[k % n].from, loop[k % n].to}] = id;
                graph.seams.push_back(s);
                chains.push_back(std::move(chain));
                uses.push_back({id, false});
            }
            graph.outlines[p].loops.push_back(std::move(uses));
        }
    }
    report_progress(options.progress, "seams", 0.2);

    // 3. Branch points.
    for (BranchPoint& b : graph.branches) {
        std::vector<const Conic*> surfaces;
        for (int q : b.parts) surfaces.push_back(&seg.parts[q].conic);
        const Vec3 v = mesh.V[b.mesh_vertex];
        Vec3 x = v;
        for (double mu = 1e-10; mu <= 1e2; mu *= 100.0) {
            x = solve_on_surfaces(surfaces, v, v, mu, tol);
            if ((x - v).norm() <= max_pull) break;
        }
        b.position = x;
        for (const Conic* c : surfaces) b.residual = std::max(b.residual, std::abs(c->signed_distance(x)));
    }

    // 4. Seam curves.
    for (size_t si = 0; si < graph.seams.size(); ++si) {
        Seam& s = graph.seams[si];
        const Conic& A = seg.parts[s.part_a].conic;
        const Conic* B = s.part_b >= 0 ? &seg.parts[s.part_b].conic : nullptr;
        std::vector<Vec3> pts;
        for (int v : chains[si].vertices) pts.push_back(mesh.V[v]);
        if (!s.closed) {
            pts.front() = graph.branches[s.start].position;
            pts.back() = graph.branches[s.end].position;
        }
        const size_t n = pts.size();
        // In a ring the last point repeats the first; it moves with it.
        const size_t first = s.closed ? 0 : 1;
        const size_t last = n - 1;  // exclusive: the end is a branch point, or the ring's repeat
        auto project_both = [&](Vec3 x) {
            x = A.project(x);
            if (B) x = B->project(x);
            return x;
        };
        // A border seam is the mesh border projected onto its one surface (DESIGN §7): its
        // corners are the border's, so it is neither smoothed nor resampled.
        // Points stay within `reach` of their mesh vertex: where the two surfaces are nearly
        // tangent or miss each other there, alternating projections would carry the curve far
        // from the boundary and back (a spike in the printed outline).
        const double reach =
            B ? kSeamReach * std::max({seg.parts[s.part_a].max_error, seg.parts[s.part_b].max_error,
                                       options.spacing * L})
              : 0.0;
        const std::vector<Vec3> anchor = pts;
        const int rounds = B ? options.smoothing_rounds : 0;
        for (int round = 0; round < rounds; ++round) {
            double moved = 0.0;
            std::vector<Vec3> proj = pts;
            for (size_t k = first; k < last; ++k) proj[k] = project_both(pts[k]);
            if (s.closed) proj[n - 1] = proj[0];
            for (size_t k = first; k < last; ++k) {
                const Vec3& prev = s.closed && k == 0 ? proj[n - 2] : proj[k - 1];
                const Vec3& next = proj[k + 1];
                Vec3 x = (prev + proj[k] + next) / 3.0;
                const Vec3 away = x - anchor[k];
                if (away.norm() > reach) x = anchor[k] + away * (reach / away.norm());
                moved = std::max(moved, (x - pts[k]).norm());
                pts[k] = x;
            }
            if (s.closed) pts[n - 1] = pts[0];
            if (moved < 1e-9 * L) break;
        }
        if (B) pts = resample(pts, h);
        const size_t m = pts.size();
        for (size_t k = (s.closed ? 0 : 1); k + (s.closed ? 0 : 1) < m; ++k) {
            if (s.closed && k == m - 1) break;
            const Vec3 smooth = project_both(pts[k]);
            Vec3 exact = B ? onto_intersection(A, *B, smooth, tol) : A.project(pts[k]);
            if ((exact - smooth).norm() > max_pull || !exact.allFinite()) {
                exact = smooth;
                ++s.pulled_back;
            }
            pts[k] = exact;
        }
        if (s.closed) pts[m - 1] = pts[0];
        s.points = std::move(pts);
        s.length = polyline_length(s.points);
        for (const Vec3& x : s.points) {
            s.residual_a = std::max(s.residual_a, std::abs(A.signed_distance(x)));
            if (B) s.residual_b = std::max(s.residual_b, std::abs(B->signed_distance(x)));
        }
        result.max_residual = std::max({result.max_residual, s.residual_a, s.residual_b});
        result.pulled_back += s.pulled_back;
        if ((si & 63) == 0)
            report_progress(options.progress, "seams",
                            0.2 + 0.8 * static_cast<double>(si) / graph.seams.size());
    }

    // Outer loop first: the longest.
    for (PartOutline& o : graph.outlines) {
        auto loop_length = [&](const std::vector<SeamUse>& loop) {
            double len = 0.0;
            for (const SeamUse& u : loop) len += graph.seams[u.seam].length;
            return len;
        };
        std::stable_sort(o.loops.begin(), o.loops.end(), [&](const auto& x, const auto& y) {
            return loop_length(x) > loop_length(y);
        });
    }
    result.seconds = clock.seconds();
    report_progress(options.progress, "seams", 1.0);
    return result;
}

std::string check_seam_graph(const SeamGraph& graph, int num_parts) {
    if (static_cast<int>(graph.outlines.size()) != num_parts) return "one outline per part expected";
    std::vector<int> uses_a(graph.seams.size(), 0), uses_b(graph.seams.size(), 0);
    for (int p = 0; p < num_parts; ++p) {
        const PartOutline& o = graph.outlines[p];
        if (o.loops.empty()) return "part " + std::to_string(p) + " has no outline";
        for (size_t l = 0; l < o.loops.size(); ++l) {
            const auto& loop = o.loops[l];
            for (size_t k = 0; k < loop.size(); ++k) {
                const Seam& s = graph.seams[loop[k].seam];
                if (s.part_a == p && !loop[k].reversed) ++uses_a[loop[k].seam];
                else if (s.part_b == p && loop[k].reversed) ++uses_b[loop[k].seam];
                else return "part " + std::to_string(p) + " uses a seam that is not its own";
                const Seam& next = graph.seams[loop[(k + 1) % loop.size()].seam];
                const Vec3 end = loop[k].reversed ? s.points.front() : s.points.back();
                const bool next_rev = loop[(k + 1) % loop.size()].reversed;
                const Vec3 start = next_rev ? next.points.back() : next.points.front();
                if ((end - start).norm() > 0.0)
                    return "loop " + std::to_string(l) + " of part " + std::to_string(p) +
                           " is not closed between consecutive seams";
            }
        }
    }
    for (size_t s = 0; s < graph.seams.size(); ++s) {
        if (uses_a[s] != 1) return "seam " + std::to_string(s) + " is not used once by its part_a";
        if (graph.seams[s].part_b >= 0 && uses_b[s] != 1)
            return "seam " + std::to_string(s) + " is not used once by its part_b";
    }
    return {};
}

}  // namespace papercraft
