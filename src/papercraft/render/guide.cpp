// The assembly guide page: previews of the paper model, the facts, the gluing order.
//
// The preview is drawn with the page writer's own primitives (filled triangles on the Canvas,
// between begin_image() and end_image()), so it is countable in tests and pixels in the PNG
// and, at kImageDpi, in the PDF, with no second graphics library: Cairo (already the page
// writer, confined to render/) has no depth buffer, so the triangles are drawn back to front (painter's algorithm) after culling those facing
// away. The paper model is a closed or nearly closed surface of small, similar triangles, for
// which sorting by centroid depth is right except where triangles cross or nearly touch at a
// steep angle — invisible at preview size. A proper offscreen renderer (OSMesa/EGL) would add a
// GL dependency and a context that is not guaranteed on a headless build machine, for a picture
// that is the size of a thumbnail. Shading is Lambert's cosine law with one light from above
// the camera's left shoulder plus an ambient term, per triangle (flat shading shows the facets
// of the paper, which is what the builder will hold). Each triangle is filled grown by 0.06 mm
// (grow()), so that anti-aliasing leaves no light hairlines between triangles; until issue 9
// it was filled and stroked in its own colour 0.12 mm wide, which looks the same and cost
// Cairo twice the work (a stroke per triangle, and 70 % more PDF content).
// Before any of this the model is clustered to about a millimetre on the page (cluster()): the
// paper model has up to a million triangles. Until session 7 each triangle was a vector path in
// the PDF, and Cairo's PDF surface pays per path: bunny.obj's render stage took 0.43 s with the
// PDF, 0.20 s with the previews as images (PDF 1.12 → 0.62 MB), and looks the same printed.
//
// A coarse item and depth buffer (per cell the nearest triangle and its depth) serves twice.
// Seams — the part boundaries, drawn dark over the triangles — are shown where they are not
// behind the surface. Part numbers: each part's visible cells; the number goes on the cell
// farthest from the part's visible border (a city-block distance transform), if the part shows
// at least kMinCells cells and the number does not overlap one already written.
#include "papercraft/render/guide.hpp"

#include <algorithm>
#include <array>
#include <cmath>
#include <cstdio>
#include <map>
#include <numbers>
#include <unordered_map>
#include <unordered_set>

#include "papercraft/core/error.hpp"
#include "papercraft/core/geometry.hpp"
#include "papercraft/layout/text_metrics.hpp"
#include "papercraft/render/write_mesh.hpp"

namespace papercraft {

namespace {

constexpr int kGrid = 120;                    // item-buffer cells across a view
constexpr int kMinCells = 24;                 // visible cells a part needs to get its number
constexpr double kSeamDepthTolerance = 0.03;  // fraction of the model's bounding radius
constexpr double kPreviewCellMm = 0.9;        // vertex clustering cell, page mm at preview scale

struct ArrayHash {
    size_t operator()(const std::array<int, 3>& a) const {
        return (static_cast<size_t>(a[0]) * 73856093u) ^ (static_cast<size_t>(a[1]) * 19349663u) ^
               (static_cast<size_t>(a[2]) * 83492791u);
    }
};

struct Box2 {
    double x0, y0, x1, y1;
    bool overlaps(const Box2& o) const { return x0 < o.x1 && o.x0 < x1 && y0 < o.y1 && o.y0 < y1; }
};

// Text with its left end at x, centred vertically on y (ink of digits and capitals).
void text_left(Canvas& c, const std::string& s, double x, double y, double size, const Rgb& col) {
    const double w = text_width_em(s) * size;
    c.text(Layer::Print, s, Vec2(x + w / 2.0, y), 0.0, size, col);
}

// A font size ≤ size at which s fits `room` mm.
double fit(const std::string& s, double size, double room) {
    return std::min(size, room / std::max(text_width_em(s), 1e-9));
}

std::string percent(double fraction) {
    const double v = 100.0 * fraction;
    char buf[32];
    std::snprintf(buf, sizeof buf, v < 1.0 ? "%.2f" : v < 10.0 ? "%.1f" : "%.0f", v);
    return buf;
}

std::string mm(double v) {
    char buf[32];
    std::snprintf(buf, sizeof buf, std::abs(v - std::round(v)) < 0.05 ? "%.0f" : "%.1f", v);
    return buf;
}

// Vertex clustering (Rossignac–Borrel) per part: vertices of a part in the same cube of side
// `cell` merge into their mean, triangles that collapse or repeat are dropped. The paper model
// has up to ~10⁶ triangles far below a printed dot at preview size; clustering at about a
// millimetre on the page keeps the look and bounds the PDF (every triangle is a vector path).
// Merging only within a part keeps the part boundaries where they are.
struct PreviewMesh {
    TriMesh mesh;
    std::vector<int> face_part;
};

PreviewMesh cluster(const TriMesh& M, const std::vector<int>& face_part, const Vec3& lo,
                    double cell) {
    struct Key {
        int part;
        long x, y, z;
        bool operator==(const Key& o) const {
            return part == o.part && x == o.x && y == o.y && z == o.z;
        }
    };
    struct KeyHash {
        size_t operator()(const Key& k) const {
            size_t h = std::hash<long>()(k.x);
            h = h * 1000003u ^ std::hash<long>()(k.y);
            h = h * 1000003u ^ std::hash<long>()(k.z);
            return h * 1000003u ^ std::hash<int>()(k.part);
        }
    };
    PreviewMesh out;
    std::unordered_map<Key, int, KeyHash> ids;  // looked up only: ids follow first appearance
    std::vector<Vec3> sum;
    std::vector<int> count;
    std::unordered_set<std::array<int, 3>, ArrayHash> seen;
    for (size_t f = 0; f < M.F.size(); ++f) {
        Face nf;
        for (int k = 0; k < 3; ++k) {
            const Vec3& p = M.V[M.F[f][k]];
            const Vec3 q = (p - lo) / cell;
            const Key key{face_part[f], static_cast<long>(std::floor(q.x())),
                          static_cast<long>(std::floor(q.y())),
                          static_cast<long>(std::floor(q.z()))};
            const auto [it, fresh] = ids.emplace(key, static_cast<int>(sum.size()));
            if (fresh) {
                sum.push_back(Vec3::Zero());
                count.push_back(0);
            }
            nf[k] = it->second;
        }
        for (int k = 0; k < 3; ++k) {
            // Each input corner counts once per triangle: the mean leans to where triangles are.
            sum[nf[k]] += M.V[M.F[f][k]];
            ++count[nf[k]];
        }
        if (nf[0] == nf[1] || nf[1] == nf[2] || nf[2] == nf[0]) continue;
        std::array<int, 3> sorted = nf;
        std::sort(sorted.begin(), sorted.end());
        if (!seen.insert(sorted).second) continue;
        out.mesh.F.push_back(nf);
        out.face_part.push_back(face_part[f]);
    }
    out.mesh.V.resize(sum.size());
    for (size_t v = 0; v < sum.size(); ++v) out.mesh.V[v] = sum[v] / count[v];
    return out;
}

// The triangle grown by r on every side: each edge moved out by r, the corners joined by the
// meeting point of the moved edges where the corner is 60° or more (at most 2r from it), else
// by a bevel (2 points). It stays within r of the triangle's round-joined stroke of width 2r.
// A degenerate triangle comes back as it is.
std::vector<Vec2> grow(const std::vector<Vec2>& t, double r) {
    const double area2 = cross2(t[1] - t[0], t[2] - t[0]);
    if (!(std::abs(area2) > 0.0)) return t;
    const double side = area2 > 0.0 ? 1.0 : -1.0;  // outward normal of edge a→b: side·(dy, −dx)
    std::array<Vec2, 3> normal;
    for (int k = 0; k < 3; ++k) {
        const Vec2 e = t[(k + 1) % 3] - t[k];
        const double len = e.norm();
        if (!(len > 0.0)) return t;
        normal[k] = side * Vec2(e.y(), -e.x()) / len;
    }
    std::vector<Vec2> out;
    out.reserve(6);
    for (int k = 0; k < 3; ++k) {
        const Vec2& n1 = normal[(k + 2) % 3];  // edge into corner k
        const Vec2& n2 = normal[k];            // edge out of corner k
        const double c = 1.0 + n1.dot(n2);     // miter length r·sqrt(2 / c)
        if (c >= 0.5) {
            out.push_back(t[k] + r * (n1 + n2) / c);
        } else {
            out.push_back(t[k] + r * n1);
            out.push_back(t[k] + r * n2);
        }
    }
    return out;
}

// One view of the model into the box [x, x + w] × [y, y + h] (page mm). `radius` and `center`
// fix the scale, the same in every view.
void draw_view(Canvas& canvas, const TriMesh& M, const std::vector<int>& face_part,
               const std::vector<std::vector<Vec3>>& seams, const PreviewView& view, double x,
               double y, double w, double h, const Vec3& center, double radius, double outset,
               GuideSummary& sum) {
    const double az = view.azimuth_deg * std::numbers::pi / 180.0;
    const double el = view.elevation_deg * std::numbers::pi / 180.0;
    const Vec3 E(std::cos(el) * std::sin(az), std::sin(el), std::cos(el) * std::cos(az));
    const Vec3 R = Vec3(E.z(), 0.0, -E.x()).normalized();
    const Vec3 U = E.cross(R);
    const Vec3 light = (0.8 * E + 0.5 * U - 0.35 * R).normalized();
    const double s = 0.5 * std::min(w, h) / radius * 0.96;
    const Vec2 mid(x + w / 2.0, y + h / 2.0);
    std::vector<Vec2> P(M.V.size());
    std::vector<double> depth(M.V.size());
    for (size_t v = 0; v < M.V.size(); ++v) {
        const Vec3 q = M.V[v] - center;
        P[v] = mid + s * Vec2(q.dot(R), -q.dot(U));
        depth[v] = q.dot(E);
    }
    // Front-facing triangles, back to front (ties by index: the same order every run).
    std::vector<int> tris;
    std::vector<double> tri_depth(M.F.size());
    std::vector<double> shade(M.F.size());
    for (size_t f = 0; f < M.F.size(); ++f) {
        const Face& F = M.F[f];
        const Vec3 n = (M.V[F[1]] - M.V[F[0]]).cross(M.V[F[2]] - M.V[F[0]]);
        const double len = n.norm();
        if (!(len > 0.0) || n.dot(E) <= 0.0) continue;
        tris.push_back(static_cast<int>(f));
        tri_depth[f] = (depth[F[0]] + depth[F[1]] + depth[F[2]]) / 3.0;
        shade[f] = 0.5 + 0.5 * std::max(0.0, n.dot(light) / len);
    }
    std::stable_sort(tris.begin(), tris.end(),
                     [&](int a, int b) { return tri_depth[a] < tri_depth[b]; });

    const double cell = w / kGrid;
    const int gw = kGrid, gh = std::max(1, static_cast<int>(std::ceil(h / cell)));
    std::vector<int> item(static_cast<size_t>(gw) * gh, -1);
    std::vector<double> zbuf(item.size(), -1e300);  // depth of the nearest surface per cell
    canvas.begin_image(x, y, w, h);
    for (int f : tris) {
        const Face& F = M.F[f];
        const Rgb base = preview_color(face_part[f]);
        const Rgb c{base.r * shade[f], base.g * shade[f], base.b * shade[f]};
        const std::vector<Vec2> tri = {P[F[0]], P[F[1]], P[F[2]]};
        canvas.fill(Layer::Print, {outset > 0.0 ? grow(tri, outset) : tri}, c);
        ++sum.triangles_drawn;
        // Item buffer: cells whose centre the triangle covers.
        const double bx0 = std::min({tri[0].x(), tri[1].x(), tri[2].x()}) - x,
                     bx1 = std::max({tri[0].x(), tri[1].x(), tri[2].x()}) - x,
                     by0 = std::min({tri[0].y(), tri[1].y(), tri[2].y()}) - y,
                     by1 = std::max({tri[0].y(), tri[1].y(), tri[2].y()}) - y;
        const int i0 = std::max(0, static_cast<int>(std::floor(bx0 / cell - 0.5)));
        const int i1 = std::min(gw - 1, static_cast<int>(std::ceil(bx1 / cell - 0.5)));
        const int j0 = std::max(0, static_cast<int>(std::floor(by0 / cell - 0.5)));
        const int j1 = std::min(gh - 1, static_cast<int>(std::ceil(by1 / cell - 0.5)));
        auto side = [](const Vec2& a, const Vec2& b, const Vec2& p) {
            return (b.x() - a.x()) * (p.y() - a.y()) - (b.y() - a.y()) * (p.x() - a.x());
        };
        for (int j = j0; j <= j1; ++j)
            for (int i = i0; i <= i1; ++i) {
                const Vec2 p(x + (i + 0.5) * cell, y + (j + 0.5) * cell);
                const double d0 = side(tri[0], tri[1], p), d1 = side(tri[1], tri[2], p),
                             d2 = side(tri[2], tri[0], p);
                if (!((d0 >= 0 && d1 >= 0 && d2 >= 0) || (d0 <= 0 && d1 <= 0 && d2 <= 0))) continue;
                const double area = d0 + d1 + d2;  // barycentric weights d1, d2, d0 over it
                const double z =
                    area != 0.0 ? (d1 * depth[F[0]] + d2 * depth[F[1]] + d0 * depth[F[2]]) / area
                                : tri_depth[f];
                const size_t cidx = static_cast<size_t>(j) * gw + i;
                if (z >= zbuf[cidx]) {
                    item[cidx] = f;
                    zbuf[cidx] = z;
                }
            }
    }
    canvas.end_image();

    // Seams (the part boundaries), where they are not behind the surface: a segment is drawn
    // when its midpoint is within kSeamDepthTolerance·radius of the nearest surface there (or
    // off the surface, on the silhouette).
    const Pen seam_pen{.width_mm = 0.2, .dash_mm = {}, .color = {0.1, 0.1, 0.1}};
    for (const std::vector<Vec3>& line : seams) {
        std::vector<Vec2> run;
        auto flush = [&]() {
            if (run.size() >= 2) {
                canvas.polyline(Layer::Print, run, false, seam_pen);
                ++sum.seam_lines_drawn;
            }
            run.clear();
        };
        for (size_t k = 1; k < line.size(); ++k) {
            const Vec3 a = line[k - 1] - center, b = line[k] - center;
            const Vec2 pa = mid + s * Vec2(a.dot(R), -a.dot(U)),
                       pb = mid + s * Vec2(b.dot(R), -b.dot(U));
            const Vec2 pm = (pa + pb) / 2.0;
            const double zm = (a + b).dot(E) / 2.0;
            const int i = static_cast<int>(std::floor((pm.x() - x) / cell));
            const int j = static_cast<int>(std::floor((pm.y() - y) / cell));
            bool shown = true;
            if (i >= 0 && j >= 0 && i < gw && j < gh) {
                const size_t cidx = static_cast<size_t>(j) * gw + i;
                shown = item[cidx] < 0 || zm >= zbuf[cidx] - kSeamDepthTolerance * radius;
            }
            if (!shown) {
                flush();
                continue;
            }
            if (run.empty()) run.push_back(pa);
            run.push_back(pb);
        }
        flush();
    }

    // Part numbers on the parts.
    std::map<int, int> visible;
    for (int f : item)
        if (f >= 0) ++visible[face_part[f]];
    const double size = std::clamp(h / 22.0, 1.8, 3.2);
    std::vector<Box2> taken;
    for (const auto& [part, count] : visible) {
        if (count < kMinCells) continue;
        // City-block distance of every cell of the part to the nearest cell not of the part
        // (two passes); the number goes where it is largest (first in scan order on ties).
        std::vector<int> dist(item.size(), 0);
        auto own = [&](int i, int j) {
            const int f = item[static_cast<size_t>(j) * gw + i];
            return f >= 0 && face_part[f] == part;
        };
        for (int j = 0; j < gh; ++j)
            for (int i = 0; i < gw; ++i) {
                if (!own(i, j)) continue;
                const int up = j > 0 ? dist[static_cast<size_t>(j - 1) * gw + i] : 0;
                const int left = i > 0 ? dist[static_cast<size_t>(j) * gw + i - 1] : 0;
                dist[static_cast<size_t>(j) * gw + i] = std::min(up, left) + 1;
            }
        int best = -1, best_d = 0;
        for (int j = gh - 1; j >= 0; --j)
            for (int i = gw - 1; i >= 0; --i) {
                int& d = dist[static_cast<size_t>(j) * gw + i];
                if (d == 0) continue;
                const int down = j + 1 < gh ? dist[static_cast<size_t>(j + 1) * gw + i] : 0;
                const int right = i + 1 < gw ? dist[static_cast<size_t>(j) * gw + i + 1] : 0;
                d = std::min(d, std::min(down, right) + 1);
            }
        for (int j = 0; j < gh; ++j)
            for (int i = 0; i < gw; ++i)
                if (dist[static_cast<size_t>(j) * gw + i] > best_d) {
                    best_d = dist[static_cast<size_t>(j) * gw + i];
                    best = j * gw + i;
                }
        if (best < 0) continue;
        const std::string text = std::to_string(part);
        const Vec2 c(x + (best % gw + 0.5) * cell, y + (best / gw + 0.5) * cell);
        const double tw = text_width_em(text) * size, th = (kTextTopEm + 0.1) * size;
        const Box2 b{c.x() - tw / 2.0, c.y() - th / 2.0, c.x() + tw / 2.0, c.y() + th / 2.0};
        if (std::any_of(taken.begin(), taken.end(), [&](const Box2& o) { return o.overlaps(b); }))
            continue;
        taken.push_back(b);
        canvas.text(Layer::Print, text, c, 0.0, size, {0.05, 0.05, 0.05});
        ++sum.numbers_drawn;
    }
    canvas.text(Layer::Print, view.name, Vec2(x + w / 2.0, y + h + 2.0), 0.0, 2.2,
                {0.35, 0.35, 0.35});
}

}  // namespace

std::vector<PreviewView> default_views() {
    return {{"front left", -35.0, 25.0},
            {"front right", 35.0, 25.0},
            {"back left", -145.0, 25.0},
            {"back right", 145.0, 25.0}};
}

Rgb preview_color(int part) {
    const std::array<unsigned char, 3> c = part_color(part);
    return {c[0] / 255.0, c[1] / 255.0, c[2] / 255.0};
}

std::string step_line(const GuideStep& st) {
    std::string s = std::to_string(st.step) + ". part " + std::to_string(st.part);
    if (st.step == 1) {
        s += ": start here";
    } else if (st.starts_piece) {
        s += ": start a new piece";
    } else {
        s += " \u2192 ";
        const size_t shown = std::min<size_t>(st.glue_to.size(), 4);
        for (size_t k = 0; k < shown; ++k) s += (k ? ", " : "") + std::to_string(st.glue_to[k]);
        if (st.glue_to.size() > shown) s += ", +" + std::to_string(st.glue_to.size() - shown);
    }
    if (st.sheet > 0) s += " (sheet " + std::to_string(st.sheet) + ")";
    if (st.ring_cut) s += ", close its cut first";
    if (st.closes) s += ", closes";
    return s;
}

GuideSummary draw_guide(const Guide& g, Canvas& canvas) {
    if (g.face_part.size() != g.model.F.size())
        throw InvalidInputError("guide: face_part has " + std::to_string(g.face_part.size()) +
                                " entries for " + std::to_string(g.model.F.size()) + " faces");
    for (int p : g.face_part)
        if (p < 0) throw InvalidInputError("guide: negative part id");
    if (!(g.outset_mm >= 0.0 && g.outset_mm <= 1.0))
        throw InvalidOptionError("guide: outset_mm must be in [0, 1]");
    GuideSummary sum;
    const double W = g.page_width_mm, H = g.page_height_mm, m = g.margin_mm;
    const double room = W - 2.0 * m;
    const Rgb ink{0.0, 0.0, 0.0}, grey{0.3, 0.3, 0.3};
    canvas.begin_page(W, H);

    double y = m + 3.0;
    const std::string title = "Assembly guide" + (g.title.empty() ? "" : ": " + g.title);
    text_left(canvas, title, m, y, fit(title, 6.0, room), ink);
    y += 7.5;
    std::vector<std::string> facts;
    facts.push_back(std::to_string(g.parts) + " parts on " + std::to_string(g.sheets) +
                    (g.sheets == 1 ? " sheet" : " sheets") + " of " + g.paper_name + " (" +
                    mm(g.page_width_mm) + " \u00D7 " + mm(g.page_height_mm) +
                    " mm), printed at 100 %  \u00B7  longest side of the model " + mm(g.size_mm) +
                    " mm (" + mm(g.scale_mm_per_unit) + " mm per model unit)");
    if (g.rms_error >= 0.0)
        facts.push_back("Shape: within " + percent(g.rms_error) +
                        " % of the original (RMS distance, of the longest side), " +
                        percent(g.max_error) + " % at worst");
    facts.push_back(g.instructions_on_back
                        ? "Cut the solid lines; the numbers are printed on the back of each "
                          "sheet (print long-edge duplex). Fold tabs back on the dashed lines."
                        : "Cut the solid lines, fold the grey tabs back on the dashed lines, "
                          "glue each tab under the edge of the part it names.");
    facts.push_back(
        "Edge labels: \u219212 s34 = glue to part 12 along edge s34 (the same s34 is "
        "printed on both edges). \u21925 c = close part 5 along its cut.");
    facts.push_back(
        "Glue the parts in the order below: each new part joins the parts listed "
        "after the arrow, already built. Every part shows its step under its number.");
    for (const std::string& f : facts) {
        text_left(canvas, f, m, y, fit(f, 2.8, room), ink);
        y += 4.3;
    }
    y += 1.0;

    // Previews, 2 × 2 (or fewer), with one scale for every view.
    if (!g.model.F.empty() && !g.views.empty()) {
        Vec3 lo = g.model.V[g.model.F[0][0]], hi = lo;
        for (const Face& F : g.model.F)
            for (int v : F) {
                lo = lo.cwiseMin(g.model.V[v]);
                hi = hi.cwiseMax(g.model.V[v]);
            }
        const Vec3 center = (lo + hi) / 2.0;
        double radius = 0.0;
        for (const Face& F : g.model.F)
            for (int v : F) radius = std::max(radius, (g.model.V[v] - center).norm());
        radius = std::max(radius, 1e-12);
        const int cols = g.views.size() == 1 ? 1 : 2;
        const int rows = static_cast<int>((g.views.size() + cols - 1) / cols);
        const double gap = 4.0;
        const double cw = (room - (cols - 1) * gap) / cols;
        const double total_h = std::min(0.5 * (H - 2.0 * m), rows * cw * 0.8 + rows * gap);
        const double ch = (total_h - rows * gap) / rows;
        // The views' scale (draw_view), and clustering at kPreviewCellMm on the page.
        const double scale = 0.5 * std::min(cw, ch) / radius * 0.96;
        const PreviewMesh pm = cluster(g.model, g.face_part, lo, kPreviewCellMm / scale);
        sum.preview_triangles = pm.mesh.num_faces();
        for (size_t k = 0; k < g.views.size(); ++k) {
            const int r = static_cast<int>(k) / cols, c = static_cast<int>(k) % cols;
            draw_view(canvas, pm.mesh, pm.face_part, g.seams, g.views[k], m + c * (cw + gap),
                      y + r * (ch + gap), cw, ch, center, radius, g.outset_mm, sum);
        }
        y += total_h + 2.0;
    }

    // The gluing order in columns: the largest font (2.6 mm down to 1.4 mm) at which every
    // step fits; else as many as fit at 1.4 mm and a last line saying where the rest is.
    const std::string head = "Gluing order";
    text_left(canvas, head, m, y + 2.0, 3.6, ink);
    y += 6.0;
    std::vector<std::string> lines;
    for (const GuideStep& st : g.steps) lines.push_back(step_line(st));
    double widest_em = 0.0;
    for (const std::string& l : lines) widest_em = std::max(widest_em, text_width_em(l));
    const double room_h = H - m - y;
    const int n = static_cast<int>(lines.size());
    double size = 0.0;
    int cols = 1, rows = 1;
    for (double s : {2.6, 2.4, 2.2, 2.0, 1.8, 1.6, 1.4}) {
        const double colw = widest_em * s + 4.0;
        cols = std::max(1, static_cast<int>((room + 4.0) / colw));
        rows = std::max(1, static_cast<int>(room_h / (1.45 * s)));
        size = std::min(s, room / std::max(widest_em, 1e-9));
        if (cols * rows >= n) break;
    }
    const int capacity = cols * rows;
    int listed = n;
    if (n > capacity) {
        listed = capacity - 1;
        lines[listed] = "\u2026 steps " + std::to_string(listed + 1) + "\u2013" +
                        std::to_string(n) + ": see report.json (assembly)";
    }
    const double colw = cols > 1 ? (room + 4.0) / cols : room;
    // Column-major: read down the first column, then the next.
    rows = std::max(1, std::min(rows, (std::min(n, capacity) + cols - 1) / cols));
    for (int k = 0; k < std::min(n, capacity); ++k) {
        const int c = k / rows, r = k % rows;
        text_left(canvas, lines[k], m + c * colw, y + (r + 0.5) * 1.45 * size, size,
                  k < listed ? ink : grey);
    }
    sum.steps_listed = listed;
    sum.step_font_mm = size;
    canvas.end_page();
    return sum;
}

}  // namespace papercraft
