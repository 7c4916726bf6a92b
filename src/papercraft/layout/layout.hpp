#pragma once
/// Stage 5b (DESIGN §9): the printable kit. Glue tabs on one side of every seam between two
/// parts, part numbers and gluing instructions (the neighbour's number and the seam id along
/// every edge, paper §6), and every part with its tabs packed by its true shape, with rotation,
/// onto as few pages as possible at the physical scale.
///
/// Two levels of API: `lay_out()` does everything for the pipeline; `check_layout()` re-measures
/// a result independently (exact polygon tests) for the metrics and the tests. The steps
/// (tabs, labels, packing) are in `layout/detail/` for tests and debugging.
///
/// Coordinates: the input is in model units (y up, outer loops counter-clockwise seen from the
/// printed side). Everything in a `LayoutResult` is in page millimetres, origin at the page's
/// top-left corner, y down (as in PDF viewers, SVG and layout.json); angles are radians,
/// positive clockwise on the page (the sense of SVG/Cairo `rotate`).

#include <array>
#include <string>
#include <vector>

#include "papercraft/core/mesh.hpp"
#include "papercraft/core/progress.hpp"

namespace papercraft {

// ---------------------------------------------------------------------------------------------
// Input: plain value types, filled from UnfoldResult + SeamGraph by layout_input_from()
// (layout/from_unfold.hpp) or by hand in tests.

/// A run of consecutive points of one loop of a flat outline that belongs to one seam or to one
/// copy of a ring cut.
struct OutlinePiece {
    int seam = -1;  ///< seam id (index into LayoutInput::seams); −1 for a ring cut
    int loop = 0;   ///< which loop of the outline
    int begin = 0;  ///< index of the first point in the loop
    int count = 0;  ///< points in the piece, ≥ 2, consecutive modulo the loop size; the
                    ///< last one is the first point of the next piece
    int neighbor =
        -1;  ///< part on the other side; −1 mesh border or free edge; the part itself for a cut
    bool reversed = false;  ///< runs against the seam's own direction
    int cut_twin = -1;      ///< ring cut: index in `pieces` of the other copy of the cut; −1
                        ///< with seam −1: a free edge (cut, glued to nothing: no tab, no label)
};

/// One developed part.
struct FlatOutline {
    int id = -1;  ///< part id: the number printed on the part, ≥ 0, unique
    /// Closed polygons without a repeated last point, in model units: the outer loop first,
    /// counter-clockwise, then the holes, clockwise.
    std::vector<std::vector<Vec2>> loops;
    /// The pieces covering every loop, in loop order.
    std::vector<OutlinePiece> pieces;
    /// Assembly step (1-based), printed as "step N" under the part number; 0 = none.
    int step = 0;
};

/// A seam of the seam graph (only its parts matter here).
struct LayoutSeam {
    int id = -1;      ///< equals its index in LayoutInput::seams
    int part_a = -1;  ///< ≥ 0
    int part_b = -1;  ///< −1: along the mesh border (no tab, no neighbour)
};

/// What the layout needs: the flat parts and the seams between them.
struct LayoutInput {
    std::vector<FlatOutline> parts;
    std::vector<LayoutSeam> seams;
};

// ---------------------------------------------------------------------------------------------
// Options

/// Which side of the sheet carries the numbers (`--instructions`).
enum class InstructionSide {
    Front,  ///< numbers printed inside the parts on the cut side
    Back,   ///< each sheet is followed by its reverse page with the numbers, mirrored for
            ///< long-edge duplex; the front has only cut and fold lines
};

struct LayoutOptions {
    /// Millimetres on paper per model unit: size_mm / L. > 0.
    double scale_mm_per_unit = 1.0;
    /// The printed length of the model's longest side (only used in messages), mm, ≥ 0
    /// (0 = unknown).
    double size_mm = 0.0;
    /// Paper name for messages ("a4", "letter", "210x297").
    std::string paper_name = "a4";
    double page_width_mm = 210.0;   ///< > 0
    double page_height_mm = 297.0;  ///< > 0
    /// Nothing is placed closer than this to a page edge, mm, ≥ 0 and < half the shorter side.
    double margin_mm = 10.0;
    /// Glue tab width (height of its trapezoids), mm, (0, 50].
    double tab_width_mm = 6.0;
    /// Angle between a trapezoid's base and its slanted sides, radians, [π/8, π/2).
    double tab_angle = 0.96;  // 55°
    /// A trapezoid's hinge (a stretch of the seam) stays within this distance of its chord, so it
    /// folds like a straight line, mm, (0, 2].
    double tab_max_sagitta_mm = 0.25;
    /// Clearance between the shapes (part plus tabs) of different parts on a page, mm, [0, 20].
    double gap_mm = 1.0;
    /// Nominal and smallest font size (cap height ≈ 0.73 × size) of the seam labels, mm,
    /// 0 < min ≤ nominal ≤ 20.
    double seam_label_mm = 2.8;
    double seam_label_min_mm = 1.6;
    /// Largest and smallest font size of the part numbers, mm, 0 < min ≤ max ≤ 100.
    double part_label_max_mm = 12.0;
    double part_label_min_mm = 2.4;
    /// Distance between a seam label and its edge, mm, [0, 5].
    double label_gap_mm = 0.7;
    /// Labels keep at least this distance from the cut line, mm, [0, 2].
    double label_inset_mm = 0.3;
    InstructionSide instructions = InstructionSide::Front;
    /// Height of a strip kept free at the bottom of the printable area for the page legend
    /// (sheet number, how to read the labels), mm, [0, 30]; 0 = no legend.
    double legend_mm = 5.0;
    /// Cell size of the packing raster, mm, [0.1, 5]. Smaller packs tighter and slower.
    double pack_resolution_mm = 0.5;
    /// Orientations tried per part: multiples of 360°/rotations, plus the four orientations of
    /// its tightest bounding box. [1, 72].
    int rotations = 8;
    /// Orientations the search for fewer sheets tries besides (multiples of 360°/this), [1, 72].
    int search_rotations = 32;
    /// Tries of each of the two chains of the search for fewer sheets (detail/pack
    /// fewer_sheets); 0 turns it off. ≥ 0.
    int sheet_search_tries = 3000;
    /// Stop after the fit test (tabs built, every part tested against the page): the result
    /// has the status, the message and `too_big`, and no pages. To find the parts to split
    /// before laying a kit out.
    bool fit_test_only = false;
    ProgressCallback progress;

    /// Throws InvalidOptionError naming the field and its range.
    void validate() const;
};

// ---------------------------------------------------------------------------------------------
// Result

enum class LayoutStatus {
    Ok,
    PartTooBig,  ///< a part with its tabs fits no page at this scale, even rotated (exit 4)
};

enum class LabelKind {
    Part,  ///< the part number, inside the part
    Seam,  ///< along an edge: the neighbour's number and the seam id, e.g. "→12 s34"
    Step,  ///< under the part number: its assembly step, e.g. "step 5"
};

/// A text on the page. Its box is the text's cap-height box with a small padding.
struct Label {
    LabelKind kind = LabelKind::Part;
    std::string text;             ///< UTF-8
    int seam = -1;                ///< seam id (seam labels; −1 for a ring cut's)
    Vec2 center;                  ///< page mm
    double angle = 0.0;           ///< text direction, radians clockwise from +x on the page
    double size_mm = 0.0;         ///< font size
    std::array<Vec2, 4> corners;  ///< the rotated box, page mm
    std::array<double, 4> box{};  ///< axis-aligned bounds of `corners`: x0, y0, x1, y1
};

/// One trapezoid of a glue tab strip.
struct Tab {
    int seam = -1;   ///< seam id; −1 for a ring cut
    int piece = -1;  ///< index of the outline piece it is attached to
    /// Closed polygon, page mm, no repeated last point: the hinge points (shared with the part's
    /// outline) followed by the two outer corners.
    std::vector<Vec2> polygon;
    int hinge_points = 0;  ///< the first hinge_points points of `polygon` are the hinge
    bool reduced = false;  ///< narrowed or shortened to avoid an overlap
};

/// A seam edge of a placed part: where it is printed and what happens there.
struct PlacedEdge {
    int seam = -1;      ///< seam id; −1 for a ring cut
    int piece = -1;     ///< index of the outline piece
    int neighbor = -1;  ///< part on the other side (−1: mesh border or free edge; itself: ring cut)
    std::vector<Vec2> points;  ///< page mm, in loop direction
    bool has_tab = false;      ///< a tab strip is attached here (the hinges are fold lines)
};

/// A part placed on a page with its tabs and labels.
struct PlacedPart {
    int id = -1;
    int page = 0;           ///< sheet index, 0-based
    double rotation = 0.0;  ///< radians, clockwise on the page, applied to the flat outline
    /// Loops in page mm: outer first, then holes (same order and points as the input).
    std::vector<std::vector<Vec2>> loops;
    std::vector<Tab> tabs;
    /// The part number first (if placed), then its step (if any and placed), then seam labels.
    std::vector<Label> labels;
    std::vector<PlacedEdge> edges;  ///< one per outline piece, same order
    /// Closed cut contours (page mm): each loop with its tabs' outer edges spliced in.
    std::vector<std::vector<Vec2>> cut_contours;
    /// Fold lines: the hinge runs of the tab strips.
    std::vector<std::vector<Vec2>> fold_lines;
};

/// Both printed edges of one seam.
struct SeamEdges {
    int id = -1;
    int part_a = -1, part_b = -1;
    /// Page mm in the order of each part's loop, the pieces joined (a seam crossing a ring cut
    /// is two pieces on the cut part).
    std::vector<Vec2> on_a, on_b;
    std::array<double, 2> length_mm{};  ///< printed lengths on a and on b (without joins)
    int tab_part = -1;  ///< the part carrying the tab; −1: none (border seam or dropped)
};

/// Why a seam has no tab or a shorter one.
struct TabIssue {
    int seam = -1;  ///< −1 for a ring cut
    int part = -1;  ///< part that would carry it
    bool dropped = false;
    std::string reason;
};

struct LayoutMetrics {
    int pages = 0;            ///< sheets (the PDF has twice as many with instructions on the back)
    int overlaps = 0;         ///< pairs of parts, tabs and labels with a common area (check_layout)
    double paper_used = 0.0;  ///< area of parts and tabs / area of the sheets used, [0, 1]
    int tabs = 0;             ///< tab strips made (one per glued seam or ring cut)
    int tab_pieces = 0;       ///< trapezoids
    int tabs_shortened = 0;   ///< strips with a trapezoid narrowed, shortened or left out
    int tabs_dropped = 0;     ///< glued seams that got no tab at all
    int labels_placed = 0;
    int labels_skipped = 0;   ///< part numbers or seam labels that found no room
    /// Edges to glue (a seam or a ring cut, on one part) none of whose pieces got its label:
    /// what a builder finds unlabelled (labels_skipped also counts a second piece of an edge
    /// whose first one is labelled).
    int edges_without_label = 0;
    int labels_shrunk = 0;    ///< placed below their nominal size or without the seam id
    int outside_margins = 0;  ///< items not inside the printable area (check_layout)
    /// Largest |l_a − l_b| / max(l_a, l_b) of a seam's two printed edges (check_layout).
    double seam_print_mismatch_max = 0.0;
    int seams_without_tab = 0;  ///< seams between two placed parts with no tab (check_layout)
};

struct LayoutResult {
    LayoutStatus status = LayoutStatus::Ok;
    std::string message;  ///< empty when Ok; else what failed and what to change
    double scale_mm_per_unit = 1.0;
    double page_width_mm = 210.0, page_height_mm = 297.0, margin_mm = 10.0;
    double legend_mm = 0.0;  ///< legend strip at the bottom of the printable area
    InstructionSide instructions = InstructionSide::Front;
    std::vector<PlacedPart> parts;  ///< in input order
    std::vector<SeamEdges> seams;   ///< indexed by seam id
    std::vector<TabIssue> tab_issues;
    LayoutMetrics metrics;
    /// With PartTooBig: the ids of the parts that fit the page in no orientation, with their
    /// tabs, ascending.
    std::vector<int> too_big;
    double seconds = 0.0;
};

/// Lays the parts out on pages. Throws InvalidInputError when the input is inconsistent
/// (pieces that do not cover their loops, unknown seams, duplicate part ids) and
/// InvalidOptionError. A part too big for the page is `LayoutStatus::PartTooBig` with a message
/// naming the part, its size and a `--size` / `--paper` that would work.
LayoutResult lay_out(const LayoutInput& input, const LayoutOptions& options);

/// The largest relative difference between a seam's two edges that a kit may have (issue 7's
/// oracle: 0.1 %): check_layout reports a seam printed farther apart, and the pipeline's report
/// says why (`mismatch_cause`).
constexpr double kSeamEdgeTolerance = 1e-3;

/// An independent check of a layout with exact polygon tests (Clipper, 1 µm).
struct LayoutCheck {
    /// Pairs on a page with an intersection of positive area among: two parts, a tab and a
    /// part or another tab, a label and a tab, another part or another label.
    int overlaps = 0;
    int outside_margins = 0;  ///< parts, tabs or labels not inside the printable area (the
                              ///< legend strip excluded)
    int labels_outside = 0;   ///< labels not inside their own part
    /// Largest relative difference between the printed lengths of a seam's two edges, over the
    /// seams between two placed parts, measured on the printed polylines.
    double seam_print_mismatch_max = 0.0;
    int seams_without_tab = 0;          ///< seams between two placed parts whose tab_part is −1
    std::vector<std::string> problems;  ///< one line per finding (at most 50)
};
LayoutCheck check_layout(const LayoutResult& layout);

/// Number of PDF pages: sheets, or twice that with instructions on the back.
int pdf_page_count(const LayoutResult& layout);

}  // namespace papercraft
