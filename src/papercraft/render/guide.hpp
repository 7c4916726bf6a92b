#pragma once
/// The assembly guide (issue 11): the first page of the PDF and `<stem>-guide.png`. It shows the
/// paper model shaded from four sides, one colour per part with the part numbers on it, the
/// gluing order, the scale, the paper, the part and sheet counts and the shape error in one
/// line. Drawn onto any Canvas (Cairo for the PDF and PNG, RecordingCanvas in tests).

#include <string>
#include <vector>

#include "papercraft/core/mesh.hpp"
#include "papercraft/render/canvas.hpp"

namespace papercraft {

/// One step of the gluing order as the guide lists it.
struct GuideStep {
    int step = 0;  ///< 1-based
    int part = -1;
    int sheet = 0;              ///< 1-based sheet the part is printed on; 0: not printed
    std::vector<int> glue_to;   ///< earlier parts it is glued to
    bool starts_piece = false;  ///< the first part of a separate piece of the model
    bool closes = false;        ///< all its neighbours are built: it closes a ring or a gap
    bool ring_cut = false;      ///< the part is cut open: close its own cut (→N c) first
};

/// A view of the preview: the camera direction seen from the model, degrees (y is up).
struct PreviewView {
    std::string name;            ///< caption, e.g. "front left"
    double azimuth_deg = 0.0;    ///< about +y, 0 = looking along −z (from +z)
    double elevation_deg = 0.0;  ///< above the xz-plane, (−90, 90)
};

/// The four default views: front left, front right, back left, back right, from 25° above.
std::vector<PreviewView> default_views();

struct Guide {
    std::string title;                     ///< e.g. the input stem
    TriMesh model;                         ///< the 3D paper model
    std::vector<int> face_part;            ///< per model face: part id, ≥ 0
    std::vector<std::vector<Vec3>> seams;  ///< seam polylines (model units), drawn as part borders
    std::vector<GuideStep> steps;          ///< in gluing order
    std::vector<PreviewView> views = default_views();
    double size_mm = 0.0;  ///< printed longest side
    double scale_mm_per_unit = 0.0;
    std::string paper_name;  ///< e.g. "a4"
    double page_width_mm = 210.0, page_height_mm = 297.0, margin_mm = 10.0;
    int parts = 0;
    int sheets = 0;
    double rms_error = -1.0;  ///< Metro RMS distance, fraction of L; < 0: unknown
    double max_error = -1.0;  ///< Hausdorff distance, fraction of L; < 0: unknown
    bool instructions_on_back = false;
    /// Every preview triangle is filled grown by this (page mm), so that anti-aliasing shows no
    /// seams between triangles; 0 fills the exact triangles. Range [0, 1].
    double outset_mm = 0.06;
};

/// What draw_guide() put on the page, for tests and the report.
struct GuideSummary {
    int steps_listed = 0;       ///< step lines drawn (all unless the page ran out of room)
    int preview_triangles = 0;  ///< triangles of the model after clustering for the preview
    int triangles_drawn = 0;    ///< preview triangles filled, over all views
    int numbers_drawn = 0;      ///< part numbers written on the previews, over all views
    int seam_lines_drawn = 0;   ///< visible seam runs stroked, over all views
    double step_font_mm = 0.0;  ///< font size the step list got
};

/// Draws the guide as one page of the guide's page size. Throws InvalidInputError when
/// face_part does not match the model.
GuideSummary draw_guide(const Guide& guide, Canvas& canvas);

/// The text of one step line, e.g. "5. part 7 → 3, 12 (sheet 2)".
std::string step_line(const GuideStep& step);

/// A part's preview colour: its colour in `<stem>-segments.ply` (write_mesh.hpp part_color).
Rgb preview_color(int part);

}  // namespace papercraft
