#include "papercraft/render/write_mesh.hpp"

#include <cmath>
#include <cstdio>
#include <algorithm>
#include <ostream>
#include <string>

namespace papercraft {

namespace {

std::string fmt(double x) {
    char buf[32];
    std::snprintf(buf, sizeof buf, "%.9g", x);
    return buf;
}

}  // namespace

std::array<unsigned char, 3> part_color(int id) {
    // Hue by the golden ratio so neighbouring ids differ; saturation and value alternate a little
    // so that hues that come round again stay distinguishable.
    const double h = std::fmod(0.13 + id * 0.6180339887498949, 1.0) * 6.0;
    const double s = (id % 3 == 0) ? 0.55 : (id % 3 == 1 ? 0.7 : 0.45);
    const double v = (id % 2 == 0) ? 0.95 : 0.8;
    const int sector = static_cast<int>(h) % 6;
    const double f = h - std::floor(h);
    const double p = v * (1 - s), q = v * (1 - s * f), t = v * (1 - s * (1 - f));
    double r = 0, g = 0, b = 0;
    switch (sector) {
        case 0: r = v, g = t, b = p; break;
        case 1: r = q, g = v, b = p; break;
        case 2: r = p, g = v, b = t; break;
        case 3: r = p, g = q, b = v; break;
        case 4: r = t, g = p, b = v; break;
        default: r = v, g = p, b = q; break;
    }
    auto byte = [](double x) { return static_cast<unsigned char>(std::lround(x * 255.0)); };
    return {byte(r), byte(g), byte(b)};
}

void write_segments_ply(std::ostream& out, const TriMesh& mesh, const std::vector<int>& face_part) {
    out << "ply\nformat ascii 1.0\ncomment papercraft segmentation: one part per face\n"
        << "element vertex " << mesh.num_vertices() << "\nproperty double x\nproperty double y\n"
        << "property double z\nelement face " << mesh.num_faces()
        << "\nproperty list uchar int vertex_indices\nproperty uchar red\nproperty uchar green\n"
        << "property uchar blue\nproperty int part\nend_header\n";
    for (const Vec3& p : mesh.V) out << fmt(p.x()) << ' ' << fmt(p.y()) << ' ' << fmt(p.z()) << '\n';
    for (int f = 0; f < mesh.num_faces(); ++f) {
        const auto c = part_color(face_part[f]);
        out << "3 " << mesh.F[f][0] << ' ' << mesh.F[f][1] << ' ' << mesh.F[f][2] << ' '
            << int(c[0]) << ' ' << int(c[1]) << ' ' << int(c[2]) << ' ' << face_part[f] << '\n';
    }
}

void write_parts_obj(std::ostream& out, const TriMesh& mesh, const std::vector<int>& face_part) {
    out << "# papercraft paper model: one group per part\n";
    for (const Vec3& p : mesh.V) out << "v " << fmt(p.x()) << ' ' << fmt(p.y()) << ' ' << fmt(p.z()) << '\n';
    std::vector<int> order(mesh.F.size());
    for (size_t i = 0; i < order.size(); ++i) order[i] = static_cast<int>(i);
    std::stable_sort(order.begin(), order.end(),
                     [&](int a, int b) { return face_part[a] < face_part[b]; });
    int current = -1;
    for (int f : order) {
        if (face_part[f] != current) {
            current = face_part[f];
            out << "g part-" << current << '\n';
        }
        out << "f " << mesh.F[f][0] + 1 << ' ' << mesh.F[f][1] + 1 << ' ' << mesh.F[f][2] + 1 << '\n';
    }
}

void write_polylines_obj(std::ostream& out, const std::vector<std::vector<Vec3>>& lines,
                         const std::vector<std::string>& names) {
    out << "# papercraft polylines\n";
    long long base = 1;
    for (size_t i = 0; i < lines.size(); ++i) {
        out << "g " << (i < names.size() ? names[i] : "line-" + std::to_string(i)) << '\n';
        for (const Vec3& p : lines[i])
            out << "v " << fmt(p.x()) << ' ' << fmt(p.y()) << ' ' << fmt(p.z()) << '\n';
        out << 'l';
        for (size_t k = 0; k < lines[i].size(); ++k) out << ' ' << base + static_cast<long long>(k);
        out << '\n';
        base += static_cast<long long>(lines[i].size());
    }
}

}  // namespace papercraft
