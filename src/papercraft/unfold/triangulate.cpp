// The flat outline is inserted into a CGAL constrained Delaunay triangulation with interior
// points on a triangular lattice, so that every triangle is small enough to follow the curved
// surface; faces are marked in the domain by nesting level (odd = inside, as in CGAL's polygon
// triangulation example). One of the few translation units that include CGAL.
#include "papercraft/unfold/triangulate.hpp"

#include <CGAL/Constrained_Delaunay_triangulation_2.h>
#include <CGAL/Delaunay_mesh_face_base_2.h>
#include <CGAL/Delaunay_mesh_vertex_base_2.h>
#include <CGAL/Exact_predicates_inexact_constructions_kernel.h>
#include <CGAL/Triangulation_face_base_with_info_2.h>
#include <CGAL/Triangulation_vertex_base_with_info_2.h>

#include <numbers>
#include <queue>
#include <vector>

namespace papercraft {

namespace {

using K = CGAL::Exact_predicates_inexact_constructions_kernel;
// A vertex's info: −1 from its creation; 0 once a split pass has seen it; at the end, its
// number in the result.
struct VertexInfo {
    int value = -1;
};
using Vb = CGAL::Triangulation_vertex_base_with_info_2<VertexInfo, K,
                                                       CGAL::Delaunay_mesh_vertex_base_2<K>>;
// A face's info: its nesting level while mark_domain runs (−1: not reached yet).
using Fb = CGAL::Triangulation_face_base_with_info_2<int, K, CGAL::Delaunay_mesh_face_base_2<K>>;
using Tds = CGAL::Triangulation_data_structure_2<Vb, Fb>;
// Constraints that cross are refused (an exception), not resolved: a crossing outline is a
// defect the caller reports. The tolerant one splits constraints where they meet, for an
// outline its caller knows only touches itself (an edge through another loop's vertex).
using StrictCDT =
    CGAL::Constrained_Delaunay_triangulation_2<K, Tds, CGAL::No_constraint_intersection_tag>;
using TolerantCDT = CGAL::Constrained_Delaunay_triangulation_2<K, Tds, CGAL::Exact_predicates_tag>;
using Point = K::Point_2;

}  // namespace

namespace {

// Marks the faces inside the outline: nesting level 0 outside, +1 across every constraint, odd
// levels are in the domain.
template <class CDT>
void mark_domain(CDT& cdt) {
    using Face_handle = typename CDT::Face_handle;
    for (auto f = cdt.all_faces_begin(); f != cdt.all_faces_end(); ++f) {
        f->set_in_domain(false);
        f->info() = -1;
    }
    std::queue<std::pair<Face_handle, int>> border;
    border.push({cdt.infinite_face(), 0});
    std::vector<Face_handle> q;  // the faces of one level's region still to spread from
    while (!border.empty()) {
        auto [start, lvl] = border.front();
        border.pop();
        if (start->info() >= 0) continue;
        start->info() = lvl;
        q.assign(1, start);
        while (!q.empty()) {
            const Face_handle f = q.back();
            q.pop_back();
            f->set_in_domain(lvl % 2 == 1);
            for (int i = 0; i < 3; ++i) {
                const Face_handle n = f->neighbor(i);
                if (n->info() >= 0) continue;
                if (cdt.is_constrained({f, i})) {
                    border.push({n, lvl + 1});
                } else {
                    n->info() = lvl;
                    q.push_back(n);
                }
            }
        }
    }
}

template <class CDT>
FlatTriangulation triangulate_with(const std::vector<std::vector<Vec2>>& loops, double max_edge,
                                   const std::optional<ApexGrading>& grading, size_t max_vertices,
                                   const std::function<bool(const Vec2&, const Vec2&)>& split) {
    using Face_handle = typename CDT::Face_handle;
    using Vertex_handle = typename CDT::Vertex_handle;
    FlatTriangulation out;
    CDT cdt;
    // Outline points are spaced at most this far apart (long straight pieces, such as a ring's
    // cut along a generator, are split), so that no triangle edge on the outline is long; near
    // a cone's apex the spacing shrinks with the distance to it.
    const double h = 0.8 * max_edge;
    auto local = [&](const Vec2& p) {
        if (!grading) return h;
        // Within min_radius of the apex no point is added: the apex's fan of triangles has
        // exact edges along the generators and short ones across at min_radius.
        const double rho = (p - grading->apex).norm();
        if (rho < grading->min_radius) return std::min(h, grading->min_radius);
        return std::min(h, 0.8 * grading->per_radius * rho);
    };
    Vec2 lo = Vec2::Constant(std::numeric_limits<double>::infinity()), hi = -lo;
    double merge = 0.0;  // points closer than this are one
    try {
        // Points closer than this to the previous one are merged: near-duplicates make
        // constraints nearly touch.
        double extent = 0.0;
        for (const std::vector<Vec2>& loop : loops)
            for (const Vec2& p : loop) {
                extent = std::max(extent, p.cwiseAbs().maxCoeff());
                lo = lo.cwiseMin(p);
                hi = hi.cwiseMax(p);
            }
        merge = 1e-9 * std::max(extent, 1e-300);
        for (const std::vector<Vec2>& loop : loops) {
            std::vector<Vec2> clean;
            for (const Vec2& p : loop)
                if (clean.empty() || (p - clean.back()).norm() > merge) clean.push_back(p);
            while (clean.size() > 1 && (clean.front() - clean.back()).norm() <= merge) clean.pop_back();
            if (clean.size() < 3) continue;
            std::vector<Vec2> dense;
            for (size_t i = 0; i < clean.size(); ++i) {
                const Vec2& a = clean[i];
                const Vec2& b = clean[(i + 1) % clean.size()];
                // Steps of the local spacing (checked at both ends of the step, so that a piece
                // running towards the apex shrinks its steps in time).
                const double len = (b - a).norm();
                const Vec2 dir = len > 0.0 ? Vec2((b - a) / len) : Vec2::Zero();
                dense.push_back(a);
                for (double t = 0.0;;) {
                    double step = local(a + t * dir);
                    step = std::min(step, local(a + std::min(t + step, len) * dir));
                    t += step;
                    if (t >= len - 0.25 * step) break;
                    dense.push_back(a + t * dir);
                }
            }
            std::vector<Vertex_handle> vh;
            for (const Vec2& p : dense) vh.push_back(cdt.insert(Point(p.x(), p.y())));
            for (size_t i = 0; i < vh.size(); ++i) {
                const auto a = vh[i], b = vh[(i + 1) % vh.size()];
                if (a != b) cdt.insert_constraint(a, b);
            }
        }
    } catch (const typename CDT::Intersection_of_constraints_exception&) {
        out.crossing = true;
        return out;
    }
    if (cdt.dimension() < 2) return out;
    mark_domain(cdt);

    // Interior points: on a triangular lattice of spacing `spacing` (equilateral triangles) and,
    // within the radius where the local spacing per_radius·ρ falls below it, on rings around
    // the apex; those inside the outline and clear of the outline are kept. The Delaunay
    // triangulation of these points and the outline has edges of about the local spacing.
    // CGAL's Delaunay mesher was tried first: on real outlines its inexact Steiner points crash
    // it, and a size field has no termination guarantee; a point set always triangulates.
    double area = 0.0;
    for (auto f = cdt.finite_faces_begin(); f != cdt.finite_faces_end(); ++f)
        if (f->is_in_domain()) area += std::abs(CGAL::to_double(cdt.triangle(f).area()));
    // Ring points (around the apex, inside the outline's bounding box) at the finest spacing.
    std::vector<std::pair<Point, double>> rings;  // point, local spacing
    auto make_rings = [&](double k) {
        rings.clear();
        if (!grading) return;
        double near = std::numeric_limits<double>::infinity(), far = 0.0;
        for (const std::vector<Vec2>& loop : loops)
            for (const Vec2& p : loop) {
                near = std::min(near, (p - grading->apex).norm());
                far = std::max(far, (p - grading->apex).norm());
            }
        const double rho_lo = std::max(near, grading->min_radius);
        const double rho_hi = std::min(far, h / grading->per_radius);
        int ring = 0;
        for (double rho = rho_lo * (1 + 0.5 * k); rho < rho_hi; rho += 0.866 * k * rho, ++ring) {
            const int n = std::max(3, static_cast<int>(std::ceil(2 * std::numbers::pi / k)));
            for (int i = 0; i < n; ++i) {
                const double phi = 2 * std::numbers::pi * (i + 0.5 * (ring % 2)) / n;
                const Vec2 p = grading->apex + rho * Vec2(std::cos(phi), std::sin(phi));
                if ((p.array() >= lo.array()).all() && (p.array() <= hi.array()).all())
                    rings.emplace_back(Point(p.x(), p.y()), k * rho);
            }
        }
    };
    const double rho_lattice = grading ? h / grading->per_radius : 0.0;  // rings inside it
    double spacing = h;
    make_rings(grading ? grading->per_radius : 0.0);
    const double lattice_points = area / (0.866 * spacing * spacing);
    const double budget = static_cast<double>(max_vertices) - static_cast<double>(cdt.number_of_vertices());
    const double wanted = lattice_points + static_cast<double>(rings.size());
    if (wanted > budget) {
        out.budget_reached = true;
        const double coarsen = std::sqrt(wanted / std::max(budget, 1.0));
        spacing *= coarsen;
        make_rings(grading ? grading->per_radius * coarsen : 0.0);
    }
    std::vector<Point> interior;
    Face_handle hint;
    auto consider = [&](const Point& p, double local_spacing) {
        const Face_handle f = cdt.locate(p, hint);
        hint = f;
        if (cdt.is_infinite(f) || !f->is_in_domain()) return;
        // Clear of the face's corners and of its constrained edges and its neighbours' (a point
        // on a constraint would be refused as an intersection).
        const double min_sq = std::pow(local_spacing / 3, 2);
        for (int k = 0; k < 3; ++k)
            if (CGAL::squared_distance(f->vertex(k)->point(), p) <= min_sq) return;
        for (int k = 0; k < 3; ++k)
            for (const Face_handle& face : {f, f->neighbor(k)}) {
                if (cdt.is_infinite(face)) continue;
                for (int e = 0; e < 3; ++e)
                    if (face->is_constrained(e) &&
                        CGAL::squared_distance(cdt.segment(face, e), p) <= min_sq)
                        return;
            }
        interior.push_back(p);
    };
    const double dy = 0.866 * spacing;
    const int rows = static_cast<int>(std::ceil((hi.y() - lo.y()) / dy));
    const int cols = static_cast<int>(std::ceil((hi.x() - lo.x()) / spacing));
    for (int j = 1; j < rows; ++j)
        for (int i = 0; i <= cols; ++i) {
            const Point p(lo.x() + (i + 0.5 * (j % 2)) * spacing, lo.y() + j * dy);
            if (grading && (Vec2(p.x(), p.y()) - grading->apex).norm() < rho_lattice) continue;
            consider(p, spacing);
        }
    for (const auto& [p, local_spacing] : rings) consider(p, local_spacing);
    cdt.insert(interior.begin(), interior.end());
    mark_domain(cdt);
    // Interior edges that `split` names get their midpoints, unless a midpoint comes within
    // 1e-9 of the extent of a constrained edge of the two faces (it would split a constraint).
    // After the first pass, only edges with a vertex added by the last one on either face are
    // looked at: every other edge and its two faces are as the last pass saw them (the faces an
    // insertion makes all hold the new vertex), so it would be refused again.
    auto vec = [](const Point& p) { return Vec2(p.x(), p.y()); };
    auto seen_before = [](const Face_handle& face) {
        for (int k = 0; k < 3; ++k)
            if (face->vertex(k)->info().value < 0) return false;
        return true;
    };
    for (int pass = 0; split && pass < 4 && cdt.number_of_vertices() < 2 * max_vertices; ++pass) {
        std::vector<Point> mids;
        for (auto e = cdt.finite_edges_begin(); e != cdt.finite_edges_end(); ++e) {
            const Face_handle f = e->first, g = f->neighbor(e->second);
            if (cdt.is_constrained(*e) || !f->is_in_domain() || cdt.is_infinite(g) ||
                !g->is_in_domain() || (seen_before(f) && seen_before(g)))
                continue;
            const Point& a = f->vertex(cdt.cw(e->second))->point();
            const Point& b = f->vertex(cdt.ccw(e->second))->point();
            if (!split(vec(a), vec(b))) continue;
            const Point m = CGAL::midpoint(a, b);
            bool clear = true;
            for (const Face_handle& face : {f, g})
                for (int k = 0; k < 3; ++k)
                    if (face->is_constrained(k) &&
                        CGAL::squared_distance(cdt.segment(face, k), m) <= merge * merge)
                        clear = false;
            if (clear) mids.push_back(m);
        }
        if (mids.empty()) break;
        for (auto v = cdt.finite_vertices_begin(); v != cdt.finite_vertices_end(); ++v)
            v->info().value = 0;
        try {
            cdt.insert(mids.begin(), mids.end());
        } catch (const typename CDT::Intersection_of_constraints_exception&) {
            return {.vertices = {}, .triangles = {}, .crossing = true, .budget_reached = false};
        }
        mark_domain(cdt);
    }

    // Vertices numbered as the faces first use them (a vertex's info: its number, −1 before).
    for (auto v = cdt.finite_vertices_begin(); v != cdt.finite_vertices_end(); ++v)
        v->info().value = -1;
    for (auto f = cdt.finite_faces_begin(); f != cdt.finite_faces_end(); ++f) {
        if (!f->is_in_domain()) continue;
        std::array<int, 3> t;
        for (int i = 0; i < 3; ++i) {
            const Vertex_handle v = f->vertex(i);
            if (v->info().value < 0) {
                v->info().value = static_cast<int>(out.vertices.size());
                out.vertices.emplace_back(v->point().x(), v->point().y());
            }
            t[i] = v->info().value;
        }
        out.triangles.push_back(t);
    }
    return out;
}

}  // namespace

FlatTriangulation triangulate_outline(const std::vector<std::vector<Vec2>>& loops, double max_edge,
                                      const std::optional<ApexGrading>& grading,
                                      size_t max_vertices,
                                      const std::function<bool(const Vec2&, const Vec2&)>& split,
                                      bool may_touch) {
    FlatTriangulation out = triangulate_with<StrictCDT>(loops, max_edge, grading, max_vertices, split);
    if (out.crossing && may_touch)
        out = triangulate_with<TolerantCDT>(loops, max_edge, grading, max_vertices, split);
    return out;
}

}  // namespace papercraft
