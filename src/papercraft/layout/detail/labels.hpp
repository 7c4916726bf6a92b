#pragma once
/// Label placement inside one placed part (paper §6: the part number inside the part, the
/// neighbour's number along each edge). Coordinates: page millimetres, y up; the part lies on
/// the left of its loops.

#include <array>
#include <string>
#include <vector>

#include "papercraft/layout/detail/polygon.hpp"

namespace papercraft::layout_detail {

struct LabelParams {
    double seam_size_mm = 2.8;
    double seam_min_mm = 1.6;
    double part_max_mm = 12.0;
    double part_min_mm = 2.4;
    double gap_mm = 0.7;        ///< seam label to its edge
    double inset_mm = 0.3;      ///< any label to the cut line
    double clearance_mm = 0.1;  ///< between two labels
};

/// A text box: reading direction `dir` (unit), centre, font size, width and height with padding.
struct TextBox {
    std::string text;
    Vec2 center = Vec2::Zero();
    Vec2 dir = Vec2(1, 0);
    double size_mm = 0.0;
    double width = 0.0, height = 0.0;
    std::array<Vec2, 4> corners() const;
};

/// Width and height (mm, with padding) of `text` at font size `size`.
Vec2 text_box_size(const std::string& text, double size);

/// An edge to label: its points (loop direction) and the text variants to try, preferred first.
struct EdgeLabelRequest {
    std::vector<Vec2> points;
    std::vector<std::string> texts;
};

struct PartLabels {
    bool has_part_label = false;
    TextBox part_label;
    /// The assembly step, on a second line under the part number at about half its size.
    bool has_step_label = false;
    TextBox step_label;
    /// One per request, in request order; size_mm 0 when no place was found.
    std::vector<TextBox> edge_labels;
    int shrunk = 0;  ///< placed smaller than nominal or with a later (shorter) text variant
};

/// Places the part number (horizontal, at the pole of inaccessibility, as large as fits up to
/// part_max_mm while leaving a band for the seam labels) with `step` (may be empty) on a line
/// under it — dropped, and counted in `shrunk`, only when the part has no room for both — and
/// then one label per edge, just
/// inside the edge and along it, readable (never upside down), tried at several positions along
/// the edge and sizes down to seam_min_mm; labels stay `inset_mm` inside the part and never
/// overlap each other.
PartLabels place_labels(const Loops& part, const std::string& number, const std::string& step,
                        const std::vector<EdgeLabelRequest>& edges, const LabelParams& params);

}  // namespace papercraft::layout_detail
