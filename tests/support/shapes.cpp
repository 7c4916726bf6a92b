// Shape generators. Surfaces of revolution are built by one routine from a profile polyline in
// the (r, h) half-plane: a profile point on the axis (r = 0) becomes a single vertex (a fan),
// a full angle range wraps its index, so closed solids are watertight by construction. With
// triangles ordered (φ, profile) the face normal is ∝ h'·r̂ − r'·n, outward for a profile that
// runs from the bottom of the axis outwards, up, and back in to the top.
#include "support/shapes.hpp"

#include <algorithm>
#include <cmath>
#include <map>
#include <random>
#include <stdexcept>
#include <tuple>

namespace papercraft::test {

namespace {

constexpr double kTwoPi = 2 * std::numbers::pi;

struct Basis {
    Vec3 o, n, e1, e2;
};

Basis basis_of(const AxisFrame& f) {
    Basis b;
    b.o = f.origin;
    b.n = f.axis.normalized();
    b.e1 = (f.reference - f.reference.dot(b.n) * b.n).normalized();
    b.e2 = b.n.cross(b.e1);
    return b;
}

/// The exact surface through the profile segment p → q (each (r, h)), and whether its conic's N
/// is the mesh's front side there.
std::pair<Conic, int> surface_of_segment(const Vec2& p, const Vec2& q, const Basis& b) {
    const double dr = q.x() - p.x();
    const double dh = q.y() - p.y();
    if (dh == 0.0) {
        const Vec3 normal = dr > 0.0 ? Vec3(-b.n) : Vec3(b.n);
        return {Conic::plane(normal, b.o + p.y() * b.n), 1};
    }
    if (dr == 0.0) return {Conic::cylinder(b.n, b.o, p.x()), dh > 0.0 ? 1 : -1};
    const double h_apex = p.y() - p.x() * dh / dr;
    const Vec2& far = p.x() > q.x() ? p : q;
    const Vec3 opening = far.y() > h_apex ? Vec3(b.n) : Vec3(-b.n);
    const double alpha = std::atan(std::abs(dr) / std::abs(dh));
    return {Conic::cone(opening, b.o + h_apex * b.n, alpha), dh > 0.0 ? 1 : -1};
}

/// A profile: points, and for each segment the part it belongs to.
struct Profile {
    std::vector<Vec2> points;
    std::vector<int> segment_part;
    int parts = 0;

    /// Appends the straight line from the last point to `to` in `cells` segments, as a new part.
    void line_to(const Vec2& to, int cells) {
        const Vec2 from = points.back();
        for (int i = 1; i <= cells; ++i) {
            const double t = static_cast<double>(i) / cells;
            Vec2 p = (1.0 - t) * from + t * to;
            if (i == cells) p = to;
            points.push_back(p);
            segment_part.push_back(parts);
        }
        ++parts;
    }
};

Shape revolve(const Profile& profile, double a0, double a1, int n_around, const AxisFrame& frame) {
    if (n_around < 1) throw std::invalid_argument("revolve: n_around must be >= 1");
    const Basis b = basis_of(frame);
    const bool closed = a1 - a0 >= kTwoPi - 1e-12;
    const int columns = closed ? n_around : n_around + 1;
    Shape shape;
    TriMesh& m = shape.mesh;

    // Vertex ids per profile point and column.
    std::vector<std::vector<int>> id(profile.points.size());
    for (size_t j = 0; j < profile.points.size(); ++j) {
        const double r = profile.points[j].x();
        const double h = profile.points[j].y();
        if (r == 0.0) {
            id[j].assign(columns, m.num_vertices());
            m.V.push_back(b.o + h * b.n);
            continue;
        }
        for (int i = 0; i < columns; ++i) {
            const double phi = closed ? a0 + kTwoPi * i / n_around : a0 + (a1 - a0) * i / n_around;
            id[j].push_back(m.num_vertices());
            m.V.push_back(b.o + h * b.n + r * (std::cos(phi) * b.e1 + std::sin(phi) * b.e2));
        }
    }
    for (size_t j = 0; j + 1 < profile.points.size(); ++j) {
        const int part = profile.segment_part[j];
        for (int i = 0; i < n_around; ++i) {
            const int i1 = closed ? (i + 1) % n_around : i + 1;
            const int a = id[j][i], bb = id[j][i1], c = id[j + 1][i1], d = id[j + 1][i];
            if (a != bb && bb != c && a != c) {
                m.F.push_back({a, bb, c});
                shape.face_part.push_back(part);
            }
            if (a != c && c != d && a != d) {
                m.F.push_back({a, c, d});
                shape.face_part.push_back(part);
            }
        }
    }
    // Exact surface of each part, from its first segment.
    shape.parts.resize(profile.parts);
    shape.part_orientation.resize(profile.parts);
    for (size_t j = 0; j + 1 < profile.points.size(); ++j) {
        const int part = profile.segment_part[j];
        if (j > 0 && profile.segment_part[j - 1] == part) continue;
        const size_t last = [&] {
            size_t k = j;
            while (k + 1 < profile.segment_part.size() && profile.segment_part[k + 1] == part) ++k;
            return k;
        }();
        auto [conic, sign] = surface_of_segment(profile.points[j], profile.points[last + 1], b);
        shape.parts[part] = conic;
        shape.part_orientation[part] = sign;
    }
    return shape;
}

Profile start_at(const Vec2& p) {
    Profile pr;
    pr.points.push_back(p);
    return pr;
}

/// Approximately standard normal, deterministic given the engine (Box–Muller on raw 32-bit
/// draws; std::normal_distribution is implementation-defined).
double gaussian(std::mt19937& rng) {
    const double u1 = (static_cast<double>(rng()) + 0.5) / 4294967296.0;
    const double u2 = (static_cast<double>(rng()) + 0.5) / 4294967296.0;
    return std::sqrt(-2.0 * std::log(u1)) * std::cos(kTwoPi * u2);
}

}  // namespace

double Shape::size() const {
    if (mesh.V.empty()) return 0.0;
    Vec3 lo = mesh.V[0], hi = mesh.V[0];
    for (const Vec3& v : mesh.V) {
        lo = lo.cwiseMin(v);
        hi = hi.cwiseMax(v);
    }
    return (hi - lo).maxCoeff();
}

std::vector<int> Shape::faces_of(int part) const {
    std::vector<int> out;
    for (int f = 0; f < mesh.num_faces(); ++f)
        if (face_part[f] == part) out.push_back(f);
    return out;
}

std::vector<int> Shape::all_faces() const {
    std::vector<int> out(mesh.num_faces());
    for (int f = 0; f < mesh.num_faces(); ++f) out[f] = f;
    return out;
}

Shape plane_patch(const Vec3& origin, const Vec3& u, const Vec3& v, int nu, int nv) {
    if (nu < 1 || nv < 1) throw std::invalid_argument("plane_patch: nu, nv must be >= 1");
    Shape s;
    for (int j = 0; j <= nv; ++j)
        for (int i = 0; i <= nu; ++i)
            s.mesh.V.push_back(origin + (static_cast<double>(i) / nu) * u +
                               (static_cast<double>(j) / nv) * v);
    auto at = [&](int i, int j) { return j * (nu + 1) + i; };
    for (int j = 0; j < nv; ++j)
        for (int i = 0; i < nu; ++i) {
            s.mesh.F.push_back({at(i, j), at(i + 1, j), at(i + 1, j + 1)});
            s.mesh.F.push_back({at(i, j), at(i + 1, j + 1), at(i, j + 1)});
        }
    s.face_part.assign(s.mesh.F.size(), 0);
    s.parts = {Conic::plane(u.cross(v), origin)};
    s.part_orientation = {1};
    return s;
}

Shape cylinder_patch(const CylinderPatch& o) {
    if (!(o.radius > 0.0) || !(o.length > 0.0) || o.n_along < 1)
        throw std::invalid_argument("cylinder_patch: bad options");
    Profile pr = start_at({o.radius, 0.0});
    pr.line_to({o.radius, o.length}, o.n_along);
    return revolve(pr, o.angle_begin, o.angle_end, o.n_around, o.frame);
}

Shape cone_patch(const ConePatch& o) {
    if (!(o.half_angle > 0.0) || !(o.half_angle < std::numbers::pi / 2) ||
        !(o.height_begin >= 0.0) || !(o.height_end > o.height_begin) || o.n_along < 1)
        throw std::invalid_argument("cone_patch: bad options");
    const double t = std::tan(o.half_angle);
    Profile pr = start_at({o.height_begin * t, o.height_begin});
    pr.line_to({o.height_end * t, o.height_end}, o.n_along);
    return revolve(pr, o.angle_begin, o.angle_end, o.n_around, o.frame);
}

Shape closed_box(const Vec3& extent, int n, const Vec3& origin) {
    if (n < 1) throw std::invalid_argument("closed_box: n must be >= 1");
    Shape s;
    std::map<std::tuple<int, int, int>, int> ids;
    auto vertex = [&](int i, int j, int k) {
        auto [it, fresh] = ids.try_emplace({i, j, k}, s.mesh.num_vertices());
        if (fresh)
            s.mesh.V.push_back(origin +
                               Vec3(extent.x() * i / n, extent.y() * j / n, extent.z() * k / n));
        return it->second;
    };
    int part = 0;
    for (int axis = 0; axis < 3; ++axis) {
        for (int side = 0; side < 2; ++side, ++part) {
            const int a1 = (axis + 1) % 3, a2 = (axis + 2) % 3;
            Vec3 outward = Vec3::Zero();
            outward[axis] = side ? 1.0 : -1.0;
            for (int p = 0; p < n; ++p)
                for (int q = 0; q < n; ++q) {
                    auto corner = [&](int dp, int dq) {
                        std::array<int, 3> c{};
                        c[axis] = side * n;
                        c[a1] = p + dp;
                        c[a2] = q + dq;
                        return vertex(c[0], c[1], c[2]);
                    };
                    const int v00 = corner(0, 0), v10 = corner(1, 0), v11 = corner(1, 1),
                              v01 = corner(0, 1);
                    // (a1, a2, axis) is right-handed, so v00 → v10 → v11 faces +axis.
                    if (side) {
                        s.mesh.F.push_back({v00, v10, v11});
                        s.mesh.F.push_back({v00, v11, v01});
                    } else {
                        s.mesh.F.push_back({v00, v11, v10});
                        s.mesh.F.push_back({v00, v01, v11});
                    }
                    s.face_part.push_back(part);
                    s.face_part.push_back(part);
                }
            Vec3 point = origin;
            point[axis] += side * extent[axis];
            s.parts.push_back(Conic::plane(outward, point));
            s.part_orientation.push_back(1);
        }
    }
    return s;
}

Shape capped_cylinder(double radius, double length, const RevolveResolution& res,
                      const AxisFrame& frame) {
    Profile pr = start_at({0.0, 0.0});
    pr.line_to({radius, 0.0}, res.n_radial);
    pr.line_to({radius, length}, res.n_along);
    pr.line_to({0.0, length}, res.n_radial);
    return revolve(pr, 0.0, kTwoPi, res.n_around, frame);
}

Shape cone_with_base(double radius, double height, const RevolveResolution& res,
                     const AxisFrame& frame) {
    Profile pr = start_at({0.0, 0.0});
    pr.line_to({radius, 0.0}, res.n_radial);
    pr.line_to({0.0, height}, res.n_along);
    return revolve(pr, 0.0, kTwoPi, res.n_around, frame);
}

Shape cylinder_with_frustum(double radius, double length, double top_radius, double frustum_height,
                            const RevolveResolution& res, const AxisFrame& frame) {
    Profile pr = start_at({0.0, 0.0});
    pr.line_to({radius, 0.0}, res.n_radial);
    pr.line_to({radius, length}, res.n_along);
    pr.line_to({top_radius, length + frustum_height}, res.n_along);
    pr.line_to({0.0, length + frustum_height}, res.n_radial);
    return revolve(pr, 0.0, kTwoPi, res.n_around, frame);
}

Shape half_cylinder(double radius, double length, int n_around, int n_along,
                    const AxisFrame& frame) {
    return cylinder_patch({.radius = radius,
                           .length = length,
                           .angle_begin = 0.0,
                           .angle_end = std::numbers::pi,
                           .n_around = n_around,
                           .n_along = n_along,
                           .frame = frame});
}

void add_noise(Shape& shape, const Noise& noise) {
    TriMesh& m = shape.mesh;
    const double sigma = noise.amplitude * shape.size();
    std::mt19937 rng(noise.seed);
    std::vector<Vec3> normal(m.V.size(), Vec3::Zero());
    if (noise.along_normal) {
        for (const Face& t : m.F) {
            const Vec3 c = (m.V[t[1]] - m.V[t[0]]).cross(m.V[t[2]] - m.V[t[0]]);
            for (int v : t) normal[v] += c;
        }
        for (Vec3& n : normal) {
            const double len = n.norm();
            if (len > 0.0) n /= len;
        }
    }
    for (size_t v = 0; v < m.V.size(); ++v) {
        if (noise.along_normal) {
            m.V[v] += sigma * gaussian(rng) * normal[v];
        } else {
            const double x = gaussian(rng), y = gaussian(rng), z = gaussian(rng);
            m.V[v] += sigma * Vec3(x, y, z);
        }
    }
}

double signed_volume(const TriMesh& mesh) {
    double v = 0.0;
    for (const Face& t : mesh.F) v += mesh.V[t[0]].dot(mesh.V[t[1]].cross(mesh.V[t[2]]));
    return v / 6.0;
}

Shape stadium_prism(double a, double R, double length, double shear, double bump, int n_arc,
                    int n_flat, int n_along) {
    // Profile loop in the xz-plane with the region of every edge.
    std::vector<Vec2> prof;
    std::vector<int> region;
    for (int i = 0; i < n_flat; ++i) {
        prof.emplace_back(-a + 2 * a * i / n_flat, -R);
        region.push_back(0);
    }
    for (int i = 0; i < n_arc; ++i) {
        const double t = -std::numbers::pi / 2 + std::numbers::pi * i / n_arc;
        prof.emplace_back(a + R * std::cos(t), R * std::sin(t));
        region.push_back(1);
    }
    for (int i = 0; i < n_flat; ++i) {
        prof.emplace_back(a - 2 * a * i / n_flat, R);
        region.push_back(2);
    }
    for (int i = 0; i < n_arc; ++i) {
        const double t = std::numbers::pi / 2 + std::numbers::pi * i / n_arc;
        prof.emplace_back(-a + R * std::cos(t), R * std::sin(t));
        region.push_back(3);
    }
    const int m = static_cast<int>(prof.size());
    Shape s;
    auto top_y = [&](double z) { return length + shear * z; };
    for (int j = 0; j <= n_along; ++j)
        for (int k = 0; k < m; ++k) {
            const double x = prof[k].x(), z = prof[k].y();
            const double y = top_y(z) * j / n_along;
            Vec3 p(x, y, z);
            if (bump > 0.0 && std::abs(z - R) < 1e-12) {
                const double rho = 0.35 * std::min(a, length);
                const double d = std::hypot(x - a / 2, y - length / 2) / rho;
                if (d < 1.0) p.z() += bump * (1 - d * d) * (1 - d * d);
            }
            s.mesh.V.push_back(p);
        }
    auto id = [&](int k, int j) { return j * m + ((k % m) + m) % m; };
    for (int j = 0; j < n_along; ++j)
        for (int k = 0; k < m; ++k) {
            s.mesh.F.push_back({id(k, j), id(k + 1, j), id(k + 1, j + 1)});
            s.mesh.F.push_back({id(k, j), id(k + 1, j + 1), id(k, j + 1)});
            s.face_part.push_back(region[k]);
            s.face_part.push_back(region[k]);
        }
    const int c0 = s.mesh.num_vertices();
    s.mesh.V.emplace_back(0, 0, 0);
    const int c1 = s.mesh.num_vertices();
    s.mesh.V.emplace_back(0, top_y(0), 0);
    for (int k = 0; k < m; ++k) {
        s.mesh.F.push_back({c0, id(k, 0), id(k + 1, 0)});
        s.face_part.push_back(4);
        s.mesh.F.push_back({c1, id(k, n_along), id(k + 1, n_along)});
        s.face_part.push_back(5);
    }
    // Orient outward: the prism is convex (the bump is small), so a face is outward when its
    // normal points away from the solid's centre.
    const Vec3 centre(0, length / 2, 0);
    for (Face& f : s.mesh.F) {
        const Vec3 &p0 = s.mesh.V[f[0]], &p1 = s.mesh.V[f[1]], &p2 = s.mesh.V[f[2]];
        const Vec3 n = (p1 - p0).cross(p2 - p0);
        if (n.dot((p0 + p1 + p2) / 3.0 - centre) < 0) std::swap(f[1], f[2]);
    }
    return s;
}

}  // namespace papercraft::test
