// The flat outline is inserted into a CGAL constrained Delaunay triangulation; faces are marked
// in the domain by nesting level (odd = inside, as in CGAL's polygon triangulation example) and
// then subdivided (see below) until they are small enough to follow the curved surface. One of
// the few translation units that include CGAL.
#include "papercraft/unfold/triangulate.hpp"

#include <CGAL/Constrained_Delaunay_triangulation_2.h>
#include <CGAL/Delaunay_mesh_face_base_2.h>
#include <CGAL/Delaunay_mesh_vertex_base_2.h>
#include <CGAL/Exact_predicates_inexact_constructions_kernel.h>

#include <cmath>
#include <limits>
#include <map>
#include <queue>

namespace papercraft {

namespace {

using K = CGAL::Exact_predicates_inexact_constructions_kernel;
using Vb = CGAL::Delaunay_mesh_vertex_base_2<K>;
using Fb = CGAL::Delaunay_mesh_face_base_2<K>;
using Tds = CGAL::Triangulation_data_structure_2<Vb, Fb>;
// Constraints that cross are refused (an exception), not resolved: a crossing outline is a
// defect the caller reports.
using CDT = CGAL::Constrained_Delaunay_triangulation_2<K, Tds, CGAL::No_constraint_intersection_tag>;
using Point = K::Point_2;

}  // namespace

FlatTriangulation triangulate_outline(const std::vector<std::vector<Vec2>>& loops, double max_edge,
                                      size_t max_vertices) {
    FlatTriangulation out;
    CDT cdt;
    try {
        // Points closer than this to the previous one are merged: near-duplicates make the
        // mesher's inexact midpoints fall on the wrong side of a constraint.
        double extent = 0.0;
        for (const std::vector<Vec2>& loop : loops)
            for (const Vec2& p : loop) extent = std::max(extent, p.cwiseAbs().maxCoeff());
        const double merge = 1e-9 * std::max(extent, 1e-300);
        for (const std::vector<Vec2>& loop : loops) {
            std::vector<Vec2> clean;
            for (const Vec2& p : loop)
                if (clean.empty() || (p - clean.back()).norm() > merge) clean.push_back(p);
            while (clean.size() > 1 && (clean.front() - clean.back()).norm() <= merge) clean.pop_back();
            if (clean.size() < 3) continue;
            std::vector<CDT::Vertex_handle> vh;
            for (const Vec2& p : clean) vh.push_back(cdt.insert(Point(p.x(), p.y())));
            for (size_t i = 0; i < vh.size(); ++i) {
                const auto a = vh[i], b = vh[(i + 1) % vh.size()];
                if (a != b) cdt.insert_constraint(a, b);
            }
        }
        // Interior points on a square grid of spacing h = max_edge/√2, so that the Delaunay
        // triangles away from the outline have edges ≤ max_edge and the outline's close-spaced
        // seam points are joined to the interior by short edges. Without them the
        // triangulation of a long strip is made of slivers spanning the strip, and splitting
        // each into n² (n from its longest edge) made millions of triangles for a few hundred
        // faces. Points within h/2 of an outline point are left out (no needles there); the
        // grid is coarsened to stay within the budget.
        Vec2 lo(std::numeric_limits<double>::infinity(), std::numeric_limits<double>::infinity());
        Vec2 hi = -lo;
        std::vector<Vec2> outline;
        for (auto v = cdt.finite_vertices_begin(); v != cdt.finite_vertices_end(); ++v) {
            const Vec2 p(v->point().x(), v->point().y());
            outline.push_back(p);
            lo = lo.cwiseMin(p);
            hi = hi.cwiseMax(p);
        }
        if (!outline.empty() && max_edge > 0.0) {
            const Vec2 span = hi - lo;
            double h = max_edge / std::sqrt(2.0);
            const double budget = 0.25 * static_cast<double>(max_vertices);
            if ((span.x() / h + 1) * (span.y() / h + 1) > budget)
                h = std::sqrt(span.x() * span.y() / budget) + std::max(span.x(), span.y()) / budget;
            const long nx = static_cast<long>(span.x() / h), ny = static_cast<long>(span.y() / h);
            // Outline points binned by grid cell, for the h/2 exclusion.
            std::map<std::pair<long, long>, std::vector<Vec2>> bins;
            for (const Vec2& p : outline)
                bins[{std::lround((p.x() - lo.x()) / h), std::lround((p.y() - lo.y()) / h)}]
                    .push_back(p);
            for (long j = 1; j <= ny; ++j)
                for (long i = 1; i <= nx; ++i) {
                    const Vec2 g = lo + Vec2(static_cast<double>(i) * h, static_cast<double>(j) * h);
                    bool near = false;
                    for (long dj = -1; dj <= 1 && !near; ++dj)
                        for (long di = -1; di <= 1 && !near; ++di) {
                            const auto it = bins.find({i + di, j + dj});
                            if (it == bins.end()) continue;
                            for (const Vec2& p : it->second)
                                if ((p - g).norm() < 0.5 * h) near = true;
                        }
                    if (!near) cdt.insert(Point(g.x(), g.y()));
                }
        }
    } catch (const CDT::Intersection_of_constraints_exception&) {
        out.crossing = true;
        return out;
    }
    if (cdt.dimension() < 2) return out;

    // Nesting levels: 0 outside, then +1 across every constraint.
    std::map<CDT::Face_handle, int> level;
    for (auto f = cdt.all_faces_begin(); f != cdt.all_faces_end(); ++f) f->set_in_domain(false);
    std::queue<std::pair<CDT::Face_handle, int>> border;
    border.push({cdt.infinite_face(), 0});
    while (!border.empty()) {
        auto [start, lvl] = border.front();
        border.pop();
        if (level.count(start)) continue;
        std::queue<CDT::Face_handle> q;
        q.push(start);
        level[start] = lvl;
        while (!q.empty()) {
            const CDT::Face_handle f = q.front();
            q.pop();
            f->set_in_domain(lvl % 2 == 1);
            for (int i = 0; i < 3; ++i) {
                const CDT::Face_handle n = f->neighbor(i);
                if (level.count(n)) continue;
                if (cdt.is_constrained({f, i})) {
                    border.push({n, lvl + 1});
                } else {
                    level[n] = lvl;
                    q.push(n);
                }
            }
        }
    }

    // Refinement: every triangle of the constrained Delaunay triangulation is split into n²
    // congruent triangles, n the smallest power of two that brings its longest edge under
    // max_edge (the caller derives it from the surface's curvature). CGAL's
    // Delaunay mesher was tried first: on real outlines its inexact Steiner points crash it
    // (exact constructions make it a hundred times slower), and a size field has no termination
    // guarantee. Neighbouring triangles may be split differently: their shared edge then has
    // different sample points on the same straight segment (a T-junction, harmless for a model
    // that is looked at and measured, not simulated).
    for (auto f = cdt.finite_faces_begin(); f != cdt.finite_faces_end(); ++f) {
        if (!f->is_in_domain()) continue;
        Vec2 p[3];
        for (int i = 0; i < 3; ++i) p[i] = Vec2(f->vertex(i)->point().x(), f->vertex(i)->point().y());
        int n = 1;
        for (; n < 4096; n *= 2) {
            bool fine = true;
            for (int i = 0; i < 3 && fine; ++i) {
                const Vec2 a = p[i], b = a + (p[(i + 1) % 3] - a) / n;
                fine = (b - a).norm() <= max_edge;
            }
            if (fine) break;
        }
        if (out.triangles.size() + static_cast<size_t>(n) * n > max_vertices) {
            out.budget_reached = true;
            n = std::max(1, n / 2);
        }
        const int base = static_cast<int>(out.vertices.size());
        const Vec2 u = (p[1] - p[0]) / n, v = (p[2] - p[0]) / n;
        auto id = [&](int i, int j) { return base + j * (n + 1) - j * (j - 1) / 2 + i; };
        for (int j = 0; j <= n; ++j)
            for (int i = 0; i + j <= n; ++i) out.vertices.push_back(p[0] + i * u + j * v);
        for (int j = 0; j < n; ++j)
            for (int i = 0; i + j < n; ++i) {
                out.triangles.push_back({id(i, j), id(i + 1, j), id(i, j + 1)});
                if (i + j + 1 < n) out.triangles.push_back({id(i + 1, j), id(i + 1, j + 1), id(i, j + 1)});
            }
    }
    return out;
}

}  // namespace papercraft
