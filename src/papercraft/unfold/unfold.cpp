// Unfolding (DESIGN §8).
//
// For each part, the 3D outline loops (from the seam graph) are developed with the part's
// surface's development map. The printed side is the outside: when the surface normal N points
// into the model (area-weighted disagreement with the face normals) the map is mirrored, so the
// outline always runs counter-clockwise around the part on paper.
//
// Curved parts: the angle φ of every outline point about the axis is measured. A loop whose φ
// winds once round the axis makes the part a ring, which is cut along the generator at φ0 (the
// shortest cut that crosses each winding loop once and no other loop): the two winding loops are
// joined by the two copies of the cut, or, for a cone cap around its apex, the one winding loop
// is joined to the apex. Otherwise φ0 goes in the middle of the largest gap of all the outline's
// angles.
//
// The flat outline is triangulated (triangulate.hpp) and rolled back onto the surface: that is
// the 3D paper model, so model and print come from one polygon.
#include "papercraft/unfold/unfold.hpp"

#include <tbb/parallel_for.h>

#include <algorithm>
#include <cmath>
#include <limits>
#include <map>
#include <mutex>
#include <numeric>
#include <numbers>
#include <optional>
#include <tuple>

#include "papercraft/core/error.hpp"
#include "papercraft/core/geometry.hpp"
#include "papercraft/core/resources.hpp"
#include "papercraft/surface/development.hpp"
#include "papercraft/unfold/triangulate.hpp"

namespace papercraft {

void UnfoldOptions::validate() const {
    if (!(max_edge_change > 0.0 && max_edge_change <= 0.1))
        throw InvalidOptionError("max_edge_change must be in (0, 0.1]");
    if (!(max_edge > 0.0 && max_edge <= 1.0))
        throw InvalidOptionError("max_edge must be in (0, 1]");
    if (!(min_edge > 0.0 && min_edge <= max_edge))
        throw InvalidOptionError("min_edge must be in (0, max_edge]");
    if (!(model_outline_tolerance >= 0.0 && model_outline_tolerance <= 0.001))
        throw InvalidOptionError("model_outline_tolerance must be in [0, 0.001]");
}

namespace {

constexpr double kTwoPi = 2.0 * std::numbers::pi;

// A stretch of 3D outline belonging to one seam (seam −1: a ring cut), with both end points.
struct Piece3 {
    int seam = -1;
    bool reversed = false;
    std::vector<Vec3> points;
};

// Middle of the largest gap between the sorted angles (in (−π, π]); 0 when there are none.
double largest_gap_middle(std::vector<double> angles) {
    if (angles.empty()) return 0.0;
    std::sort(angles.begin(), angles.end());
    double best_gap = angles.front() + kTwoPi - angles.back(),
           best_mid = angles.back() + 0.5 * best_gap;
    for (size_t i = 1; i < angles.size(); ++i) {
        const double gap = angles[i] - angles[i - 1];
        if (gap > best_gap) best_gap = gap, best_mid = angles[i - 1] + 0.5 * gap;
    }
    return best_mid;
}

// x wrapped into [−π, π]. The differences of two angles in (−π, π] (nearly all calls) take no
// fmod, which is slow: x + π in [2π, 4π) is brought down by 2π exactly (Sterbenz), as fmod
// does; the result is fmod's to the bit.
double wrap_pi(double x) {
    double s = x + std::numbers::pi;
    if (s >= kTwoPi && s < 2.0 * kTwoPi) {
        s -= kTwoPi;
    } else if (!(s >= 0.0 && s < kTwoPi)) {
        s = std::fmod(s, kTwoPi);
        if (s < 0) s += kTwoPi;
    }
    return s - std::numbers::pi;
}

// How often a closed loop of angles crosses the generator at angle phi0.
int crossings(const std::vector<double>& angles, double phi0) {
    if (angles.empty()) return 0;
    int n = 0;
    const double first = wrap_pi(angles[0] - phi0);
    double a = first;
    for (size_t i = 0; i < angles.size(); ++i) {
        const double b = i + 1 < angles.size() ? wrap_pi(angles[i + 1] - phi0) : first;
        if (((a <= 0.0 && b > 0.0) || (a > 0.0 && b <= 0.0)) && std::abs(a - b) < std::numbers::pi)
            ++n;
        a = b;
    }
    return n;
}

// Where a closed loop first crosses the generator at angle phi0 along a segment short enough
// for start_at_cut() to split there, or nullopt.
// Where a segment between angles a and b (measured from a cut's generator, in (−π, π])
// crosses that generator (ψ = 0, not ±π: a and b on both sides of 0 and close), as a fraction
// of the segment, or nullopt.
std::optional<double> crosses_cut(double a, double b) {
    if (!((a <= 0.0 && b > 0.0) || (a >= 0.0 && b < 0.0)) || std::abs(a - b) > 1.0)
        return std::nullopt;
    return a == b ? 0.0 : a / (a - b);
}

std::optional<Vec3> crossing_point(const std::vector<Vec3>& pts, const std::vector<double>& angles,
                                   double phi0) {
    for (size_t i = 0; i < angles.size(); ++i) {
        const size_t j = (i + 1) % angles.size();
        if (const auto t = crosses_cut(wrap_pi(angles[i] - phi0), wrap_pi(angles[j] - phi0)))
            return pts[i] + *t * (pts[j] - pts[i]);
    }
    return std::nullopt;
}

// Total turn of a closed loop about the axis, in turns (rounded).
int winding(const Development& dev, const std::vector<Vec3>& loop) {
    double total = 0.0;
    for (size_t i = 0; i < loop.size(); ++i)
        total += wrap_pi(dev.angle_of(loop[(i + 1) % loop.size()]) - dev.angle_of(loop[i]));
    return static_cast<int>(std::lround(total / kTwoPi));
}

// The 3D pieces of one loop of `part`, and its points (closed: no repeated last point).
std::vector<Piece3> loop_pieces(const SeamGraph& graph, int part, const std::vector<SeamUse>& loop) {
    std::vector<Piece3> pieces;
    for (const SeamUse& use : loop) {
        Piece3 p;
        p.seam = use.seam;
        p.reversed = use.reversed;
        p.points = graph.seams[use.seam].printed_by(part);
        if (use.reversed) std::reverse(p.points.begin(), p.points.end());
        pieces.push_back(std::move(p));
    }
    return pieces;
}

std::vector<Vec3> pieces_points(const std::vector<Piece3>& pieces) {
    std::vector<Vec3> pts;
    for (const Piece3& p : pieces)
        for (size_t k = 0; k + 1 < p.points.size(); ++k) pts.push_back(p.points[k]);
    return pts;
}

// Rotates a winding loop so that it starts where it crosses the generator at ψ = 0 (φ = φ0),
// splitting the piece there. Returns false if no crossing is found.
bool start_at_cut(const Development& dev, std::vector<Piece3>& pieces) {
    const double phi0 = dev.options().angle_origin;
    for (size_t pi = 0; pi < pieces.size(); ++pi) {
        const std::vector<Vec3>& pts = pieces[pi].points;
        for (size_t k = 0; k + 1 < pts.size(); ++k) {
            const std::optional<double> t = crosses_cut(wrap_pi(dev.angle_of(pts[k]) - phi0),
                                                        wrap_pi(dev.angle_of(pts[k + 1]) - phi0));
            if (!t) continue;
            const Vec3 x = pts[k] + *t * (pts[k + 1] - pts[k]);
            Piece3 head = pieces[pi], tail = pieces[pi];
            head.points.assign(pts.begin(), pts.begin() + static_cast<long>(k) + 1);
            head.points.push_back(x);
            tail.points.assign(pts.begin() + static_cast<long>(k) + 1, pts.end());
            tail.points.insert(tail.points.begin(), x);
            std::vector<Piece3> rotated;
            rotated.push_back(tail);
            for (size_t j = pi + 1; j < pieces.size(); ++j) rotated.push_back(pieces[j]);
            for (size_t j = 0; j < pi; ++j) rotated.push_back(pieces[j]);
            rotated.push_back(head);
            // Drop pieces degenerated to a point by the split.
            rotated.erase(std::remove_if(rotated.begin(), rotated.end(),
                                         [](const Piece3& p) {
                                             return p.points.size() < 2 ||
                                                    (p.points.size() == 2 &&
                                                     (p.points[0] - p.points[1]).norm() == 0.0);
                                         }),
                          rotated.end());
            pieces = std::move(rotated);
            return true;
        }
    }
    return false;
}

// A flat piece: 2D points with both ends.
struct Piece2 {
    int seam = -1;
    bool reversed = false;
    std::vector<Vec2> points;
};

// Develops pieces with continuous (unwrapped) angles starting from ψ_start (each piece's first
// point repeats the last of the one before). `psi_range`, if given, receives the smallest and
// the largest ψ used.
std::vector<Piece2> develop_pieces(const Development& dev, const std::vector<Piece3>& pieces,
                                   double psi_start,
                                   std::pair<double, double>* psi_range = nullptr) {
    std::vector<Piece2> out;
    double psi = psi_start, lo = psi_start, hi = psi_start;
    std::vector<double> angles;
    for (const Piece3& p : pieces) {
        out.push_back({p.seam, p.reversed, dev.develop_curve(p.points, psi, &angles)});
        if (angles.empty()) continue;
        psi = angles.back();
        lo = std::min(lo, *std::min_element(angles.begin(), angles.end()));
        hi = std::max(hi, *std::max_element(angles.begin(), angles.end()));
    }
    if (psi_range) *psi_range = {lo, hi};
    return out;
}

// Joins flat pieces into one closed loop (dropping each piece's last point, shared with the
// next) and records the pieces.
void append_loop(FlatPart& fp, const std::vector<Piece2>& pieces) {
    // A loop with fewer than three points encloses nothing (a seam ring that collapsed): it is
    // left out, with its pieces.
    size_t total = 0;
    for (const Piece2& p : pieces) total += p.points.empty() ? 0 : p.points.size() - 1;
    if (total < 3) return;
    const int loop = static_cast<int>(fp.loops.size());
    std::vector<Vec2> pts;
    for (const Piece2& p : pieces) {
        FlatSeamPiece piece;
        piece.seam = p.seam;
        piece.loop = loop;
        piece.begin = static_cast<int>(pts.size());
        piece.count = static_cast<int>(p.points.size());
        piece.reversed = p.reversed;
        fp.pieces.push_back(piece);
        for (size_t k = 0; k + 1 < p.points.size(); ++k) pts.push_back(p.points[k]);
    }
    fp.loops.push_back(std::move(pts));
}

// Flat length of a seam piece along its loop.
double piece_length(const std::vector<Vec2>& loop, const FlatSeamPiece& piece) {
    const size_t n = loop.size();
    double len = 0.0;
    for (int k = 0; k + 1 < piece.count; ++k)
        len += (loop[(piece.begin + k + 1) % n] - loop[(piece.begin + k) % n]).norm();
    return len;
}

}  // namespace

// Largest area, as a fraction of its loop's, of a loop cut out of a flat outline because it runs
// the wrong way round (see remove_local_crossings). Measured (session 7, --size 150mm, parts
// over themselves): knight 4 → 2, armadillo 2 → 1, cow 4 → 3, elephant 3 → 2, lion 4 → 3 with
// 0.1 and with 0.25; truck 25 → 25 with 0.1, 23 with 0.25 and 21 without a bound. Truck has
// outlines that run clockwise as a whole, where a bound matters most.
constexpr double kInvertedLoopArea = 0.1;
// Largest area, as a fraction of its loop's, of a loop through one branch point cut out at any
// length: the two seams leaving the branch point cross beyond it, and the corner's tip lies
// over the part. Sweep of session 7 (31 kits): parts over themselves 68 → 64 (knight 3 → 1,
// ogre 9 → 7), no Hausdorff distance changed.
constexpr double kCornerTipArea = 0.05;
// Longest seam piece, as a fraction of its loop's perimeter, that may go with a loop cut out
// (its seam is then printed on the neighbour only, and layout gives it no tab). Sweep of
// session 7: parts over themselves 64 → 61 with 0.01, 58 with 0.03, 51 without a bound (where
// pieces of up to 20 mm went).
constexpr double kLostPieceLength = 0.03;

namespace {

// Whether `piece` of `loop` may lose all its points where a crossing is removed: a seam's or
// a ring cut's piece of at most kLostPieceLength of the loop's perimeter (the seam is then
// printed on the other part only; the cut's other copy is glued to nothing), never a free
// edge, which closes the outline.
bool may_lose(const std::vector<Vec2>& loop, const FlatSeamPiece& piece) {
    if (piece.seam < 0 && piece.cut_twin < 0) return false;
    double perimeter = 0.0;
    for (size_t k = 0; k < loop.size(); ++k) perimeter += (loop[(k + 1) % loop.size()] - loop[k]).norm();
    return piece_length(loop, piece) <= kLostPieceLength * perimeter;
}

// Smallest piece of paper kept, as a fraction of a part's paper, where an outline is replaced
// by its paper's boundary (apply_paper). Session 8 sweep: pieces of 2–30 % (amo, igea,
// bunny00, cow) are real; below 1 % they were slivers between a loop and one running close
// beside it and crossing it (elephant's part 19: 24 of them, 0.2 % in all).
constexpr double kMinPaperPiece = 0.01;

// Least paper, as a fraction of the part's area, remove_local_crossings may leave of an outline
// crossing itself; with less, the outline stays as it is, over itself, and the pipeline splits
// the part. Session 20: boeing.off's wing, a plane part whose seams with four cylinders run
// across its seam with the fuselage on its print, kept 7 % of its paper in five scraps
// (Hausdorff 0.040 → 0.106 L once a tip beside it moved); with the floor, 0.040. Over the 140
// libcgal-demo kits seams apart 309 → 297, but parts over themselves 39 → 44 (cheese's tiny
// parts, 2 → 5); the 20 shared kits unchanged. A half changes ogre (79 → 81 parts, 13 → 17
// seams apart); a third is the same as a quarter on ogre and boeing.
constexpr double kMinPaperKept = 0.25;

// The boundary of a crossing outline's paper, with each point's source (loop, edge).
struct PaperLoops {
    std::vector<std::vector<Vec2>> loops;
    std::vector<std::vector<std::pair<int, int>>> src;
};

// The paper of a part whose loops cross (DESIGN §8): where their winding number is positive.
// Its boundary is made of the arcs of the loops between crossing points that have paper on
// their left and none on their right, joined at the crossing points into loops. Paper twice
// over (winding 2) is printed once: the development of a plane, a cone or a cylinder is one to
// one, so there the mesh has two sheets at one place (a thin part, modelled by one surface as
// in paper §6) or a seam curls over itself. The paper may come out in several pieces (more
// than one outer loop): where the outline turned inside out across the part, the paper falls
// apart there. Each point keeps the edge it lies on (a crossing point, the edge it starts),
// so the pieces can be rebuilt (apply_paper). nullopt where the loops do not cross, where
// edges touch or overlap, where an arc has paper on its right and none on its left, or where
// arcs do not join one way only.
std::optional<PaperLoops> paper_loops(const FlatPart& fp) {
    const std::vector<std::vector<Vec2>>& loops = fp.loops;
    const int nl = static_cast<int>(loops.size());
    // 1. Proper crossings between non-adjacent edges, by a sweep over x.
    struct Edge {
        int loop, k;
        double x0, x1;
    };
    std::vector<Edge> edges;
    for (int l = 0; l < nl; ++l)
        for (int k = 0; k < static_cast<int>(loops[l].size()); ++k) {
            const Vec2 &a = loops[l][k], &b = loops[l][(k + 1) % loops[l].size()];
            edges.push_back({l, k, std::min(a.x(), b.x()), std::max(a.x(), b.x())});
        }
    std::sort(edges.begin(), edges.end(), [](const Edge& u, const Edge& v) {
        return std::tie(u.x0, u.loop, u.k) < std::tie(v.x0, v.loop, v.k);
    });
    struct Event {
        int k;     // edge of the loop
        double t;  // where along it
        int node;  // crossing point
    };
    std::vector<std::vector<Event>> events(nl);
    std::vector<Vec2> nodes;
    for (size_t e = 0; e < edges.size(); ++e) {
        const Edge& u = edges[e];
        const std::vector<Vec2>& lu = loops[u.loop];
        const Vec2 &p1 = lu[u.k], &p2 = lu[(u.k + 1) % lu.size()];
        for (size_t f = e + 1; f < edges.size() && edges[f].x0 <= u.x1; ++f) {
            const Edge& v = edges[f];
            const std::vector<Vec2>& lv = loops[v.loop];
            const int nv = static_cast<int>(lv.size());
            if (u.loop == v.loop && ((u.k + 1) % nv == v.k || (v.k + 1) % nv == u.k)) continue;
            const Vec2 &q1 = lv[v.k], &q2 = lv[(v.k + 1) % nv];
            // Edges that share a point (loops split where a part is pinched to a point) meet
            // there without crossing, as find_crossing() takes them.
            if (p1 == q1 || p1 == q2 || p2 == q1 || p2 == q2) continue;
            if (std::max(q1.y(), q2.y()) < std::min(p1.y(), p2.y()) ||
                std::min(q1.y(), q2.y()) > std::max(p1.y(), p2.y()))
                continue;
            const Vec2 d = p2 - p1, g = q2 - q1;
            const double den = cross2(d, g);
            const double ta = den == 0.0 ? -1.0 : cross2(q1 - p1, g) / den;
            const double tb = den == 0.0 ? -1.0 : cross2(q1 - p1, d) / den;
            if (den == 0.0 || ta <= 0.0 || ta >= 1.0 || tb <= 0.0 || tb >= 1.0) {
                // Touching or overlapping edges have no crossing point to join arcs at.
                const bool touch = den == 0.0 ? std::abs(cross2(q1 - p1, d)) == 0.0
                                              : ta >= 0.0 && ta <= 1.0 && tb >= 0.0 && tb <= 1.0;
                if (touch) return std::nullopt;
                continue;
            }
            const int node = static_cast<int>(nodes.size());
            nodes.push_back(p1 + ta * d);
            events[u.loop].push_back({u.k, ta, node});
            events[v.loop].push_back({v.k, tb, node});
        }
    }
    if (nodes.empty()) return std::nullopt;
    // 2. Arcs: each loop between consecutive crossing points (a loop without any is one arc).
    struct Arc {
        int loop, from_node, to_node;  // −1, −1: a whole loop
        std::vector<Vec2> pts;         // from its first point (a crossing point) to the last
                                       // before its end
        std::vector<int> edge;         // per point, the loop edge it starts
    };
    std::vector<Arc> arcs;
    for (int l = 0; l < nl; ++l) {
        const std::vector<Vec2>& L = loops[l];
        const int n = static_cast<int>(L.size());
        std::vector<Event>& ev = events[l];
        std::sort(ev.begin(), ev.end(),
                  [](const Event& u, const Event& v) { return std::tie(u.k, u.t) < std::tie(v.k, v.t); });
        if (ev.empty()) {
            Arc arc{l, -1, -1, L, {}};
            for (int k = 0; k < n; ++k) arc.edge.push_back(k);
            arcs.push_back(std::move(arc));
            continue;
        }
        for (size_t e = 0; e < ev.size(); ++e) {
            const Event &u = ev[e], &v = ev[(e + 1) % ev.size()];
            Arc arc{l, u.node, v.node, {nodes[u.node]}, {u.k}};
            // Loop points after u's edge start, up to v's edge start.
            int count = ((v.k - u.k) % n + n) % n;
            if (ev.size() == 1 || (count == 0 && e + 1 == ev.size())) count = count == 0 ? n : count;
            for (int c = 1; c <= count; ++c) {
                arc.pts.push_back(L[(u.k + c) % n]);
                arc.edge.push_back((u.k + c) % n);
            }
            arcs.push_back(std::move(arc));
        }
    }
    // 3. Which arcs bound the paper: the winding number just left and right of each.
    double extent = 0.0;
    for (const auto& l : loops)
        for (const Vec2& v : l) extent = std::max(extent, v.cwiseAbs().maxCoeff());
    const double eps = 1e-9 * std::max(extent, 1e-300);
    std::vector<char> keep(arcs.size(), 0);
    for (size_t i = 0; i < arcs.size(); ++i) {
        const Arc& arc = arcs[i];
        std::vector<Vec2> line = arc.pts;
        line.push_back(arc.to_node >= 0 ? nodes[arc.to_node] : arc.pts.front());
        const size_t e = (line.size() - 1) / 2;
        const Vec2 dir = line[e + 1] - line[e];
        if (dir.norm() == 0.0) return std::nullopt;
        const Vec2 mid = 0.5 * (line[e] + line[e + 1]);
        const Vec2 left = Vec2(-dir.y(), dir.x()).normalized() * eps;
        const int wl = winding_number(loops, mid + left), wr = winding_number(loops, mid - left);
        if (wr > 0 && wl <= 0) return std::nullopt;  // paper on the wrong side
        keep[i] = wl > 0 && wr <= 0;
    }
    // 4. Join the kept arcs at their crossing points: one leaves where one arrives.
    std::vector<int> leaving(nodes.size(), -1);
    for (size_t i = 0; i < arcs.size(); ++i) {
        if (!keep[i] || arcs[i].from_node < 0) continue;
        if (leaving[arcs[i].from_node] >= 0) return std::nullopt;
        leaving[arcs[i].from_node] = static_cast<int>(i);
    }
    std::vector<std::vector<Vec2>> out;
    std::vector<std::vector<std::pair<int, int>>> out_src;  // per point: (loop, edge)
    std::vector<char> used(arcs.size(), 0);
    for (size_t i = 0; i < arcs.size(); ++i) {
        if (!keep[i] || used[i]) continue;
        std::vector<Vec2> pts;
        std::vector<std::pair<int, int>> src;
        for (int j = static_cast<int>(i); j >= 0 && !used[j];) {
            used[j] = 1;
            const Arc& arc = arcs[j];
            for (size_t k = 0; k < arc.pts.size(); ++k) {
                pts.push_back(arc.pts[k]);
                src.emplace_back(arc.loop, arc.edge[k]);
            }
            if (arc.to_node < 0) break;
            j = leaving[arc.to_node];
            if (j < 0) return std::nullopt;  // nothing leaves where this arrives
        }
        if (pts.size() < 3) return std::nullopt;
        out.push_back(std::move(pts));
        out_src.push_back(std::move(src));
    }
    return PaperLoops{std::move(out), std::move(out_src)};
}

// Replaces fp's loops by `paper` (paper_loops of them), each piece of paper its outer loop
// then its holes, the largest first; with `drop_slivers`, pieces under kMinPaperPiece of the
// paper go with their holes. Refused (false, nothing changed): regions turned inside out, or
// slivers dropped, of more than `max_inverted` of the paper kept; a piece that may not lose
// all its points (may_lose); a ring cut in two runs.
bool apply_paper(FlatPart& fp, const PaperLoops& paper, double max_inverted, bool drop_slivers) {
    const std::vector<std::vector<Vec2>>& loops = fp.loops;
    double kept = 0.0, before = 0.0;
    for (const auto& l : loops) before += signed_area(l);
    for (const auto& l : paper.loops) kept += signed_area(l);
    const std::vector<std::vector<int>> pieces = paper_pieces(paper.loops);
    if (pieces.empty() || kept - before > max_inverted * kept) return false;
    std::vector<std::vector<Vec2>> out;
    std::vector<std::vector<std::pair<int, int>>> out_src;
    double dropped = 0.0;
    for (const std::vector<int>& piece : pieces) {
        double area = 0.0;
        for (int l : piece) area += signed_area(paper.loops[l]);
        if (drop_slivers && area < kMinPaperPiece * kept) {
            dropped += area;
            continue;
        }
        for (int l : piece) out.push_back(paper.loops[l]), out_src.push_back(paper.src[l]);
    }
    if (out.empty() || dropped > max_inverted * kept) return false;
    if (find_crossing(out, true)) return false;
    // 6. Pieces from their points' owners.
    std::vector<std::vector<int>> owner(loops.size());
    for (size_t l = 0; l < loops.size(); ++l) owner[l].assign(loops[l].size(), -1);
    for (size_t pc = 0; pc < fp.pieces.size(); ++pc) {
        const FlatSeamPiece& piece = fp.pieces[pc];
        const int n = static_cast<int>(loops[piece.loop].size());
        for (int k = 0; k + 1 < piece.count; ++k)
            owner[piece.loop][(piece.begin + k) % n] = static_cast<int>(pc);
    }
    std::vector<std::vector<std::tuple<int, int, int>>> runs(fp.pieces.size());  // loop, begin, points
    for (size_t l = 0; l < out.size(); ++l) {
        const int size = static_cast<int>(out[l].size());
        std::vector<int> own(size);
        for (int k = 0; k < size; ++k) {
            own[k] = owner[out_src[l][k].first][out_src[l][k].second];
            if (own[k] < 0) return false;
        }
        int start = 0;
        while (start < size && own[start] == own[(start + size - 1) % size]) ++start;
        if (start == size) start = 0;  // one owner all round
        for (int k = 0; k < size;) {
            const int first = (start + k) % size, o = own[first];
            int len = 0;
            while (k < size && own[(start + k) % size] == o) ++k, ++len;
            runs[o].emplace_back(static_cast<int>(l), first, len);
        }
    }
    std::vector<FlatSeamPiece> left;
    std::vector<int> index(fp.pieces.size(), -1);
    for (size_t pc = 0; pc < fp.pieces.size(); ++pc) {
        const FlatSeamPiece& piece = fp.pieces[pc];
        if (runs[pc].empty()) {
            if (!may_lose(loops[piece.loop], piece)) return false;
            continue;
        }
        if (piece.cut_twin >= 0 && runs[pc].size() != 1) return false;
        index[pc] = static_cast<int>(left.size());
        for (const auto& [l, begin, len] : runs[pc]) {
            FlatSeamPiece q = piece;
            q.loop = l;
            q.begin = begin;
            q.count = len + 1;
            left.push_back(q);
        }
    }
    for (FlatSeamPiece& piece : left)
        if (piece.cut_twin >= 0) piece.cut_twin = index[piece.cut_twin];  // −1 if it went
    fp.pieces = std::move(left);
    fp.loops = std::move(out);
    return true;
}

}  // namespace

namespace {

// remove_local_crossings without its floor, on an outline known to cross itself.
int remove_crossings(FlatPart& fp) {
    // The paper's boundary first, without its slivers if their seam pieces may go, else with
    // them. Where it is refused (a region turned inside out too large for the whole outline,
    // loops that touch, a long piece lost), the local rules below cut out what they may, one
    // loop at a time, and where they stop the paper's boundary is tried again on what is left.
    // Sweep of session 8 (31 kits): parts over themselves 37 with the paper's boundary alone,
    // 34 with it only where the local rules stop, 33 with it first.
    auto paper_boundary = [&fp] {
        const std::optional<PaperLoops> paper = paper_loops(fp);
        return paper && (apply_paper(fp, *paper, kInvertedLoopArea, true) ||
                         apply_paper(fp, *paper, kInvertedLoopArea, false));
    };
    if (paper_boundary()) return 1;  // the caller found a crossing
    int removed = 0;
    for (int pass = 0; pass < 256; ++pass) {
        const std::optional<PolylineCrossing> c = find_crossing(fp.loops, true);
        if (!c) break;
        auto last_resort = [&] {
            if (removed > 0 && paper_boundary()) ++removed;
        };
        if (c->line_i != c->line_j) {
            last_resort();
            break;
        }
        std::vector<Vec2>& loop = fp.loops[c->line_i];
        const int n = static_cast<int>(loop.size());
        const Vec2 &p1 = loop[c->i], &p2 = loop[(c->i + 1) % n];
        const Vec2 &q1 = loop[c->j], &q2 = loop[(c->j + 1) % n];
        const Vec2 d = p2 - p1, e = q2 - q1;
        const double t = cross2(q1 - p1, e) / cross2(d, e);
        const Vec2 x = p1 + t * d;
        // The run of points cut out: i+1 … j, or (the other way round) j+1 … i, modulo n; with
        // the crossing point it closes a loop of its own.
        const double whole = signed_area(loop);
        auto way = [&](bool forward) {
            const int inner = c->j - c->i;
            const int first = forward ? c->i + 1 : c->j + 1;
            const int count = forward ? inner : n - inner;
            std::vector<Vec2> cut = {x};
            for (int k = 0; k < count; ++k) cut.push_back(loop[(first + k) % n]);
            return std::tuple{first, count, signed_area(cut)};
        };
        // The shorter way round goes if it is small (a zigzag, a crossing beside a branch
        // point); either way goes if it runs against the loop (the outline turned inside out
        // between two seams that cross: no paper there), or if it holds one branch point (a
        // piece starts in it: the two seams leaving that point cross beyond it, and the
        // corner's tip lies over the part) and little area.
        auto may_go = [&](int from, int points, double a, bool shorter) {
            int starts = 0;
            for (const FlatSeamPiece& piece : fp.pieces)
                if (piece.loop == c->line_i && ((piece.begin - from) % n + n) % n < points)
                    ++starts;
            const double share = std::abs(a) / std::abs(whole);
            return (shorter && points <= std::max(8, n / 4) && share <= 0.02) ||
                   (a * whole < 0.0 && share <= kInvertedLoopArea) ||
                   (starts == 1 && share <= kCornerTipArea);
        };
        const bool shorter_forward = c->j - c->i <= n - (c->j - c->i);
        auto [first, count, area] = way(shorter_forward);
        if (!may_go(first, count, area, true)) {
            std::tie(first, count, area) = way(!shorter_forward);
            if (!may_go(first, count, area, false)) {
                last_resort();
                break;
            }
        }
        // Owner piece of every point of this loop (each piece owns its points but its last,
        // which is the next piece's first).
        std::vector<int> owner(n, -1);
        for (size_t pc = 0; pc < fp.pieces.size(); ++pc) {
            const FlatSeamPiece& piece = fp.pieces[pc];
            if (piece.loop != c->line_i) continue;
            for (int k = 0; k + 1 < piece.count; ++k)
                owner[(piece.begin + k) % n] = static_cast<int>(pc);
        }
        std::vector<char> drop(n, 0);
        for (int k = 0; k < count; ++k) drop[(first + k) % n] = 1;
        std::vector<int> kept(fp.pieces.size(), 0);
        for (int k = 0; k < n; ++k)
            if (!drop[k] && owner[k] >= 0) ++kept[owner[k]];
        // A piece with no point left (the crossing point goes to the owner of the first dropped
        // point) goes too if it is short: its seam is then printed on its other part only. A
        // short copy of a ring cut may go too (a band cut through its neck, where the two
        // edges cross just before the cut): the other copy is then an edge glued to nothing.
        // Never a free edge, which closes the outline.
        std::vector<bool> lost(fp.pieces.size(), false);
        bool refuse = false;
        for (size_t pc = 0; pc < fp.pieces.size(); ++pc) {
            const FlatSeamPiece& piece = fp.pieces[pc];
            lost[pc] = piece.loop == c->line_i && kept[pc] == 0 &&
                       static_cast<int>(pc) != owner[first % n];
            if (lost[pc]) refuse |= !may_lose(loop, piece);
        }
        if (refuse) {
            last_resort();
            break;
        }
        // The crossing point takes the place of the first dropped point, with its owner.
        std::vector<Vec2> pts;
        std::vector<int> own;
        for (int k = 0; k < n; ++k) {
            if (k == first % n) {
                pts.push_back(x);
                own.push_back(owner[k]);
            }
            if (drop[k]) continue;
            pts.push_back(loop[k]);
            own.push_back(owner[k]);
        }
        // Rebuild the pieces of this loop from their owned runs (runs are contiguous and in
        // loop order; the one that wraps round the end starts late; a piece that is the whole
        // loop starts at 0). The result must tile the loop, else the removal is not made.
        std::vector<FlatSeamPiece> pieces = fp.pieces;
        const int m = static_cast<int>(pts.size());
        int covered = 0;
        for (size_t pc = 0; pc < pieces.size(); ++pc) {
            FlatSeamPiece& piece = pieces[pc];
            if (piece.loop != c->line_i || lost[pc]) continue;
            int begin = -1, cnt = 0;
            for (int k = 0; k < m; ++k) {
                if (own[k] != static_cast<int>(pc)) continue;
                ++cnt;
                if (own[(k + m - 1) % m] != static_cast<int>(pc)) begin = k;
            }
            piece.begin = begin < 0 ? 0 : begin;
            piece.count = cnt + 1;
            covered += cnt;
        }
        bool tiles = covered == m;
        for (size_t pc = 0; pc < pieces.size(); ++pc) {
            const FlatSeamPiece& piece = pieces[pc];
            if (piece.loop == c->line_i && !lost[pc])
                tiles &= own[piece.begin] == own[(piece.begin + piece.count - 2) % m] &&
                         (piece.count - 1 == m ||
                          own[(piece.begin + piece.count - 1) % m] != own[piece.begin]);
        }
        if (!tiles) {
            last_resort();
            break;
        }
        // Drop the lost pieces; ring cuts' twins are indices into the list.
        std::vector<int> index(pieces.size(), -1);
        std::vector<FlatSeamPiece> left;
        for (size_t pc = 0; pc < pieces.size(); ++pc)
            if (!lost[pc]) {
                index[pc] = static_cast<int>(left.size());
                left.push_back(pieces[pc]);
            }
        for (FlatSeamPiece& piece : left)
            if (piece.cut_twin >= 0) piece.cut_twin = index[piece.cut_twin];  // −1 if it went
        fp.pieces = std::move(left);
        loop = std::move(pts);
        ++removed;
    }
    return removed;
}

}  // namespace

int remove_local_crossings(FlatPart& fp, double min_paper) {
    if (!find_crossing(fp.loops, true)) return 0;
    FlatPart before = fp;
    const int removed = remove_crossings(fp);
    if (removed > 0 && total_signed_area(fp.loops) < min_paper) {
        fp = std::move(before);
        return 0;
    }
    return removed;
}

bool polygons_self_intersect(const std::vector<std::vector<Vec2>>& loops) {
    return find_crossing(loops, true).has_value();
}

namespace {

// One part developed, with its piece of the paper model (vertex indices from 0).
struct PartUnfolding {
    FlatPart flat;
    PaperModel model;
};

PartUnfolding unfold_part(const TriMesh& mesh, const Segmentation& seg, const SeamGraph& graph,
                          const UnfoldOptions& options, double L, int p) {
    PartUnfolding out;
    const Part& part = seg.parts[p];
    FlatPart fp;
    fp.part = p;
    fp.kind = part.kind;
    // Printed side out: mirror when N points into the model.
    double agree = 0.0;
    for (int f : part.faces)
        agree += face_area(mesh, f) *
                 part.conic.normal_at(face_centroid(mesh, f)).dot(face_normal(mesh, f));
    const bool mirror = agree < 0.0;

    std::vector<std::vector<Piece3>> loops3;
    for (const auto& loop : graph.outlines[p].loops) loops3.push_back(loop_pieces(graph, p, loop));

    Development probe(part.conic);
    std::vector<int> windings;
    for (const auto& l : loops3)
        windings.push_back(part.kind == SurfaceKind::Plane ? 0 : winding(probe, pieces_points(l)));
    std::vector<int> winding_loops, other_loops;
    for (size_t l = 0; l < loops3.size(); ++l)
        (windings[l] != 0 ? winding_loops : other_loops).push_back(static_cast<int>(l));

    double phi0 = 0.0;
    if (part.kind != SurfaceKind::Plane && winding_loops.empty()) {
        std::vector<double> angles;
        for (const auto& l : loops3)
            for (const Vec3& x : pieces_points(l)) angles.push_back(probe.angle_of(x));
        phi0 = largest_gap_middle(angles);
    } else if (part.kind != SurfaceKind::Plane) {
        // A ring is cut along the generator that each winding loop crosses once and no other
        // loop crosses: a wavy loop may cross some generators several times, and a cut
        // through a hole would split it. Among those, the shortest cut: between the two
        // winding loops of a band, or from the one loop of a cone's cap to the apex. It is the
        // shortest seam to glue, and where a band narrows to a neck, the cut goes through the
        // neck rather than leaving it in the middle of the strip.
        std::vector<std::vector<Vec3>> loop_points;
        std::vector<std::vector<double>> loop_angles;
        for (const auto& l : loops3) {
            loop_points.push_back(pieces_points(l));
            loop_angles.emplace_back();
            for (const Vec3& x : loop_points.back()) loop_angles.back().push_back(probe.angle_of(x));
        }
        const std::optional<Vec3> apex = part.conic.apex();
        auto cut_length = [&](double cand) {
            std::vector<Vec3> ends;
            for (int l : winding_loops)
                if (const auto x = crossing_point(loop_points[l], loop_angles[l], cand)) ends.push_back(*x);
            if (ends.size() == 1 && apex) ends.push_back(*apex);
            return ends.size() == 2 ? (ends[0] - ends[1]).norm()
                                    : std::numeric_limits<double>::infinity();
        };
        double best = std::numeric_limits<double>::infinity(), shortest = best;
        constexpr int kCandidates = 180;
        for (int c = 0; c < kCandidates; ++c) {
            const double cand = -std::numbers::pi + kTwoPi * (c + 0.5) / kCandidates;
            double cost = 0.0;
            for (size_t l = 0; l < loop_angles.size(); ++l) {
                const int n = crossings(loop_angles[l], cand);
                cost += windings[l] != 0 ? std::abs(n - 1) : 10.0 * n;
            }
            if (cost > best) continue;
            const double length = cut_length(cand);
            // Shorter by a margin: near ties (the generators of a cone are all about as long)
            // go to the first candidate whatever the rounding, at any absolute size.
            if (cost < best || length < shortest - 1e-9 * L)
                best = cost, shortest = length, phi0 = cand;
        }
    }
    const Development dev(part.conic, {.angle_origin = phi0, .mirror = mirror});

    // A single loop winding round a cone closes it only if the part reaches the apex (a
    // cone's cap); a band whose other boundary was lost must not be joined to a far apex.
    bool reaches_apex = false;
    if (const std::optional<Vec3> apex = part.conic.apex(); apex && winding_loops.size() == 1) {
        double nearest = std::numeric_limits<double>::infinity();
        for (int f : part.faces)
            for (int v : mesh.F[f]) nearest = std::min(nearest, (mesh.V[v] - *apex).norm());
        reaches_apex = nearest <= std::max(2.0 * part.max_error, 0.02 * L);
    }
    // A single winding loop with the apex is a cone's cap, joined to the apex. Without it, a
    // tube closed at one end (a horn, a finger tip): it is cut open along the generator and
    // runs on to the end farthest from the loop along the generators, where a free edge
    // (glued to nothing) closes the outline; the closed end itself is left out of the paper,
    // within the part's distance of its surface.
    const bool cap = winding_loops.size() == 1 && dev.apex_2d().has_value() && reaches_apex;
    const bool ring =
        winding_loops.size() == 1 ||
        (winding_loops.size() == 2 && windings[winding_loops[0]] == -windings[winding_loops[1]]);
    // Any other winding (two loops winding the same way, three or more) has no development
    // without a cut inside the part: flagged, so that its own faces stand in for it in the 3D
    // model.
    if (!ring && !winding_loops.empty()) {
        fp.overlaps = true;
        fp.overlap_reason =
            "its loops wind round its axis in a way no cut along one generator opens";
    }
    if (ring) {
        fp.ring_cut = true;
        // The loop whose angle increases runs ψ from 0 to 2π; the other from 2π back to 0.
        int first_cut = -1;
        std::vector<int> order = winding_loops;
        std::sort(order.begin(), order.end(),
                  [&](int a, int b) { return windings[a] > windings[b]; });
        bool ok = true;
        std::vector<std::vector<Piece2>> flat;
        for (int l : order) {
            std::vector<Piece3> pieces = loops3[l];
            ok &= start_at_cut(dev, pieces);
            flat.push_back(develop_pieces(dev, pieces, windings[l] > 0 ? 0.0 : kTwoPi));
        }
        if (ok) {
            // A cut along a generator is straight; its points in between let the layout put
            // a row of tabs on it, or halve a tab where something is in the way on the page
            // (with its two ends alone, a tab blocked anywhere along it was left out).
            auto cut_piece = [&](const Vec2& a, const Vec2& b) {
                constexpr int kCutSteps = 8;
                Piece2 c;
                for (int k = 0; k <= kCutSteps; ++k)
                    c.points.push_back(k == kCutSteps ? b : a + (b - a) * (double(k) / kCutSteps));
                return c;
            };
            std::vector<Piece2> all;
            const Vec2 a_start = flat[0].front().points.front();
            const Vec2 a_end = flat[0].back().points.back();
            all.insert(all.end(), flat[0].begin(), flat[0].end());
            if (flat.size() == 2) {
                const Vec2 b_start = flat[1].front().points.front();
                const Vec2 b_end = flat[1].back().points.back();
                all.push_back(cut_piece(a_end, b_start));
                first_cut = static_cast<int>(all.size()) - 1;
                all.insert(all.end(), flat[1].begin(), flat[1].end());
                all.push_back(cut_piece(b_end, a_start));
            } else if (cap) {
                const Vec2 apex = *dev.apex_2d();
                all.push_back(cut_piece(a_end, apex));
                first_cut = static_cast<int>(all.size()) - 1;
                all.push_back(cut_piece(apex, a_start));
            } else {
                // The tube's far end: the part's vertex farthest from the loop along the
                // generators (flat height on a cylinder, flat distance from the apex on a cone).
                auto along = [&](const Vec3& x) {
                    const Vec2 q = dev.develop(x);
                    return dev.apex_2d() ? (q - *dev.apex_2d()).norm() : q.y();
                };
                double loop_mean = 0.0;
                const std::vector<Vec3> rim = pieces_points(loops3[winding_loops[0]]);
                for (const Vec3& x : rim) loop_mean += along(x);
                loop_mean /= std::max<size_t>(rim.size(), 1);
                Vec3 far = rim.front();
                double farthest = -1.0;
                for (int f : part.faces)
                    for (int v : mesh.F[f])
                        if (const double d = std::abs(along(mesh.V[v]) - loop_mean); d > farthest)
                            farthest = d, far = mesh.V[v];
                const double psi_end = windings[order[0]] > 0 ? kTwoPi : 0.0;
                const double psi_start = kTwoPi - psi_end;
                const Vec2 top_end = dev.develop(far, psi_end),
                           top_start = dev.develop(far, psi_start);
                all.push_back(cut_piece(a_end, top_end));
                first_cut = static_cast<int>(all.size()) - 1;
                // The free edge, from ψ_end back to ψ_start at the far end (an arc on a cone).
                Piece2 free_edge;
                constexpr int kSteps = 64;
                for (int k = 0; k <= kSteps; ++k)
                    free_edge.points.push_back(
                        dev.develop(far, psi_end + (psi_start - psi_end) * k / kSteps));
                all.push_back(free_edge);  // seam −1 and no twin: glued to nothing
                all.push_back(cut_piece(top_start, a_start));
            }
            const size_t before = fp.pieces.size();
            append_loop(fp, all);
            // Pair the two cut copies.
            const int c1 = static_cast<int>(before) + first_cut;
            const int c2 = static_cast<int>(fp.pieces.size()) - 1;
            fp.pieces[c1].cut_twin = c2;
            fp.pieces[c2].cut_twin = c1;
            for (int l : other_loops) {
                std::vector<Piece2> pieces = develop_pieces(
                    dev, loops3[l],
                    std::fmod(dev.angle_of(loops3[l].front().points.front()) - phi0 + 2 * kTwoPi,
                              kTwoPi));
                append_loop(fp, pieces);
            }
        } else {
            fp.ring_cut = false;
            fp.overlaps = true;  // could not cut: flagged, developed as is below
            fp.overlap_reason = "it is a ring but no generator cuts it open once";
        }
    }
    if (!fp.ring_cut) {
        fp.loops.clear();
        fp.pieces.clear();
        for (const auto& l : loops3) {
            const double psi0 =
                std::fmod(dev.angle_of(l.front().points.front()) - phi0 + 2 * kTwoPi, kTwoPi);
            std::pair<double, double> psi{psi0, psi0};
            append_loop(fp, develop_pieces(dev, l, psi0, &psi));
            // A loop may go more than a turn round the axis and back (it does not wind): a
            // part wrapped round its axis a little more than once, at different heights. Its
            // outline develops with continuous angles and rolls back onto its part as long as
            // roll() reads those angles back (always on a cylinder); only beyond that is it
            // flagged (a crossing outline is found below, as for any part).
            if (!dev.rolls_back(psi.first) || !dev.rolls_back(psi.second)) {
                fp.overlaps = true;
                fp.overlap_reason =
                    "an outline loop goes further round the axis than its cone can be rolled back";
            }
        }
    }

    if (fp.loops.empty()) {
        out.flat = std::move(fp);
        return out;
    }
    // Outer loop first and counter-clockwise; holes clockwise.
    if (!fp.loops.empty()) {
        size_t outer = 0;
        for (size_t l = 1; l < fp.loops.size(); ++l)
            if (std::abs(signed_area(fp.loops[l])) > std::abs(signed_area(fp.loops[outer])))
                outer = l;
        if (outer != 0) {
            std::swap(fp.loops[0], fp.loops[outer]);
            for (FlatSeamPiece& piece : fp.pieces)
                if (piece.loop == 0)
                    piece.loop = static_cast<int>(outer);
                else if (piece.loop == static_cast<int>(outer))
                    piece.loop = 0;
        }
    }
    if (!fp.overlaps) {
        fp.local_crossings_removed = remove_local_crossings(fp, kMinPaperKept * part.area);
        fp.overlaps = polygons_self_intersect(fp.loops);
        if (fp.overlaps) fp.overlap_reason = "its developed outline crosses itself";
    }
    fp.area = total_signed_area(fp.loops);
    // Loops that do not cross but do not cover the paper once. (An outline clockwise as a
    // whole is the pipeline's other case, cannot_print; a loop of under 0.1 % of the paper, a
    // speck, is printed as it is: even-odd, the layout labels round it.)
    if (!fp.overlaps && fp.area > 0.0 && paper_not_once(fp.loops, 1e-3)) {
        fp.overlaps = true;
        fp.overlap_reason =
            "a loop of its developed outline turned the wrong way round "
            "(paper twice over, or a hole outside the paper)";
    }
    const bool counted_overlap = fp.overlaps;

    // Paper model: triangulate and roll back.
    auto change = [&](const Vec2& a, const Vec2& b) {
        const double flat = (a - b).norm();
        return flat > 0.0 ? std::abs((dev.roll(a) - dev.roll(b)).norm() / flat - 1.0) : 0.0;
    };
    // Size bound from the curvature: a flat edge of length l rolled onto a circle of radius
    // R keeps its length within l²/(24 R²), so l ≤ R·k, k = sqrt(24·max_edge_change). A
    // cylinder's R is its radius. A cone's R = ρ·tan α grows with the flat distance ρ from
    // the apex: the triangulation grades the spacing k·ρ·tan α around the apex.
    const double k = std::sqrt(24.0 * options.max_edge_change);
    double edge = options.max_edge * L;
    std::optional<ApexGrading> grading;
    if (part.kind == SurfaceKind::Cylinder)
        edge = std::clamp(part.conic.radius() * k, options.min_edge * L, edge);
    if (part.kind == SurfaceKind::Cone && dev.apex_2d())
        grading = ApexGrading{.apex = *dev.apex_2d(),
                              .per_radius = k * std::tan(part.conic.half_angle()),
                              .min_radius = options.min_edge * L};
    // Edges near a cone's apex cannot keep their length (the curvature grows without bound
    // there): the rings stop at min_radius and such edges are counted apart.
    auto at_apex = [&](const Vec2& a, const Vec2& b) {
        return grading && std::min((a - grading->apex).norm(), (b - grading->apex).norm()) <
                              2.0 * grading->min_radius;
    };
    // Interior edges changing length by more than 1.6 × the aim are split (the Delaunay edges
    // from the outline to the lattice can be longer than the spacing).
    const auto split = [&](const Vec2& a, const Vec2& b) {
        return !at_apex(a, b) && change(a, b) > 1.6 * options.max_edge_change;
    };
    // The model's outline is the flat outline simplified within model_outline_tolerance: the
    // seams' points are far denser than its triangles need. If that makes it cross itself, the
    // outline as it is (which does not cross itself, but may touch itself). An outline known to
    // cross itself is not handed to the triangulation.
    FlatTriangulation tri{.vertices = {}, .triangles = {}, .crossing = true};
    if (!fp.overlaps) {
        std::vector<std::vector<Vec2>> coarse;
        for (const std::vector<Vec2>& loop : fp.loops)
            coarse.push_back(simplify_polyline(loop, options.model_outline_tolerance * L, true));
        tri = triangulate_outline(coarse, edge, grading, 20000, split);
        if (tri.crossing || tri.triangles.empty())  // the outline itself, which may touch itself
            tri = triangulate_outline(fp.loops, edge, grading, 20000, split, true);
    }
    if (tri.crossing || tri.triangles.empty()) {
        // No flat triangulation: the part's own faces, projected onto its surface, stand in
        // for it in the 3D model so the distance measure still sees the part.
        if (!counted_overlap) {
            fp.overlap_reason = "its outline could not be triangulated";
        }
        fp.overlaps = true;
        std::map<int, int> local;
        for (int f : part.faces)
            for (int v : mesh.F[f])
                if (local.emplace(v, static_cast<int>(local.size())).second) {
                    out.model.mesh.V.push_back(part.conic.project(mesh.V[v]));
                    out.model.flat_vertices.push_back(dev.develop(mesh.V[v]));
                }
        for (int f : part.faces) {
            const Face& t = mesh.F[f];
            out.model.mesh.F.push_back({local[t[0]], local[t[1]], local[t[2]]});
            out.model.face_part.push_back(p);
        }
        out.flat = std::move(fp);
        return out;
    }
    PAPERCRAFT_ASSERT(out.model.mesh.V.empty(), "a part's model starts empty");
    for (const Vec2& v : tri.vertices) {
        out.model.mesh.V.push_back(dev.roll(v));
        out.model.flat_vertices.push_back(v);
    }
    const std::vector<Vec3>& rolled = out.model.mesh.V;
    for (const auto& t : tri.triangles) {
        out.model.mesh.F.push_back(t);
        out.model.face_part.push_back(p);
        for (int i = 0; i < 3; ++i) {
            const int j = t[(i + 1) % 3];
            const Vec2& a = tri.vertices[t[i]];
            const Vec2& b = tri.vertices[j];
            // change(a, b), from the vertices rolled once above.
            const double flat = (a - b).norm();
            const double ch =
                flat > 0.0 ? std::abs((rolled[t[i]] - rolled[j]).norm() / flat - 1.0) : 0.0;
            out.model.max_edge_change = std::max(out.model.max_edge_change, ch);
            if (!at_apex(a, b))
                out.model.max_edge_change_off_apex =
                    std::max(out.model.max_edge_change_off_apex, ch);
        }
    }
    out.flat = std::move(fp);
    return out;
}

}  // namespace

void tally_flat_parts(UnfoldResult& result, const SeamGraph& graph) {
    result.seam_lengths.assign(graph.seams.size(), {0.0, 0.0});
    result.seam_mismatch_max = 0.0;
    result.overlapping_parts = result.inside_out_parts = result.local_crossings_removed =
        result.empty_parts = result.ring_cuts = 0;
    for (const FlatPart& fp : result.parts) {
        result.ring_cuts += fp.ring_cut ? 1 : 0;
        result.empty_parts += fp.loops.empty() ? 1 : 0;
        result.overlapping_parts += fp.overlaps ? 1 : 0;
        result.inside_out_parts += fp.inside_out() ? 1 : 0;
        result.local_crossings_removed += fp.local_crossings_removed;
        for (const FlatSeamPiece& piece : fp.pieces) {
            if (piece.seam < 0) continue;
            const Seam& s = graph.seams[piece.seam];
            result.seam_lengths[piece.seam][s.part_a == fp.part && !piece.reversed ? 0 : 1] +=
                piece_length(fp.loops[piece.loop], piece);
        }
    }
    for (size_t s = 0; s < graph.seams.size(); ++s) {
        if (graph.seams[s].part_b < 0) continue;
        const auto [a, b] = result.seam_lengths[s];
        const double m = std::max(a, b);
        if (m > 0.0)
            result.seam_mismatch_max = std::max(result.seam_mismatch_max, std::abs(a - b) / m);
    }
}

UnfoldResult unfold(const TriMesh& mesh, const Segmentation& seg, const SeamGraph& graph,
                    const UnfoldOptions& options) {
    options.validate();
    const Stopwatch clock;
    UnfoldResult result;
    const int np = static_cast<int>(seg.parts.size());
    const double L = std::max(bounding_box(mesh).longest_side(), 1e-300);

    // Parts are developed in parallel and gathered in order: the result is the same for any
    // number of threads.
    std::vector<PartUnfolding> done(np);
    std::mutex progress_lock;
    int finished = 0;
    PAPERCRAFT_ASSERT(options.develop.empty() || static_cast<int>(options.develop.size()) == np,
                      "unfold: options.develop needs one flag per part");
    // Part p from the cache, or developed (and kept there).
    auto develop = [&](int p) {
        if (!options.cache) return unfold_part(mesh, seg, graph, options, L, p);
        const Part& part = seg.parts[p];
        UnfoldCache::Key key;
        key.faces = part.faces;
        key.numbers = {part.conic.axis.x(),   part.conic.axis.y(),   part.conic.axis.z(),
                       part.conic.center.x(), part.conic.center.y(), part.conic.center.z(),
                       part.conic.offset,     part.conic.angle,      L,
                       options.max_edge_change, options.max_edge,   options.min_edge,
                       options.model_outline_tolerance};
        key.shape = {static_cast<int>(part.kind)};
        std::vector<int> seams;
        for (const std::vector<SeamUse>& loop : graph.outlines[p].loops) {
            key.shape.push_back(static_cast<int>(loop.size()));
            for (const SeamUse& use : loop) {
                const std::vector<Vec3>& pts = graph.seams[use.seam].printed_by(p);
                key.shape.push_back(static_cast<int>(pts.size()));
                key.shape.push_back(use.reversed ? 1 : 0);
                for (const Vec3& x : pts) key.numbers.insert(key.numbers.end(), {x.x(), x.y(), x.z()});
                seams.push_back(use.seam);
            }
        }
        if (std::optional<UnfoldedPart> known = options.cache->find(key)) {
            // This call's numbers: the same uses in the same order.
            std::map<int, int> seam_now;
            for (size_t k = 0; k < seams.size(); ++k) seam_now[known->seams[k]] = seams[k];
            PartUnfolding u{std::move(known->flat), std::move(known->model)};
            u.flat.part = p;
            for (FlatSeamPiece& piece : u.flat.pieces)
                if (piece.seam >= 0) piece.seam = seam_now.at(piece.seam);
            std::fill(u.model.face_part.begin(), u.model.face_part.end(), p);
            return u;
        }
        PartUnfolding u = unfold_part(mesh, seg, graph, options, L, p);
        options.cache->insert(std::move(key), {u.flat, u.model, std::move(seams)});
        return u;
    };
    tbb::parallel_for(0, np, [&](int p) {
        if (options.develop.empty() || options.develop[p])
            done[p] = develop(p);
        else
            done[p].flat.part = p;
        const std::lock_guard<std::mutex> hold(progress_lock);
        report_progress(options.progress, "unfold", static_cast<double>(++finished) / np);
    });
    for (PartUnfolding& u : done) {
        PaperModel& m = result.model;
        const int base = m.mesh.num_vertices();
        m.mesh.V.insert(m.mesh.V.end(), u.model.mesh.V.begin(), u.model.mesh.V.end());
        m.flat_vertices.insert(m.flat_vertices.end(), u.model.flat_vertices.begin(),
                               u.model.flat_vertices.end());
        for (const Face& t : u.model.mesh.F)
            m.mesh.F.push_back({base + t[0], base + t[1], base + t[2]});
        m.face_part.insert(m.face_part.end(), u.model.face_part.begin(), u.model.face_part.end());
        m.max_edge_change = std::max(m.max_edge_change, u.model.max_edge_change);
        m.max_edge_change_off_apex =
            std::max(m.max_edge_change_off_apex, u.model.max_edge_change_off_apex);
        result.parts.push_back(std::move(u.flat));
    }
    tally_flat_parts(result, graph);
    result.seconds = clock.seconds();
    return result;
}

}  // namespace papercraft
