// Metro-style sampling distance. Samples from sample_surface (core/geometry): every vertex,
// plus points uniform by area on a low-discrepancy sequence, deterministic. Closest points come from CGAL's AABB tree; this is one of
// the few translation units that include CGAL (compile time).
#include "papercraft/report/metro.hpp"

#include <CGAL/AABB_traits.h>
#include <CGAL/AABB_tree.h>
#include <CGAL/AABB_triangle_primitive.h>
#include <CGAL/Exact_predicates_inexact_constructions_kernel.h>
#include <tbb/parallel_for.h>

#include <cmath>
#include <vector>

#include "papercraft/core/error.hpp"
#include "papercraft/core/geometry.hpp"

namespace papercraft {

void MetroOptions::validate() const {
    if (samples < 1000 || samples > 100'000'000)
        throw InvalidOptionError("metro samples must be in [1000, 1e8]");
}

namespace {

using K = CGAL::Exact_predicates_inexact_constructions_kernel;
using Triangle = K::Triangle_3;
using Primitive = CGAL::AABB_triangle_primitive<K, std::vector<Triangle>::const_iterator>;
using Tree = CGAL::AABB_tree<CGAL::AABB_traits<K, Primitive>>;

}  // namespace

OneSidedDistance one_sided_distance(const TriMesh& from, const TriMesh& to,
                                    const MetroOptions& options) {
    options.validate();
    std::vector<Triangle> triangles;
    triangles.reserve(to.F.size());
    for (int f = 0; f < to.num_faces(); ++f) {
        if (!(face_area(to, f) > 0.0)) continue;
        const Face& t = to.F[f];
        auto P = [&](int v) { return K::Point_3(to.V[v].x(), to.V[v].y(), to.V[v].z()); };
        triangles.emplace_back(P(t[0]), P(t[1]), P(t[2]));
    }
    if (triangles.empty() || !(surface_area(from) > 0.0))
        throw InvalidInputError("distance measure: a surface has no face of positive area");
    Tree tree(triangles.begin(), triangles.end());
    tree.accelerate_distance_queries();

    const std::vector<Vec3> samples = sample_surface(from, options.samples);
    std::vector<double> d2(samples.size());
    tbb::parallel_for(size_t{0}, samples.size(), [&](size_t i) {
        const Vec3& p = samples[i];
        d2[i] = CGAL::to_double(tree.squared_distance(K::Point_3(p.x(), p.y(), p.z())));
    });
    OneSidedDistance out;
    double sum = 0.0, sum2 = 0.0;
    for (double x : d2) {
        const double d = std::sqrt(x);
        sum += d;
        sum2 += x;
        out.max = std::max(out.max, d);
    }
    out.samples = static_cast<long long>(samples.size());
    out.mean = sum / static_cast<double>(samples.size());
    out.rms = std::sqrt(sum2 / static_cast<double>(samples.size()));
    return out;
}

SurfaceDistance metro_distance(const TriMesh& a, const TriMesh& b, const MetroOptions& options) {
    SurfaceDistance d;
    d.a_to_b = one_sided_distance(a, b, options);
    d.b_to_a = one_sided_distance(b, a, options);
    d.rms = std::max(d.a_to_b.rms, d.b_to_a.rms);
    d.mean = std::max(d.a_to_b.mean, d.b_to_a.mean);
    d.hausdorff = std::max(d.a_to_b.max, d.b_to_a.max);
    return d;
}

}  // namespace papercraft
