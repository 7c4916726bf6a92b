#include "papercraft/render/canvas.hpp"

#include <algorithm>

#include "papercraft/core/error.hpp"

namespace papercraft {

int RecordingCanvas::Page::count(Layer layer) const {
    return static_cast<int>(std::count_if(polylines.begin(), polylines.end(),
                                          [&](const Polyline& p) { return p.layer == layer; }));
}

void RecordingCanvas::begin_page(double width_mm, double height_mm) {
    PAPERCRAFT_ASSERT(!open, "begin_page inside a page");
    pages.push_back({width_mm, height_mm, {}, {}, {}});
    open = true;
}

void RecordingCanvas::polyline(Layer layer, const std::vector<Vec2>& points, bool closed,
                               const Pen& pen) {
    PAPERCRAFT_ASSERT(open, "drawing outside a page");
    pages.back().polylines.push_back({layer, points, closed, pen});
}

void RecordingCanvas::fill(Layer layer, const std::vector<std::vector<Vec2>>& loops,
                           const Rgb& color) {
    PAPERCRAFT_ASSERT(open, "drawing outside a page");
    pages.back().fills.push_back({layer, loops, color});
}

void RecordingCanvas::text(Layer layer, const std::string& utf8, const Vec2& center, double angle,
                           double size_mm, const Rgb&) {
    PAPERCRAFT_ASSERT(open, "drawing outside a page");
    pages.back().texts.push_back({layer, utf8, center, angle, size_mm});
}

void RecordingCanvas::end_page() {
    PAPERCRAFT_ASSERT(open, "end_page outside a page");
    open = false;
}

}  // namespace papercraft
