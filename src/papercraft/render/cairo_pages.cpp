// The Cairo canvas behind the PDF and PNG writers. Drawing is in millimetres (the context is
// scaled from points or pixels). Text uses the toy API with DejaVu Sans and no hinting, so
// advances scale linearly and match layout/text_metrics.
//
// Determinism: Cairo 1.16 stamps a PDF with the time of writing; setting
// CAIRO_PDF_METADATA_CREATE_DATE to a string that is not a date makes it leave the entry out
// (checked by the determinism test), so the same layout gives the same bytes.
#include <cairo-pdf.h>
#include <cairo.h>

#include <cmath>
#include <memory>

#include "papercraft/core/error.hpp"
#include "papercraft/layout/text_metrics.hpp"
#include "papercraft/render/pages.hpp"

namespace papercraft {

namespace {

constexpr double kPtPerMm = 72.0 / 25.4;

class CairoCanvas : public Canvas {
  public:
    // PDF: every page into one surface. PNG: one page into an image surface.
    enum class Kind { Pdf, Png };

    CairoCanvas(Kind kind, std::filesystem::path path, double dpi)
        : kind_(kind), path_(std::move(path)), dpi_(dpi) {}
    ~CairoCanvas() override { release(); }

    void begin_page(double w, double h) override {
        if (kind_ == Kind::Pdf) {
            if (!surface_) {
                surface_ = cairo_pdf_surface_create(path_.c_str(), w * kPtPerMm, h * kPtPerMm);
                check(cairo_surface_status(surface_));
                cairo_pdf_surface_set_metadata(surface_, CAIRO_PDF_METADATA_CREATE_DATE, "none");
                cairo_pdf_surface_set_metadata(surface_, CAIRO_PDF_METADATA_TITLE,
                                               "papercraft kit");
                cairo_pdf_surface_set_metadata(surface_, CAIRO_PDF_METADATA_CREATOR, "papercraft");
                cr_ = cairo_create(surface_);
            } else {
                cairo_pdf_surface_set_size(surface_, w * kPtPerMm, h * kPtPerMm);
            }
            cairo_save(cr_);
            cairo_scale(cr_, kPtPerMm, kPtPerMm);
        } else {
            const double px = dpi_ / 25.4;
            surface_ =
                cairo_image_surface_create(CAIRO_FORMAT_RGB24, static_cast<int>(std::ceil(w * px)),
                                           static_cast<int>(std::ceil(h * px)));
            check(cairo_surface_status(surface_));
            cr_ = cairo_create(surface_);
            cairo_set_source_rgb(cr_, 1, 1, 1);
            cairo_paint(cr_);
            cairo_save(cr_);
            cairo_scale(cr_, px, px);
        }
        cairo_font_options_t* fo = cairo_font_options_create();
        cairo_font_options_set_hint_style(fo, CAIRO_HINT_STYLE_NONE);
        cairo_font_options_set_hint_metrics(fo, CAIRO_HINT_METRICS_OFF);
        cairo_set_font_options(cr_, fo);
        cairo_font_options_destroy(fo);
        cairo_select_font_face(cr_, "DejaVu Sans", CAIRO_FONT_SLANT_NORMAL,
                               CAIRO_FONT_WEIGHT_NORMAL);
        cairo_set_line_join(cr_, CAIRO_LINE_JOIN_ROUND);
        cairo_set_line_cap(cr_, CAIRO_LINE_CAP_BUTT);
    }

    void polyline(Layer, const std::vector<Vec2>& pts, bool closed, const Pen& pen) override {
        if (pts.size() < 2) return;
        path(cr_, pts, closed);
        cairo_set_source_rgb(cr_, pen.color.r, pen.color.g, pen.color.b);
        cairo_set_line_width(cr_, pen.width_mm);
        cairo_set_dash(cr_, pen.dash_mm.data(), static_cast<int>(pen.dash_mm.size()), 0.0);
        cairo_stroke(cr_);
    }

    void fill(Layer, const std::vector<std::vector<Vec2>>& loops, const Rgb& c) override {
        cairo_t* cr = image_cr_ ? image_cr_ : cr_;
        for (const auto& l : loops)
            if (l.size() >= 3) path(cr, l, true);
        cairo_set_fill_rule(cr, CAIRO_FILL_RULE_EVEN_ODD);
        cairo_set_source_rgb(cr, c.r, c.g, c.b);
        cairo_fill(cr);
    }

    // In the PDF, the picture's fills go to an image of its box, white where nothing is drawn,
    // painted onto the page at end_image(): Cairo's PDF surface spends per path (the assembly
    // guide's ~20 000 preview triangles were most of the render stage). A PNG is pixels anyway.
    void begin_image(double x, double y, double w, double h) override {
        if (kind_ != Kind::Pdf || image_cr_ || !(w > 0.0 && h > 0.0)) return;
        const double px = kImageDpi / 25.4;
        image_ = cairo_image_surface_create(CAIRO_FORMAT_RGB24, static_cast<int>(std::ceil(w * px)),
                                            static_cast<int>(std::ceil(h * px)));
        check(cairo_surface_status(image_));
        image_cr_ = cairo_create(image_);
        cairo_set_source_rgb(image_cr_, 1, 1, 1);
        cairo_paint(image_cr_);
        cairo_scale(image_cr_, px, px);
        cairo_translate(image_cr_, -x, -y);
        image_x_ = x;
        image_y_ = y;
    }

    void end_image() override {
        if (!image_cr_) return;
        check(cairo_status(image_cr_));
        cairo_destroy(image_cr_);
        image_cr_ = nullptr;
        cairo_surface_flush(image_);
        const double px = kImageDpi / 25.4;
        cairo_save(cr_);
        cairo_translate(cr_, image_x_, image_y_);
        cairo_scale(cr_, 1.0 / px, 1.0 / px);
        cairo_set_source_surface(cr_, image_, 0.0, 0.0);
        cairo_paint(cr_);
        cairo_restore(cr_);
        cairo_surface_destroy(image_);
        image_ = nullptr;
    }

    void text(Layer, const std::string& utf8, const Vec2& center, double angle, double size,
              const Rgb& c) override {
        cairo_save(cr_);
        cairo_translate(cr_, center.x(), center.y());
        cairo_rotate(cr_, angle);
        cairo_set_font_size(cr_, size);
        cairo_text_extents_t e;
        cairo_text_extents(cr_, utf8.c_str(), &e);
        cairo_move_to(cr_, -e.x_advance / 2.0, kBaselineBelowCenterEm * size);
        cairo_set_source_rgb(cr_, c.r, c.g, c.b);
        cairo_show_text(cr_, utf8.c_str());
        cairo_restore(cr_);
    }

    void end_page() override {
        cairo_restore(cr_);
        check(cairo_status(cr_));
        if (kind_ == Kind::Pdf) {
            cairo_show_page(cr_);
        } else {
            cairo_surface_flush(surface_);
            check(cairo_surface_write_to_png(surface_, path_.c_str()));
            release();
        }
    }

    // Finishes the PDF (writes it out). Throws IoError.
    void finish() {
        if (!surface_) return;
        cairo_destroy(cr_);
        cr_ = nullptr;
        cairo_surface_finish(surface_);
        const cairo_status_t st = cairo_surface_status(surface_);
        cairo_surface_destroy(surface_);
        surface_ = nullptr;
        check(st);
    }

  private:
    static void path(cairo_t* cr, const std::vector<Vec2>& pts, bool closed) {
        cairo_move_to(cr, pts[0].x(), pts[0].y());
        for (size_t k = 1; k < pts.size(); ++k) cairo_line_to(cr, pts[k].x(), pts[k].y());
        if (closed) cairo_close_path(cr);
    }
    void check(cairo_status_t st) const {
        if (st != CAIRO_STATUS_SUCCESS)
            throw IoError("cannot write " + path_.string() + ": " + cairo_status_to_string(st));
    }
    void release() {
        if (image_cr_) cairo_destroy(image_cr_);
        if (image_) cairo_surface_destroy(image_);
        image_cr_ = nullptr;
        image_ = nullptr;
        if (cr_) cairo_destroy(cr_);
        if (surface_) cairo_surface_destroy(surface_);
        cr_ = nullptr;
        surface_ = nullptr;
    }

    Kind kind_;
    std::filesystem::path path_;
    double dpi_;
    cairo_surface_t* surface_ = nullptr;
    cairo_t* cr_ = nullptr;
    cairo_surface_t* image_ = nullptr;  // begin_image()'s picture, until end_image()
    cairo_t* image_cr_ = nullptr;
    double image_x_ = 0.0, image_y_ = 0.0;
};

}  // namespace

void write_pdf(const std::filesystem::path& path, const LayoutResult& L, const PageStyle& style,
               const Guide* guide) {
    style.validate();
    CairoCanvas canvas(CairoCanvas::Kind::Pdf, path, style.png_dpi);
    const int n = pdf_page_count(L);
    if (guide) {
        draw_guide(*guide, canvas);
        if (L.instructions == InstructionSide::Back) {
            canvas.begin_page(L.page_width_mm, L.page_height_mm);
            canvas.end_page();
        }
    }
    if (n == 0 && !guide) {  // an empty kit still gets a (blank) page, so the file is a valid PDF
        canvas.begin_page(L.page_width_mm, L.page_height_mm);
        canvas.end_page();
    }
    for (int k = 0; k < n; ++k) draw_page(L, k, canvas, style);
    canvas.finish();
}

MeasuredText measure_text(const std::string& utf8, double size_mm) {
    cairo_surface_t* s = cairo_image_surface_create(CAIRO_FORMAT_RGB24, 4, 4);
    cairo_t* cr = cairo_create(s);
    cairo_font_options_t* fo = cairo_font_options_create();
    cairo_font_options_set_hint_style(fo, CAIRO_HINT_STYLE_NONE);
    cairo_font_options_set_hint_metrics(fo, CAIRO_HINT_METRICS_OFF);
    cairo_set_font_options(cr, fo);
    cairo_font_options_destroy(fo);
    cairo_select_font_face(cr, "DejaVu Sans", CAIRO_FONT_SLANT_NORMAL, CAIRO_FONT_WEIGHT_NORMAL);
    cairo_set_font_size(cr, size_mm);
    cairo_text_extents_t e;
    cairo_text_extents(cr, utf8.c_str(), &e);
    cairo_destroy(cr);
    cairo_surface_destroy(s);
    return {e.x_advance, -e.y_bearing, e.height + e.y_bearing};
}

void write_guide_png(const std::filesystem::path& path, const Guide& guide,
                     const PageStyle& style) {
    style.validate();
    CairoCanvas canvas(CairoCanvas::Kind::Png, path, style.png_dpi);
    draw_guide(guide, canvas);
}

void write_page_png(const std::filesystem::path& path, const LayoutResult& L, int pdf_page,
                    const PageStyle& style) {
    CairoCanvas canvas(CairoCanvas::Kind::Png, path, style.png_dpi);
    draw_page(L, pdf_page, canvas, style);
}

}  // namespace papercraft
