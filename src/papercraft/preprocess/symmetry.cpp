// Reflection symmetry.
//
// Candidates: the area-weighted principal axes of the surface (second moments of the triangles,
// exact), each as the normal of a plane through the area centroid — any reflection plane of a
// shape passes through its centroid and is orthogonal to a principal axis (paper §2, [10]).
//
// Refinement: point-to-plane ICP on the plane itself. For samples p of the surface, x = R(p) is
// matched to its closest surface point q with that face's normal m; one Gauss–Newton step on
// (normal, offset) minimises Σ (m·(R(p) − q))² over the closest 80 % of the pairs and any others
// within three times the median distance (the rest are taken as the asymmetric part). A few
// steps converge to the plane of an exactly symmetric mesh; on a nearly symmetric one they settle
// where the symmetric parts agree best, and then jitter as matches hop between faces, so the
// steps stop when the trimmed mean distance stops falling. The steps run on a quarter of the
// refinement samples first and are polished on all of them (session 8: the search 16–32 %
// faster on spot, beetle, armadillo and hand, planes the same within 0.01°).
//
// Score: the Hausdorff distance between the surface M and its reflection R(M). R is an isometry
// and an involution, so sup_{x∈R(M)} d(x, M) = sup_{p∈M} d(R(p), M) = sup_{p∈M} d(p, R(M)): the
// two directions are equal, and one, measured from every vertex and the area samples, is the
// symmetric figure. The maximum over the refinement's subset of those samples is a lower bound
// of it (the quick score): a candidate whose quick score is above the tolerance is refused on
// that alone, and the full measure is taken only for the others and for the best candidate.
//
// Mirroring: vertices within snap·L of the plane are put on it; faces on the positive side are
// kept, faces crossing it are clipped (Sutherland–Hodgman, cut points shared through an edge map
// and placed exactly on the plane), the rest dropped; the half is then reflected with reversed
// winding, its on-plane vertices shared with the reflection.
#include "papercraft/preprocess/symmetry.hpp"

#include <Eigen/Eigenvalues>
#include <tbb/parallel_for.h>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <map>
#include <limits>
#include <sstream>

#include "papercraft/core/error.hpp"
#include "papercraft/core/geometry.hpp"
#include "papercraft/core/closest_point.hpp"

namespace papercraft {

void SymmetryOptions::validate() const {
    auto fail = [](const std::string& m) { throw InvalidOptionError(m); };
    if (!(max_hausdorff > 0.0 && max_hausdorff <= 1.0))
        fail("--symmetry-tolerance must be in (0, 1] (a fraction of the model size)");
    if (samples < 1000 || samples > 10'000'000) fail("symmetry samples must be in [1000, 1e7]");
    if (refine_samples < 100 || refine_samples > samples)
        fail("symmetry refine_samples must be in [100, samples]");
    if (refine_iterations < 0 || refine_iterations > 200)
        fail("symmetry refine_iterations must be in [0, 200]");
}

namespace {

// f(i, x, hit) for the reflection x of every pts[i] and its closest point, in parallel over fixed
// blocks of consecutive points (near each other: the samples go face by face), each query
// starting from the previous one's closest triangle. The blocks do not depend on the threads,
// so neither do the hits, ties included.
template <class F>
void for_reflections(const TriangleTree& index, const std::vector<Vec3>& pts,
                     const SymmetryPlane& plane, F&& f) {
    constexpr size_t kBlock = 128;
    tbb::parallel_for(size_t{0}, (pts.size() + kBlock - 1) / kBlock, [&](size_t b) {
        int hint = 0;
        for (size_t i = b * kBlock; i < std::min(pts.size(), (b + 1) * kBlock); ++i) {
            const Vec3 x = plane.reflect(pts[i]);
            f(i, x, index.closest(x, hint));
        }
    });
}

// Largest distance from the reflected points to the surface (order-independent maximum).
double max_reflected_distance(const TriangleTree& index, const std::vector<Vec3>& pts,
                              const SymmetryPlane& plane) {
    std::vector<double> d2(pts.size());
    for_reflections(index, pts, plane,
                    [&](size_t i, const Vec3&, const TriangleTree::Hit& h) { d2[i] = h.distance2; });
    return d2.empty() ? 0.0 : std::sqrt(*std::max_element(d2.begin(), d2.end()));
}

// Point-to-plane ICP on the mirror plane (see the top of the file), on points centred near the
// origin (the offset step is then in length units). Returns the plane of lowest trimmed mean
// distance seen; `steps` receives the steps taken. It stops when that mean has not dropped by
// 0.1 % for `patience` steps: past that the matches only jitter between neighbouring faces.
SymmetryPlane refine_plane(const TriMesh& mesh, const TriangleTree& index,
                           const std::vector<Vec3>& pts, double L, int iterations,
                           SymmetryPlane plane, int& steps, int patience = 3) {
    const size_t n = pts.size();
    std::vector<Vec3> x(n), q(n), m(n);
    std::vector<double> e(n);
    SymmetryPlane best = plane;
    double best_trimmed = std::numeric_limits<double>::infinity();
    int stalled = 0;
    steps = 0;
    for (int it = 0; it <= iterations; ++it) {
        for_reflections(index, pts, plane, [&](size_t i, const Vec3& xi, const TriangleTree::Hit& h) {
            x[i] = xi;
            q[i] = h.point;
            m[i] = face_normal(mesh, h.face);
            e[i] = std::sqrt(h.distance2);
        });
        // Trimmed ICP: the closest 80 % of the matches, and any others within 3 medians, drive the
        // step; their mean distance measures progress. (A median alone can be 0 while the plane
        // is off: reflected points that slide within faces orthogonal to the plane match
        // exactly.)
        std::vector<double> sorted = e;
        const size_t k80 = std::min(n - 1, n * 4 / 5);
        std::nth_element(sorted.begin(), sorted.begin() + k80, sorted.end());
        const double p80 = sorted[k80];
        std::nth_element(sorted.begin(), sorted.begin() + n / 2, sorted.begin() + k80);
        const double keep = std::max({3.0 * sorted[n / 2], p80, 1e-12 * L});
        double trimmed = 0.0;
        for (size_t i = 0; i <= k80; ++i) trimmed += sorted[i];
        trimmed /= static_cast<double>(k80 + 1);
        if (trimmed < (1.0 - 1e-3) * best_trimmed) {
            stalled = 0;
        } else if (++stalled >= patience) {
            break;
        }
        if (trimmed < best_trimmed) {
            best_trimmed = trimmed;
            best = plane;
        }
        if (it == iterations) break;
        // Tangent frame of the normal.
        const Vec3 nn = plane.normal;
        const Vec3 t1 = (std::abs(nn.x()) < 0.9 ? Vec3::UnitX() : Vec3::UnitY()).cross(nn).normalized();
        const Vec3 t2 = nn.cross(t1);
        Eigen::Matrix3d JtJ = Eigen::Matrix3d::Zero();
        Eigen::Vector3d Jtr = Eigen::Vector3d::Zero();
        for (size_t i = 0; i < n; ++i) {
            if (e[i] > keep) continue;
            const Vec3& p = pts[i];
            const double s = plane.signed_distance(p);
            // x = p − 2 s n: derivatives along t1, t2 (normal turns) and d (offset).
            const Vec3 dx1 = -2.0 * (t1.dot(p)) * nn - 2.0 * s * t1;
            const Vec3 dx2 = -2.0 * (t2.dot(p)) * nn - 2.0 * s * t2;
            const Vec3 dxd = 2.0 * nn;
            const Eigen::Vector3d J(m[i].dot(dx1), m[i].dot(dx2), m[i].dot(dxd));
            const double res = m[i].dot(x[i] - q[i]);
            JtJ += J * J.transpose();
            Jtr += J * res;
        }
        JtJ.diagonal() += Eigen::Vector3d::Constant(1e-12 * (JtJ.trace() + 1e-300));
        const Eigen::Vector3d step = -JtJ.ldlt().solve(Jtr);
        if (!step.allFinite()) break;
        const double turn = std::hypot(step[0], step[1]);
        const double max_turn = 0.05;  // radians per step: stay in the basin
        const double scale = turn > max_turn ? max_turn / turn : 1.0;
        plane.normal = (nn + scale * (step[0] * t1 + step[1] * t2)).normalized();
        plane.offset += scale * step[2];
        ++steps;
        if (turn * scale < 1e-10 && std::abs(scale * step[2]) < 1e-10 * L) break;
    }
    return best;
}

// Every `stride`-th point, at most about `count` of them.
std::vector<Vec3> every_nth(const std::vector<Vec3>& pts, int count) {
    std::vector<Vec3> out;
    const size_t stride = std::max<size_t>(1, pts.size() / static_cast<size_t>(count));
    for (size_t i = 0; i < pts.size(); i += stride) out.push_back(pts[i]);
    return out;
}

// The surface moved so that `c` is at the origin (better conditioned ICP: the offset step is in
// length units), with its closest-point tree, its samples and the refinement's subset of them.
// Planes go in with local() and come back with world().
struct CentredSurface {
    Vec3 c;
    TriMesh mesh;
    TriangleTree index;
    std::vector<Vec3> pts, quick_pts, coarse_pts;

    CentredSurface(const TriMesh& input, const Vec3& centre, const SymmetryOptions& options)
        : c(centre), mesh(moved(input, centre)), index(mesh),
          pts(sample_surface(mesh, options.samples)), quick_pts(every_nth(pts, options.refine_samples)),
          coarse_pts(every_nth(quick_pts, std::max(100, options.refine_samples / 4))) {}

    // The refinement from `start` (local): most steps on a quarter of the refinement samples,
    // then, from where those stop, on all of them until a step does not improve their trimmed
    // mean. A step on the coarse subset costs a quarter; the fine steps only polish.
    SymmetryPlane refine(double L, int iterations, const SymmetryPlane& start, int& steps) const {
        int coarse = 0, fine = 0;
        const SymmetryPlane mid = refine_plane(mesh, index, coarse_pts, L, iterations, start, coarse);
        const SymmetryPlane out = refine_plane(mesh, index, quick_pts, L, iterations, mid, fine, 1);
        steps = coarse + fine;
        return out;
    }

    SymmetryPlane local(const SymmetryPlane& p) const { return {p.normal, p.offset - p.normal.dot(c)}; }
    SymmetryPlane world(const SymmetryPlane& p) const { return {p.normal, p.offset + p.normal.dot(c)}; }

  private:
    static TriMesh moved(const TriMesh& input, const Vec3& centre) {
        TriMesh m = input;
        for (Vec3& v : m.V) v -= centre;
        return m;
    }
};

}  // namespace

double reflection_hausdorff(const TriMesh& mesh, const SymmetryPlane& plane, int samples) {
    const TriangleTree index(mesh);
    return max_reflected_distance(index, sample_surface(mesh, samples), plane);
}

SymmetryResult find_symmetry(const TriMesh& mesh, const SymmetryOptions& options) {
    options.validate();
    const auto t0 = std::chrono::steady_clock::now();
    SymmetryResult result;
    const double area = surface_area(mesh);
    if (!(area > 0.0)) throw InvalidInputError("symmetry: the mesh has no area");
    const double L = bounding_box(mesh).longest_side();

    // Area-weighted second moments: ∫ x xᵀ dA = A/12 (Σ v vᵀ + s sᵀ), s = Σ v, per triangle.
    Vec3 first = Vec3::Zero();
    Mat3 second = Mat3::Zero();
    for (int f = 0; f < mesh.num_faces(); ++f) {
        const double a = face_area(mesh, f);
        const Face& t = mesh.F[f];
        const Vec3 s = mesh.V[t[0]] + mesh.V[t[1]] + mesh.V[t[2]];
        first += a / 3.0 * s;
        Mat3 vv = s * s.transpose();
        for (int v : t) vv += mesh.V[v] * mesh.V[v].transpose();
        second += a / 12.0 * vv;
    }
    const Vec3 c = first / area;
    const Mat3 cov = second / area - c * c.transpose();
    const Eigen::SelfAdjointEigenSolver<Mat3> eig(cov);
    result.centroid = c;

    // Samples centred at the centroid; planes are moved back at the end.
    const CentredSurface cs(mesh, c, options);
    const TriangleTree& index = cs.index;
    const std::vector<Vec3>& pts = cs.pts;
    const std::vector<Vec3>& quick_pts = cs.quick_pts;

    // Quick scores (lower bounds) for every candidate; the full measure only where it decides.
    for (int k = 2; k >= 0; --k) {
        SymmetryCandidate cand;
        cand.axis = eig.eigenvectors().col(k).normalized();
        cand.variance = eig.eigenvalues()[k];
        const SymmetryPlane pca{cand.axis, 0.0};
        SymmetryPlane plane = cs.refine(L, options.refine_iterations, pca, cand.iterations);
        cand.quick_pca = max_reflected_distance(index, quick_pts, pca) / L;
        cand.quick = max_reflected_distance(index, quick_pts, plane) / L;
        // Keep the better of the PCA and the refined plane (ICP minimises a trimmed mean, not
        // the maximum the score is).
        if (cand.quick_pca < cand.quick) {
            plane = pca;
            cand.quick = cand.quick_pca;
        }
        cand.turned = std::acos(std::clamp(std::abs(plane.normal.dot(cand.axis)), 0.0, 1.0));
        cand.plane = plane;
        result.candidates.push_back(cand);
    }
    int best = -1;
    for (int k = 0; k < 3; ++k) {
        SymmetryCandidate& cand = result.candidates[k];
        const bool best_quick = std::all_of(result.candidates.begin(), result.candidates.end(),
                                            [&](const SymmetryCandidate& o) { return cand.quick <= o.quick; });
        if (cand.quick <= options.max_hausdorff || best_quick)
            cand.hausdorff = max_reflected_distance(index, pts, cand.plane) / L;
        if (cand.hausdorff >= 0.0 && (best < 0 || cand.hausdorff < result.candidates[best].hausdorff))
            best = k;
    }
    for (SymmetryCandidate& cand : result.candidates) cand.plane = cs.world(cand.plane);
    const SymmetryCandidate& b = result.candidates[best];
    result.hausdorff = b.hausdorff;
    std::ostringstream msg;
    msg.precision(3);
    if (b.hausdorff <= options.max_hausdorff) {
        result.found = true;
        result.chosen = best;
        result.plane = b.plane;
        msg << "symmetry plane n = (" << b.plane.normal.x() << ", " << b.plane.normal.y() << ", "
            << b.plane.normal.z() << "), <n, x> = " << b.plane.offset << ": Hausdorff distance to "
            << "the reflection " << b.hausdorff << " L (accepted below " << options.max_hausdorff
            << " L)";
    } else {
        msg << "no symmetry plane: the best of the three principal planes has Hausdorff distance "
            << b.hausdorff << " L to its reflection, above the tolerance " << options.max_hausdorff
            << " L (--symmetry-tolerance)";
    }
    result.message = msg.str();
    result.seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
    return result;
}

SymmetryPlane refine_symmetry_plane(const TriMesh& mesh, const SymmetryPlane& start,
                                    const SymmetryOptions& options, int* steps) {
    options.validate();
    const BoundingBox box = bounding_box(mesh);
    const CentredSurface cs(mesh, 0.5 * (box.min + box.max), options);
    int taken = 0;
    const SymmetryPlane plane = cs.refine(box.longest_side(), options.refine_iterations,
                                          cs.local({start.normal.normalized(), start.offset}), taken);
    if (steps) *steps = taken;
    return cs.world(plane);
}

MirroredMesh mirror_half(const TriMesh& mesh, const SymmetryPlane& plane, double snap) {
    MirroredMesh out;
    out.plane = plane;
    const double L = bounding_box(mesh).longest_side();
    const int nv = mesh.num_vertices();
    std::vector<double> s(nv);
    std::vector<Vec3> pos(mesh.V);
    for (int v = 0; v < nv; ++v) {
        s[v] = plane.signed_distance(mesh.V[v]);
        if (std::abs(s[v]) <= snap * L) {
            pos[v] -= s[v] * plane.normal;
            s[v] = 0.0;
        }
    }
    // Half vertices: input vertices in order of index (those used), then cut points.
    std::vector<int> new_index(nv, -1);
    std::vector<Vec3> cut_points;
    std::map<std::pair<int, int>, int> cut_of_edge;  // index into cut_points
    std::vector<std::vector<int>> polys;  // corners: ≥ 0 input vertex, < 0 cut point −1−k
    for (const Face& t : mesh.F) {
        const bool any_pos = s[t[0]] > 0 || s[t[1]] > 0 || s[t[2]] > 0;
        const bool any_neg = s[t[0]] < 0 || s[t[1]] < 0 || s[t[2]] < 0;
        if (!any_pos) {
            ++out.dropped_faces;
            continue;
        }
        std::vector<int> poly;
        for (int i = 0; i < 3; ++i) {
            const int a = t[i], b = t[(i + 1) % 3];
            if (s[a] >= 0) poly.push_back(a);
            if ((s[a] > 0 && s[b] < 0) || (s[a] < 0 && s[b] > 0)) {
                const auto key = std::minmax(a, b);
                auto it = cut_of_edge.find(key);
                if (it == cut_of_edge.end()) {
                    const int lo = key.first, hi = key.second;
                    const double tt = s[lo] / (s[lo] - s[hi]);
                    Vec3 x = pos[lo] + tt * (pos[hi] - pos[lo]);
                    x -= plane.signed_distance(x) * plane.normal;
                    it = cut_of_edge.emplace(key, static_cast<int>(cut_points.size())).first;
                    cut_points.push_back(x);
                }
                poly.push_back(-1 - it->second);
            }
        }
        if (any_neg) ++out.split_faces;
        polys.push_back(std::move(poly));
    }
    if (polys.empty())
        throw InvalidInputError("symmetry: no face lies on the positive side of the plane");
    for (const auto& poly : polys)
        for (int c : poly)
            if (c >= 0) new_index[c] = 0;
    TriMesh& m = out.mesh;
    std::vector<int> original;  // input vertex of every half vertex before the cut points
    for (int v = 0; v < nv; ++v)
        if (new_index[v] == 0) {
            new_index[v] = m.num_vertices();
            m.V.push_back(pos[v]);
            original.push_back(v);
        }
    const int first_cut = m.num_vertices();
    for (const Vec3& x : cut_points) m.V.push_back(x);
    auto corner = [&](int c) { return c >= 0 ? new_index[c] : first_cut + (-1 - c); };
    for (const auto& poly : polys) {
        if (poly.size() == 3) {
            m.F.push_back({corner(poly[0]), corner(poly[1]), corner(poly[2])});
        } else {
            PAPERCRAFT_ASSERT(poly.size() == 4, "clipped triangle with more than four corners");
            // Split the (convex) quad along its shorter diagonal.
            const int a = corner(poly[0]), b = corner(poly[1]), cc = corner(poly[2]),
                      d = corner(poly[3]);
            if ((m.V[a] - m.V[cc]).squaredNorm() <= (m.V[b] - m.V[d]).squaredNorm()) {
                m.F.push_back({a, b, cc});
                m.F.push_back({a, cc, d});
            } else {
                m.F.push_back({a, b, d});
                m.F.push_back({b, cc, d});
            }
        }
    }
    out.half_faces = m.num_faces();
    out.half_vertices = m.num_vertices();
    out.mirror_vertex.resize(out.half_vertices);
    for (int v = 0; v < out.half_vertices; ++v) {
        const bool on_plane = v >= first_cut || s[original[v]] == 0.0;
        if (on_plane) {
            out.mirror_vertex[v] = v;
        } else {
            out.mirror_vertex[v] = m.num_vertices();
            m.V.push_back(plane.reflect(m.V[v]));
        }
    }
    out.mirror_vertex.resize(m.num_vertices());
    for (int v = out.half_vertices; v < m.num_vertices(); ++v) out.mirror_vertex[v] = -1;
    for (int v = 0; v < out.half_vertices; ++v)
        if (out.mirror_vertex[v] != v) out.mirror_vertex[out.mirror_vertex[v]] = v;
    for (int f = 0; f < out.half_faces; ++f) {
        const Face t = m.F[f];
        m.F.push_back({out.mirror_vertex[t[0]], out.mirror_vertex[t[2]], out.mirror_vertex[t[1]]});
    }
    return out;
}

TriMesh sub_mesh(const TriMesh& mesh, const std::vector<int>& faces, std::vector<int>* vertex_of) {
    TriMesh out;
    std::vector<int> index(mesh.V.size(), -1);
    if (vertex_of) vertex_of->clear();
    for (int f : faces) {
        Face t;
        for (int i = 0; i < 3; ++i) {
            const int v = mesh.F[f][i];
            if (index[v] < 0) {
                index[v] = out.num_vertices();
                out.V.push_back(mesh.V[v]);
                if (vertex_of) vertex_of->push_back(v);
            }
            t[i] = index[v];
        }
        out.F.push_back(t);
    }
    return out;
}

}  // namespace papercraft
