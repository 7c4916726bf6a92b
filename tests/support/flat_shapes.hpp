#pragma once
/// Generated flat parts for the layout and render tests: nets of polyhedra (each face a part,
/// each edge a seam, both printed edges exactly the same length), a lone square, an open
/// cylinder cut open along a generator with its two caps, a frame with a hole.

#include <algorithm>
#include <cmath>
#include <map>
#include <numbers>
#include <tuple>
#include <utility>
#include <vector>

#include "papercraft/layout/layout.hpp"

namespace papercraft::test {

/// Each face (vertex indices, counter-clockwise seen from outside) becomes a part developed in
/// its own plane; each edge a seam (id by first appearance), part_a the first face using it.
/// An edge used by one face only is a mesh border.
inline LayoutInput polyhedron_net(const std::vector<Vec3>& V,
                                  const std::vector<std::vector<int>>& faces) {
    LayoutInput in;
    std::map<std::pair<int, int>, int> seam_of;
    for (size_t f = 0; f < faces.size(); ++f) {
        const auto& face = faces[f];
        for (size_t k = 0; k < face.size(); ++k) {
            const int a = face[k], b = face[(k + 1) % face.size()];
            const auto key = std::make_pair(std::min(a, b), std::max(a, b));
            auto it = seam_of.find(key);
            if (it == seam_of.end()) {
                seam_of[key] = static_cast<int>(in.seams.size());
                in.seams.push_back({static_cast<int>(in.seams.size()), static_cast<int>(f), -1});
            } else {
                in.seams[it->second].part_b = static_cast<int>(f);
            }
        }
    }
    for (size_t f = 0; f < faces.size(); ++f) {
        const auto& face = faces[f];
        const Vec3 o = V[face[0]];
        const Vec3 u = (V[face[1]] - o).normalized();
        Vec3 n = Vec3::Zero();
        for (size_t k = 0; k < face.size(); ++k)
            n += V[face[k]].cross(V[face[(k + 1) % face.size()]]);
        n.normalize();
        const Vec3 v = n.cross(u);
        FlatOutline part;
        part.id = static_cast<int>(f);
        std::vector<Vec2> loop;
        for (int i : face) loop.emplace_back((V[i] - o).dot(u), (V[i] - o).dot(v));
        part.loops.push_back(loop);
        for (size_t k = 0; k < face.size(); ++k) {
            const int a = face[k], b = face[(k + 1) % face.size()];
            const int s = seam_of.at({std::min(a, b), std::max(a, b)});
            OutlinePiece pc;
            pc.seam = s;
            pc.loop = 0;
            pc.begin = static_cast<int>(k);
            pc.count = 2;
            pc.reversed = a > b;
            const LayoutSeam& seam = in.seams[s];
            pc.neighbor =
                seam.part_b < 0 ? -1 : (seam.part_a == part.id ? seam.part_b : seam.part_a);
            part.pieces.push_back(pc);
        }
        in.parts.push_back(std::move(part));
    }
    return in;
}

/// The unit cube: 6 square parts, 12 seams.
inline LayoutInput cube_net(double side = 1.0) {
    std::vector<Vec3> V;
    for (int i = 0; i < 8; ++i)
        V.emplace_back(side * (i & 1), side * ((i >> 1) & 1), side * ((i >> 2) & 1));
    const std::vector<std::vector<int>> F = {{0, 2, 3, 1}, {4, 5, 7, 6}, {0, 1, 5, 4},
                                             {2, 6, 7, 3}, {0, 4, 6, 2}, {1, 3, 7, 5}};
    return polyhedron_net(V, F);
}

/// An L-shaped prism (the L of arms 2 and 1, height h): 2 L faces and 6 rectangles, 18 seams.
inline LayoutInput l_prism_net(double h = 1.0) {
    const std::vector<Vec2> L = {{0, 0}, {2, 0}, {2, 1}, {1, 1}, {1, 2}, {0, 2}};
    std::vector<Vec3> V;
    for (const Vec2& p : L) V.emplace_back(p.x(), p.y(), 0.0);
    for (const Vec2& p : L) V.emplace_back(p.x(), p.y(), h);
    std::vector<std::vector<int>> F;
    F.push_back({5, 4, 3, 2, 1, 0});    // bottom, seen from below
    F.push_back({6, 7, 8, 9, 10, 11});  // top
    for (int k = 0; k < 6; ++k) {
        const int a = k, b = (k + 1) % 6;
        F.push_back({a, b, b + 6, a + 6});
    }
    return polyhedron_net(V, F);
}

/// One square part, every edge on the mesh border.
inline LayoutInput lone_square(double side = 1.0) {
    LayoutInput in;
    FlatOutline p;
    p.id = 0;
    p.loops = {{{0, 0}, {side, 0}, {side, side}, {0, side}}};
    for (int k = 0; k < 4; ++k) {
        in.seams.push_back({k, 0, -1});
        p.pieces.push_back({.seam = k, .loop = 0, .begin = k, .count = 2, .neighbor = -1});
    }
    in.parts.push_back(p);
    return in;
}

/// An open cylinder of radius r and height h unrolled to a 2πr × h rectangle (part 0; its
/// bottom and top edges sampled at n points, its two vertical edges the copies of the ring cut)
/// and its two caps, n-gons of the same perimeter (parts 1 and 2). Seam 0: bottom ring, seam 1:
/// top ring, each a whole loop of its cap.
inline LayoutInput cut_cylinder(double r = 1.0, double h = 1.5, int n = 48) {
    LayoutInput in;
    in.seams = {{0, 0, 1}, {1, 0, 2}};
    const double w = 2.0 * std::numbers::pi * r;
    FlatOutline side;
    side.id = 0;
    std::vector<Vec2> loop;
    for (int k = 0; k < n; ++k) loop.emplace_back(w * k / n, 0.0);  // bottom, left to right
    loop.emplace_back(w, 0.0);
    for (int k = 0; k < n; ++k) loop.emplace_back(w - w * k / n, h);  // top, right to left
    loop.emplace_back(0.0, h);
    side.loops = {loop};
    // pieces: bottom [0..n], cut right [n..n+1], top [n+1..2n+1], cut left [2n+1..0]
    side.pieces.push_back({.seam = 0, .loop = 0, .begin = 0, .count = n + 1, .neighbor = 1});
    side.pieces.push_back(
        {.seam = -1, .loop = 0, .begin = n, .count = 2, .neighbor = 0, .cut_twin = 3});
    side.pieces.push_back({.seam = 1, .loop = 0, .begin = n + 1, .count = n + 1, .neighbor = 2});
    side.pieces.push_back(
        {.seam = -1, .loop = 0, .begin = 2 * n + 1, .count = 2, .neighbor = 0, .cut_twin = 1});
    in.parts.push_back(side);
    // Caps: regular n-gons with side w / n, counter-clockwise.
    const double R = (w / n) / (2.0 * std::sin(std::numbers::pi / n));
    for (int c = 0; c < 2; ++c) {
        FlatOutline cap;
        cap.id = 1 + c;
        std::vector<Vec2> poly;
        for (int k = 0; k < n; ++k) {
            const double a = 2.0 * std::numbers::pi * k / n;
            poly.emplace_back(R * std::cos(a), R * std::sin(a));
        }
        cap.loops = {poly};
        cap.pieces.push_back(
            {.seam = c, .loop = 0, .begin = 0, .count = n + 1, .neighbor = 0, .reversed = true});
        in.parts.push_back(cap);
    }
    return in;
}

/// A square frame (outer side 3, hole side 1) and the unit square that fills its hole; the hole's
/// four edges are seams 0–3 between them, the frame's outer edges the mesh border (4–7).
inline LayoutInput frame_and_plug() {
    LayoutInput in;
    for (int k = 0; k < 4; ++k) in.seams.push_back({k, 0, 1});
    for (int k = 0; k < 4; ++k) in.seams.push_back({4 + k, 0, -1});
    FlatOutline frame;
    frame.id = 0;
    frame.loops = {{{0, 0}, {3, 0}, {3, 3}, {0, 3}}, {{1, 1}, {1, 2}, {2, 2}, {2, 1}}};
    for (int k = 0; k < 4; ++k)
        frame.pieces.push_back({.seam = 4 + k, .loop = 0, .begin = k, .count = 2, .neighbor = -1});
    for (int k = 0; k < 4; ++k)
        frame.pieces.push_back({.seam = k, .loop = 1, .begin = k, .count = 2, .neighbor = 1});
    in.parts.push_back(frame);
    FlatOutline plug;
    plug.id = 1;
    plug.loops = {{{0, 0}, {1, 0}, {1, 1}, {0, 1}}};
    // hole edges: (1,1)→(1,2) left, (1,2)→(2,2) top, (2,2)→(2,1) right, (2,1)→(1,1) bottom
    const int seam_of_edge[4] = {3, 2, 1, 0};  // plug edges bottom, right, top, left
    for (int k = 0; k < 4; ++k)
        plug.pieces.push_back({.seam = seam_of_edge[k],
                               .loop = 0,
                               .begin = k,
                               .count = 2,
                               .neighbor = 0,
                               .reversed = true});
    in.parts.push_back(plug);
    return in;
}

/// A jigsaw: an nx × ny grid of square cells of side `cell`, every inner edge a wavy curve
/// (one sine period of amplitude `amp`, sampled every `step`) shared by its two cells, the
/// outer edges straight mesh borders. Parts are numbered row by row; seams: vertical inner edges
/// first, then horizontal ones, then the borders.
inline LayoutInput jigsaw(int nx = 4, int ny = 3, double cell = 1.0, double amp = 0.12,
                          double step = 0.01) {
    LayoutInput in;
    const int samples = std::max(2, static_cast<int>(std::ceil(cell / step)));
    // Points of an edge from a to b, waving sideways (to the left of a→b) when wavy.
    auto edge = [&](const Vec2& a, const Vec2& b, bool wavy) {
        std::vector<Vec2> pts;
        const Vec2 d = b - a;
        const Vec2 n(-d.y() / d.norm(), d.x() / d.norm());
        const int m = wavy ? samples : 1;
        for (int k = 0; k <= m; ++k) {
            const double t = static_cast<double>(k) / m;
            pts.push_back(a + t * d +
                          (wavy ? amp * std::sin(2.0 * std::numbers::pi * t) : 0.0) * n);
        }
        return pts;
    };
    auto part_id = [&](int i, int j) { return j * nx + i; };
    // Seam ids.
    std::map<std::tuple<int, int, int>, int> seam;  // (kind 0 vertical / 1 horizontal, i, j)
    for (int j = 0; j < ny; ++j)
        for (int i = 1; i < nx; ++i) {
            seam[{0, i, j}] = static_cast<int>(in.seams.size());
            in.seams.push_back(
                {static_cast<int>(in.seams.size()), part_id(i - 1, j), part_id(i, j)});
        }
    for (int j = 1; j < ny; ++j)
        for (int i = 0; i < nx; ++i) {
            seam[{1, i, j}] = static_cast<int>(in.seams.size());
            in.seams.push_back(
                {static_cast<int>(in.seams.size()), part_id(i, j - 1), part_id(i, j)});
        }
    for (int j = 0; j < ny; ++j)
        for (int i = 0; i < nx; ++i) {
            FlatOutline p;
            p.id = part_id(i, j);
            const Vec2 c00(i * cell, j * cell), c10((i + 1) * cell, j * cell),
                c11((i + 1) * cell, (j + 1) * cell), c01(i * cell, (j + 1) * cell);
            // Each side in counter-clockwise order, generated in a canonical direction (left to
            // right, bottom to top) so both cells of a seam get the same points, reversed as
            // needed.
            struct Side {
                Vec2 a, b;
                bool reversed;
                int seam;
                int neighbor;
            };
            std::vector<Side> sides;
            auto add_side = [&](Vec2 a, Vec2 b, bool rev, std::tuple<int, int, int> key, bool inner,
                                int nb) {
                int id;
                if (inner) {
                    id = seam.at(key);
                } else {
                    id = static_cast<int>(in.seams.size());
                    in.seams.push_back({id, p.id, -1});
                }
                sides.push_back({a, b, rev, id, inner ? nb : -1});
            };
            add_side(c00, c10, false, {1, i, j}, j > 0, j > 0 ? part_id(i, j - 1) : -1);
            add_side(c10, c11, false, {0, i + 1, j}, i + 1 < nx,
                     i + 1 < nx ? part_id(i + 1, j) : -1);
            add_side(c01, c11, true, {1, i, j + 1}, j + 1 < ny,
                     j + 1 < ny ? part_id(i, j + 1) : -1);
            add_side(c00, c01, true, {0, i, j}, i > 0, i > 0 ? part_id(i - 1, j) : -1);
            std::vector<Vec2> loop;
            for (const Side& sd : sides) {
                std::vector<Vec2> pts = edge(sd.a, sd.b, sd.neighbor >= 0);
                if (sd.reversed) std::reverse(pts.begin(), pts.end());
                OutlinePiece pc;
                pc.seam = sd.seam;
                pc.loop = 0;
                pc.begin = static_cast<int>(loop.size());
                pc.count = static_cast<int>(pts.size());
                pc.neighbor = sd.neighbor;
                pc.reversed = sd.reversed;
                p.pieces.push_back(pc);
                loop.insert(loop.end(), pts.begin(), pts.end() - 1);
            }
            p.loops = {loop};
            in.parts.push_back(std::move(p));
        }
    return in;
}

/// Appends `b` to `a`, renumbering b's parts and seams after a's.
inline void append_input(LayoutInput& a, const LayoutInput& b) {
    int part_base = 0;
    for (const FlatOutline& p : a.parts) part_base = std::max(part_base, p.id + 1);
    const int seam_base = static_cast<int>(a.seams.size());
    for (LayoutSeam s : b.seams) {
        s.id += seam_base;
        s.part_a += part_base;
        if (s.part_b >= 0) s.part_b += part_base;
        a.seams.push_back(s);
    }
    for (FlatOutline p : b.parts) {
        p.id += part_base;
        for (OutlinePiece& pc : p.pieces) {
            if (pc.seam >= 0) pc.seam += seam_base;
            if (pc.neighbor >= 0) pc.neighbor += part_base;
        }
        a.parts.push_back(std::move(p));
    }
}

/// The regular icosahedron of circumradius r: 20 triangles, 30 seams.
inline LayoutInput icosahedron_net(double r = 1.0) {
    const double t = (1.0 + std::sqrt(5.0)) / 2.0;
    std::vector<Vec3> V = {{-1, t, 0}, {1, t, 0}, {-1, -t, 0}, {1, -t, 0},
                           {0, -1, t}, {0, 1, t}, {0, -1, -t}, {0, 1, -t},
                           {t, 0, -1}, {t, 0, 1}, {-t, 0, -1}, {-t, 0, 1}};
    for (Vec3& v : V) v = v.normalized() * r;
    const std::vector<std::vector<int>> F = {
        {0, 11, 5},  {0, 5, 1},  {0, 1, 7},  {0, 7, 10}, {0, 10, 11}, {1, 5, 9}, {5, 11, 4},
        {11, 10, 2}, {10, 7, 6}, {7, 1, 8},  {3, 9, 4},  {3, 4, 2},   {3, 2, 6}, {3, 6, 8},
        {3, 8, 9},   {4, 9, 5},  {2, 4, 11}, {6, 2, 10}, {8, 6, 7},   {9, 8, 1}};
    return polyhedron_net(V, F);
}

/// A lamp: a cylinder (radius r1, height hc; part 0, cut open) standing on a disc (part 2),
/// topped by a cone frustum (radius r1 to r2 over height hf; part 1, an annulus sector, cut
/// open) closed by a smaller disc (part 3). Every ring is sampled at n segments of equal chord,
/// so both printed edges of each seam have exactly the same length. Seams: 0 cylinder–bottom
/// disc, 1 cylinder–frustum, 2 frustum–top disc.
inline LayoutInput lamp_kit(double r1 = 0.5, double r2 = 0.3, double hc = 1.0, double hf = 0.6,
                            int n = 64) {
    const double pi = std::numbers::pi;
    const double P1 = 2 * pi * r1, P2 = 2 * pi * r2;
    LayoutInput in;
    in.seams = {{0, 0, 2}, {1, 0, 1}, {2, 1, 3}};
    // Cylinder: bottom edge left to right (seam 0), right cut, top edge right to left (seam 1),
    // left cut.
    {
        FlatOutline c;
        c.id = 0;
        std::vector<Vec2> loop;
        for (int k = 0; k <= n; ++k) loop.emplace_back(P1 * k / n, 0.0);
        for (int k = 0; k <= n; ++k) loop.emplace_back(P1 - P1 * k / n, hc);
        c.loops = {loop};
        c.pieces.push_back({.seam = 0, .loop = 0, .begin = 0, .count = n + 1, .neighbor = 2});
        c.pieces.push_back(
            {.seam = -1, .loop = 0, .begin = n, .count = 2, .neighbor = 0, .cut_twin = 3});
        c.pieces.push_back({.seam = 1, .loop = 0, .begin = n + 1, .count = n + 1, .neighbor = 1});
        c.pieces.push_back(
            {.seam = -1, .loop = 0, .begin = 2 * n + 1, .count = 2, .neighbor = 0, .cut_twin = 1});
        in.parts.push_back(c);
    }
    // Frustum: slant s, apex distances rho1 > rho2, sector angle by equal chords P/n.
    {
        const double s = std::hypot(hf, r1 - r2);
        const double rho1 = r1 * s / (r1 - r2), rho2 = r2 * s / (r1 - r2);
        const double delta = 2.0 * std::asin((P1 / n) / (2.0 * rho1));
        const double theta0 = pi / 2 - n * delta / 2;
        FlatOutline f;
        f.id = 1;
        std::vector<Vec2> loop;
        // Outer arc counter-clockwise (seam 1), cut, inner arc clockwise (seam 2), cut.
        for (int k = 0; k <= n; ++k) {
            const double a = theta0 + k * delta;
            loop.emplace_back(rho1 * std::cos(a), rho1 * std::sin(a));
        }
        for (int k = n; k >= 0; --k) {
            const double a = theta0 + k * delta;
            loop.emplace_back(rho2 * std::cos(a), rho2 * std::sin(a));
        }
        f.loops = {loop};
        f.pieces.push_back(
            {.seam = 1, .loop = 0, .begin = 0, .count = n + 1, .neighbor = 0, .reversed = true});
        f.pieces.push_back(
            {.seam = -1, .loop = 0, .begin = n, .count = 2, .neighbor = 1, .cut_twin = 3});
        f.pieces.push_back({.seam = 2, .loop = 0, .begin = n + 1, .count = n + 1, .neighbor = 3});
        f.pieces.push_back(
            {.seam = -1, .loop = 0, .begin = 2 * n + 1, .count = 2, .neighbor = 1, .cut_twin = 1});
        in.parts.push_back(f);
    }
    // Discs: regular n-gons with side P/n.
    for (int d = 0; d < 2; ++d) {
        const double P = d == 0 ? P1 : P2;
        const double R = (P / n) / (2.0 * std::sin(pi / n));
        FlatOutline disc;
        disc.id = 2 + d;
        std::vector<Vec2> poly;
        for (int k = 0; k < n; ++k) {
            const double a = 2.0 * pi * k / n;
            poly.emplace_back(R * std::cos(a), R * std::sin(a));
        }
        disc.loops = {poly};
        disc.pieces.push_back({.seam = d == 0 ? 0 : 2,
                               .loop = 0,
                               .begin = 0,
                               .count = n + 1,
                               .neighbor = d == 0 ? 0 : 1,
                               .reversed = true});
        in.parts.push_back(disc);
    }
    return in;
}

}  // namespace papercraft::test
