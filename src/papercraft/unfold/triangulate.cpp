// The flat outline is inserted into a CGAL constrained Delaunay triangulation; faces are marked
// in the domain by nesting level (odd = inside, as in CGAL's polygon triangulation example), and
// CGAL's Delaunay mesher refines them with a criteria class of our own: a triangle is bad when
// an edge is longer than the size bound or changes length by more than max_change when rolled
// onto the surface, so the paper model follows curved surfaces closely. One of the few
// translation units that include CGAL.
#include "papercraft/unfold/triangulate.hpp"

#include <CGAL/Constrained_Delaunay_triangulation_2.h>
#include <CGAL/Delaunay_mesh_criteria_2.h>
#include <CGAL/Delaunay_mesh_face_base_2.h>
#include <CGAL/Delaunay_mesh_vertex_base_2.h>
#include <CGAL/Delaunay_mesher_2.h>
#include <CGAL/Exact_predicates_inexact_constructions_kernel.h>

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

// Size and roll-up criteria on top of CGAL's angle criterion.
class RollCriteria : public virtual CGAL::Delaunay_mesh_criteria_2<CDT> {
public:
    using Base = CGAL::Delaunay_mesh_criteria_2<CDT>;
    using Edge_change = std::function<double(const Vec2&, const Vec2&)>;

    RollCriteria(double max_edge, double max_change, const Edge_change* change)
        : Base(0.125), max_edge_(max_edge), max_change_(max_change), change_(change) {}

    // first: squared minimum sine; second: badness by size or roll-up (> 1 means too big).
    struct Quality : public std::pair<double, double> {
        Quality() = default;
        Quality(double sine, double size) : std::pair<double, double>(sine, size) {}
        double sine() const { return first; }
        double size() const { return second; }
        bool operator<(const Quality& q) const {
            if (size() > 1) return q.size() > 1 ? size() > q.size() : true;
            if (q.size() > 1) return false;
            return sine() < q.sine();
        }
    };

    class Is_bad : public Base::Is_bad {
    public:
        Is_bad(double aspect, double max_edge, double max_change, const Edge_change* change,
               const K& traits)
            : Base::Is_bad(aspect, traits),
              max_edge_(max_edge),
              max_change_(max_change),
              change_(change) {}

        CGAL::Mesh_2::Face_badness operator()(const Quality q) const {
            if (q.size() > 1) return CGAL::Mesh_2::IMPERATIVELY_BAD;
            if (q.sine() < this->B) return CGAL::Mesh_2::BAD;
            return CGAL::Mesh_2::NOT_BAD;
        }

        CGAL::Mesh_2::Face_badness operator()(const CDT::Face_handle& fh, Quality& q) const {
            Vec2 p[3];
            for (int i = 0; i < 3; ++i)
                p[i] = Vec2(fh->vertex(i)->point().x(), fh->vertex(i)->point().y());
            double sq[3], worst = 0.0;
            for (int i = 0; i < 3; ++i) {
                const Vec2& a = p[(i + 1) % 3];
                const Vec2& b = p[(i + 2) % 3];
                sq[i] = (a - b).squaredNorm();
                worst = std::max(worst, std::sqrt(sq[i]) / max_edge_);
                // A change of more than 50 % is not a curved edge but a flat edge that rolls onto
                // another turn of the surface: splitting cannot mend it, so it does not count.
                if (*change_) {
                    const double c = (*change_)(a, b);
                    if (c < 0.5) worst = std::max(worst, c / max_change_);
                }
            }
            std::sort(sq, sq + 3);
            const double area2 = (p[1] - p[0]).x() * (p[2] - p[0]).y() -
                                 (p[1] - p[0]).y() * (p[2] - p[0]).x();
            const double sine = sq[1] > 0.0 ? area2 * area2 / (sq[2] * sq[1]) : 0.0;
            q = Quality(sine, worst);
            return operator()(q);
        }

    private:
        double max_edge_, max_change_;
        const Edge_change* change_;
    };

    Is_bad is_bad_object() const {
        return Is_bad(this->bound(), max_edge_, max_change_, change_, this->traits);
    }

private:
    double max_edge_, max_change_;
    const Edge_change* change_;
};

}  // namespace

FlatTriangulation triangulate_outline(const std::vector<std::vector<Vec2>>& loops, double max_edge,
                                      double max_change,
                                      const std::function<double(const Vec2&, const Vec2&)>& edge_change,
                                      size_t max_vertices) {
    FlatTriangulation out;
    CDT cdt;
    try {
        for (const std::vector<Vec2>& loop : loops) {
            if (loop.size() < 3) continue;
            std::vector<CDT::Vertex_handle> vh;
            for (const Vec2& p : loop) vh.push_back(cdt.insert(Point(p.x(), p.y())));
            for (size_t i = 0; i < vh.size(); ++i) {
                const auto a = vh[i], b = vh[(i + 1) % vh.size()];
                if (a != b) cdt.insert_constraint(a, b);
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

    const std::function<double(const Vec2&, const Vec2&)> change = edge_change;
    RollCriteria criteria(max_edge, max_change, &change);
    CGAL::Delaunay_mesher_2<CDT, RollCriteria> mesher(cdt, criteria);
    try {
        mesher.init(true);
        // Refinement is guaranteed to end for the angle bound, not for an arbitrary size field:
        // the vertex count and the number of steps are both capped.
        for (size_t steps = 0; !mesher.is_refinement_done(); ++steps) {
            if (cdt.number_of_vertices() >= max_vertices || steps >= 4 * max_vertices) {
                out.budget_reached = true;
                break;
            }
            mesher.step_by_step_refine_mesh();
        }
    } catch (const CDT::Intersection_of_constraints_exception&) {
        out.crossing = true;
        return out;
    }

    std::map<CDT::Vertex_handle, int> index;
    for (auto f = cdt.finite_faces_begin(); f != cdt.finite_faces_end(); ++f) {
        if (!f->is_in_domain()) continue;
        std::array<int, 3> t{};
        for (int i = 0; i < 3; ++i) {
            const CDT::Vertex_handle v = f->vertex(i);
            auto [it, inserted] = index.emplace(v, static_cast<int>(out.vertices.size()));
            if (inserted) out.vertices.emplace_back(v->point().x(), v->point().y());
            t[i] = it->second;
        }
        out.triangles.push_back(t);
    }
    return out;
}

}  // namespace papercraft
