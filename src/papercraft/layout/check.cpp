// check_layout(): an independent recount of a layout's overlaps, on the page coordinates the
// writers print, with exact polygon intersections on Clipper's 1 µm grid (an area > 0 counts).
// It trusts nothing the packer or the tab builder decided. Pairs are found by a sweep over the
// items' bounding boxes; each item is a Region (normalised once, its large outlines indexed),
// so a pair costs the edges near where their boxes meet, not the whole outlines.
#include <algorithm>
#include <map>
#include <sstream>

#include "papercraft/layout/detail/polygon.hpp"
#include "papercraft/layout/layout.hpp"

namespace papercraft {

using namespace layout_detail;

namespace {

enum class ItemKind { Part, Tab, Label };

struct Item {
    ItemKind kind;
    int part;   // index in layout.parts
    int index;  // tab or label index
    Region region;
    Box box;
};

std::string describe(const LayoutResult& L, const Item& it) {
    std::ostringstream s;
    const PlacedPart& p = L.parts[it.part];
    switch (it.kind) {
        case ItemKind::Part:
            s << "part " << p.id;
            break;
        case ItemKind::Tab:
            s << "tab " << it.index << " of part " << p.id << " (seam " << p.tabs[it.index].seam
              << ")";
            break;
        case ItemKind::Label:
            s << "label '" << p.labels[it.index].text << "' of part " << p.id;
            break;
    }
    return s.str();
}

}  // namespace

LayoutCheck check_layout(const LayoutResult& L) {
    LayoutCheck out;
    auto problem = [&](const std::string& what) {
        if (out.problems.size() < 50) out.problems.push_back(what);
    };
    int pages = 0;
    for (const PlacedPart& p : L.parts) pages = std::max(pages, p.page + 1);
    const double x0 = L.margin_mm, y0 = L.margin_mm;
    const double x1 = L.page_width_mm - L.margin_mm;
    const double y1 = L.page_height_mm - L.margin_mm - L.legend_mm;
    constexpr double kTol = 1e-6;

    std::vector<size_t> part_item(L.parts.size());  // index in `items` of each part on the page
    for (int page = 0; page < pages; ++page) {
        std::vector<Item> items;
        for (size_t i = 0; i < L.parts.size(); ++i) {
            const PlacedPart& p = L.parts[i];
            if (p.page != page) continue;
            const int pi = static_cast<int>(i);
            part_item[pi] = items.size();
            items.push_back({ItemKind::Part, pi, 0, Region(p.loops), bounds(p.loops)});
            for (size_t t = 0; t < p.tabs.size(); ++t) {
                const Loops r = {p.tabs[t].polygon};
                items.push_back({ItemKind::Tab, pi, static_cast<int>(t), Region(r), bounds(r)});
            }
            for (size_t l = 0; l < p.labels.size(); ++l) {
                const Loops r = {Loop(p.labels[l].corners.begin(), p.labels[l].corners.end())};
                items.push_back({ItemKind::Label, pi, static_cast<int>(l), Region(r), bounds(r)});
            }
        }
        for (const Item& it : items) {
            if (it.box.x0 < x0 - kTol || it.box.y0 < y0 - kTol || it.box.x1 > x1 + kTol ||
                it.box.y1 > y1 + kTol) {
                ++out.outside_margins;
                problem(describe(L, it) + " is outside the printable area of sheet " +
                        std::to_string(page + 1));
            }
            if (it.kind == ItemKind::Label) {
                const Label& label = L.parts[it.part].labels[it.index];
                const double outside = items[part_item[it.part]].region.area_outside(
                    {Loop(label.corners.begin(), label.corners.end())});
                if (outside > 0.0) {
                    ++out.labels_outside;
                    problem(describe(L, it) + " leaves its part");
                }
            }
        }
        // Sort by box for a sweep over x.
        std::vector<size_t> order(items.size());
        for (size_t k = 0; k < order.size(); ++k) order[k] = k;
        std::sort(order.begin(), order.end(), [&](size_t a, size_t b) {
            return items[a].box.x0 != items[b].box.x0 ? items[a].box.x0 < items[b].box.x0 : a < b;
        });
        for (size_t a = 0; a < order.size(); ++a) {
            const Item& A = items[order[a]];
            for (size_t b = a + 1; b < order.size(); ++b) {
                const Item& B = items[order[b]];
                if (B.box.x0 > A.box.x1) break;
                if (!A.box.touches(B.box)) continue;
                const bool same = A.part == B.part;
                // A label belongs inside its own part (checked above), so that pair is not an
                // overlap; everything else is.
                if (same && ((A.kind == ItemKind::Label && B.kind == ItemKind::Part) ||
                             (A.kind == ItemKind::Part && B.kind == ItemKind::Label)))
                    continue;
                const double area = A.region.intersection_area(B.region);
                if (area > 0.0) {
                    ++out.overlaps;
                    std::ostringstream s;
                    s << describe(L, A) << " overlaps " << describe(L, B) << " on sheet "
                      << page + 1 << " (" << area << " mm²)";
                    problem(s.str());
                }
            }
        }
    }
    // Seams: both printed edges measured again from the placed parts' edge polylines (a seam
    // split by a ring cut is two pieces on its part, summed), and a tab on one of them.
    std::map<std::pair<int, int>, double> printed;  // (seam, part id) → length
    for (const PlacedPart& p : L.parts)
        for (const PlacedEdge& e : p.edges) {
            if (e.seam < 0) continue;
            double& l = printed[{e.seam, p.id}];
            for (size_t k = 1; k < e.points.size(); ++k)
                l += (e.points[k] - e.points[k - 1]).norm();
        }
    for (const SeamEdges& s : L.seams) {
        if (s.part_b < 0 || s.part_b == s.part_a) continue;
        const auto ia = printed.find({s.id, s.part_a}), ib = printed.find({s.id, s.part_b});
        if (ia == printed.end() || ib == printed.end()) continue;  // a part not printed
        const double la = ia->second, lb = ib->second;
        const double top = std::max(la, lb);
        const double rel = top > 0.0 ? std::abs(la - lb) / top : 0.0;
        if (rel > out.seam_print_mismatch_max) out.seam_print_mismatch_max = rel;
        if (rel > kSeamEdgeTolerance) {
            std::ostringstream m;
            m << "seam " << s.id << " is " << la << " mm on part " << s.part_a << " but " << lb
              << " mm on part " << s.part_b;
            problem(m.str());
        }
        // Not a problem line: a dropped tab is reported with its reason in tab_issues.
        if (s.tab_part < 0) ++out.seams_without_tab;
    }
    return out;
}

}  // namespace papercraft
