// CGAL for the preprocessing: the SDF segmentation.
// This is the only translation unit of preprocess/ that includes CGAL (about 20 s to compile).
#include "papercraft/preprocess/detail/cgal_backend.hpp"

#include <CGAL/Exact_predicates_inexact_constructions_kernel.h>
#include <CGAL/Surface_mesh.h>
#include <CGAL/mesh_segmentation.h>

#include <algorithm>

#include "papercraft/core/error.hpp"
#include "papercraft/core/geometry.hpp"

namespace papercraft::detail {

namespace {

using K = CGAL::Exact_predicates_inexact_constructions_kernel;
using Point = K::Point_3;
using SurfaceMesh = CGAL::Surface_mesh<Point>;

Point to_point(const Vec3& v) { return Point(v.x(), v.y(), v.z()); }

}  // namespace

SdfSegmentation sdf_segmentation(const TriMesh& mesh, int clusters, double smoothing) {
    SurfaceMesh sm;
    std::vector<SurfaceMesh::Vertex_index> vs;
    vs.reserve(mesh.V.size());
    for (const Vec3& v : mesh.V) vs.push_back(sm.add_vertex(to_point(v)));
    std::vector<SurfaceMesh::Face_index> faces;
    faces.reserve(mesh.F.size());
    for (const Face& t : mesh.F) {
        const SurfaceMesh::Face_index f = sm.add_face(vs[t[0]], vs[t[1]], vs[t[2]]);
        PAPERCRAFT_ASSERT(f != SurfaceMesh::null_face(),
                          "sdf_segmentation: the mesh is not an oriented 2-manifold");
        faces.push_back(f);
    }
    auto sdf = sm.add_property_map<SurfaceMesh::Face_index, double>("f:sdf", 0.0).first;
    CGAL::sdf_values(sm, sdf);
    auto ids = sm.add_property_map<SurfaceMesh::Face_index, std::size_t>("f:sid", 0).first;
    SdfSegmentation result;
    result.num_segments = static_cast<int>(
        CGAL::segmentation_from_sdf_values(sm, sdf, ids, static_cast<std::size_t>(clusters), smoothing));
    result.face_segment.resize(mesh.F.size());
    result.sdf.resize(mesh.F.size());
    for (size_t f = 0; f < faces.size(); ++f) {
        result.face_segment[f] = static_cast<int>(ids[faces[f]]);
        result.sdf[f] = sdf[faces[f]];
    }
    return result;
}

}  // namespace papercraft::detail
