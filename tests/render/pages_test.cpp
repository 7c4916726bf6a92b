// Page drawing and writers: primitives on a recording canvas, duplex back pages, the SVG
// groups, byte-identical PDF/SVG for the same layout, layout.json, and write failures.
#include "papercraft/render/pages.hpp"

#include <gtest/gtest.h>

#include <cctype>
#include <chrono>
#include <cmath>
#include <fstream>
#include <sstream>
#include <thread>

#include "papercraft/core/error.hpp"
#include "papercraft/layout/text_metrics.hpp"
#include "support/flat_shapes.hpp"
#include "support/test_paths.hpp"

namespace fs = std::filesystem;

// Fontconfig (under Cairo's toy text API) keeps its configuration allocated until exit;
// LeakSanitizer would fail the asan build on it. Unused in builds without the sanitizer.
extern "C" const char* __lsan_default_suppressions() { return "leak:libfontconfig.so\n"; }

namespace papercraft {
namespace {

std::string read_all(const fs::path& p) {
    std::ifstream in(p, std::ios::binary);
    return std::string(std::istreambuf_iterator<char>(in), {});
}

LayoutResult lay(const LayoutInput& in, double scale,
                 InstructionSide side = InstructionSide::Front) {
    LayoutOptions o;
    o.scale_mm_per_unit = scale;
    o.instructions = side;
    LayoutResult L = lay_out(in, o);
    EXPECT_EQ(L.status, LayoutStatus::Ok) << L.message;
    return L;
}

int count(const std::string& s, const std::string& what) {
    int n = 0;
    for (size_t at = s.find(what); at != std::string::npos; at = s.find(what, at + 1)) ++n;
    return n;
}

TEST(Pages, SquareDrawsOneCutLineAndItsNumber) {
    const LayoutResult L = lay(test::lone_square(), 50.0);
    RecordingCanvas c;
    draw_page(L, 0, c);
    ASSERT_EQ(c.pages.size(), 1u);
    const auto& p = c.pages[0];
    EXPECT_EQ(p.width_mm, 210.0);
    EXPECT_EQ(p.height_mm, 297.0);
    EXPECT_EQ(p.count(Layer::Cut), 1);
    EXPECT_EQ(p.count(Layer::Fold), 0);
    EXPECT_TRUE(p.fills.empty());
    ASSERT_EQ(p.texts.size(), 2u);  // the number and the legend
    EXPECT_EQ(p.texts[0].text.rfind("Sheet 1/1", 0), 0u);
    EXPECT_EQ(p.texts[1].text, "0");
    EXPECT_TRUE(p.polylines[0].closed);
    EXPECT_TRUE(p.polylines[0].pen.dash_mm.empty());
}

TEST(Pages, CubeNetPrimitives) {
    const LayoutResult L = lay(test::cube_net(), 40.0);
    RecordingCanvas c;
    draw_page(L, 0, c);
    const auto& p = c.pages[0];
    EXPECT_EQ(p.count(Layer::Cut), 6);    // one contour per part, tabs spliced in
    EXPECT_EQ(p.count(Layer::Fold), 12);  // one hinge per seam
    EXPECT_EQ(p.fills.size(), 12u);       // tab shading
    for (const auto& pl : p.polylines) {
        if (pl.layer == Layer::Fold) {
            EXPECT_FALSE(pl.closed);
            EXPECT_FALSE(pl.pen.dash_mm.empty());
        } else {
            // Cut contour: the square's 4 corners plus 2 per tab.
            EXPECT_TRUE(pl.closed);
            EXPECT_TRUE(pl.pen.dash_mm.empty());
        }
    }
    int cut_points = 0;
    for (const auto& pl : p.polylines)
        if (pl.layer == Layer::Cut) cut_points += static_cast<int>(pl.points.size());
    EXPECT_EQ(cut_points, 6 * 4 + 12 * 2);
    // The legend, 6 part numbers and 24 seam labels naming every seam twice.
    ASSERT_EQ(p.texts.size(), 31u);
    std::map<std::string, int> seam_ids;
    int numbers = 0;
    for (const auto& t : p.texts) {
        if (t.text.rfind("Sheet", 0) == 0) continue;
        const size_t s = t.text.find(" s");
        if (s == std::string::npos) {
            ++numbers;
            continue;
        }
        seam_ids[t.text.substr(s + 1)]++;
    }
    EXPECT_EQ(numbers, 6);
    EXPECT_EQ(seam_ids.size(), 12u);
    for (const auto& [id, n] : seam_ids) EXPECT_EQ(n, 2) << id;
}

TEST(Pages, LPrismAndCylinderPrimitivesMatchTheLayout) {
    for (const LayoutInput& in : {test::l_prism_net(0.5), test::cut_cylinder()}) {
        const LayoutResult L = lay(in, 30.0);
        RecordingCanvas c;
        for (int k = 0; k < pdf_page_count(L); ++k) draw_page(L, k, c);
        int cuts = 0, folds = 0, fills = 0, texts = 0;
        for (const auto& p : c.pages) {
            cuts += p.count(Layer::Cut);
            folds += p.count(Layer::Fold);
            fills += static_cast<int>(p.fills.size());
            texts += static_cast<int>(p.texts.size());
        }
        int loops = 0, fold_lines = 0;
        for (const PlacedPart& p : L.parts) {
            loops += static_cast<int>(p.loops.size());
            fold_lines += static_cast<int>(p.fold_lines.size());
        }
        EXPECT_EQ(cuts, loops);
        EXPECT_EQ(folds, fold_lines);
        EXPECT_GE(folds, L.metrics.tabs);
        EXPECT_EQ(fills, L.metrics.tab_pieces);
        EXPECT_EQ(texts, L.metrics.labels_placed + L.metrics.pages);  // + one legend per sheet
    }
}

TEST(Pages, InstructionsOnTheBackAreMirroredForLongEdgeDuplex) {
    const LayoutResult L = lay(test::cube_net(), 40.0, InstructionSide::Back);
    ASSERT_EQ(pdf_page_count(L), 2);
    RecordingCanvas c;
    draw_page(L, 0, c);
    draw_page(L, 1, c);
    const auto& front = c.pages[0];
    const auto& back = c.pages[1];
    EXPECT_EQ(front.count(Layer::Cut), 6);
    EXPECT_EQ(front.count(Layer::Fold), 12);
    EXPECT_TRUE(front.texts.empty());
    EXPECT_TRUE(front.fills.empty());
    EXPECT_TRUE(back.polylines.empty());
    ASSERT_EQ(back.texts.size(), 31u);
    EXPECT_NE(back.texts[0].text.find("back"), std::string::npos);
    // Each number lands behind its place on the front: x mirrored about the page's centre.
    size_t k = 1;
    for (const PlacedPart& p : L.parts)
        for (const Label& l : p.labels) {
            const auto& t = back.texts[k++];
            EXPECT_EQ(t.text, l.text);
            EXPECT_NEAR(t.center.x(), 210.0 - l.center.x(), 1e-9);
            EXPECT_NEAR(t.center.y(), l.center.y(), 1e-9);
            // Readable: left to right, or upwards when vertical.
            const double cs = std::cos(t.angle), sn = std::sin(t.angle);
            EXPECT_TRUE(cs > 0.05 || (std::abs(cs) <= 0.05 && sn < 0.0)) << t.text;
        }
}

TEST(Pages, TextMetricsAgreeWithCairo) {
    for (const std::string s : {"0", "7", "123", "\u219212 s34", "\u21925 c", "\u2192108 s2047"}) {
        const MeasuredText m = measure_text(s, 10.0);
        EXPECT_NEAR(text_width_em(s) * 10.0, m.advance_mm, 1e-6) << s;
        EXPECT_LE(m.above_mm, kTextTopEm * 10.0 + 1e-9) << s;
        EXPECT_LE(m.below_mm, kTextBottomEm * 10.0 + 1e-9) << s;
    }
}

TEST(Pages, SvgHasTheNamedGroups) {
    const LayoutResult L = lay(test::cube_net(), 40.0);
    std::ostringstream os;
    write_page_svg(os, L, 0);
    const std::string svg = os.str();
    EXPECT_EQ(svg.rfind("<?xml", 0), 0u);
    EXPECT_NE(svg.find("width=\"210mm\" height=\"297mm\" viewBox=\"0 0 210 297\""),
              std::string::npos);
    const size_t cut = svg.find("<g id=\"cut\">"), fold = svg.find("<g id=\"fold\">"),
                 print = svg.find("<g id=\"print\">");
    ASSERT_NE(cut, std::string::npos);
    ASSERT_NE(fold, std::string::npos);
    ASSERT_NE(print, std::string::npos);
    const std::string cut_group = svg.substr(cut, svg.find("</g>", cut) - cut);
    const std::string fold_group = svg.substr(fold, svg.find("</g>", fold) - fold);
    const std::string print_group = svg.substr(print, svg.find("</g>", print) - print);
    EXPECT_EQ(count(cut_group, "<path"), 6);
    EXPECT_EQ(count(fold_group, "<path"), 12);
    EXPECT_EQ(count(fold_group, "stroke-dasharray"), 12);
    EXPECT_EQ(count(print_group, "<text"), 31);
    EXPECT_EQ(count(print_group, "<path"), 12);
    EXPECT_NE(svg.find("\u2192"), std::string::npos);
}

TEST(Pages, SameLayoutSameBytes) {
    const fs::path dir = test::temp_dir("pages-determinism");
    const LayoutInput in = test::l_prism_net(0.6);
    const LayoutResult a = lay(in, 35.0, InstructionSide::Back);
    write_pdf(dir / "a.pdf", a);
    write_page_svg(dir / "a.svg", a, 0);
    write_layout_json(dir / "a.json", a);
    // A second layout, written later: nothing may depend on the time.
    std::this_thread::sleep_for(std::chrono::milliseconds(1100));
    const LayoutResult b = lay(in, 35.0, InstructionSide::Back);
    write_pdf(dir / "b.pdf", b);
    write_page_svg(dir / "b.svg", b, 0);
    write_layout_json(dir / "b.json", b);
    const std::string pdf = read_all(dir / "a.pdf");
    EXPECT_EQ(pdf.rfind("%PDF-", 0), 0u);
    EXPECT_EQ(pdf, read_all(dir / "b.pdf"));
    EXPECT_EQ(pdf.find("/CreationDate"), std::string::npos);
    EXPECT_EQ(read_all(dir / "a.svg"), read_all(dir / "b.svg"));
    EXPECT_EQ(read_all(dir / "a.json"), read_all(dir / "b.json"));
    EXPECT_EQ(
        count(pdf, "/Type /Page\n") + count(pdf, "/Type /Page\r") + count(pdf, "/Type /Page "),
        pdf_page_count(a));
}

TEST(Pages, GuideIsTheFirstPdfPageAndKeepsDuplexLeavesTogether) {
    const fs::path dir = test::temp_dir("pages-guide");
    Guide g;
    g.model.V = {Vec3(0, 0, 0), Vec3(1, 0, 0), Vec3(0, 1, 0)};
    g.model.F = {{0, 1, 2}};
    g.face_part = {0};
    g.steps = {{.step = 1, .part = 0, .sheet = 1, .glue_to = {}}};
    auto pages = [&](InstructionSide side) {
        const LayoutResult L = lay(test::l_prism_net(0.6), 35.0, side);
        write_pdf(dir / "g.pdf", L, {}, &g);
        const std::string pdf = read_all(dir / "g.pdf");
        return std::pair{
            count(pdf, "/Type /Page\n") + count(pdf, "/Type /Page\r") + count(pdf, "/Type /Page "),
            pdf_page_count(L)};
    };
    const auto [front, front_kit] = pages(InstructionSide::Front);
    EXPECT_EQ(front, 1 + front_kit);
    const auto [back, back_kit] = pages(InstructionSide::Back);
    EXPECT_EQ(back, 2 + back_kit);  // the guide and a blank back, then front/back pairs
    write_guide_png(dir / "g.png", g);
    EXPECT_EQ(read_all(dir / "g.png").substr(1, 3), "PNG");
}

TEST(Pages, GuidePreviewsAreImagesInThePdf) {
    // Each view's triangles go into one image (Cairo's PDF surface pays per path); the kit
    // pages stay vector.
    const fs::path dir = test::temp_dir("pages-guide-images");
    Guide g;
    g.model.V = {Vec3(0, 0, 0), Vec3(1, 0, 0), Vec3(0, 1, 0), Vec3(0, 0, 1)};
    g.model.F = {{0, 2, 1}, {0, 1, 3}, {0, 3, 2}, {1, 2, 3}};
    g.face_part = {0, 0, 1, 1};
    g.steps = {{.step = 1, .part = 0, .sheet = 1, .glue_to = {}},
               {.step = 2, .part = 1, .sheet = 1, .glue_to = {0}}};
    const LayoutResult L = lay(test::l_prism_net(0.6), 35.0);
    write_pdf(dir / "g.pdf", L, {}, &g);
    EXPECT_EQ(count(read_all(dir / "g.pdf"), "/Subtype /Image"), static_cast<int>(g.views.size()));
    write_pdf(dir / "k.pdf", L);
    EXPECT_EQ(count(read_all(dir / "k.pdf"), "/Subtype /Image"), 0);
}

TEST(Pages, PngPreview) {
    const fs::path dir = test::temp_dir("pages-png");
    const LayoutResult L = lay(test::cube_net(), 40.0);
    PageStyle st;
    st.png_dpi = 50;
    write_page_png(dir / "p.png", L, 0, st);
    const std::string png = read_all(dir / "p.png");
    ASSERT_GT(png.size(), 8u);
    EXPECT_EQ(png.substr(1, 3), "PNG");
}

TEST(Pages, LayoutJsonFollowsTheContract) {
    const LayoutInput in = test::cube_net();
    const LayoutResult L = lay(in, 40.0);
    const nlohmann::json j = layout_to_json(L);
    EXPECT_EQ(j["version"], 1);
    EXPECT_EQ(j["paper"]["width_mm"], 210.0);
    EXPECT_EQ(j["paper"]["height_mm"], 297.0);
    EXPECT_EQ(j["paper"]["margin_mm"], 10.0);
    EXPECT_EQ(j["scale_mm_per_unit"], 40.0);
    ASSERT_EQ(j["pages"].size(), 1u);
    EXPECT_EQ(j["pages"][0]["index"], 1);
    ASSERT_EQ(j["pages"][0]["parts"].size(), 6u);
    size_t tabs = 0;
    for (const auto& p : j["pages"][0]["parts"]) {
        EXPECT_EQ(p["outline"].size(), 1u);
        EXPECT_EQ(p["outline"][0].size(), 4u);
        tabs += p["tabs"].size();
        EXPECT_EQ(p["labels"].size(), 5u);
        for (const auto& l : p["labels"]) {
            const auto& b = l["box"];
            EXPECT_LT(b[0].get<double>(), b[2].get<double>());
            EXPECT_LT(b[1].get<double>(), b[3].get<double>());
            EXPECT_GE(b[0].get<double>(), 10.0);
            EXPECT_LE(b[3].get<double>(), 287.0 - 5.0);  // above the legend strip
        }
    }
    EXPECT_EQ(tabs, 12u);
    ASSERT_EQ(j["seams"].size(), 12u);
    for (const auto& s : j["seams"]) {
        EXPECT_EQ(s["parts"].size(), 2u);
        EXPECT_EQ(s["on_a"].size(), 2u);
        EXPECT_EQ(s["on_b"].size(), 2u);
        auto len = [](const nlohmann::json& pl) {
            return std::hypot(pl[1][0].get<double>() - pl[0][0].get<double>(),
                              pl[1][1].get<double>() - pl[0][1].get<double>());
        };
        EXPECT_NEAR(len(s["on_a"]), 40.0, 0.002);
        EXPECT_NEAR(len(s["on_b"]), 40.0, 0.002);
    }
    EXPECT_EQ(j["metrics"]["overlaps"], 0);
}

TEST(Pages, LayoutJsonFileHasOneLinePerPoint) {
    // The file is the document layout_to_json builds, with every point, box and polyline
    // on one line: no line holds a lone coordinate, as an indented dump would.
    const fs::path dir = test::temp_dir("pages-json");
    const LayoutResult L = lay(test::l_prism_net(0.6), 35.0);
    write_layout_json(dir / "layout.json", L);
    const std::string text = read_all(dir / "layout.json");
    EXPECT_EQ(nlohmann::json::parse(text), layout_to_json(L));
    std::istringstream lines(text);
    int n = 0;
    for (std::string line; std::getline(lines, line); ++n) {
        const auto first = line.find_first_not_of(' ');
        ASSERT_NE(first, std::string::npos);
        EXPECT_FALSE(std::isdigit(static_cast<unsigned char>(line[first])) || line[first] == '-')
            << "line " << n << ": " << line;
    }
    EXPECT_GT(n, 10);
}

TEST(Pages, FileNames) {
    EXPECT_EQ(page_file_name("bunny", 0, "svg"), "bunny-page-01.svg");
    EXPECT_EQ(page_file_name("bunny", 11, "png"), "bunny-page-12.png");
}

TEST(Pages, WriteFailureIsIoError) {
    const LayoutResult L = lay(test::cube_net(), 40.0);
    const fs::path missing = test::temp_dir("pages-fail") / "no" / "such" / "dir";
    EXPECT_THROW(write_pdf(missing / "k.pdf", L), IoError);
    EXPECT_THROW(write_page_svg(missing / "k.svg", L, 0), IoError);
    EXPECT_THROW(write_page_png(missing / "k.png", L, 0), IoError);
    EXPECT_THROW(write_layout_json(missing / "layout.json", L), IoError);
}

}  // namespace
}  // namespace papercraft
