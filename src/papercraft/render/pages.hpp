#pragma once
/// Writers of the printable kit (DESIGN §9, §11): `<stem>.pdf` with every page,
/// `<stem>-page-NN.svg` and `<stem>-page-NN.png` per page, and `layout.json`.
///
/// Pages: with instructions on the front, one page per sheet; with instructions on the back,
/// each sheet's front (cut and fold lines only) is followed by its reverse (the numbers,
/// mirrored so that they land behind their parts when printed long-edge duplex). NN counts PDF
/// pages from 01. A page with numbers also carries a one-line legend in the strip the layout
/// kept free at the bottom (LayoutResult::legend_mm). Every writer takes the path to write (the
/// pipeline passes a staging path), writes the same bytes for the same layout, and throws
/// IoError when writing fails.

#include <filesystem>
#include <iosfwd>
#include <nlohmann/json.hpp>
#include <string>
#include <vector>

#include "papercraft/layout/layout.hpp"
#include "papercraft/render/canvas.hpp"
#include "papercraft/render/guide.hpp"

namespace papercraft {

/// How the pages look. Widths and dashes in mm.
struct PageStyle {
    Pen cut{.width_mm = 0.25, .dash_mm = {}, .color = {0.0, 0.0, 0.0}};
    Pen fold{.width_mm = 0.2, .dash_mm = {1.6, 1.0}, .color = {0.3, 0.3, 0.3}};
    Rgb tab_fill{0.88, 0.88, 0.88};  ///< tabs are shaded (front instructions only)
    bool fill_tabs = true;
    Rgb part_number{0.35, 0.35, 0.35};
    Rgb seam_label{0.0, 0.0, 0.0};
    Rgb legend{0.35, 0.35, 0.35};
    double legend_size_mm = 2.2;  ///< largest legend font size (it shrinks to fit the width)
    double png_dpi = 100.0;       ///< PNG previews, (10, 1200]

    /// Throws InvalidOptionError.
    void validate() const;
};

/// `<stem>-page-NN.<ext>` for the 0-based PDF page index.
std::string page_file_name(const std::string& stem, int pdf_page, const std::string& ext);

/// Draws PDF page `pdf_page` (0-based, < pdf_page_count(layout)) onto the canvas, between one
/// begin_page and one end_page.
void draw_page(const LayoutResult& layout, int pdf_page, Canvas& canvas,
               const PageStyle& style = {});

/// All pages in one PDF, after the assembly guide when `guide` is given (followed by a blank
/// page with instructions on the back, so that every sheet's front and back stay one leaf).
/// Throws IoError.
void write_pdf(const std::filesystem::path& path, const LayoutResult& layout,
               const PageStyle& style = {}, const Guide* guide = nullptr);
/// The assembly guide as a PNG at style.png_dpi. Throws IoError.
void write_guide_png(const std::filesystem::path& path, const Guide& guide,
                     const PageStyle& style = {});
/// One page as SVG with groups id="print", id="fold", id="cut" (in that drawing order).
void write_page_svg(std::ostream& out, const LayoutResult& layout, int pdf_page,
                    const PageStyle& style = {});
/// Same, to a file. Throws IoError.
void write_page_svg(const std::filesystem::path& path, const LayoutResult& layout, int pdf_page,
                    const PageStyle& style = {});
/// One page as a PNG preview at style.png_dpi. Throws IoError.
void write_page_png(const std::filesystem::path& path, const LayoutResult& layout, int pdf_page,
                    const PageStyle& style = {});

/// Advance width (mm) of `utf8` in DejaVu Sans at `size_mm` as Cairo measures it, and its ink
/// extent above and below the baseline (mm): what layout/text_metrics must agree with.
struct MeasuredText {
    double advance_mm = 0.0, above_mm = 0.0, below_mm = 0.0;
};
MeasuredText measure_text(const std::string& utf8, double size_mm);

/// layout.json (DESIGN §11): page coordinates in mm, origin top-left, y down.
nlohmann::json layout_to_json(const LayoutResult& layout);
/// Writes layout_to_json() to a file. Throws IoError.
void write_layout_json(const std::filesystem::path& path, const LayoutResult& layout);

}  // namespace papercraft
