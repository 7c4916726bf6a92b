// Glue tab strips. A trapezoid's hinge is the seam's own points (so the tab shares its edge with
// the part exactly and the fold follows the printed curve); its outer edge is the hinge chord
// moved outwards by the tab height and shortened at both ends by the side slants. Candidates
// shrink by height and steepen by side angle, largest area first; the first that overlaps
// nothing wins, so the result does not depend on anything but the input and the order of calls.
#include "papercraft/layout/detail/tabs.hpp"

#include <algorithm>
#include <cmath>
#include <numbers>

namespace papercraft::layout_detail {

namespace {

double chord_distance(const Vec2& p, const Vec2& a, const Vec2& b) {
    const Vec2 ab = b - a;
    const double len = ab.norm();
    if (len == 0.0) return (p - a).norm();
    const double t = (p - a).dot(ab) / (len * len);
    if (t < 0.0) return (p - a).norm();
    if (t > 1.0) return (p - b).norm();
    return std::abs(ab.x() * (p - a).y() - ab.y() * (p - a).x()) / len;
}

struct Candidate {
    double height, a0, a1, area;
};

}  // namespace

std::vector<std::pair<int, int>> split_stretches(const std::vector<Vec2>& pts, double sagitta) {
    std::vector<std::pair<int, int>> out;
    const int n = static_cast<int>(pts.size());
    int i = 0;
    while (i < n - 1) {
        int j = i + 1;
        while (j + 1 < n) {
            bool ok = true;
            for (int k = i + 1; k <= j; ++k)
                if (chord_distance(pts[k], pts[i], pts[j + 1]) > sagitta) {
                    ok = false;
                    break;
                }
            if (!ok) break;
            ++j;
        }
        out.emplace_back(i, j);
        i = j;
    }
    return out;
}

Strip build_strip(const std::vector<Vec2>& edge, const Region& blocked, const TabParams& p) {
    Strip strip;
    const std::vector<std::pair<int, int>> stretches = split_stretches(edge, p.max_sagitta_mm);
    strip.stretches = static_cast<int>(stretches.size());
    Region taken = blocked;

    const double steep = std::min(p.angle, std::numbers::pi / 6.0);
    const double steeper = std::min(p.angle, std::numbers::pi / 10.0);
    const double heights[] = {1.0, 0.75, 0.5, 0.35};
    const double angles[] = {p.angle, steep, steeper};

    for (const auto& [i, j] : stretches) {
        const Vec2 a = edge[i], b = edge[j];
        const double len = (b - a).norm();
        if (len < p.min_hinge_mm) {
            ++strip.missing;
            continue;
        }
        const Vec2 d = (b - a) / len;
        const Vec2 n(d.y(), -d.x());  // outwards: right of the edge direction

        // The candidates, by area, largest first (ties keep the list order: stable sort).
        auto shape = [&](double h, double a0, double a1) {
            double e0 = h / std::tan(a0), e1 = h / std::tan(a1);
            const double room = 0.8 * len;  // keep the outer edge at least 20 % of the hinge
            if (e0 + e1 > room) {
                const double f = room / (e0 + e1);
                h *= f;
                e0 *= f;
                e1 *= f;
            }
            return Candidate{h, a0, a1, h * (len - (e0 + e1) / 2.0)};
        };
        std::vector<Candidate> cands;
        for (double f : heights)
            for (double a0 : angles)
                for (double a1 : angles) cands.push_back(shape(f * p.width_mm, a0, a1));
        std::stable_sort(cands.begin(), cands.end(),
                         [](const Candidate& x, const Candidate& y) { return x.area > y.area; });
        strip.nominal_area += cands.front().area;

        bool placed = false;
        for (size_t c = 0; c < cands.size(); ++c) {
            const Candidate& k = cands[c];
            LocalTab tab;
            tab.first = i;
            tab.last = j;
            for (int m = i; m <= j; ++m) tab.polygon.push_back(edge[m]);
            tab.polygon.push_back(b - d * (k.height / std::tan(k.a1)) + n * k.height);
            tab.polygon.push_back(a + d * (k.height / std::tan(k.a0)) + n * k.height);
            if (taken.intersection_area({tab.polygon}) > 0.0) continue;
            tab.reduced = c != 0;
            strip.area += k.area;
            if (tab.reduced) ++strip.reduced;
            taken.add({tab.polygon});
            strip.tabs.push_back(std::move(tab));
            placed = true;
            break;
        }
        if (!placed) ++strip.missing;
    }
    return strip;
}

}  // namespace papercraft::layout_detail
