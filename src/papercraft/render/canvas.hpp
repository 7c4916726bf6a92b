#pragma once
/// A drawing surface for kit pages in millimetres (origin top-left, y down): polylines, fills
/// and text on the three layers a cutting machine and a printer need. The PDF/PNG (Cairo) and
/// SVG writers implement it; RecordingCanvas keeps the primitives for tests.

#include <string>
#include <vector>

#include "papercraft/core/mesh.hpp"

namespace papercraft {

/// The layers of a page; the SVG writer emits them as groups id="cut", "fold", "print".
enum class Layer { Cut, Fold, Print };

struct Rgb {
    double r = 0.0, g = 0.0, b = 0.0;  ///< each in [0, 1]
};

/// A stroke: width in mm, dash pattern in mm (empty = solid), colour.
struct Pen {
    double width_mm = 0.25;
    std::vector<double> dash_mm;
    Rgb color;
};

class Canvas {
  public:
    virtual ~Canvas() = default;
    /// Starts a page of the given size.
    virtual void begin_page(double width_mm, double height_mm) = 0;
    /// Strokes a polyline (closed: back to its first point).
    virtual void polyline(Layer layer, const std::vector<Vec2>& points, bool closed,
                          const Pen& pen) = 0;
    /// Fills a region (loops filled even-odd), no stroke.
    virtual void fill(Layer layer, const std::vector<std::vector<Vec2>>& loops,
                      const Rgb& color) = 0;
    /// Draws UTF-8 text in DejaVu Sans, `size_mm` font size, its advance centred on `center`
    /// along the direction `angle` (radians, clockwise) and its baseline
    /// kBaselineBelowCenterEm · size below `center` (so digits' ink is centred there).
    virtual void text(Layer layer, const std::string& utf8, const Vec2& center, double angle,
                      double size_mm, const Rgb& color) = 0;
    /// Ends the page.
    virtual void end_page() = 0;
    /// The fills from here to end_image() lie in the box [x, x + w] × [y, y + h] and make one
    /// picture: a writer may draw them as one image of that box (the PDF writer does, at
    /// kImageDpi) instead of one vector path each. Polylines and text stay vector. Pairs
    /// do not nest.
    virtual void begin_image(double /*x*/, double /*y*/, double /*w*/, double /*h*/) {}
    virtual void end_image() {}
};

/// Resolution of begin_image()'s pictures in the PDF.
inline constexpr double kImageDpi = 200.0;

/// Keeps every primitive, page by page, for tests.
class RecordingCanvas : public Canvas {
  public:
    struct Polyline {
        Layer layer;
        std::vector<Vec2> points;
        bool closed;
        Pen pen;
    };
    struct Fill {
        Layer layer;
        std::vector<std::vector<Vec2>> loops;
        Rgb color;
    };
    struct Text {
        Layer layer;
        std::string text;
        Vec2 center;
        double angle;
        double size_mm;
    };
    struct Page {
        double width_mm = 0.0, height_mm = 0.0;
        std::vector<Polyline> polylines;
        std::vector<Fill> fills;
        std::vector<Text> texts;
        int count(Layer layer) const;  ///< polylines on a layer
    };

    void begin_page(double width_mm, double height_mm) override;
    void polyline(Layer layer, const std::vector<Vec2>& points, bool closed,
                  const Pen& pen) override;
    void fill(Layer layer, const std::vector<std::vector<Vec2>>& loops, const Rgb& color) override;
    void text(Layer layer, const std::string& utf8, const Vec2& center, double angle,
              double size_mm, const Rgb& color) override;
    void end_page() override;

    std::vector<Page> pages;
    bool open = false;  ///< between begin_page and end_page
};

}  // namespace papercraft
