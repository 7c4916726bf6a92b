// Page drawing (what goes on which page and layer), the SVG writer (text, written by hand:
// Cairo's SVG surface cannot name groups) and layout.json.
//
// Drawing order on a front: tab shading, fold lines, cut lines, then the numbers. On a back
// page only the numbers, each mirrored in position about the page's vertical centre line (long-
// edge duplex turns the sheet about that line) and turned to read upright.
#include "papercraft/render/pages.hpp"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <fstream>
#include <functional>
#include <numbers>
#include <ostream>
#include <sstream>

#include "papercraft/core/error.hpp"
#include "papercraft/core/geometry.hpp"
#include "papercraft/layout/text_metrics.hpp"

namespace papercraft {

void PageStyle::validate() const {
    if (!(cut.width_mm > 0.0 && fold.width_mm > 0.0))
        throw InvalidOptionError("page style: line widths must be > 0");
    for (double d : fold.dash_mm)
        if (!(d > 0.0)) throw InvalidOptionError("page style: dash lengths must be > 0");
    if (!(png_dpi > 10.0 && png_dpi <= 1200.0))
        throw InvalidOptionError("page style: png_dpi must be in (10, 1200]");
}

std::string page_file_name(const std::string& stem, int pdf_page, const std::string& ext) {
    char num[16];
    std::snprintf(num, sizeof num, "%02d", pdf_page + 1);
    return stem + "-page-" + num + "." + ext;
}

namespace {

// A readable text direction (y down): never right to left; vertical text reads upwards.
double upright(double angle) {
    double c = std::cos(angle), s = std::sin(angle);
    if (c < -0.05 || (std::abs(c) <= 0.05 && s > 0.0)) {  // within 3° of vertical: upwards
        c = -c;
        s = -s;
    }
    return std::atan2(s, c);
}

}  // namespace

namespace {
// Lines are drawn and written with the points Douglas–Peucker keeps within this tolerance, the
// layout.json coordinates' rounding: on the bunny that halves the points (the outlines are
// sampled every 0.25 mm, straight in places), and nothing moves by more than the rounding
// already moves it.
constexpr double kLineToleranceMm = 0.001;
}  // namespace

void draw_page(const LayoutResult& L, int pdf_page, Canvas& canvas, const PageStyle& style) {
    style.validate();
    const bool duplex = L.instructions == InstructionSide::Back;
    PAPERCRAFT_ASSERT(pdf_page >= 0 && pdf_page < pdf_page_count(L), "draw_page: no such page");
    const int sheet = duplex ? pdf_page / 2 : pdf_page;
    const bool back = duplex && pdf_page % 2 == 1;
    const double W = L.page_width_mm;

    canvas.begin_page(L.page_width_mm, L.page_height_mm);
    if (!back) {
        if (style.fill_tabs && !duplex)
            for (const PlacedPart& p : L.parts)
                if (p.page == sheet)
                    for (const Tab& t : p.tabs)
                        canvas.fill(Layer::Print,
                                    {simplify_polyline(t.polygon, kLineToleranceMm, true)},
                                    style.tab_fill);
        for (const PlacedPart& p : L.parts)
            if (p.page == sheet)
                for (const auto& f : p.fold_lines)
                    canvas.polyline(Layer::Fold, simplify_polyline(f, kLineToleranceMm, false),
                                    false, style.fold);
        for (const PlacedPart& p : L.parts)
            if (p.page == sheet)
                for (const auto& c : p.cut_contours)
                    canvas.polyline(Layer::Cut, simplify_polyline(c, kLineToleranceMm, true), true,
                                    style.cut);
    }
    if ((!duplex || back) && L.legend_mm > 0.0) {
        const std::string sheet_name =
            "Sheet " + std::to_string(sheet + 1) + "/" + std::to_string(L.metrics.pages);
        const std::string text =
            (back ? sheet_name + ", back (print long-edge duplex)" : sheet_name) +
            "  \u00B7  \u219212 s34: glue to part 12 along edge s34  \u00B7  \u21925 c: close "
            "part 5 along its cut  \u00B7  " +
            (back ? std::string("tabs: fold back on the dashed lines, glue under the neighbour")
                  : std::string("grey: glue tabs, fold back on the dashed lines, glue under the "
                                "neighbour"));
        const double room = L.page_width_mm - 2.0 * L.margin_mm;
        const double size = std::min(
            {style.legend_size_mm, 0.9 * L.legend_mm, room / std::max(text_width_em(text), 1e-9)});
        canvas.text(Layer::Print, text,
                    Vec2(L.page_width_mm / 2.0, L.page_height_mm - L.margin_mm - L.legend_mm / 2.0),
                    0.0, size, style.legend);
    }
    if (!duplex || back) {
        for (const PlacedPart& p : L.parts) {
            if (p.page != sheet) continue;
            for (const Label& l : p.labels) {
                Vec2 c = l.center;
                double a = l.angle;
                if (back) {
                    c.x() = W - c.x();
                    a = upright(std::numbers::pi - a);
                }
                canvas.text(Layer::Print, l.text, c, a, l.size_mm,
                            l.kind == LabelKind::Seam ? style.seam_label : style.part_number);
            }
        }
    }
    canvas.end_page();
}

// ---------------------------------------------------------------------------------------------
// SVG

namespace {

// Fixed-point with up to 3 decimals, no trailing zeros: the same bytes everywhere.
std::string num(double v) {
    if (std::abs(v) < 5e-4) return "0";
    char buf[32];
    std::snprintf(buf, sizeof buf, "%.3f", v);
    std::string s(buf);
    while (!s.empty() && s.back() == '0') s.pop_back();
    if (!s.empty() && s.back() == '.') s.pop_back();
    return s;
}

std::string color(const Rgb& c) {
    auto byte = [](double x) {
        return static_cast<int>(std::lround(std::clamp(x, 0.0, 1.0) * 255));
    };
    char buf[8];
    std::snprintf(buf, sizeof buf, "#%02x%02x%02x", byte(c.r), byte(c.g), byte(c.b));
    return buf;
}

std::string escape(const std::string& s) {
    std::string out;
    for (char ch : s) {
        switch (ch) {
            case '&':
                out += "&amp;";
                break;
            case '<':
                out += "&lt;";
                break;
            case '>':
                out += "&gt;";
                break;
            case '"':
                out += "&quot;";
                break;
            default:
                out += ch;
        }
    }
    return out;
}

std::string path_data(const std::vector<Vec2>& pts, bool closed) {
    std::string d;
    for (size_t k = 0; k < pts.size(); ++k) {
        d += k ? " L" : "M";
        d += num(pts[k].x());
        d += ' ';
        d += num(pts[k].y());
    }
    if (closed) d += " Z";
    return d;
}

class SvgCanvas : public Canvas {
  public:
    explicit SvgCanvas(std::ostream& out) : out_(out) {}

    void begin_page(double w, double h) override {
        w_ = w;
        h_ = h;
        for (auto& g : groups_) g.clear();
    }
    void polyline(Layer layer, const std::vector<Vec2>& pts, bool closed, const Pen& pen) override {
        if (pts.size() < 2) return;
        std::string& g = groups_[static_cast<int>(layer)];
        g += "<path d=\"" + path_data(pts, closed) + "\" fill=\"none\" stroke=\"" +
             color(pen.color) + "\" stroke-width=\"" + num(pen.width_mm) +
             "\" stroke-linejoin=\"round\"";
        if (!pen.dash_mm.empty()) {
            g += " stroke-dasharray=\"";
            for (size_t k = 0; k < pen.dash_mm.size(); ++k) {
                if (k) g += ' ';
                g += num(pen.dash_mm[k]);
            }
            g += "\"";
        }
        g += "/>\n";
    }
    void fill(Layer layer, const std::vector<std::vector<Vec2>>& loops, const Rgb& c) override {
        std::string d;
        for (const auto& l : loops)
            if (l.size() >= 3) {
                if (!d.empty()) d += ' ';
                d += path_data(l, true);
            }
        if (d.empty()) return;
        groups_[static_cast<int>(layer)] += "<path d=\"" + d + "\" fill=\"" + color(c) +
                                            "\" fill-rule=\"evenodd\" stroke=\"none\"/>\n";
    }
    void text(Layer layer, const std::string& utf8, const Vec2& center, double angle, double size,
              const Rgb& c) override {
        const double deg = angle * 180.0 / std::numbers::pi;
        groups_[static_cast<int>(layer)] +=
            "<text transform=\"translate(" + num(center.x()) + " " + num(center.y()) + ") rotate(" +
            num(deg) + ")\" x=\"0\" y=\"" + num(kBaselineBelowCenterEm * size) +
            "\" font-family=\"DejaVu Sans\" font-size=\"" + num(size) +
            "\" text-anchor=\"middle\" fill=\"" + color(c) + "\">" + escape(utf8) + "</text>\n";
    }
    void end_page() override {
        out_ << "<?xml version=\"1.0\" encoding=\"UTF-8\"?>\n"
             << "<svg xmlns=\"http://www.w3.org/2000/svg\" version=\"1.1\" width=\"" << num(w_)
             << "mm\" height=\"" << num(h_) << "mm\" viewBox=\"0 0 " << num(w_) << " " << num(h_)
             << "\">\n";
        // Drawing order: shading and text under the lines.
        const char* names[] = {"cut", "fold", "print"};
        for (int g : {2, 1, 0}) {
            out_ << "<g id=\"" << names[g] << "\">\n" << groups_[g] << "</g>\n";
        }
        out_ << "</svg>\n";
    }

  private:
    std::ostream& out_;
    double w_ = 0.0, h_ = 0.0;
    std::string groups_[3];
};

void write_file(const std::filesystem::path& path, const std::string& what,
                const std::function<void(std::ostream&)>& writer) {
    std::ofstream out(path, std::ios::binary);
    if (!out) throw IoError("cannot write " + what + " " + path.string());
    writer(out);
    out.flush();
    if (!out) throw IoError("writing " + what + " " + path.string() + " failed");
}

}  // namespace

void write_page_svg(std::ostream& out, const LayoutResult& L, int pdf_page,
                    const PageStyle& style) {
    SvgCanvas canvas(out);
    draw_page(L, pdf_page, canvas, style);
}

void write_page_svg(const std::filesystem::path& path, const LayoutResult& L, int pdf_page,
                    const PageStyle& style) {
    write_file(path, "SVG page", [&](std::ostream& os) { write_page_svg(os, L, pdf_page, style); });
}

// ---------------------------------------------------------------------------------------------
// layout.json

namespace {

double r3(double v) { return std::round(v * 1000.0) / 1000.0; }

nlohmann::json point(const Vec2& p) { return nlohmann::json::array({r3(p.x()), r3(p.y())}); }

nlohmann::json polyline(const std::vector<Vec2>& pts, bool closed) {
    nlohmann::json a = nlohmann::json::array();
    for (const Vec2& p : simplify_polyline(pts, kLineToleranceMm, closed)) a.push_back(point(p));
    return a;
}

nlohmann::json polylines(const std::vector<std::vector<Vec2>>& lines, bool closed) {
    nlohmann::json a = nlohmann::json::array();
    for (const auto& l : lines) a.push_back(polyline(l, closed));
    return a;
}

bool is_scalar_array(const nlohmann::json& j) {
    return j.is_array() &&
           std::all_of(j.begin(), j.end(), [](const auto& e) { return e.is_primitive(); });
}

// JSON with objects and lists of lines indented one space per level, and every point, box
// or polyline on one line: as readable as an indented dump, a third of its size.
void write_json(std::ostream& os, const nlohmann::json& j, int depth) {
    const bool inline_array =
        j.is_array() && (is_scalar_array(j) || std::all_of(j.begin(), j.end(), is_scalar_array));
    if (!j.is_structured() || inline_array || j.empty()) {
        os << j.dump();
        return;
    }
    const std::string pad(depth + 1, ' ');
    os << (j.is_object() ? '{' : '[');
    bool first = true;
    for (auto it = j.begin(); it != j.end(); ++it) {
        os << (first ? "\n" : ",\n") << pad;
        first = false;
        if (j.is_object()) os << nlohmann::json(it.key()).dump() << ": ";
        write_json(os, *it, depth + 1);
    }
    os << '\n' << std::string(depth, ' ') << (j.is_object() ? '}' : ']');
}

}  // namespace

nlohmann::json layout_to_json(const LayoutResult& L) {
    using nlohmann::json;
    const bool duplex = L.instructions == InstructionSide::Back;
    json pages = json::array();
    for (int s = 0; s < L.metrics.pages; ++s) {
        json parts = json::array();
        for (const PlacedPart& p : L.parts) {
            if (p.page != s) continue;
            json tabs = json::array(), labels = json::array();
            for (const Tab& t : p.tabs) tabs.push_back(polyline(t.polygon, true));
            for (const Label& l : p.labels)
                labels.push_back({{"text", l.text},
                                  {"kind", l.kind == LabelKind::Part   ? "part"
                                           : l.kind == LabelKind::Step ? "step"
                                                                       : "seam"},
                                  {"seam", l.seam},
                                  {"box", {r3(l.box[0]), r3(l.box[1]), r3(l.box[2]), r3(l.box[3])}},
                                  {"center", point(l.center)},
                                  {"angle_deg", r3(l.angle * 180.0 / std::numbers::pi)},
                                  {"size_mm", r3(l.size_mm)}});
            parts.push_back({{"id", p.id},
                             {"rotation_deg", r3(p.rotation * 180.0 / std::numbers::pi)},
                             {"outline", polylines(p.loops, true)},
                             {"tabs", tabs},
                             {"labels", labels},
                             {"cut", polylines(p.cut_contours, true)},
                             {"fold", polylines(p.fold_lines, false)}});
        }
        json pdf = duplex ? json::array({2 * s + 1, 2 * s + 2}) : json::array({s + 1});
        pages.push_back({{"index", s + 1}, {"pdf_pages", pdf}, {"parts", parts}});
    }
    json seams = json::array();
    for (const SeamEdges& e : L.seams) {
        json parts = e.part_b >= 0 ? json::array({e.part_a, e.part_b}) : json::array({e.part_a});
        seams.push_back({{"id", e.id},
                         {"parts", parts},
                         {"on_a", polyline(e.on_a, false)},
                         {"on_b", polyline(e.on_b, false)},
                         {"length_mm", {r3(e.length_mm[0]), r3(e.length_mm[1])}},
                         {"tab_part", e.tab_part}});
    }
    json issues = json::array();
    for (const TabIssue& t : L.tab_issues)
        issues.push_back(
            {{"seam", t.seam}, {"part", t.part}, {"dropped", t.dropped}, {"reason", t.reason}});
    const LayoutMetrics& m = L.metrics;
    return {{"version", 1},
            {"paper",
             {{"width_mm", r3(L.page_width_mm)},
              {"height_mm", r3(L.page_height_mm)},
              {"margin_mm", r3(L.margin_mm)}}},
            {"scale_mm_per_unit", L.scale_mm_per_unit},
            {"instructions", duplex ? "back" : "front"},
            {"pages", pages},
            {"seams", seams},
            {"tab_issues", issues},
            {"metrics",
             {{"pages", m.pages},
              {"pdf_pages", pdf_page_count(L)},
              {"overlaps", m.overlaps},
              {"outside_margins", m.outside_margins},
              {"seam_print_mismatch_max", m.seam_print_mismatch_max},
              {"seams_without_tab", m.seams_without_tab},
              {"paper_used", r3(m.paper_used)},
              {"tabs", m.tabs},
              {"tab_pieces", m.tab_pieces},
              {"tabs_shortened", m.tabs_shortened},
              {"tabs_dropped", m.tabs_dropped},
              {"labels_placed", m.labels_placed},
              {"labels_skipped", m.labels_skipped},
              {"edges_without_label", m.edges_without_label},
              {"labels_shrunk", m.labels_shrunk}}}};
}

void write_layout_json(const std::filesystem::path& path, const LayoutResult& L) {
    write_file(path, "layout", [&](std::ostream& os) {
        write_json(os, layout_to_json(L), 0);
        os << '\n';
    });
}

}  // namespace papercraft
