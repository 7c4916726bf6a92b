#include "papercraft/core/geometry.hpp"

#include <Eigen/Geometry>  // Vec3::cross is defined there, not in Eigen/Core
#include <cmath>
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

std::vector<Vec3> sample_surface(const TriMesh& mesh, long long target) {
    const double total = surface_area(mesh);
    std::vector<bool> used(mesh.V.size(), false);
    for (const Face& t : mesh.F)
        for (int v : t) used[v] = true;
    std::vector<Vec3> points;
    for (size_t v = 0; v < mesh.V.size(); ++v)
        if (used[v]) points.push_back(mesh.V[v]);
    if (!(total > 0.0)) return points;
    constexpr double g = 1.32471795724474602596;  // plastic number: the R2 sequence
    const double a1 = 1.0 / g, a2 = 1.0 / (g * g);
    double carry = 0.0;
    long long index = 0;
    for (int f = 0; f < mesh.num_faces(); ++f) {
        const double want = face_area(mesh, f) / total * static_cast<double>(target) + carry;
        const long long n = static_cast<long long>(std::floor(want));
        carry = want - static_cast<double>(n);
        const Face& t = mesh.F[f];
        const Vec3 &p0 = mesh.V[t[0]], &p1 = mesh.V[t[1]], &p2 = mesh.V[t[2]];
        for (long long k = 0; k < n; ++k, ++index) {
            double u = std::fmod(0.5 + a1 * static_cast<double>(index), 1.0);
            double v = std::fmod(0.5 + a2 * static_cast<double>(index), 1.0);
            if (u + v > 1.0) u = 1.0 - u, v = 1.0 - v;
            points.push_back(p0 + u * (p1 - p0) + v * (p2 - p0));
        }
    }
    return points;
}

}  // namespace papercraft
