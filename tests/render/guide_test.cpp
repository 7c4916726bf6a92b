// The assembly guide on a recording canvas: previews of a generated shape (triangles drawn back
// to front, part numbers on the parts), the step lines, the facts.
#include "papercraft/render/guide.hpp"

#include <gtest/gtest.h>

#include <set>

#include "papercraft/core/error.hpp"
#include "papercraft/core/geometry.hpp"
#include "support/shapes.hpp"

namespace papercraft {
namespace {

// Standing on its bottom disc, y up (the previews' up).
test::Shape standing_cylinder() {
    return test::capped_cylinder(
        1.0, 3.0, {}, {.origin = Vec3(0, 0, 0), .axis = Vec3(0, 1, 0), .reference = Vec3(1, 0, 0)});
}

Guide capped_cylinder_guide() {
    const test::Shape s = standing_cylinder();
    Guide g;
    g.title = "capped cylinder";
    g.model = s.mesh;
    g.face_part = s.face_part;
    g.steps = {{.step = 1, .part = 1, .sheet = 1, .glue_to = {}, .ring_cut = true},
               {.step = 2, .part = 0, .sheet = 1, .glue_to = {1}},
               {.step = 3, .part = 2, .sheet = 2, .glue_to = {1}}};
    g.size_mm = 200.0;
    g.scale_mm_per_unit = 200.0 / 3.0;
    g.paper_name = "A4";
    g.parts = 3;
    g.sheets = 2;
    g.rms_error = 0.0077;
    g.max_error = 0.031;
    return g;
}

bool has_text(const RecordingCanvas::Page& p, const std::string& t) {
    for (const auto& x : p.texts)
        if (x.text == t) return true;
    return false;
}

TEST(Guide, StepLinesSayWhatToGlueToWhat) {
    EXPECT_EQ(step_line({.step = 1, .part = 7, .sheet = 2, .glue_to = {}}),
              "1. part 7: start here (sheet 2)");
    EXPECT_EQ(step_line({.step = 5, .part = 7, .sheet = 2, .glue_to = {3, 12}}),
              "5. part 7 \u2192 3, 12 (sheet 2)");
    EXPECT_EQ(step_line({.step = 9, .part = 4, .glue_to = {1, 2, 3, 5, 6}, .closes = true}),
              "9. part 4 \u2192 1, 2, 3, 5, +1, closes");
    EXPECT_EQ(step_line({.step = 6, .part = 8, .glue_to = {}, .starts_piece = true}),
              "6. part 8: start a new piece");
    EXPECT_EQ(step_line({.step = 1, .part = 1, .sheet = 1, .glue_to = {}, .ring_cut = true}),
              "1. part 1: start here (sheet 1), close its cut first");
}

TEST(Guide, CappedCylinderPageHasPreviewsStepsAndFacts) {
    const Guide g = capped_cylinder_guide();
    RecordingCanvas c;
    const GuideSummary sum = draw_guide(g, c);
    ASSERT_EQ(c.pages.size(), 1u);
    const auto& page = c.pages[0];
    EXPECT_EQ(page.width_mm, 210.0);
    EXPECT_EQ(sum.steps_listed, 3);
    for (const GuideStep& st : g.steps) EXPECT_TRUE(has_text(page, step_line(st))) << st.step;
    EXPECT_TRUE(has_text(page, "Assembly guide: capped cylinder"));
    bool scale = false, error = false;
    for (const auto& t : page.texts) {
        scale = scale || t.text.find("3 parts on 2 sheets of A4") == 0;
        error = error || t.text.find("within 0.77 % of the original") != std::string::npos;
    }
    EXPECT_TRUE(scale);
    EXPECT_TRUE(error);
    // Four views of a closed convex shape: each shows its front-facing triangles, about half of
    // them (a side view sees a little more or less than half of the discs' and the side's).
    const int F = g.model.num_faces();
    // Triangles much larger than the clustering cell: (almost) all kept.
    EXPECT_GE(sum.preview_triangles, F - F / 50);
    EXPECT_LE(sum.preview_triangles, F);
    EXPECT_EQ(static_cast<int>(page.fills.size()), sum.triangles_drawn);
    EXPECT_GT(sum.triangles_drawn, 4 * F / 3);
    EXPECT_LT(sum.triangles_drawn, 4 * 2 * F / 3);
    // Every part's number shows on some view: the side in all four, each disc seen from 25°
    // above or not at all (the bottom disc faces away from every view).
    std::set<std::string> numbers;
    for (const auto& t : page.texts)
        if (t.text == "0" || t.text == "1" || t.text == "2") numbers.insert(t.text);
    EXPECT_TRUE(numbers.count("1"));
    EXPECT_TRUE(numbers.count("2"));   // the top disc, seen from above
    EXPECT_FALSE(numbers.count("0"));  // the bottom disc faces away from every view
    EXPECT_EQ(sum.numbers_drawn, 8);   // side and top in each of the four views
    for (const PreviewView& v : g.views) EXPECT_TRUE(has_text(page, v.name));
}

// Two squares facing the camera (+z), part 0 behind part 1 and overlapping it on the screen:
// painter's order draws part 0's triangles first, and part 1's on top.
TEST(Guide, NearerTrianglesAreDrawnLast) {
    Guide g;
    g.views = {{"front", 0.0, 0.0}};
    auto square = [&](double z, double dx, int part) {
        const int b = g.model.num_vertices();
        for (const Vec2& p : {Vec2(0, 0), Vec2(1, 0), Vec2(1, 1), Vec2(0, 1)})
            g.model.V.push_back(Vec3(p.x() + dx, p.y(), z));
        g.model.F.push_back({b, b + 1, b + 2});
        g.model.F.push_back({b, b + 2, b + 3});
        g.face_part.insert(g.face_part.end(), 2, part);
    };
    square(1.0, 0.5, 1);  // in front, listed first
    square(0.0, 0.0, 0);
    RecordingCanvas c;
    const GuideSummary sum = draw_guide(g, c);
    ASSERT_EQ(sum.triangles_drawn, 4);
    const auto& fills = c.pages[0].fills;
    ASSERT_EQ(fills.size(), 4u);
    // Same shading for all four (same normal): colours tell the parts apart.
    auto same = [](const Rgb& a, const Rgb& b) {
        return std::abs(a.r * b.g - a.g * b.r) < 1e-9 && std::abs(a.g * b.b - a.b * b.g) < 1e-9;
    };
    EXPECT_TRUE(same(fills[0].color, preview_color(0)));
    EXPECT_TRUE(same(fills[1].color, preview_color(0)));
    EXPECT_TRUE(same(fills[2].color, preview_color(1)));
    EXPECT_TRUE(same(fills[3].color, preview_color(1)));
    // The square in front is to the right on the page: its fills have the larger x.
    EXPECT_GT(fills[3].loops[0][0].x() + fills[3].loops[0][1].x() + fills[3].loops[0][2].x(),
              fills[0].loops[0][0].x() + fills[0].loops[0][1].x() + fills[0].loops[0][2].x());
}

// Seams are drawn where they are not behind the surface: a line in front of a square shows, the
// same line behind it does not, one beside it (off the surface) does.
TEST(Guide, SeamsBehindTheSurfaceAreHidden) {
    Guide g;
    g.views = {{"front", 0.0, 0.0}};
    g.model.V = {Vec3(0, 0, 0), Vec3(1, 0, 0), Vec3(1, 1, 0), Vec3(0, 1, 0)};
    g.model.F = {{0, 1, 2}, {0, 2, 3}};
    g.face_part = {0, 0};
    auto seams_drawn = [&](double z, double x) {
        Guide h = g;
        h.seams = {{Vec3(x, 0.2, z), Vec3(x, 0.5, z), Vec3(x, 0.8, z)}};
        RecordingCanvas c;
        const int polylines_before = 0;  // triangles are filled only
        const GuideSummary sum = draw_guide(h, c);
        EXPECT_EQ(static_cast<int>(c.pages[0].polylines.size()),
                  polylines_before + sum.seam_lines_drawn);
        return sum.seam_lines_drawn;
    };
    EXPECT_EQ(seams_drawn(0.0, 0.5), 1);   // on the surface
    EXPECT_EQ(seams_drawn(0.2, 0.5), 1);   // in front
    EXPECT_EQ(seams_drawn(-0.5, 0.5), 0);  // behind
    EXPECT_EQ(seams_drawn(-0.5, 1.3), 1);  // behind the plane but beside the square
}

TEST(Guide, BottomDiscIsHiddenFromViewsAbove) {
    // The bottom disc (part 0) faces −y; every default view is 25° above the horizon, so none of
    // its triangles is drawn and its number is not written.
    const test::Shape s = standing_cylinder();
    Guide g = capped_cylinder_guide();
    Guide only_bottom = g;
    only_bottom.model.F.clear();
    only_bottom.face_part.clear();
    for (int f = 0; f < s.mesh.num_faces(); ++f)
        if (s.face_part[f] == 0) {
            only_bottom.model.F.push_back(s.mesh.F[f]);
            only_bottom.face_part.push_back(0);
        }
    RecordingCanvas c;
    const GuideSummary sum = draw_guide(only_bottom, c);
    EXPECT_EQ(sum.triangles_drawn, 0);
    EXPECT_EQ(sum.numbers_drawn, 0);
    // Seen from below it shows.
    only_bottom.views = {{"below", 0.0, -60.0}};
    RecordingCanvas c2;
    const GuideSummary below = draw_guide(only_bottom, c2);
    EXPECT_GT(below.triangles_drawn, 0);
    EXPECT_EQ(below.numbers_drawn, 1);
}

TEST(Guide, LongStepListsShrinkAndSayWhereTheRestIs) {
    Guide g = capped_cylinder_guide();
    g.steps.clear();
    for (int k = 1; k <= 2000; ++k)
        g.steps.push_back({.step = k, .part = k - 1, .sheet = 1 + k / 50, .glue_to = {k - 2}});
    RecordingCanvas c;
    const GuideSummary sum = draw_guide(g, c);
    EXPECT_LT(sum.steps_listed, 2000);
    EXPECT_GT(sum.steps_listed, 100);
    EXPECT_DOUBLE_EQ(sum.step_font_mm, 1.4);
    bool rest = false;
    for (const auto& t : c.pages[0].texts)
        rest = rest || t.text.find("see report.json") != std::string::npos;
    EXPECT_TRUE(rest);
    // Every text stays on the page.
    for (const auto& t : c.pages[0].texts) {
        EXPECT_GE(t.center.y(), 0.0);
        EXPECT_LE(t.center.y(), g.page_height_mm - g.margin_mm + 1.0) << t.text;
    }
}

TEST(Guide, FineMeshesAreClusteredForThePreview) {
    // A 300 × 300 grid (180 000 triangles) of two parts, seen from the front: clustered to about
    // a millimetre on the page, still covering the same area, both parts numbered.
    const test::Shape s = test::plane_patch(Vec3(0, 0, 0), Vec3(1, 0, 0), Vec3(0, 1, 0), 300, 300);
    Guide g;
    g.views = {{"front", 0.0, 0.0}};
    g.outset_mm = 0.0;  // the exact triangles, to sum their area
    g.model = s.mesh;
    g.face_part.resize(g.model.F.size());
    for (size_t f = 0; f < g.model.F.size(); ++f) {
        const Vec3 c =
            (g.model.V[g.model.F[f][0]] + g.model.V[g.model.F[f][1]] + g.model.V[g.model.F[f][2]]) /
            3.0;
        g.face_part[f] = c.x() < 0.5 ? 0 : 1;
    }
    RecordingCanvas rc;
    const GuideSummary sum = draw_guide(g, rc);
    EXPECT_LT(sum.preview_triangles, 40000);
    EXPECT_GT(sum.preview_triangles, 1000);
    EXPECT_EQ(sum.triangles_drawn, sum.preview_triangles);  // all face the camera
    EXPECT_EQ(sum.numbers_drawn, 2);
    // The filled area is the square's, at the view's scale (clustering moves the border by
    // under a cell).
    double area = 0.0, xmin = 1e9, xmax = -1e9;
    for (const auto& f : rc.pages[0].fills) {
        const auto& t = f.loops[0];
        area += 0.5 * std::abs((t[1] - t[0]).x() * (t[2] - t[0]).y() -
                               (t[1] - t[0]).y() * (t[2] - t[0]).x());
        for (const Vec2& p : t) {
            xmin = std::min(xmin, p.x());
            xmax = std::max(xmax, p.x());
        }
    }
    const double side = xmax - xmin;
    EXPECT_NEAR(area, side * side, 0.03 * side * side);
}

// Each preview triangle is filled grown by outset_mm: the polygon holds the triangle and a band
// of that width along every edge, and no point of it is farther than twice that from a corner.
TEST(Guide, PreviewTrianglesAreGrownByTheOutset) {
    Guide g;
    g.views = {{"front", 0.0, 0.0}};
    g.model.V = {Vec3(0, 0, 0), Vec3(1, 0, 0), Vec3(0.05, 1, 0)};  // one corner under 60°
    g.model.F = {{0, 1, 2}};
    g.face_part = {0};
    Guide exact = g;
    exact.outset_mm = 0.0;
    RecordingCanvas grown_canvas, exact_canvas;
    draw_guide(g, grown_canvas);
    draw_guide(exact, exact_canvas);
    const std::vector<Vec2>& t = exact_canvas.pages.at(0).fills.at(0).loops.at(0);
    const std::vector<Vec2>& p = grown_canvas.pages.at(0).fills.at(0).loops.at(0);
    ASSERT_EQ(t.size(), 3u);
    EXPECT_GE(p.size(), 4u);  // a bevel at the sharp corner
    EXPECT_LE(p.size(), 6u);
    auto area = [](const std::vector<Vec2>& q) {
        double a = 0.0;
        for (size_t k = 0; k < q.size(); ++k) a += cross2(q[k], q[(k + 1) % q.size()]);
        return std::abs(a) / 2.0;
    };
    const double r = g.outset_mm;
    double perimeter = 0.0;
    for (int k = 0; k < 3; ++k) perimeter += (t[(k + 1) % 3] - t[k]).norm();
    EXPECT_GE(area(p), area(t) + r * perimeter - 1e-9);
    EXPECT_LE(area(p), area(t) + r * perimeter + 12.0 * r * r);
    for (const Vec2& q : p) {
        double nearest = 1e300;
        for (const Vec2& c : t) nearest = std::min(nearest, (q - c).norm());
        EXPECT_LE(nearest, 2.0 * r + 1e-9);
    }
}

TEST(Guide, MismatchedPartsAreRejected) {
    Guide g = capped_cylinder_guide();
    g.face_part.pop_back();
    RecordingCanvas c;
    EXPECT_THROW(draw_guide(g, c), InvalidInputError);
}

}  // namespace
}  // namespace papercraft
