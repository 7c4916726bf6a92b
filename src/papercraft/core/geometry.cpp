#include "papercraft/core/geometry.hpp"

#include <Eigen/Geometry>  // Vec3::cross is defined there, not in Eigen/Core

#include <limits>

namespace papercraft {

Vec3 face_cross(const TriMesh& mesh, int f) {
    const Face& t = mesh.F[f];
    const Vec3& a = mesh.V[t[0]];
    return (mesh.V[t[1]] - a).cross(mesh.V[t[2]] - a);
}

Vec3 face_normal(const TriMesh& mesh, int f) {
    const Vec3 c = face_cross(mesh, f);
    const double n = c.norm();
    return n > 0.0 ? Vec3(c / n) : Vec3::Zero();
}

double face_area(const TriMesh& mesh, int f) { return 0.5 * face_cross(mesh, f).norm(); }

Vec3 face_centroid(const TriMesh& mesh, int f) {
    const Face& t = mesh.F[f];
    return (mesh.V[t[0]] + mesh.V[t[1]] + mesh.V[t[2]]) / 3.0;
}

BoundingBox bounding_box(const TriMesh& mesh) {
    BoundingBox box;
    box.min = Vec3::Constant(std::numeric_limits<double>::infinity());
    box.max = -box.min;
    auto add = [&](const Vec3& p) {
        box.min = box.min.cwiseMin(p);
        box.max = box.max.cwiseMax(p);
    };
    if (mesh.F.empty()) {
        for (const Vec3& p : mesh.V) add(p);
    } else {
        for (const Face& t : mesh.F)
            for (int v : t) add(mesh.V[v]);
    }
    if (!(box.min.array() <= box.max.array()).all()) box = BoundingBox{};
    return box;
}

double surface_area(const TriMesh& mesh) {
    double area = 0.0;
    for (int f = 0; f < mesh.num_faces(); ++f) area += face_area(mesh, f);
    return area;
}

}  // namespace papercraft
