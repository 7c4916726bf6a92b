// Label placement. Every test is exact on Clipper's grid: a label must lie inside the part
// shrunk by the inset, and must not meet another label grown by the clearance.
//
// Part number: the pole of inaccessibility is the centre of the largest inscribed circle; the
// number is tried there horizontally at sizes from part_max_mm down by 15 % steps, first inside
// the part shrunk by the band the seam labels need, then (small parts) inside the part shrunk by
// the inset only.
//
// Edge labels: at the arc-length positions 50, 35, 65, 20, 80 % of the edge, the label's box is
// laid along the chord of the edge under it, lifted off the edge by the gap plus however far the
// edge bulges into the part under the box. Each text variant at the nominal size, then 80 % and
// 65 % and the minimum, is tried at each position before the next size.
#include "papercraft/layout/detail/labels.hpp"

#include <algorithm>
#include <cmath>

#include "papercraft/layout/text_metrics.hpp"

namespace papercraft::layout_detail {

namespace {

Loop box_loop(const TextBox& b) {
    const std::array<Vec2, 4> c = b.corners();
    return Loop(c.begin(), c.end());
}

// Point at arc length s along the polyline (clamped), with cumulative lengths `cum`.
Vec2 point_at(const std::vector<Vec2>& pts, const std::vector<double>& cum, double s) {
    s = std::clamp(s, 0.0, cum.back());
    const auto it = std::upper_bound(cum.begin(), cum.end(), s);
    size_t k = static_cast<size_t>(std::max<long>(1, it - cum.begin())) - 1;
    if (k + 1 >= pts.size()) return pts.back();
    const double seg = cum[k + 1] - cum[k];
    const double t = seg > 0.0 ? (s - cum[k]) / seg : 0.0;
    return pts[k] + t * (pts[k + 1] - pts[k]);
}

}  // namespace

std::array<Vec2, 4> TextBox::corners() const {
    const Vec2 u = dir * (width / 2.0);
    const Vec2 v = Vec2(-dir.y(), dir.x()) * (height / 2.0);
    return {center - u - v, center + u - v, center + u + v, center - u + v};
}

Vec2 text_box_size(const std::string& text, double size) {
    return {(text_width_em(text) + 2.0 * kLabelPadEm) * size,
            (kTextTopEm + kTextBottomEm + 2.0 * kLabelPadEm) * size};
}

PartLabels place_labels(const Loops& part, const std::string& number, const std::string& step,
                        const std::vector<EdgeLabelRequest>& edges, const LabelParams& p) {
    const Region inner(offset(part, -p.inset_mm));
    const double band = p.gap_mm + text_box_size("0", p.seam_size_mm).y() + p.inset_mm;
    const Pole pole = pole_of_inaccessibility(part, 0.1);
    const Region banded(offset(part, -band));

    std::vector<double> part_sizes;
    for (double s = p.part_max_mm; s > p.part_min_mm; s *= 0.85) part_sizes.push_back(s);
    part_sizes.push_back(p.part_min_mm);
    std::vector<double> seam_sizes = {p.seam_size_mm, 0.8 * p.seam_size_mm, 0.65 * p.seam_size_mm};
    seam_sizes.erase(std::remove_if(seam_sizes.begin(), seam_sizes.end(),
                                    [&](double s) { return s <= p.seam_min_mm; }),
                     seam_sizes.end());
    seam_sizes.push_back(p.seam_min_mm);
    const double fractions[] = {0.5, 0.35, 0.65, 0.2, 0.8};

    // The part number at `size`, and the step line under it (y up) when `with_step`; the pair
    // is centred on the pole.
    auto number_boxes = [&](double size, bool with_step) {
        std::vector<TextBox> boxes(1);
        TextBox& b = boxes[0];
        b.text = number;
        b.size_mm = size;
        const Vec2 wh = text_box_size(number, size);
        b.width = wh.x();
        b.height = wh.y();
        b.center = pole.center;
        if (with_step) {
            TextBox s;
            s.text = step;
            s.size_mm = std::max(0.45 * size, p.seam_min_mm);
            const Vec2 sh = text_box_size(step, s.size_mm);
            s.width = sh.x();
            s.height = sh.y();
            const double h = b.height + s.height;
            b.center = pole.center + Vec2(0.0, h / 2.0 - b.height / 2.0);
            s.center = pole.center - Vec2(0.0, h / 2.0 - s.height / 2.0);
            boxes.push_back(s);
        }
        return boxes;
    };

    // One attempt with the part number no larger than part_sizes[first].
    auto attempt = [&](size_t first) {
        PartLabels out;
        out.edge_labels.resize(edges.size());
        Region taken;
        // Passes: with the step line inside the band, then inside the inset only; then the
        // number alone (no room for the step) the same two ways.
        const int passes = step.empty() ? 2 : 4;
        for (int pass = 0; pass < passes && !out.has_part_label; ++pass) {
            const bool with_step = !step.empty() && pass < 2;
            const Region& room = pass % 2 == 0 ? banded : inner;
            for (size_t k = first; k < part_sizes.size(); ++k) {
                const std::vector<TextBox> boxes = number_boxes(part_sizes[k], with_step);
                bool fits = true;
                for (const TextBox& b : boxes)
                    fits = fits && room.area_outside({box_loop(b)}) <= 0.0;
                if (!fits) continue;
                out.part_label = boxes[0];
                out.has_part_label = true;
                taken.add({box_loop(boxes[0])});
                if (boxes.size() > 1) {
                    out.step_label = boxes[1];
                    out.has_step_label = true;
                    taken.add({box_loop(boxes[1])});
                } else if (!step.empty()) {
                    ++out.shrunk;
                }
                break;
            }
        }
        auto free = [&](const TextBox& b) {
            const Loop loop = box_loop(b);
            if (inner.area_outside({loop}) > 0.0) return false;
            if (taken.intersection_area(offset({loop}, p.clearance_mm)) > 0.0) return false;
            return true;
        };
        for (size_t e = 0; e < edges.size(); ++e) {
            const std::vector<Vec2>& pts = edges[e].points;
            if (pts.size() < 2) continue;
            std::vector<double> cum(pts.size(), 0.0);
            for (size_t k = 1; k < pts.size(); ++k)
                cum[k] = cum[k - 1] + (pts[k] - pts[k - 1]).norm();
            const double total = cum.back();
            bool done = false;
            for (size_t ti = 0; ti < edges[e].texts.size() && !done; ++ti) {
                const std::string& text = edges[e].texts[ti];
                for (size_t si = 0; si < seam_sizes.size() && !done; ++si) {
                    const Vec2 wh = text_box_size(text, seam_sizes[si]);
                    if (wh.x() > total) continue;
                    for (double f : fractions) {
                        const double s0 = std::clamp(f * total - wh.x() / 2.0, 0.0, total - wh.x());
                        const double s1 = s0 + wh.x();
                        const Vec2 a = point_at(pts, cum, s0), b = point_at(pts, cum, s1);
                        if ((b - a).norm() < 1e-9) continue;
                        const Vec2 d = (b - a).normalized();
                        const Vec2 nu(-d.y(), d.x());  // into the part
                        const Vec2 q = (a + b) / 2.0;
                        double lift = 0.0;
                        for (size_t k = 0; k < pts.size(); ++k)
                            if (cum[k] > s0 && cum[k] < s1)
                                lift = std::max(lift, (pts[k] - q).dot(nu));
                        TextBox box;
                        box.text = text;
                        box.size_mm = seam_sizes[si];
                        box.width = wh.x();
                        box.height = wh.y();
                        box.center = q + nu * (lift + p.gap_mm + wh.y() / 2.0);
                        // Readable: never right to left; vertical text reads upwards.
                        // (Within 3° of vertical counts as vertical.)
                        box.dir = (d.x() < -0.05 || (std::abs(d.x()) <= 0.05 && d.y() < 0))
                                      ? Vec2(-d)
                                      : d;
                        if (!free(box)) continue;
                        taken.add({box_loop(box)});
                        out.edge_labels[e] = box;
                        if (ti > 0 || si > 0) ++out.shrunk;
                        done = true;
                        break;
                    }
                }
            }
        }
        return out;
    };
    auto placed = [](const PartLabels& l) {
        int n = l.has_part_label ? 1 : 0;
        for (const TextBox& b : l.edge_labels) n += b.size_mm > 0.0;
        return n;
    };

    // The largest part number that leaves room for every edge label; else the attempt placing
    // the most labels (the larger number on ties).
    PartLabels best = attempt(0);
    PartLabels last = best;
    const int all = static_cast<int>(edges.size()) + 1;
    size_t first = 0;
    while (placed(last) < all && last.has_part_label) {
        // Restart just below the size the number got last time.
        while (first < part_sizes.size() && part_sizes[first] >= last.part_label.size_mm) ++first;
        if (first >= part_sizes.size()) break;
        last = attempt(first);
        if (placed(last) > placed(best)) best = last;
    }
    return best;
}

}  // namespace papercraft::layout_detail
