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
// 4. Seam curves: a spine (the chain's vertices smoothed, a spline drawn through them,
//    resampled at the requested spacing) and one sparse least-squares problem per seam: every point
//    moves in the plane normal to the spine at its place, onto both surfaces, held smooth by a
//    bending term and within reach of the mesh boundary (solve_seam_curve). Solved twice, the
//    second time along the first solution, then finished with a Newton step onto s_a = s_b = 0 in
//    each point's plane, so that the points lie on both surfaces wherever the surfaces meet within
//    reach. Where they miss each other (a flat boundary with a gap) the curve runs smoothly between
//    them; such points are counted, and the curve is moved across the gap to where both parts print
//    it equally long (equalize_prints). (The paper's alternating projections and averaging, §5, are
//    the fixed-point iteration of a problem like this one; they converge slowly on flat boundaries
//    and, where the intersection runs far from the chain, fold the curve back on itself.)
// 5. Where two seams leaving a branch point cross beside it on a part, the branch point moves
//    to the crossing (remove_branch_lenses); where two seams on either side of a short one
//    cross beside it, the short one becomes a point there (move_tips); short seams are
//    contracted to a point; small loops where a seam's print crosses itself are cut out of the
//    curve (cut_small_loops), and spikes where it runs out from an end and back beside it
//    (cut_end_spikes; both also once before the rest). All twice, the second time for what
//    the first one made. All change both parts' prints alike, where the unfolding would cut
//    one outline only.
// 6. Where the curve still prints to different lengths on the two surfaces, each part prints
//    its own edge instead, reshaped on its own surface to one length (even_out_prints).
#include "papercraft/seams/seams.hpp"

#include <tbb/parallel_for.h>

#include <Eigen/Dense>
#include <Eigen/Sparse>
#include <algorithm>
#include <array>
#include <cmath>
#include <iterator>
#include <limits>
#include <map>
#include <mutex>
#include <numbers>
#include <optional>
#include <set>

#include "papercraft/core/error.hpp"
#include "papercraft/core/geometry.hpp"
#include "papercraft/core/resources.hpp"
#include "papercraft/seams/detail/crossings.hpp"
#include "papercraft/seams/detail/reshape.hpp"
#include "papercraft/surface/detail/frame.hpp"
#include "papercraft/surface/development.hpp"

namespace papercraft {

namespace {
// How far a seam point may move from its mesh vertex, in units of the larger of its two parts'
// largest vertex errors (the distance a boundary vertex can be from either surface).
constexpr double kSeamReach = 1.5;
// A ring between two parts solved to under this fraction of the mesh boundary's length is
// replaced by the boundary, smoothed. Session 17: libcgal-demo's bones.off, whose small bones'
// two surfaces met in 0–1 mm rings, seams without a tab 12 → 2; armadillo's ring between
// parts 6 and 9 printed 4.4 and 6.7 mm long, now 18.9 mm on both.
constexpr double kMinRingFraction = 0.5;
// The length, as a fraction of L, below which a seam does not bend away from the intersection
// of its surfaces: where they cross only here and there (a flat boundary), it runs smoothly
// past instead of spiking out to each crossing. A circle of radius R is followed within
// about kBendingLength⁴ / R³.
constexpr double kBendingLength = 0.01;
// A seam's two prints differing by up to this fraction of the longer are left as they are
// (equalize_prints, even_out_prints): a tenth of the kit's bound on its edges.
constexpr double kEvenPrints = 1e-4;
// Where a reshaped print crosses one of its part's other edges more often than the seam's
// curve does (even_out_prints), it is reshaped again with its ends held: the change fades in over
// this fraction of its length from each end, so it leaves its branch points as the curve does.
// Session 21: the Stanford bunny's seams 20 and 23, whose first segment, turned by the reshaping,
// crossed the last of the next seam's, which hooks into their branch point (0.1 mm).
constexpr double kHeldEnds = 0.1;
}  // namespace

void SeamOptions::validate() const {
    auto fail = [](const std::string& m) { throw InvalidOptionError(m); };
    if (!(spacing > 0.0 && spacing <= 0.1)) fail("seam spacing must be in (0, 0.1]");
    if (!(min_length >= 0.0 && min_length <= 0.1)) fail("seam min_length must be in [0, 0.1]");
}

namespace {

struct HalfEdge {
    int face, slot;
    int from, to;
    int label;  // part on the other side, −1 on the mesh border
};

// Length of a 3D polyline, or of a 2D one (a developed curve).
template <class Point>
double polyline_length(const std::vector<Point>& p) {
    double s = 0.0;
    for (size_t i = 1; i < p.size(); ++i) s += (p[i] - p[i - 1]).norm();
    return s;
}

// Resamples a polyline at `segments` equal arc-length steps, keeping both ends.
std::vector<Vec3> resample_n(const std::vector<Vec3>& p, int segments) {
    const double total = polyline_length(p);
    if (p.size() < 2 || !(total > 0.0)) return std::vector<Vec3>(segments + 1, p.front());
    std::vector<Vec3> out;
    out.reserve(segments + 1);
    out.push_back(p.front());
    size_t seg = 1;
    double seg_start = 0.0;
    for (int k = 1; k < segments; ++k) {
        const double target = total * k / segments;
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

// Resamples a polyline at equal arc-length steps no longer than h, keeping both ends.
std::vector<Vec3> resample(const std::vector<Vec3>& p, double h) {
    const double total = polyline_length(p);
    if (p.size() < 2 || !(total > 0.0)) return p;
    return resample_n(p, std::max(1, static_cast<int>(std::ceil(total / h))));
}

// A smooth curve through the vertices of a polyline (closed: last point = first): centripetal
// Catmull–Rom pieces between consecutive vertices, each sampled at steps no longer than
// `step`. The seam solve moves each point in the plane normal to its spine; along a polyline
// of long straight edges those planes are parallel along each edge and turn at once at its
// vertices, so points bunch there and spread apart elsewhere as they move away from the
// spine, and the curve's bending holds them back (a coarse ring's seam stopped a quarter of
// the way to the intersection). The spline turns its normal planes gradually.
std::vector<Vec3> spline_through(const std::vector<Vec3>& p, bool ring, double step) {
    const size_t n = p.size();
    if (n < 3 || !(step > 0.0)) return p;
    const size_t m = ring ? n - 1 : n;  // distinct points
    auto at = [&](long i) -> Vec3 {
        if (ring) return p[static_cast<size_t>((i % static_cast<long>(m) + static_cast<long>(m)) % static_cast<long>(m))];
        if (i < 0) return 2.0 * p[0] - p[1];
        if (i >= static_cast<long>(n)) return 2.0 * p[n - 1] - p[n - 2];
        return p[static_cast<size_t>(i)];
    };
    std::vector<Vec3> out{p.front()};
    for (size_t i = 0; i + 1 < n; ++i) {
        const long k = static_cast<long>(i);
        const Vec3 P1 = at(k), P2 = at(k + 1);
        const double len = (P2 - P1).norm();
        // A neighbour on top of its end (its knot interval would vanish) is replaced by the
        // segment's own continuation.
        Vec3 P0 = at(k - 1), P3 = at(k + 2);
        if (!((P1 - P0).norm() > 1e-6 * len)) P0 = 2.0 * P1 - P2;
        if (!((P3 - P2).norm() > 1e-6 * len)) P3 = 2.0 * P2 - P1;
        const int pieces = std::clamp(static_cast<int>(std::ceil(len / step)), 1, 1024);
        // Centripetal knots (Barry–Goldman): t_{j+1} = t_j + |P_{j+1} − P_j|^½.
        auto knot = [](const Vec3& a, const Vec3& b) { return std::max(std::sqrt((b - a).norm()), 1e-12); };
        const double t0 = 0.0, t1 = t0 + knot(P0, P1), t2 = t1 + knot(P1, P2), t3 = t2 + knot(P2, P3);
        for (int j = 1; j < pieces; ++j) {
            const double t = t1 + (t2 - t1) * j / pieces;
            const Vec3 A1 = ((t1 - t) * P0 + (t - t0) * P1) / (t1 - t0);
            const Vec3 A2 = ((t2 - t) * P1 + (t - t1) * P2) / (t2 - t1);
            const Vec3 A3 = ((t3 - t) * P2 + (t - t2) * P3) / (t3 - t2);
            const Vec3 B1 = ((t2 - t) * A1 + (t - t0) * A2) / (t2 - t0);
            const Vec3 B2 = ((t3 - t) * A2 + (t - t1) * A3) / (t3 - t1);
            out.push_back(((t2 - t) * B1 + (t - t1) * B2) / (t2 - t1));
        }
        out.push_back(p[i + 1]);
    }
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

// Laplacian smoothing of an open polyline (ends fixed) or a closed one (last point = first).
std::vector<Vec3> smoothed(std::vector<Vec3> p, bool ring, int rounds) {
    const size_t n = p.size();
    if (n < 3) return p;
    const size_t m = ring ? n - 1 : n;
    for (int r = 0; r < rounds; ++r) {
        std::vector<Vec3> q = p;
        for (size_t k = ring ? 0 : 1; k < (ring ? m : n - 1); ++k)
            q[k] = 0.25 * p[(k + m - 1) % m] + 0.5 * p[k] + 0.25 * p[(k + 1) % m];
        if (ring) q[n - 1] = q[0];
        p = std::move(q);
    }
    return p;
}

// For every point of `x`, the nearest point of the polyline `chain`.
std::vector<Vec3> nearest_on(const std::vector<Vec3>& chain, const std::vector<Vec3>& x) {
    // The point of segment i (from chain[i - 1] to chain[i]) nearest p.
    auto on_segment = [&](const Vec3& p, size_t i) {
        const Vec3 a = chain[i - 1], d = chain[i] - a;
        const double len2 = d.squaredNorm();
        const double t = len2 > 0.0 ? std::clamp((p - a).dot(d) / len2, 0.0, 1.0) : 0.0;
        return Vec3(a + t * d);
    };
    // Runs of segments in boxes: a run whose box is farther from p than a distance already
    // reached (near the last point's nearest segment: x runs along the chain) holds no nearer
    // point, so the scan below, in order, finds what scanning every segment finds.
    constexpr size_t kRun = 16;
    struct Run {
        Eigen::AlignedBox3d box;
        size_t begin, end;
    };
    std::vector<Run> runs;
    for (size_t i = 1; i < chain.size(); i += kRun) {
        Run r{Eigen::AlignedBox3d(chain[i - 1]), i, std::min(i + kRun, chain.size())};
        for (size_t j = i; j < r.end; ++j) r.box.extend(chain[j]);
        runs.push_back(r);
    }
    std::vector<Vec3> out;
    out.reserve(x.size());
    size_t hint = 1;
    for (const Vec3& p : x) {
        Vec3 best = chain.front();
        double best_d = (p - best).squaredNorm();
        double reached = best_d;
        for (size_t i = hint > 2 ? hint - 2 : 1; i < std::min(hint + 3, chain.size()); ++i)
            reached = std::min(reached, (p - on_segment(p, i)).squaredNorm());
        for (const Run& r : runs) {
            if (r.box.squaredExteriorDistance(p) > reached) continue;
            for (size_t i = r.begin; i < r.end; ++i) {
                const Vec3 q = on_segment(p, i);
                const double dq = (p - q).squaredNorm();
                if (dq < best_d) best_d = dq, best = q, hint = i;
            }
        }
        out.push_back(best);
    }
    return out;
}

// Largest distance from a point of `x` to the polyline `chain`.
double farthest_from(const std::vector<Vec3>& chain, const std::vector<Vec3>& x) {
    double d = 0.0;
    const std::vector<Vec3> near = nearest_on(chain, x);
    for (size_t k = 0; k < x.size(); ++k) d = std::max(d, (x[k] - near[k]).norm());
    return d;
}

// The seam curve between surfaces a and b along `spine` (a smooth curve near the mesh
// boundary, resampled at the seam spacing; its first and last points are the fixed branch
// points unless `ring`, where the last repeats the first). Every point x_k moves only in the
// plane normal to the spine at its spine point p_k, so the points keep their order and spacing
// along the curve: the curve cannot fold back on itself. In that plane two unknowns (u, v)
// meet two equations s_a = s_b = 0, a well-posed solve where the surfaces cross at an angle.
// Gauss–Newton with Levenberg damping on
//   Σ_k s_a(x_k)² + s_b(x_k)²                     (on both surfaces)
//   + bending² Σ_k |x_{k−1} − 2x_k + x_{k+1}|²     (where the surfaces barely cross or miss
//                                                   each other, the curve stays smooth)
//   + kAnchorWeight² Σ_k |x_k − p_k|²             (fixes what the rest leaves free)
//   + Σ_k max(0, |x_k − a_k| − reach)²            (stays within reach of the mesh boundary)
// with a_k = anchor[k], the nearest point of the mesh boundary. One sparse, banded
// least-squares problem per seam.
std::vector<Vec3> solve_seam_curve(const Conic& a, const Conic& b, const std::vector<Vec3>& spine,
                                   const std::vector<Vec3>& anchor, bool ring, double reach,
                                   double bending, double tolerance) {
    constexpr double kAnchorWeight = 1e-3;
    const int n = static_cast<int>(spine.size());
    const int m = ring ? n - 1 : n;      // distinct points
    const int first = ring ? 0 : 1;      // first unknown point
    const int count = ring ? m : n - 2;  // unknown points
    if (count <= 0 || m < 3) return spine;
    // Normal-plane frames of the spine.
    std::vector<Eigen::Matrix<double, 3, 2>> frame(n);
    for (int k = first; k < first + count; ++k) {
        const Vec3 t = (spine[(k + 1) % m] - spine[(k + m - 1) % m]);
        const Vec3 e1 = t.norm() > 0.0 ? detail::perpendicular(t.normalized()) : Vec3::UnitX();
        const Vec3 e2 = t.norm() > 0.0 ? Vec3(t.normalized().cross(e1)) : Vec3::UnitY();
        frame[k].col(0) = e1;
        frame[k].col(1) = e2;
    }
    std::vector<Eigen::Vector2d> uv(n, Eigen::Vector2d::Zero());
    auto position = [&](const std::vector<Eigen::Vector2d>& q, int k) -> Vec3 {
        k = (k + m) % m;
        if (!ring && (k == 0 || k == n - 1)) return spine[k];
        return spine[k] + frame[k] * q[k];
    };
    auto unknown = [&](int k) {
        if (ring) return (k + m) % m;
        return k >= 1 && k <= n - 2 ? k - 1 : -1;
    };
    const int bend_begin = ring ? 0 : 1, bend_end = ring ? m : n - 1;
    const double w2 = bending * bending;
    auto cost = [&](const std::vector<Eigen::Vector2d>& q) {
        double c = 0.0;
        for (int k = first; k < first + count; ++k) {
            const Vec3 x = position(q, k);
            c += std::pow(a.signed_distance(x), 2) + std::pow(b.signed_distance(x), 2);
            c += std::pow(kAnchorWeight * q[k].norm(), 2) +
                 std::pow(std::max(0.0, (x - anchor[k]).norm() - reach), 2);
        }
        for (int k = bend_begin; k < bend_end; ++k)
            c +=
                w2 * (position(q, k - 1) - 2.0 * position(q, k) + position(q, k + 1)).squaredNorm();
        return c;
    };
    Eigen::SimplicialLDLT<Eigen::SparseMatrix<double>> solver;
    bool analysed = false;
    double damping = 1e-9;
    double current = cost(uv);
    for (int it = 0; it < 60; ++it) {
        std::vector<Eigen::Triplet<double>> t;
        t.reserve(static_cast<size_t>(count) * 40);
        Eigen::VectorXd g = Eigen::VectorXd::Zero(2 * count);
        for (int k = first; k < first + count; ++k) {
            const int u = unknown(k);
            const Vec3 x = position(uv, k);
            Eigen::Matrix2d H =
                (kAnchorWeight * kAnchorWeight + damping) * Eigen::Matrix2d::Identity();
            Eigen::Vector2d grad = kAnchorWeight * kAnchorWeight * uv[k];
            for (const Conic* c : {&a, &b}) {
                const Eigen::Vector2d j = frame[k].transpose() * c->normal_at(x);
                H += j * j.transpose();
                grad += c->signed_distance(x) * j;
            }
            const Vec3 away = x - anchor[k];
            const double dist = away.norm();
            if (dist > reach) {
                const Vec3 dir = away / dist;
                const Eigen::Matrix<double, 3, 2> J =
                    (Mat3::Identity() -
                     (reach / dist) * (Mat3::Identity() - dir * dir.transpose())) *
                    frame[k];
                H += J.transpose() * J;
                grad += J.transpose() * (away - reach * dir);
            }
            for (int i = 0; i < 2; ++i)
                for (int j = 0; j < 2; ++j) t.emplace_back(2 * u + i, 2 * u + j, H(i, j));
            g.segment<2>(2 * u) += grad;
        }
        for (int k = bend_begin; k < bend_end; ++k) {
            const Vec3 r = position(uv, k - 1) - 2.0 * position(uv, k) + position(uv, k + 1);
            const int idx[3] = {unknown(k - 1), unknown(k), unknown(k + 1)};
            const int pt[3] = {(k - 1 + m) % m, k, (k + 1) % m};
            const double coef[3] = {1.0, -2.0, 1.0};
            for (int i = 0; i < 3; ++i) {
                if (idx[i] < 0) continue;
                const Eigen::Matrix<double, 3, 2> Ji = coef[i] * frame[pt[i]];
                g.segment<2>(2 * idx[i]) += w2 * Ji.transpose() * r;
                for (int j = 0; j < 3; ++j) {
                    if (idx[j] < 0) continue;
                    const Eigen::Matrix2d B = w2 * Ji.transpose() * (coef[j] * frame[pt[j]]);
                    for (int r1 = 0; r1 < 2; ++r1)
                        for (int c1 = 0; c1 < 2; ++c1)
                            t.emplace_back(2 * idx[i] + r1, 2 * idx[j] + c1, B(r1, c1));
                }
            }
        }
        Eigen::SparseMatrix<double> H(2 * count, 2 * count);
        H.setFromTriplets(t.begin(), t.end());
        if (!analysed) {
            solver.analyzePattern(H);
            analysed = true;
        }
        solver.factorize(H);
        if (solver.info() != Eigen::Success) break;
        const Eigen::VectorXd step = solver.solve(-g);
        if (!step.allFinite()) break;
        std::vector<Eigen::Vector2d> trial = uv;
        double largest = 0.0;
        for (int k = first; k < first + count; ++k) {
            trial[k] += step.segment<2>(2 * unknown(k));
            largest = std::max(largest, step.segment<2>(2 * unknown(k)).norm());
        }
        const double next = cost(trial);
        if (next <= current) {
            uv = std::move(trial);
            current = next;
            damping = std::max(damping * 0.1, 1e-15);
            if (largest < tolerance) break;
        } else {
            damping = std::max(damping * 10.0, 1e-12);
            if (damping > 1e6) break;
        }
    }
    // Finish exactly: Newton on s_a = s_b = 0 in each point's plane, a small step (the bending
    // leaves the curve about h²/R off the intersection; a larger one would go to another branch
    // of the intersection, or across a gap between surfaces that miss each other).
    const double h = (spine[1] - spine[0]).norm();
    const double snap = 2.0 * h;
    std::vector<Vec3> out(n);
    for (int k = 0; k < n; ++k) out[k] = position(uv, k);
    std::vector<Vec3> snapped = out;
    std::vector<double> moved(n, 0.0);  // how far each point is snapped; −1: it is not
    constexpr double kSnapSlope = 0.1;
    // The fixed branch points count as snapped where they lie on both surfaces (within what
    // the step rule below allows next to a point that is not).
    for (int k : {0, n - 1})
        if (!ring && std::max(std::abs(a.signed_distance(spine[k])),
                              std::abs(b.signed_distance(spine[k]))) > kSnapSlope * h)
            moved[k] = -1.0;
    for (int k = first; k < first + count; ++k) {
        Eigen::Vector2d q = uv[k];
        bool ok = true;
        for (int it = 0; it < 30 && ok; ++it) {
            const Vec3 x = spine[k] + frame[k] * q;
            Eigen::Matrix2d J;
            J.row(0) = (frame[k].transpose() * a.normal_at(x)).transpose();
            J.row(1) = (frame[k].transpose() * b.normal_at(x)).transpose();
            const Eigen::Vector2d r(a.signed_distance(x), b.signed_distance(x));
            const Eigen::Vector2d step = J.fullPivLu().solve(-r);
            ok = step.allFinite() && J.fullPivLu().rank() == 2;
            if (!ok) break;
            q += step;
            if (step.norm() < tolerance) break;
        }
        const Vec3 x = spine[k] + frame[k] * q;
        const bool lands = ok && (x - anchor[k]).norm() <= reach &&
                           std::abs(a.signed_distance(x)) <= 1e3 * tolerance &&
                           std::abs(b.signed_distance(x)) <= 1e3 * tolerance &&
                           (q - uv[k]).norm() <= snap;
        snapped[k] = x;
        moved[k] = lands ? (q - uv[k]).norm() : -1.0;
    }
    // Where the surfaces meet along part of the seam only (they miss each other elsewhere),
    // the snapped points next to the others would make a step in the curve, up to `snap`
    // high: a point is snapped only by at most kSnapSlope·h per point it lies from the nearest
    // point that is not. Dropping one can only bring others nearer, so it runs to a fixed point.
    for (bool changed = true; changed;) {
        changed = false;
        // Points to the nearest point not snapped, carried along the curve one way, then the
        // other (twice round a ring). A ring has m distinct points, an open curve m = n.
        std::vector<int> gap(m, n);
        const int sweep = ring ? 2 * m : m;
        for (int way : {1, -1})
            for (int t = 0; t < sweep; ++t) {
                const int k = way > 0 ? t % m : m - 1 - t % m, prev = k - way;
                if (moved[k] < 0.0) gap[k] = 0;
                else if (ring || (prev >= 0 && prev < m))
                    gap[k] = std::min(gap[k], gap[(prev + m) % m] + 1);
            }
        for (int k = first; k < first + count; ++k)
            if (moved[k] >= 0.0 && moved[k] > kSnapSlope * h * gap[k]) moved[k] = -1.0, changed = true;
    }
    for (int k = first; k < first + count; ++k)
        if (moved[k] >= 0.0) out[k] = snapped[k];
    if (ring) out[n - 1] = out[0];
    return out;
}

// The development of `conic` cut opposite `x`: a curve from x, developed with continuous
// angles from ψ = π (Development::develop_curve), has no jump at the cut.
Development centred_on(const Conic& conic, const Vec3& x) {
    return Development(conic, {.angle_origin = Development(conic).angle_of(x) - std::numbers::pi});
}

// The angle ψ in [0, 2π) of x on `dev`: where a curve from x starts when developed with
// continuous angles on it (Development::develop_curve), beside curves developed from elsewhere.
double angle_on(const Development& dev, const Vec3& x) {
    const double psi = dev.angle_of(x) - dev.options().angle_origin;
    return psi - 2.0 * std::numbers::pi * std::floor(psi / (2.0 * std::numbers::pi));
}

// The points developed on `conic`, the first at the middle of the turn.
std::vector<Vec2> developed(const Conic& conic, const std::vector<Vec3>& pts) {
    return centred_on(conic, pts.front()).develop_curve(pts, std::numbers::pi);
}

// The straight line on `conic`'s print between the ends of `chain` (developed as above),
// rolled back onto it at `segments` equal steps: the shortest way between them on the surface.
std::vector<Vec3> straight_on(const Conic& conic, const std::vector<Vec3>& chain, int segments) {
    const Development dev = centred_on(conic, chain.front());
    const std::vector<Vec2> flat = dev.develop_curve(chain, std::numbers::pi);
    std::vector<Vec3> out;
    for (int k = 0; k <= segments; ++k)
        out.push_back(dev.roll(flat.front() + (flat.back() - flat.front()) * (double(k) / segments)));
    out.front() = chain.front();
    out.back() = chain.back();
    return out;
}

// A surface's four values (axis, centre, offset, angle) at the end of a cache key.
void append_numbers(std::vector<double>& key, const Conic& c) {
    key.insert(key.end(), {c.axis.x(), c.axis.y(), c.axis.z(), c.center.x(), c.center.y(),
                           c.center.z(), c.offset, c.angle});
}

// Whether the curve, developed on either surface, crosses itself: it folds back somewhere.
bool folds(const Conic& a, const Conic& b, const std::vector<Vec3>& pts) {
    return pts.size() >= 4 && (find_crossing({developed(a, pts)}, false).has_value() ||
                               find_crossing({developed(b, pts)}, false).has_value());
}

// Where surfaces a and b miss each other the seam's points lie between them, and each part
// prints their projection onto its own surface: of a curve off a cylinder of radius R by d,
// the cylinder prints a length R/(R + d) of the other's. Where in the gap the curve runs is
// free (nothing decides it there but the bending and the pull to the spine), so it is moved
// across the gap to where both prints are equally long: x_k(t) = x_k + t (b_k − a_k), with a_k
// and b_k the point's projections onto a and b, one t for the whole seam, the smallest |t| ≤ 2
// at which the two lengths cross (regula falsi; past the gap, |t| > 1, one print stays and the
// other moves on). Points on both surfaces (a_k = b_k) and the fixed branch points do not
// move. Where the lengths do not cross, the curve goes where they differ least within the gap
// (|t| ≤ 1) if that halves the difference (session 13, 22 kits: seams over 1 % 242 → 234, over
// 1 mm 176 → 167; within 2 gaps 228 and 162, but Hausdorff +0.5 %). Left as it is where the
// lengths jump across each other, already agree within `tolerance` (relative), or where the
// moved curve would fold (folds). Returns whether it moved the curve.
bool equalize_prints(const Conic& a, const Conic& b, std::vector<Vec3>& pts, bool ring,
                     double tolerance) {
    constexpr double kMostAcross = 2.0;  // gaps (4: 2 % fewer seams over 1 %, Hausdorff +0.6 %)
    const size_t n = pts.size();
    if (n < 3) return false;
    const size_t first = ring ? 0 : 1, last = n - 1;  // the moving points: [first, last)
    std::vector<Vec3> across(n, Vec3::Zero());
    for (size_t k = first; k < last; ++k) across[k] = b.project(pts[k]) - a.project(pts[k]);
    auto at = [&](double t) {
        std::vector<Vec3> x = pts;
        for (size_t k = first; k < last; ++k) x[k] += t * across[k];
        if (ring) x[n - 1] = x[0];
        return x;
    };
    auto gap = [&](double t) {
        const std::vector<Vec3> x = at(t);
        return print_length(a, x) - print_length(b, x);
    };
    auto take = [&](std::vector<Vec3> x) {
        if (folds(a, b, x)) return false;
        pts = std::move(x);
        return true;
    };
    const double on_a = print_length(a, pts), on_b = print_length(b, pts);
    const double now = on_a - on_b, scale = std::max(on_a, on_b);
    if (!(scale > 0.0) || std::abs(now) <= tolerance * scale) return false;
    const double enough = 0.01 * tolerance * scale;  // a crossing found that closely will do
    auto as_now = [&](double g) { return (g > 0.0) == (now > 0.0); };
    // The smallest |t| first, both ways, up to kMostAcross gaps.
    double prev[2] = {0.0, 0.0}, prev_gap[2] = {now, now};
    double best_t = 0.0, best = std::abs(now);  // where they differ least within the gap
    for (double step = 0.125; step <= kMostAcross * (1.0 + 1e-9); step *= std::sqrt(2.0))
        for (int side = 0; side < 2; ++side) {
            const double t = side == 0 ? step : -step;
            const double g = gap(t);
            if (as_now(g)) {
                prev[side] = t, prev_gap[side] = g;
                if (std::abs(t) <= 1.0 + 1e-9 && std::abs(g) < best) best = std::abs(g), best_t = t;
                continue;
            }
            // The sign changes between them: regula falsi (Illinois: the end kept twice in a
            // row has its value halved). A crossing where the lengths jump (a point carried
            // over an axis of its surface, where its projection jumps) is no crossing: the
            // interval shrinks and |gap| stays large.
            double t0 = prev[side], g0 = prev_gap[side], t1 = t, g1 = g, tc = t, gc = g;
            for (int it = 0; it < 60 && std::abs(gc) > enough; ++it) {
                if (std::abs(t1 - t0) <= 1e-9) return false;
                tc = (t0 * g1 - t1 * g0) / (g1 - g0);
                gc = gap(tc);
                if ((gc > 0.0) != (g1 > 0.0))
                    t0 = t1, g0 = g1;
                else
                    g0 *= 0.5;
                t1 = tc, g1 = gc;
            }
            if (std::abs(gc) > enough) return false;
            return take(at(tc));
        }
    if (best_t != 0.0 && best < 0.5 * std::abs(now)) {
        // Golden-section search of |gap| between the best sample's neighbours, within the gap.
        const double sign = best_t > 0.0 ? 1.0 : -1.0;
        auto f = [&](double u) { return std::abs(gap(sign * u)); };
        const double r = 0.5 * (std::sqrt(5.0) - 1.0);
        double lo = std::abs(best_t) / std::sqrt(2.0),
               hi = std::min(std::abs(best_t) * std::sqrt(2.0), 1.0);
        double c = hi - r * (hi - lo), d = lo + r * (hi - lo), fc = f(c), fd = f(d);
        for (int it = 0; it < 24; ++it) {
            if (fc < fd) {
                hi = d, d = c, fd = fc;
                c = hi - r * (hi - lo), fc = f(c);
            } else {
                lo = c, c = d, fc = fd;
                d = lo + r * (hi - lo), fd = f(d);
            }
        }
        const double u = fc < fd ? c : d;
        return take(at(std::min(fc, fd) < best ? sign * u : best_t));
    }
    return false;
}

// Longest loop, as a fraction of its seam's length, cut out of a seam that crosses itself on
// one of its surfaces (cut_small_loops). Session 18, 20 shared kits: 0.1 → 0.3, seams whose
// flat edges differ by over 0.1 % 109 → 102 (the unfolding had cut those loops off one part's
// outline), Hausdorff and RMS unchanged; 0.5 and no bound: 101 and 98, Hausdorff +1 % and +7 %.
constexpr double kSmallLoop = 0.3;

// Longest piece of a seam, as a multiple of the seams' reach, a lens move cuts off between the
// branch point and the crossing (which lies within twice the reach of it, but the curve may
// wander on the way). Session 21: amo's part 4, whose two seams from a branch point met again
// 0.15·L away, along 0.16 and 0.32·L of them, and its neighbours' paper then ran out 0.11·L
// from the mesh (Hausdorff 0.070 → 0.109); 20 kits, seams over 0.1 % apart 61 with 3, 65
// with 2 (and one without a tab), and 61 but amo's Hausdorff 0.109 with 4.
constexpr double kLensCut = 3.0;

// Where two curves leaving a corner of a part's outline cross, developed on its surface: `in`
// and `out` are their points from the corner outwards, both from one branch point, or, with
// `shared_start` false, from the two ends of a short seam between them. The crossing nearest
// the corner, as (segment of in, segment of out, the 3D point), if any among their first
// `reach` and within three quarters of each.
struct Crossing {
    size_t i = 0, j = 0;
    Vec3 point = Vec3::Zero();
};
std::optional<Crossing> crossing_near(const Conic& surface, const std::vector<Vec3>& in,
                                      const std::vector<Vec3>& out, double reach,
                                      bool shared_start = true) {
    // Three quarters of each curve at most, and only as far from b as `reach`. (Half until
    // session 23: amo's part 1, whose seams 12 and 13 left their branch point side by side and
    // crossed at 51 % of the first. 20 kits, seams over 0.1 % apart 50 → 39, Σ Hausdorff
    // 1.0099 → 0.9473 (armadillo 0.131 → 0.064), parts 497 → 493; two thirds 39, 1.0144; the
    // whole curve 42, 0.9477. 140 libcgal-demo kits 191 → 178 with the end spikes below.)
    auto window = [&](const std::vector<Vec3>& c) {
        size_t n = 1;
        while (n < (3 * c.size() + 3) / 4 && (c[n] - c[0]).norm() <= reach) ++n;
        return n + 1 <= c.size() ? n + 1 : c.size();
    };
    const size_t ni = window(in), no = window(out);
    // At least the first segment of each, however long: a straight edge of the mesh border is
    // a seam of two points (until session 24 three were needed, and truck's seams 228 and 240,
    // crossing such a border seam beside their branch point, were cut by the unfolding: 20
    // kits, seams over 0.1 % apart 38 → 33; 140 libcgal-demo kits 175 → 173).
    if (ni < 2 || no < 2) return std::nullopt;
    const Development dev = centred_on(surface, in[0]);
    const std::vector<Vec2> a =
        dev.develop_curve({in.begin(), in.begin() + static_cast<long>(ni)}, std::numbers::pi);
    const std::vector<Vec2> b =
        dev.develop_curve({out.begin(), out.begin() + static_cast<long>(no)},
                          shared_start ? std::numbers::pi : angle_on(dev, out[0]));
    std::optional<Crossing> best;
    double best_rank = std::numeric_limits<double>::infinity();
    for (size_t i = 0; i + 1 < a.size(); ++i)
        for (size_t j = (i == 0 && shared_start ? 1 : 0); j + 1 < b.size(); ++j) {
            if (static_cast<double>(i + j) >= best_rank) break;
            if (!segments_cross(a[i], a[i + 1], b[j], b[j + 1])) continue;
            // The crossing's parameter on each segment.
            const Vec2 da = a[i + 1] - a[i], db = b[j + 1] - b[j];
            const double den = cross2(da, db);
            const double t = cross2(b[j] - a[i], db) / den;
            const double u = cross2(b[j] - a[i], da) / den;
            const Vec3 on_in = in[i] + t * (in[i + 1] - in[i]);
            const Vec3 on_out = out[j] + u * (out[j + 1] - out[j]);
            best = Crossing{i, j, 0.5 * (on_in + on_out)};
            best_rank = static_cast<double>(i + j);
        }
    return best;
}

// The branch point a use of a seam starts from and the one it ends at, in loop direction
// (−1 for a closed ring).
int branch_before(const SeamGraph& graph, const SeamUse& u) {
    const Seam& s = graph.seams[u.seam];
    return u.reversed ? s.end : s.start;
}
int branch_after(const SeamGraph& graph, const SeamUse& u) {
    const Seam& s = graph.seams[u.seam];
    return u.reversed ? s.start : s.end;
}

// Largest |s_i(x)| over the surfaces of the parts.
double largest_distance(const Segmentation& seg, const std::vector<int>& parts, const Vec3& x) {
    double d = 0.0;
    for (int q : parts) d = std::max(d, std::abs(seg.parts[q].conic.signed_distance(x)));
    return d;
}

// How far a seam point (or a branch point, or a part's reshaped edge) may move from the mesh
// boundary among `parts`: kSeamReach times the largest of their largest vertex errors, and
// never under the point spacing h.
double seam_reach(const Segmentation& seg, const std::vector<int>& parts, double h) {
    double reach = h;
    for (int q : parts) reach = std::max(reach, seg.parts[q].max_error);
    return kSeamReach * reach;
}

// Rounds of remove_branch_lenses: moving a branch point and evening out the three seams'
// prints can make two of them cross again beside it. Session 13, 22 kits, seams whose two
// printed edges differ by more than 1 %: 339 moving only to triple points, 269 with one
// round, 254 with 2, 244 with 4 (246 with up to 10 and no comparison of the prints). Session
// 14, 22 kits, seams over 0.1 % / 1 % / 1 mm: 318 / 225 / 158 with 4 rounds, 315 / 223 / 153
// with 6, 313 / 223 / 153 with 10, nothing else changed (a corner can creep, each round to a
// new small crossing beside it); ogre's seam stage 0.50 → 0.60 s.
constexpr int kLensRounds = 10;

// The seam between parts q and r (−1: the border) with one end at branch point b, or −1 where
// there is none, or more than one end there.
int seam_at(const SeamGraph& graph, int q, int r, int b) {
    int found = -1, ends = 0;
    for (size_t t = 0; t < graph.seams.size(); ++t) {
        const Seam& c = graph.seams[t];
        if (std::minmax(c.part_a, c.part_b) == std::minmax(q, r) && (c.start == b || c.end == b)) {
            found = static_cast<int>(t);
            ends += c.start == c.end ? 2 : 1;
        }
    }
    return ends == 1 ? found : -1;
}

// A seam's points as they are (forward) or the other way round: from one of its ends outwards.
std::vector<Vec3> outward(const std::vector<Vec3>& pts, bool forward) {
    return forward ? pts : std::vector<Vec3>(pts.rbegin(), pts.rend());
}

// The parts at branch point b, and one more where it is on the mesh border (a border seam
// ends there).
size_t junction_degree(const SeamGraph& graph, int b) {
    size_t degree = graph.branches[b].parts.size();
    for (const Seam& s : graph.seams)
        if (s.part_b < 0 && (s.start == b || s.end == b)) return degree + 1;
    return degree;
}

// The part across seam `s` from part p (−1: the border).
int other_part(const Seam& s, int p) { return s.part_a == p ? s.part_b : s.part_a; }

// The use of `seam` in `loop`, or loop.size().
size_t use_of(const std::vector<SeamUse>& loop, int seam) {
    size_t k = 0;
    while (k < loop.size() && loop[k].seam != seam) ++k;
    return k;
}

// A junction of four parts at branch point b, where part p's loop ends use u_in of a seam
// (with part q) and starts u_out (with part r), split into two junctions of three at b's place:
// a new branch point for p, q and r, where the two seams now end, and b for q, r and the part
// opposite p, joined by a new seam between q and r of no length yet (a single point, which
// move_lens runs on to the crossing). Returns the new branch point, or −1, changing nothing,
// where the loops of q and r do not run round b as a junction of four parts does.
int split_junction(SeamGraph& graph, int p, const SeamUse& u_in, const SeamUse& u_out, int b) {
    const int q = other_part(graph.seams[u_in.seam], p);
    const int r = other_part(graph.seams[u_out.seam], p);
    // q's loop runs round b (an edge with the opposite part) into u_in's seam; r's leaves
    // u_out's seam at b (into an edge with the opposite part).
    auto find = [&](int part, int seam) -> std::pair<std::vector<SeamUse>*, size_t> {
        for (std::vector<SeamUse>& loop : graph.outlines[part].loops) {
            const size_t k = use_of(loop, seam);
            if (k < loop.size()) return {&loop, k};
        }
        return {nullptr, 0};
    };
    const auto [loop_q, kq] = find(q, u_in.seam);
    const auto [loop_r, kr] = find(r, u_out.seam);
    if (!loop_q || !loop_r || loop_q->size() < 2 || loop_r->size() < 2) return -1;
    const SeamUse before_q = (*loop_q)[(kq + loop_q->size() - 1) % loop_q->size()];
    const SeamUse after_r = (*loop_r)[(kr + 1) % loop_r->size()];
    if (branch_before(graph, (*loop_q)[kq]) != b || branch_after(graph, before_q) != b ||
        branch_after(graph, (*loop_r)[kr]) != b || branch_before(graph, after_r) != b)
        return -1;
    const int opposite_q = other_part(graph.seams[before_q.seam], q);
    const int opposite_r = other_part(graph.seams[after_r.seam], r);
    if (opposite_q != opposite_r || opposite_q == p) return -1;
    const int nb = static_cast<int>(graph.branches.size());
    BranchPoint corner = graph.branches[b];
    corner.parts = {p, q, r};
    std::sort(corner.parts.begin(), corner.parts.end());
    BranchPoint& rest = graph.branches[b];
    rest.parts = {q, r};
    if (opposite_q >= 0) rest.parts.push_back(opposite_q);  // else the border
    std::sort(rest.parts.begin(), rest.parts.end());
    graph.branches.push_back(std::move(corner));
    Seam& in = graph.seams[u_in.seam];
    (u_in.reversed ? in.start : in.end) = nb;
    Seam& out = graph.seams[u_out.seam];
    (u_out.reversed ? out.end : out.start) = nb;
    // The new seam runs from b to the new point in q's loop, the other way in r's (part_a, the
    // lower of the two, runs it forward).
    const bool q_first = q < r;
    Seam t;
    t.part_a = q_first ? q : r;
    t.part_b = q_first ? r : q;
    t.start = q_first ? b : nb;
    t.end = q_first ? nb : b;
    t.points = {graph.branches[b].position};
    const int ts = static_cast<int>(graph.seams.size());
    graph.seams.push_back(std::move(t));
    loop_q->insert(loop_q->begin() + static_cast<long>(kq), SeamUse{ts, !q_first});
    loop_r->insert(loop_r->begin() + static_cast<long>(kr) + 1, SeamUse{ts, q_first});
    return nb;
}

// The corner of part p's outline where use u_in of a seam ends at branch point b and u_out
// starts (remove_branch_lenses): whether b moved to where the two seams cross beside it. A
// junction of four parts is split in two first (split_junction), so that the corner's own
// junction of three moves.
bool move_lens(SeamGraph& graph, const Segmentation& seg, int p, const SeamUse& u_in,
               const SeamUse& u_out, int b, double h, double L, double tol,
               SharedMap<LensKey, LensMove>* cache, bool split_junctions) {
    const int q = other_part(graph.seams[u_in.seam], p);
    const int r = other_part(graph.seams[u_out.seam], p);
    // Three parts, or two and the border; or four (or three and the border), the corner's two
    // seams with parts.
    const size_t degree = junction_degree(graph, b);
    const bool three = degree == 3;
    const bool four = split_junctions && degree == 4 && q >= 0 && r >= 0;
    if ((!three && !four) || (q < 0 && r < 0) || q == r) return false;
    std::vector<int> around = {p};  // the junction's parts
    for (int o : {q, r})
        if (o >= 0) around.push_back(o);
    // From b outwards: the loop ends u_in at b and starts u_out there.
    const bool in_forward = u_in.reversed, out_forward = !u_out.reversed;
    const std::vector<Vec3> in = outward(graph.seams[u_in.seam].points, in_forward);
    const std::vector<Vec3> out = outward(graph.seams[u_out.seam].points, out_forward);
    const double reach = seam_reach(seg, around, h);
    const Conic& surface = seg.parts[p].conic;
    // Crossings up to twice the seams' reach from b: session 13, 22 kits, seams over 1 mm
    // 166 → 164, without a tab 13 → 11 (the comparison of the prints below keeps the moves
    // that do not help out).
    const std::optional<Crossing> x = crossing_near(surface, in, out, 2.0 * reach);
    if (!x) return false;
    // The pieces of the two seams cut off, from b to the crossing.
    std::vector<Vec3> cut_in(in.begin(), in.begin() + static_cast<long>(x->i) + 1);
    std::vector<Vec3> cut_out(out.begin(), out.begin() + static_cast<long>(x->j) + 1);
    cut_in.push_back(x->point);
    cut_out.push_back(x->point);
    if (std::max(polyline_length(cut_in), polyline_length(cut_out)) > kLensCut * reach)
        return false;
    if (four && (b = split_junction(graph, p, u_in, u_out, b)) < 0) return false;
    Seam& s_in = graph.seams[u_in.seam];
    Seam& s_out = graph.seams[u_out.seam];
    BranchPoint& branch = graph.branches[b];
    const int third = seam_at(graph, q, r, b);
    if (third < 0) return false;
    Seam& s3 = graph.seams[third];
    // Everything the move below reads, for the cache.
    LensKey key;
    if (cache) {
        auto add_part = [&](int part) {
            if (part >= 0)
                append_numbers(key.numbers, seg.parts[part].conic);
            else
                key.numbers.push_back(-1.0);  // the border
        };
        for (const Seam* m : {&s_in, &s_out, &s3}) {
            add_part(m->part_a);
            add_part(m->part_b);
            key.numbers.push_back(static_cast<double>(m->points.size()));
            for (const Vec3& pt : m->points)
                key.numbers.insert(key.numbers.end(), {pt.x(), pt.y(), pt.z()});
        }
        append_numbers(key.numbers, surface);
        key.numbers.insert(key.numbers.end(), {in_forward ? 1.0 : 0.0, out_forward ? 1.0 : 0.0,
                                               s3.start == b ? 1.0 : 0.0, reach, h, L, tol});
        if (const std::optional<LensMove> known = cache->find(key)) {
            s_in.points = known->points[0];
            s_out.points = known->points[1];
            s3.points = known->points[2];
            branch.position = known->position;
            branch.residual = largest_distance(seg, branch.parts, known->position);
            return true;
        }
    }
    // The two seams from the crossing on.
    std::vector<Vec3> kept_in{x->point}, kept_out{x->point};
    kept_in.insert(kept_in.end(), in.begin() + static_cast<long>(x->i) + 1, in.end());
    kept_out.insert(kept_out.end(), out.begin() + static_cast<long>(x->j) + 1, out.end());
    s_in.points = outward(kept_in, in_forward);
    s_out.points = outward(kept_out, out_forward);
    // The third seam runs on from the crossing to b along the neighbours'
    // intersection, started between the two cut-off pieces.
    const int segments = std::max(
        2, static_cast<int>(
               std::ceil(std::max(polyline_length(cut_in), polyline_length(cut_out)) / h)));
    const std::vector<Vec3> a = resample_n(cut_in, segments), c = resample_n(cut_out, segments);
    std::vector<Vec3> spine(a.size());
    for (size_t t = 0; t < a.size(); ++t) spine[t] = 0.5 * (a[t] + c[t]);
    // Along the border, the one neighbour's border seam: the spine on its surface.
    std::vector<Vec3> ext = spine;  // from b to the crossing
    if (q >= 0 && r >= 0)
        ext = solve_seam_curve(seg.parts[q].conic, seg.parts[r].conic, spine, spine, false, reach,
                               std::pow(kBendingLength * L / h, 2), tol);
    else
        for (size_t t = 1; t + 1 < ext.size(); ++t)
            ext[t] = seg.parts[q >= 0 ? q : r].conic.project(ext[t]);
    std::vector<Vec3> joined(ext.rbegin(), ext.rend());  // from the crossing to b
    const std::vector<Vec3> rest = outward(s3.points, s3.start == b);
    joined.insert(joined.end(), rest.begin() + 1, rest.end());
    s3.points = outward(joined, s3.start == b);
    for (Seam* m : {&s_in, &s_out, &s3}) {
        if (m->part_b < 0) continue;  // along the border: printed once
        const Conic& A = seg.parts[m->part_a].conic;
        const Conic& B = seg.parts[m->part_b].conic;
        equalize_prints(A, B, m->points, m->closed, kEvenPrints);
    }
    branch.position = x->point;
    branch.residual = largest_distance(seg, branch.parts, x->point);
    if (cache)
        cache->insert(std::move(key), {.points = {s_in.points, s_out.points, s3.points},
                                       .position = x->point});
    return true;
}

// A tip of part p's outline: uses u_a, u_m, u_b of three seams one after the other, where the
// middle seam M is short (three times the seams' reach at most: session 19, 140 libcgal-demo
// kits, seams over 0.1 % apart 338 with twice, 336 with three or four times, the 20 shared
// kits the same) and the other two, A and B, cross beside it on p's print (as far out), so that
// the outline runs over itself round M. A and B end at the crossing X; M's two branch points
// move there, the other seams at them (between M's other part and A's, and B's) start there
// instead, and M is left a point at X, for contract_short_seams. Junctions of three parts,
// four distinct parts round the tip, or three where A and B both go to one part that meets M's
// part along a single seam, whose two ends then both move to X (session 24: 20 kits, seams over
// 0.1 % apart 39 → 38; 140 libcgal-demo kits 181 → 175). Returns whether it moved.
bool move_tip(SeamGraph& graph, const Segmentation& seg,
              const std::vector<std::vector<int>>& vertex_parts, int p, const SeamUse& u_a,
              const SeamUse& u_m, const SeamUse& u_b, double h) {
    Seam& sa = graph.seams[u_a.seam];
    Seam& sm = graph.seams[u_m.seam];
    Seam& sb = graph.seams[u_b.seam];
    const int b1 = branch_after(graph, u_a), b2 = branch_after(graph, u_m);
    const int q = other_part(sa, p), m = other_part(sm, p), r = other_part(sb, p);
    if (b1 < 0 || b2 < 0 || b1 == b2 || q < 0 || m < 0 || r < 0 || q == m || m == r || q == p ||
        m == p || r == p)
        return false;
    if (vertex_parts[graph.branches[b1].mesh_vertex].size() != 3 ||
        vertex_parts[graph.branches[b2].mesh_vertex].size() != 3)
        return false;
    const double reach = seam_reach(seg, {p, q, m, r}, h);
    if (polyline_length(sm.points) > 3.0 * reach) return false;
    const int t1 = seam_at(graph, q, m, b1), t2 = seam_at(graph, m, r, b2);
    if (t1 < 0 || t2 < 0 || (t1 == t2) != (q == r)) return false;
    // m keeps two seams besides M (where q is r, one: its seam with q, from X round to X)
    for (const std::vector<SeamUse>& loop : graph.outlines[m].loops)
        for (const SeamUse& u : loop)
            if (u.seam == u_m.seam && loop.size() < (q == r ? 2u : 3u)) return false;
    // A from b1 and B from b2, outwards.
    const bool a_forward = u_a.reversed, b_forward = !u_b.reversed;
    const std::vector<Vec3> in = outward(sa.points, a_forward);
    const std::vector<Vec3> out = outward(sb.points, b_forward);
    const std::optional<Crossing> x =
        crossing_near(seg.parts[p].conic, in, out, 3.0 * reach, /*shared_start=*/false);
    if (!x) return false;
    std::vector<Vec3> kept_a{x->point}, kept_b{x->point};
    kept_a.insert(kept_a.end(), in.begin() + static_cast<long>(x->i) + 1, in.end());
    kept_b.insert(kept_b.end(), out.begin() + static_cast<long>(x->j) + 1, out.end());
    sa.points = outward(kept_a, a_forward);
    sb.points = outward(kept_b, b_forward);
    for (const auto& [t, b] : {std::pair{t1, b1}, std::pair{t2, b2}}) {
        Seam& c = graph.seams[t];
        (c.start == b ? c.points.front() : c.points.back()) = x->point;
    }
    sm.points = {x->point, x->point};
    for (int b : {b1, b2}) {
        graph.branches[b].position = x->point;
        graph.branches[b].residual = largest_distance(seg, graph.branches[b].parts, x->point);
    }
    return true;
}

}  // namespace

namespace detail {

int move_tips(SeamGraph& graph, const Segmentation& seg,
              const std::vector<std::vector<int>>& vertex_parts, double h) {
    int moved = 0;
    // Branch points moved by a tip: a seam may take part in a second tip at its other end.
    std::vector<bool> moved_branch(graph.branches.size(), false);
    for (int p = 0; p < static_cast<int>(seg.parts.size()); ++p)
        for (const std::vector<SeamUse>& loop : graph.outlines[p].loops)
            for (size_t k = 0; k < loop.size() && loop.size() >= 3; ++k) {
                const SeamUse ua = loop[k], um = loop[(k + 1) % loop.size()],
                              ub = loop[(k + 2) % loop.size()];
                bool free = true;
                for (const SeamUse& u : {ua, um, ub}) {
                    const Seam& c = graph.seams[u.seam];
                    free = free && !c.closed && c.start != c.end;
                }
                const int b1 = branch_after(graph, ua), b2 = branch_after(graph, um);
                if (!free || moved_branch[b1] || moved_branch[b2] || ua.seam == um.seam ||
                    um.seam == ub.seam || ua.seam == ub.seam ||
                    !move_tip(graph, seg, vertex_parts, p, ua, um, ub, h))
                    continue;
                ++moved;
                moved_branch[b1] = moved_branch[b2] = true;
            }
    return moved;
}

// Where a seam's print on either of its surfaces crosses itself (a spike beside a branch point
// where the curve runs out to it, a fold left by the steps after the solve), the loop between
// the two crossing edges is cut out of the 3D curve, which runs straight through the crossing
// point: both parts then print the same curve without it, where the unfolding would cut it out
// of one part's outline only. Loops of up to kSmallLoop of the seam's length; the ends stay.
// Each cut takes two points at least out for one (the crossing edges are not neighbours), so
// it ends. (Until session 21, 64 cuts at most: igea's seam 5 runs out and back along itself,
// its two arms crossing 129 times on both prints, and each cut takes out one of those small
// loops; 64 left it 0.0245·L long, where the unfolding cut 35 % and 65 % of it off its two
// parts' outlines. It takes 192, and the seam is 0.0090·L long.) Returns the loops cut.
int cut_small_loops(const Conic& a, const Conic* b, std::vector<Vec3>& pts) {
    int cut = 0;
    for (bool found = true; found && pts.size() >= 4;) {
        found = false;
        for (const Conic* surface : {&a, b}) {
            if (!surface) continue;
            const std::vector<Vec2> flat = developed(*surface, pts);
            const std::optional<PolylineCrossing> c = find_crossing({flat}, false);
            if (!c) continue;
            const int i = std::min(c->i, c->j), j = std::max(c->i, c->j);
            const Vec2 d = flat[i + 1] - flat[i], e = flat[j + 1] - flat[j];
            const double t = std::clamp(cross2(flat[j] - flat[i], e) / cross2(d, e), 0.0, 1.0);
            const Vec3 x = pts[i] + t * (pts[i + 1] - pts[i]);
            std::vector<Vec3> loop = {x};  // from the crossing round to it
            loop.insert(loop.end(), pts.begin() + i + 1, pts.begin() + j + 1);
            loop.push_back(x);
            if (polyline_length(loop) > kSmallLoop * polyline_length(pts)) continue;
            pts.erase(pts.begin() + i + 1, pts.begin() + j + 1);
            pts.insert(pts.begin() + i + 1, x);
            found = true;
            ++cut;
            break;
        }
    }
    return cut;
}

// Where a seam runs out from one of its ends and comes back to within the point spacing `h` of
// it (a spike: the curve folded back beside itself without crossing itself, so cut_small_loops
// does not see it), the points between the end and the return are cut out of the 3D curve,
// which runs from its end straight to where it came back: both parts then print it without
// the spike. Session 23: amo's seam 8 ran 3.8 out from its branch point and came back 0.07
// beside it (29 % of its length); the unfolding cut the lens that followed off part 1's
// outline only, and the seam's two edges differed by 55 %. The return must lie within
// kSmallLoop of the seam's length from the end, the curve between must have gone more than
// twice `h` away, and the last such return is taken (the whole spike goes). Returns the
// spikes cut (0, 1 or 2).
int cut_end_spikes(std::vector<Vec3>& pts, double h) {
    int cut = 0;
    for (int end = 0; end < 2; ++end) {
        if (pts.size() >= 4) {
            const double total = polyline_length(pts);
            double along = 0.0, farthest = 0.0;
            size_t back = 0;  // the last return to the end
            for (size_t k = 1; k + 1 < pts.size(); ++k) {
                along += (pts[k] - pts[k - 1]).norm();
                if (along > kSmallLoop * total) break;
                const double d = (pts[k] - pts.front()).norm();
                if (d < h && farthest > 2.0 * h) back = k;
                farthest = std::max(farthest, d);
            }
            if (back > 1) {
                pts.erase(pts.begin() + 1, pts.begin() + static_cast<long>(back));
                ++cut;
            }
        }
        std::reverse(pts.begin(), pts.end());
    }
    return cut;
}

// The solved curve hooks into its branch points: the ends are held there while the next points
// settle on the surfaces' intersection, a fraction of the point spacing away, and most prints
// then cross their neighbour's within a fraction of a millimetre of the shared point, where the
// unfolding cuts such loops off one outline only. Interior points nearer an end than
// `min_gap` are dropped: the curve runs straight into its branch point. Returns the points
// dropped.
int straighten_ends(std::vector<Vec3>& pts, double min_gap) {
    const size_t before = pts.size();
    while (pts.size() > 3 && (pts[1] - pts[0]).norm() < min_gap) pts.erase(pts.begin() + 1);
    while (pts.size() > 3 && (pts[pts.size() - 2] - pts.back()).norm() < min_gap)
        pts.erase(pts.end() - 2);
    return static_cast<int>(before - pts.size());
}

// Lenses at branch points. Where two seams leaving a branch point along one part cross just
// beside it, that part's outline loops back over itself; the unfolding would cut the loop off
// that part only, and the two neighbours' edges would be longer than the part's by it. The
// branch point moves to the crossing instead: both seams end there, and the third seam of
// the junction, between the two neighbours, is extended to it along their intersection; the
// three seams' prints are then evened out (equalize_prints). Where the surfaces meet at a
// second triple point there, that is where the junction is; where they miss each other, the
// prints left apart are evened out on each part at the end (even_out_prints). (Until session
// 18 such a move was kept only if the three seams' prints then differed less in all than with
// the loop cut off the one part: without that, 20 kits, seams over 0.1 % apart 102 → 86 with
// even_out_prints, Hausdorff Σ 1.0100 → 1.0092; 140 libcgal-demo kits 448 → 385, Hausdorff
// Σ +0.14 %, lion.off's 0.0515 → 0.0580.) Junctions of three
// parts, or of two and the mesh border, where the neighbour's border seam is the one extended
// (on its surface); `vertex_parts`: the parts, and −1 for the border, round every mesh vertex.
// Each corner once a round, kLensRounds rounds at most. Returns the branch points moved.
int remove_branch_lenses(SeamGraph& graph, const Segmentation& seg, double h, double L,
                         double tol, SharedMap<LensKey, LensMove>* cache, bool split_junctions) {
    int moved_count = 0;
    for (int round = 0, before_round = -1; round < kLensRounds && moved_count != before_round;
         ++round) {
        before_round = moved_count;
        std::set<std::pair<int, int>> done;  // (branch point, part) corners seen this round
        for (int p = 0; p < static_cast<int>(seg.parts.size()); ++p)
            for (const std::vector<SeamUse>& loop : graph.outlines[p].loops)
                for (size_t k = 0; k < loop.size() && loop.size() >= 2; ++k) {
                    const SeamUse u_in = loop[k], u_out = loop[(k + 1) % loop.size()];
                    const Seam& s_in = graph.seams[u_in.seam];
                    const Seam& s_out = graph.seams[u_out.seam];
                    const int b = branch_after(graph, u_in);
                    if (u_in.seam == u_out.seam || b < 0 || s_in.start == s_in.end ||
                        s_out.start == s_out.end || !done.insert({b, p}).second)
                        continue;
                    moved_count += move_lens(graph, seg, p, u_in, u_out, b, h, L, tol, cache,
                                             split_junctions)
                                       ? 1
                                       : 0;
                }
    }
    return moved_count;
}

std::optional<std::vector<Vec3>> reshaped_print(const Conic& conic, const std::vector<Vec3>& pts,
                                                bool ring, double target, double held) {
    constexpr double kFarthestBlend = 8.0;  // offsets scaled up to 1 + this
    const size_t n = pts.size();
    if (n < 3 || !(target > 0.0)) return std::nullopt;
    const Development dev = centred_on(conic, pts.front());
    std::vector<double> psi;
    const std::vector<Vec2> flat = dev.develop_curve(pts, std::numbers::pi, &psi);
    if (!std::all_of(psi.begin(), psi.end(), [&](double a) { return dev.rolls_back(a); }))
        return std::nullopt;
    const double length = polyline_length(flat);
    if (!(length > 0.0)) return std::nullopt;
    // What the print is blended with: each point's foot on the straight line through the
    // ends (so the blend scales the print's offsets from that line); where the ends meet, the
    // centroid of a ring, or the ends of any other curve.
    std::vector<Vec2> line(n, flat.front());
    const Vec2 chord = flat.back() - flat.front();
    const bool closes = chord.norm() <= 1e-9 * length;
    if (closes && ring) {
        Vec2 c = Vec2::Zero();
        for (size_t k = 1; k < n; ++k)
            c += 0.5 * (flat[k] + flat[k - 1]) * (flat[k] - flat[k - 1]).norm();
        std::fill(line.begin(), line.end(), c / length);
    } else if (!closes) {
        const Vec2 u = chord.normalized();
        for (size_t k = 0; k < n; ++k) line[k] = flat.front() + (flat[k] - flat.front()).dot(u) * u;
    }
    // How much of the change each point takes: all of it, but within `held` of the length from
    // an open curve's ends, where it fades in smoothly from none at the end.
    std::vector<double> along(n, 0.0);
    for (size_t k = 1; k < n; ++k) along[k] = along[k - 1] + (flat[k] - flat[k - 1]).norm();
    std::vector<double> weight(n, 1.0);
    if (held > 0.0 && !(closes && ring))
        for (size_t k = 0; k < n; ++k) {
            const double u = std::min(1.0, std::min(along[k], length - along[k]) / (held * length));
            weight[k] = u * u * (3.0 - 2.0 * u);
        }
    auto blend = [&](double t) {
        std::vector<Vec2> p(n);
        for (size_t k = 0; k < n; ++k) p[k] = flat[k] + t * weight[k] * (line[k] - flat[k]);
        return p;
    };
    // The curve of `shape` (a family of curves whose length is at least target at lo and at
    // most at hi) whose length is target.
    auto solve = [&](auto&& shape, double lo, double hi) {
        auto length_at = [&](double t) { return polyline_length(shape(t)); };
        for (int it = 0; it < 60; ++it) {
            const double mid = 0.5 * (lo + hi);
            (length_at(mid) >= target ? lo : hi) = mid;
        }
        return shape(std::abs(length_at(lo) - target) <= std::abs(length_at(hi) - target) ? lo
                                                                                           : hi);
    };
    // Lengthened along `shape` (the print itself at 0, longer as t falls): t doubled from
    // `first` until the curve is long enough, down to `last` at most.
    auto lengthened = [&](auto&& shape, double first,
                          double last) -> std::optional<std::vector<Vec2>> {
        double t = first;
        while (polyline_length(shape(t)) < target && t > last) t *= 2.0;
        if (polyline_length(shape(t)) < target) return std::nullopt;
        return solve(shape, t, 0.0);
    };
    // Every blend has the print's ends. Its length is convex in t; with every point taking all
    // of the change it is the same at t and 2 − t (the print mirrored in the line), so least at
    // t = 1, and it falls all the way to there (with ends held, at least to near there).
    std::optional<std::vector<Vec2>> p;
    if (target <= length) {
        if (polyline_length(blend(1.0)) > target) return std::nullopt;
        p = solve(blend, 0.0, 1.0);
    } else {
        p = lengthened(blend, -1.0, -kFarthestBlend);
        if (!p && !closes) {
            // Too straight to be lengthened so (its offsets would have to grow more than
            // 1 + kFarthestBlend times): a bump instead, s times a half sine wave over its length,
            // across the straight line through its ends, on the side its offsets lean to, as
            // high as half the line at most.
            const Vec2 u = chord.normalized();
            double lean = 0.0;
            for (size_t k = 0; k < n; ++k) lean += cross2(u, flat[k] - line[k]);
            const Vec2 across = (lean < 0.0 ? -1.0 : 1.0) * Vec2(-u.y(), u.x());
            auto bump = [&](double s) {
                std::vector<Vec2> q(n);
                for (size_t k = 0; k < n; ++k)
                    q[k] = flat[k] -
                           s * weight[k] * std::sin(std::numbers::pi * along[k] / length) * across;
                return q;
            };
            p = lengthened(bump, -0.01 * chord.norm(), -0.5 * chord.norm());
        }
        if (!p) return std::nullopt;
    }
    if (find_crossing({*p}, false)) return std::nullopt;
    std::vector<Vec3> out;
    out.reserve(n);
    for (const Vec2& x : *p) out.push_back(dev.roll(x));
    if (closes) {
        out.back() = out.front();
    } else {
        out.front() = pts.front();
        out.back() = pts.back();
    }
    if (!(std::abs(print_length(conic, out) - target) <= 1e-6 * target)) return std::nullopt;
    return out;
}

}  // namespace detail

namespace detail {

// Where a seam's curve prints to different lengths on its two parts' surfaces (it runs off one
// or both, and equalize_prints found no place between them where both prints are equally long),
// each part's print is reshaped on its own surface (detail::reshaped_print) to one length: the
// curve's own where that lies between the two prints, the nearer print, the other print, half,
// a quarter and three quarters of the way from the shorter to the longer (session 20: 20 kits,
// seams over 0.1 % apart 81 → 76; libcgal-demo 294 → 278). Of those that may be taken, the one
// that moves the prints least (`print_moved`); until session 22 the first in that order, which
// could bulge a part's paper out by nearly its reach where the other part's print moved less
// (libcgal-demo's knot1.off: seam 19 lengthened on part 5 by 0.046, the paper 0.075·L off the
// mesh, where shortening it on part 17 moves it 0.031; 20 kits 55 → 52 seams apart,
// libcgal-demo 196 → 191). The two parts' edges then differ in shape but not in length, so they
// glue edge to edge; the paper model has each part's own edge (its distance from the input counts
// it). A reshaped print is not taken where it crosses one of the part's other edges more often than
// the curve's own print does (`crossings`; until session 21 where it crossed one at all: most
// prints cross a neighbouring edge beside a shared branch point, where each hooks into it, 34
// of the Stanford bunny's 57 seams on one part or both, and the unfolding cuts such loops
// out), or where it lies farther than `reach[side]` from the print it replaces anywhere (both
// ways): the seam's reach on that part alone (its paper would otherwise reach past where its
// surface holds the mesh). Sets s.prints and s.print_moved.
void even_out_prints(Seam& s, const Conic& a, const Conic& b, double tolerance,
                     const std::array<double, 2>& reach, const PrintCrossings& crossings) {
    s.prints = {};
    s.print_moved = 0.0;
    if (s.points.size() < 3) return;
    std::array<std::optional<std::vector<int>>, 2> own_crossings;
    auto crosses = [&](int side, const std::vector<Vec3>& print) {
        if (!own_crossings[side]) own_crossings[side] = crossings(side, s.points);
        const std::vector<int> now = crossings(side, print);
        for (size_t k = 0; k < now.size(); ++k)
            if (now[k] > own_crossings[side]->at(k)) return true;
        return false;
    };
    const std::array<const Conic*, 2> surface = {&a, &b};
    const std::array<double, 2> print = {print_length(a, s.points), print_length(b, s.points)};
    const double longer = std::max(print[0], print[1]), shorter = std::min(print[0], print[1]);
    if (!(shorter > 0.0) || longer - shorter <= tolerance * longer) return;
    const double own = std::clamp(polyline_length(s.points), shorter, longer);
    const double nearer = std::abs(own - shorter) <= std::abs(own - longer) ? shorter : longer;
    const double apart = longer - shorter;
    std::vector<double> targets;
    for (const double t : {own, nearer, shorter + longer - nearer, shorter + 0.5 * apart,
                           shorter + 0.25 * apart, shorter + 0.75 * apart})
        if (std::find(targets.begin(), targets.end(), t) == targets.end()) targets.push_back(t);
    std::array<std::vector<Vec3>, 2> before;  // the prints as they are, on each surface
    for (int side = 0; side < 2; ++side)
        for (const Vec3& x : s.points) before[side].push_back(surface[side]->project(x));
    double least = std::numeric_limits<double>::infinity();  // the move of the reshape chosen
    for (const double target : targets) {
        std::array<std::vector<Vec3>, 2> prints;
        double moved = 0.0;
        bool all = true;
        for (int side = 0; side < 2 && all; ++side) {
            if (std::abs(print[side] - target) <= 1e-6 * target) continue;
            std::optional<std::vector<Vec3>> r =
                detail::reshaped_print(*surface[side], s.points, s.closed, target);
            if (r && crosses(side, *r))
                r = detail::reshaped_print(*surface[side], s.points, s.closed, target, kHeldEnds);
            if (!r || crosses(side, *r)) {
                all = false;
                break;
            }
            const double d =
                std::max(farthest_from(before[side], *r), farthest_from(*r, before[side]));
            moved = std::max(moved, d);
            // Too far, or no nearer than the reshape already chosen.
            all = d <= reach[side] && moved < least;
            prints[side] = std::move(*r);
        }
        if (!all) continue;
        s.prints = std::move(prints);
        s.print_moved = least = moved;
    }
}

std::vector<int> crossings_with_shared_ends(std::vector<Vec2> flat,
                                            const std::vector<std::vector<Vec2>>& others,
                                            double tolerance) {
    for (Vec2* end : {&flat.front(), &flat.back()})
        for (const std::vector<Vec2>& other : others)
            for (const Vec2& q : {other.front(), other.back()})
                if ((*end - q).norm() <= tolerance) *end = q;
    std::vector<int> n;
    for (const std::vector<Vec2>& other : others) n.push_back(polyline_crossings(flat, other));
    return n;
}

}  // namespace detail

namespace {

// Seams between two parts shorter than `min_length` (no tab fits on them, and nobody glues
// them) become a point: their two branch points merge at the seam's middle point, and the seam
// leaves both parts' loops, which then meet at that point only. Only between two junctions
// (of three or more parts, or of two on the mesh border) that share no part but the seam's two
// (a third part's loop would pass the merged point twice), and where both loops keep at least
// two other seams. Seam and branch
// ids are renumbered. A ring that short between two parts (a pin-hole through a thin plate
// modelled by two planes) is closed: the loop it makes on each part goes, the part's paper
// covering the hole, where both parts keep another loop. Returns the seams contracted.
int contract_short_seams(SeamGraph& graph, const Segmentation& seg, double min_length) {
    const int ns = static_cast<int>(graph.seams.size());
    const int nb = static_cast<int>(graph.branches.size());
    std::vector<int> merged_into(nb);
    for (int b = 0; b < nb; ++b) merged_into[b] = b;
    auto root = [&](int b) {
        while (merged_into[b] != b) b = merged_into[b];
        return b;
    };
    auto uses_in_loop = [&](int part, int seam) {
        for (const std::vector<SeamUse>& loop : graph.outlines[part].loops)
            for (const SeamUse& u : loop)
                if (u.seam == seam) return static_cast<int>(loop.size());
        return 0;
    };
    std::vector<bool> gone(ns, false);
    int contracted = 0;
    for (int si = 0; si < ns; ++si) {
        const Seam& sm = graph.seams[si];
        if (sm.part_b < 0 || sm.points.size() < 2 || polyline_length(sm.points) >= min_length)
            continue;
        if (sm.closed) {
            // The loop of each part that is this ring alone, if the part has another.
            auto ring_loop = [&](int part) {
                const auto& loops = graph.outlines[part].loops;
                for (size_t l = 0; l < loops.size() && loops.size() >= 2; ++l)
                    if (loops[l].size() == 1 && loops[l].front().seam == si) return static_cast<long>(l);
                return -1L;
            };
            const long la = ring_loop(sm.part_a), lb = ring_loop(sm.part_b);
            if (sm.part_a == sm.part_b || la < 0 || lb < 0) continue;
            auto& loops_a = graph.outlines[sm.part_a].loops;
            loops_a.erase(loops_a.begin() + la);
            auto& loops_b = graph.outlines[sm.part_b].loops;
            loops_b.erase(loops_b.begin() + lb);
            gone[si] = true;
            ++contracted;
            continue;
        }
        const int a = root(sm.start), b = root(sm.end);
        if (a == b) continue;
        BranchPoint& A = graph.branches[a];
        const BranchPoint& B = graph.branches[b];
        std::vector<int> common, all;
        std::set_intersection(A.parts.begin(), A.parts.end(), B.parts.begin(), B.parts.end(),
                              std::back_inserter(common));
        if (common.size() != 2) continue;
        if (uses_in_loop(sm.part_a, si) < 3 || uses_in_loop(sm.part_b, si) < 3) continue;
        std::set_union(A.parts.begin(), A.parts.end(), B.parts.begin(), B.parts.end(),
                       std::back_inserter(all));
        A.position = sm.points[sm.points.size() / 2];
        A.parts = all;
        A.residual = largest_distance(seg, A.parts, A.position);
        merged_into[b] = a;
        gone[si] = true;
        // The loops lose the seam now, so that a later one sees their true sizes.
        for (int part : {sm.part_a, sm.part_b})
            for (std::vector<SeamUse>& loop : graph.outlines[part].loops)
                loop.erase(std::remove_if(loop.begin(), loop.end(),
                                          [&](const SeamUse& u) { return u.seam == si; }),
                           loop.end());
        ++contracted;
    }
    if (contracted == 0) return 0;
    std::vector<int> branch_id(nb, -1);
    std::vector<BranchPoint> branches;
    for (int b = 0; b < nb; ++b)
        if (root(b) == b) branch_id[b] = static_cast<int>(branches.size()), branches.push_back(graph.branches[b]);
    std::vector<int> seam_id(ns, -1);
    std::vector<Seam> seams;
    for (int si = 0; si < ns; ++si) {
        if (gone[si]) continue;
        Seam sm = std::move(graph.seams[si]);
        if (!sm.closed) {
            sm.start = branch_id[root(sm.start)];
            sm.end = branch_id[root(sm.end)];
            sm.points.front() = branches[sm.start].position;
            sm.points.back() = branches[sm.end].position;
        }
        seam_id[si] = static_cast<int>(seams.size());
        seams.push_back(std::move(sm));
    }
    for (PartOutline& o : graph.outlines)
        for (std::vector<SeamUse>& loop : o.loops)
            for (SeamUse& u : loop) u.seam = seam_id[u.seam];
    graph.branches = std::move(branches);
    graph.seams = std::move(seams);
    return contracted;
}

// A seam's mesh boundary: the vertices of its run of edges, in part_a's direction (a ring's
// last vertex repeats its first).
struct Chain {
    std::vector<int> vertices;
};

// For every seam, the seam whose chain is the exact mirror image of its own (joining the
// mirrored parts), and whether that chain runs against the reflected one; −1 where there is
// none, where the pairing is not mutual, or where a ring's mirror starts at another vertex.
struct Twin {
    int seam = -1;
    bool reversed = false;
};
std::vector<Twin> mirror_twins(const std::vector<Chain>& chains, const std::vector<Seam>& seams,
                               const SeamOptions::Mirror& m) {
    auto key = [](int a, int b, std::vector<int> v) {
        std::sort(v.begin(), v.end());
        return std::make_pair(std::minmax(a, b), std::move(v));
    };
    auto part = [&](int q) { return q < 0 ? -1 : m.part[q]; };
    std::map<std::pair<std::pair<int, int>, std::vector<int>>, int> by_key;
    for (size_t s = 0; s < seams.size(); ++s)
        by_key.emplace(key(seams[s].part_a, seams[s].part_b, chains[s].vertices),
                       static_cast<int>(s));
    std::vector<Twin> twin(seams.size());
    for (size_t s = 0; s < seams.size(); ++s) {
        std::vector<int> mirrored;
        for (int v : chains[s].vertices) mirrored.push_back(m.vertex[v]);
        const auto it = by_key.find(key(part(seams[s].part_a), part(seams[s].part_b), mirrored));
        if (it == by_key.end()) continue;
        const std::vector<int>& other = chains[it->second].vertices;
        if (other == mirrored) {
            twin[s] = {it->second, false};
        } else if (std::equal(other.begin(), other.end(), mirrored.rbegin(), mirrored.rend())) {
            twin[s] = {it->second, true};
        }
    }
    for (size_t s = 0; s < seams.size(); ++s)
        if (twin[s].seam >= 0 && twin[twin[s].seam].seam != static_cast<int>(s)) twin[s] = {};
    return twin;
}

}  // namespace

SeamResult extract_seams(const TriMesh& mesh, const MeshTopology& topo, const Segmentation& seg,
                         const SeamOptions& options) {
    options.validate();
    if (options.mirror && (options.mirror->vertex.size() != mesh.V.size() ||
                           options.mirror->part.size() != seg.parts.size()))
        throw InvalidOptionError("seam mirror: one mirror per vertex and per part expected");
    const Stopwatch clock;
    SeamResult result;
    SeamGraph& graph = result.graph;
    const int np = static_cast<int>(seg.parts.size());
    const double L = std::max(bounding_box(mesh).longest_side(), 1e-300);
    const double tol = 1e-13 * L;
    const double h = options.spacing * L;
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
                for (size_t guard = 0; guard < 3 * static_cast<size_t>(mesh.num_faces()) + 3;
                     ++guard) {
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
                for (int k = begin; k < end; ++k)
                    seam_of_edge[{loop[k % n].from, loop[k % n].to}] = id;
                graph.seams.push_back(s);
                chains.push_back(std::move(chain));
                uses.push_back({id, false});
            }
            // A loop through the same branch point twice (the part pinched to a point there: a
            // band whose two borders touch, a disc touching itself) is two loops, split there:
            // as one, a band's loop would wind round its axis and back instead of being a ring.
            if (ring) {
                graph.outlines[p].loops.push_back(std::move(uses));
                continue;
            }
            std::vector<SeamUse> open;
            std::map<int, size_t> seen;  // branch point → uses on `open` before it
            seen[branch_before(graph, uses.front())] = 0;
            for (const SeamUse& u : uses) {
                open.push_back(u);
                const int b = branch_after(graph, u);
                auto it = seen.find(b);
                if (it == seen.end()) {
                    seen[b] = open.size();
                    continue;
                }
                const size_t j = it->second;
                graph.outlines[p].loops.emplace_back(open.begin() + static_cast<long>(j),
                                                     open.end());
                open.resize(j);
                for (auto k = seen.begin(); k != seen.end();)
                    k = k->second > j ? seen.erase(k) : std::next(k);
            }
            PAPERCRAFT_ASSERT(open.empty(), "a loop of seams that does not close");
        }
    }
    report_progress(options.progress, "seams", 0.2);

    // 3. Branch points.
    for (BranchPoint& b : graph.branches) {
        std::vector<const Conic*> surfaces;
        for (int q : b.parts) surfaces.push_back(&seg.parts[q].conic);
        // As far from its mesh vertex as the seams that end there may go.
        const Vec3 v = mesh.V[b.mesh_vertex];
        const double reach = seam_reach(seg, b.parts, h);
        Vec3 x = v;
        for (double mu = 1e-10; mu <= 1e2; mu *= 100.0) {
            x = solve_on_surfaces(surfaces, v, v, mu, tol);
            if ((x - v).norm() <= reach) break;
        }
        b.position = x;
        b.residual = largest_distance(seg, b.parts, x);
    }

    // 4. Seam curves, each on its own (in parallel; each seam's curve is the same for any
    // number of threads).
    // With a mirror, the twin of higher index gets the reflection of the other's curve.
    std::vector<Twin> twin(graph.seams.size());
    if (options.mirror) twin = mirror_twins(chains, graph.seams, *options.mirror);
    auto reflected = [&](size_t si) { return twin[si].seam >= 0 && twin[si].seam < static_cast<int>(si); };
    std::mutex progress_lock;
    size_t solved = 0;
    tbb::parallel_for(size_t{0}, graph.seams.size(), [&](size_t si) {
        if (reflected(si)) return;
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
        SeamCurveKey key;           // everything the solve below reads
        std::optional<SeamCurve> known;
        // A border seam is the mesh border projected onto its one surface (DESIGN §7): its
        // corners are the border's, so it is neither smoothed nor resampled.
        if (!B) {
            for (size_t k = first; k < last; ++k) pts[k] = A.project(pts[k]);
        } else {
            // Points stay within `reach` of the mesh boundary: where the two surfaces are nearly
            // tangent or miss each other there, the curve would otherwise run far from it.
            const double reach = seam_reach(seg, {s.part_a, s.part_b}, h);
            const double bending = std::pow(kBendingLength * L / h, 2);
            if (options.cache) {
                for (const Conic* c : {&A, B}) append_numbers(key.numbers, *c);
                for (const Vec3& x : {pts.front(), pts.back()})
                    key.numbers.insert(key.numbers.end(), {x.x(), x.y(), x.z()});
                key.numbers.insert(key.numbers.end(), {reach, bending, tol, h});
                key.chain = chains[si].vertices;
                key.closed = s.closed;
                known = options.cache->curves.find(key);
            }
            // A seam between two pieces of one part (split on its surface) lies on that surface
            // all along: it is the straight line between its ends on the print, where that
            // stays within two mesh edges (on average) of the mesh boundary, which is then
            // straight but for its staircase of edges (else it is solved as any other).
            std::vector<Vec3> line;
            if (!known && !s.closed && A == *B) {
                const double length = polyline_length(pts);
                line = straight_on(A, pts, std::max(1, static_cast<int>(std::ceil(length / h))));
                if (farthest_from(pts, line) > 2.0 * length / static_cast<double>(n - 1))
                    line.clear();
            }
            if (known) {
                pts = std::move(known->points);
                s.replaced = known->replaced;
            } else if (!line.empty()) {
                pts = std::move(line);
            } else {
                // The first spine is the mesh boundary with its staircase of edges smoothed
                // away; the second is the first solution, smoothed, so that its normal planes
                // are the seam's own (the boundary's can cross each other within reach of it
                // where it turns sharply, which would fold the curve). Reach is measured from
                // the mesh boundary.
                const std::vector<Vec3> spine =
                    resample(spline_through(smoothed(pts, s.closed, 10), s.closed, 0.5 * h), h);
                const std::vector<Vec3> first_pass = solve_seam_curve(
                    A, *B, spine, nearest_on(pts, spine), s.closed, reach, bending, tol);
                const std::vector<Vec3> spine2 = resample_n(smoothed(first_pass, s.closed, 20),
                                                            static_cast<int>(spine.size()) - 1);
                pts = solve_seam_curve(A, *B, spine2, nearest_on(pts, spine2), s.closed, reach,
                                       bending, tol);
                // Where the intersection of the two surfaces does not follow the mesh boundary,
                // the spine, which does, replaces the solved curve: where it turns back or loops
                // where the boundary does not (the curve folds back on itself), and where a
                // ring is solved onto a circle the surfaces meet in far inside the boundary
                // (small parts, whose error and so reach are large beside them: it would print
                // next to nothing on both parts).
                const bool shrunk =
                    s.closed && polyline_length(pts) < kMinRingFraction * polyline_length(spine);
                if ((shrunk || folds(A, *B, pts)) && !folds(A, *B, spine)) {
                    pts = spine;
                    s.replaced = true;
                }
                equalize_prints(A, *B, pts, s.closed, kEvenPrints);
            }
        }
        const size_t m = pts.size();
        if (s.closed) pts[m - 1] = pts[0];
        s.points = std::move(pts);
        if (options.cache && B && !known)
            options.cache->curves.insert(std::move(key), {s.points, s.replaced});
        const std::lock_guard<std::mutex> hold(progress_lock);
        if ((++solved & 63) == 0)
            report_progress(options.progress, "seams",
                            0.2 + 0.7 * static_cast<double>(solved) / graph.seams.size());
    });
    for (size_t si = 0; si < graph.seams.size(); ++si) {
        if (!reflected(si)) continue;
        const Seam& a = graph.seams[twin[si].seam];
        Seam& s = graph.seams[si];
        s.points.clear();
        for (const Vec3& x : a.points) s.points.push_back(options.mirror->plane.reflect(x));
        if (twin[si].reversed) std::reverse(s.points.begin(), s.points.end());
        s.replaced = a.replaced;
    }
    for (const Seam& s : graph.seams) result.replaced += s.replaced ? 1 : 0;

    // Small loops cut out of seams that cross themselves on a surface (cut_small_loops): before
    // the lens moves, whose crossings beside a branch point a seam folded back over itself
    // hides (session 21: igea's seam 5, whose end, once it no longer folds, crosses its
    // neighbours' beside their branch point on both its parts), and after the moves below.
    auto cut_loops = [&] {
        for (Seam& s : graph.seams)
            if (!s.closed) {
                result.loops += detail::cut_end_spikes(s.points, h);
                result.loops += detail::cut_small_loops(
                    seg.parts[s.part_a].conic, s.part_b >= 0 ? &seg.parts[s.part_b].conic : nullptr,
                    s.points);
            }
    };
    cut_loops();

    // 5. Lenses at branch points (remove_branch_lenses), tips (move_tips), short seams, and
    // 6. small loops cut again. Twice: the second time for the lenses the first one's tips,
    // contractions and cut loops made (session 21: hand_closed's junction of four parts where
    // a contracted seam's two branch points merged, whose corner on part 7 the unfolding had
    // cut; 20 kits, seams over 0.1 % apart 67 → 61, 140 libcgal-demo kits 223 → 196).
    // Junctions of four parts are not split with a mirror: the halves' seams no longer paired
    // (spot, ogre with --symmetry auto).
    for (int round = 0; round < 2; ++round) {
        result.lenses += detail::remove_branch_lenses(
            graph, seg, h, L, tol, options.cache ? &options.cache->lenses : nullptr,
            !options.mirror);
        result.tips += detail::move_tips(graph, seg, vertex_parts, h);
        // Seams of no length (a tip's middle seam is a point now) are contracted whatever
        // min_length is.
        result.contracted +=
            contract_short_seams(graph, seg, std::max(options.min_length, 1e-12) * L);
        cut_loops();
    }

    // Seams' ends straightened into their branch points (straighten_ends): points nearer an end
    // than half the point spacing go. Session 21: 20 kits, seams over 0.1 % apart 61 → 55 (ogre
    // 13 → 9, armadillo 5 → 3), parts 502 → 497 (fewer split for crossing themselves), the
    // same with the whole spacing; libcgal-demo 195 → 196, seams without a tab 14 → 13.
    for (Seam& s : graph.seams)
        if (!s.closed) detail::straighten_ends(s.points, 0.5 * h);

    // 7. Prints evened out on each part's surface where they still differ (even_out_prints),
    // where the reshaped print crosses none of the part's other edges on its print more often
    // than the curve's own print does.
    for (size_t si = 0; si < graph.seams.size(); ++si) {
        Seam& s = graph.seams[si];
        if (s.part_b < 0 || s.part_b == s.part_a) continue;
        // Each side's part developed once, centred on the seam's start, with its other edges.
        struct Side {
            Development dev;
            std::vector<std::vector<Vec2>> others;
        };
        std::array<std::optional<Side>, 2> sides;
        auto crossings = [&](int side, const std::vector<Vec3>& print) {
            if (!sides[side]) {
                const int p = side == 0 ? s.part_a : s.part_b;
                Side d{centred_on(seg.parts[p].conic, s.points.front()), {}};
                for (const std::vector<SeamUse>& loop : graph.outlines[p].loops)
                    for (const SeamUse& use : loop) {
                        if (use.seam == static_cast<int>(si)) continue;
                        const std::vector<Vec3>& other = graph.seams[use.seam].printed_by(p);
                        d.others.push_back(
                            d.dev.develop_curve(other, angle_on(d.dev, other.front())));
                    }
                sides[side] = std::move(d);
            }
            const Side& d = *sides[side];
            return detail::crossings_with_shared_ends(
                d.dev.develop_curve(print, angle_on(d.dev, print.front())), d.others, 1e-9 * h);
        };
        const std::array<double, 2> reach = {seam_reach(seg, {s.part_a}, h),
                                             seam_reach(seg, {s.part_b}, h)};
        detail::even_out_prints(s, seg.parts[s.part_a].conic, seg.parts[s.part_b].conic,
                                kEvenPrints, reach, crossings);
        if (s.prints[0].empty() && s.prints[1].empty()) continue;
        ++result.reshaped;
        result.reshaped_max_move = std::max(result.reshaped_max_move, s.print_moved);
    }

    // 8. What each seam's points are: length, distance from its surfaces.
    for (Seam& s : graph.seams) {
        const Conic& A = seg.parts[s.part_a].conic;
        const Conic* B = s.part_b >= 0 ? &seg.parts[s.part_b].conic : nullptr;
        s.length = polyline_length(s.points);
        for (size_t k = 0; k < s.points.size(); ++k) {
            const double ra = std::abs(A.signed_distance(s.points[k]));
            const double rb = B ? std::abs(B->signed_distance(s.points[k])) : 0.0;
            s.residual_a = std::max(s.residual_a, ra);
            s.residual_b = std::max(s.residual_b, rb);
            // Interior points off the exact intersection (the ends are branch points).
            const bool interior =
                s.closed ? k + 1 < s.points.size() : k > 0 && k + 1 < s.points.size();
            if (B && interior && std::max(ra, rb) > 1e3 * tol) ++s.pulled_back;
        }
        result.max_residual = std::max({result.max_residual, s.residual_a, s.residual_b});
        result.pulled_back += s.pulled_back;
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

double print_length(const Conic& conic, const std::vector<Vec3>& pts) {
    return polyline_length(developed(conic, pts));
}

std::string check_seam_graph(const SeamGraph& graph, int num_parts) {
    if (static_cast<int>(graph.outlines.size()) != num_parts)
        return "one outline per part expected";
    std::vector<int> uses_a(graph.seams.size(), 0), uses_b(graph.seams.size(), 0);
    for (int p = 0; p < num_parts; ++p) {
        const PartOutline& o = graph.outlines[p];
        if (o.loops.empty()) return "part " + std::to_string(p) + " has no outline";
        for (size_t l = 0; l < o.loops.size(); ++l) {
            const auto& loop = o.loops[l];
            for (size_t k = 0; k < loop.size(); ++k) {
                const Seam& s = graph.seams[loop[k].seam];
                if (s.part_a == p && !loop[k].reversed)
                    ++uses_a[loop[k].seam];
                else if (s.part_b == p && loop[k].reversed)
                    ++uses_b[loop[k].seam];
                else
                    return "part " + std::to_string(p) + " uses a seam that is not its own";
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
