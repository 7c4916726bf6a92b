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

// A trapezoid on the hinge edge[i..j]: the hinge points, then its outer corners far (beside
// point j) and near (beside point i). Its polygon is made only to be tested.
struct Candidate {
    double height;  // of the outer edge over the hinge's furthest point out
    Vec2 far, near;
    double area;
};

Loop polygon(const std::vector<Vec2>& edge, int i, int j, const Candidate& c) {
    Loop poly(edge.begin() + i, edge.begin() + j + 1);
    poly.push_back(c.far);
    poly.push_back(c.near);
    return poly;
}

constexpr double kUpright = 75.0 * std::numbers::pi / 180.0;  // side angle of short hinges' tabs

// The point of pts(a..b) (b ≥ a + 2) halving its length: the first past the half, at most b − 1.
int middle_point(const std::vector<Vec2>& pts, int a, int b) {
    double half = 0.0;
    for (int k = a + 1; k <= b; ++k) half += (pts[k] - pts[k - 1]).norm() / 2.0;
    double along = 0.0;
    int mid = a + 1;
    for (; mid + 1 < b; ++mid) {
        along += (pts[mid] - pts[mid - 1]).norm();
        if (along >= half) break;
    }
    return mid;
}

}  // namespace

std::vector<std::pair<int, int>> split_stretches(const std::vector<Vec2>& pts, double sagitta,
                                                 double max_chord) {
    auto within = [&](int a, int b) {  // pts(a..b) within the sagitta of their chord
        for (int k = a + 1; k < b; ++k)
            if (chord_distance(pts[k], pts[a], pts[b]) > sagitta) return false;
        return true;
    };
    std::vector<std::pair<int, int>> out;
    const int n = static_cast<int>(pts.size());
    int i = 0;
    while (i < n - 1) {
        int j = i + 1;
        while (j + 1 < n && (pts[j + 1] - pts[i]).norm() <= max_chord && within(i, j + 1)) ++j;
        out.emplace_back(i, j);
        i = j;
    }
    // The greedy split can leave a short last stretch (too short for a tab): the last two then
    // split their points half and half by length, where both halves stay within the sagitta.
    if (out.size() >= 2) {
        const auto [p0, p1] = out[out.size() - 2];
        const int p2 = out.back().second;
        if ((pts[p2] - pts[p1]).norm() < 0.5 * (pts[p1] - pts[p0]).norm()) {
            const int mid = middle_point(pts, p0, p2);
            if (within(p0, mid) && within(mid, p2)) {
                out[out.size() - 2].second = mid;
                out.back() = {mid, p2};
            }
        }
    }
    return out;
}

double longest_hinge_onto(const std::vector<std::vector<Vec2>>& partner, double length,
                          double max_sagitta) {
    size_t stretches = 0;
    for (const std::vector<Vec2>& pts : partner)
        stretches += split_stretches(pts, max_sagitta).size();
    return stretches > 0 ? length / static_cast<double>(stretches)
                         : std::numeric_limits<double>::infinity();
}

namespace {

// The candidate trapezoids on the hinge edge[i..j], largest first (ties keep the list order:
// stable sort). The outer edge is `bulge + h` out from the chord, its corners slanting in at
// the side angles, and at least 20 % of the hinge long.
std::vector<Candidate> candidates(const std::vector<Vec2>& edge, int i, int j, const TabParams& p) {
    const double steep = std::min(p.angle, std::numbers::pi / 6.0);
    const double steeper = std::min(p.angle, std::numbers::pi / 10.0);
    const double heights[] = {1.0, 0.75, 0.5, 0.35};
    const double angles[] = {p.angle, steep, steeper};
    const Vec2 a = edge[i], b = edge[j];
    const double len = (b - a).norm();
    const Vec2 d = (b - a) / len;
    const Vec2 n(d.y(), -d.x());  // outwards: right of the edge direction
    // The outer edge is measured from the hinge's furthest point out, not from its chord: a
    // hinge bulging out by its sagitta (a convex curve) would otherwise cut through a low tab,
    // which would then cross its own part.
    double bulge = 0.0;
    for (int m = i + 1; m < j; ++m) bulge = std::max(bulge, (edge[m] - a).dot(n));
    // A polygon's signed area is its hinge's (closed by the chord) plus its trapezoid's on the
    // chord: the hinge's is the same for every candidate.
    const double hinge_area =
        signed_area(std::vector<Vec2>(edge.begin() + i, edge.begin() + j + 1));
    auto shape = [&](double h, double a0, double a1) {
        double out = bulge + h;
        double e0 = out / std::tan(a0), e1 = out / std::tan(a1);
        const double room = 0.8 * len;
        if (e0 + e1 > room) {
            const double f = room / (e0 + e1);
            out *= f;
            e0 *= f;
            e1 *= f;
        }
        const Vec2 far = b - d * e1 + n * out, near = a + d * e0 + n * out;
        return Candidate{.height = out - bulge,
                         .far = far,
                         .near = near,
                         .area = std::abs(hinge_area + signed_area({a, b, far, near}))};
    };
    std::vector<Candidate> cands;
    for (double f : heights)
        for (double a0 : angles)
            for (double a1 : angles) cands.push_back(shape(f * p.width_mm, a0, a1));
    // A hinge so short that the slants leave it a tab under the smallest nominal height also
    // gets near-rectangular tabs, taller on the same hinge (with the same slants, a taller one
    // would contain the blocked one: it is no fallback elsewhere).
    if (cands.front().height < heights[3] * p.width_mm)
        for (double f : heights) cands.push_back(shape(f * p.width_mm, kUpright, kUpright));
    std::erase_if(cands, [](const Candidate& c) { return !(c.height > 0.0); });
    std::stable_sort(cands.begin(), cands.end(),
                     [](const Candidate& x, const Candidate& y) { return x.area > y.area; });
    return cands;
}

}  // namespace

Strip build_strip(const std::vector<Vec2>& edge, const Region& blocked, const TabParams& p,
                  double max_hinge) {
    Strip strip;
    const std::vector<std::pair<int, int>> stretches =
        split_stretches(edge, p.max_sagitta_mm, max_hinge);
    strip.stretches = static_cast<int>(stretches.size());
    Region taken = blocked;
    auto chord = [&](int i, int j) { return (edge[j] - edge[i]).norm(); };

    // The first candidate on edge[i..j] that overlaps nothing taken. Where none does, the
    // hinge is halved at its middle point (by length) and each half tried the same way, down
    // to two halvings: something in the way of a whole stretch's tab (a neighbour's tab, a
    // spike of the outline) is often beside one end only. Returns the area placed.
    auto place = [&](auto&& self, int i, int j, int depth,
                     const std::vector<Candidate>& cands) -> double {
        const bool whole = depth == 0;
        for (size_t c = 0; c < cands.size(); ++c) {
            Loop poly = polygon(edge, i, j, cands[c]);
            if (taken.intersection_area({poly}) > 0.0) continue;
            LocalTab tab{
                .first = i, .last = j, .polygon = std::move(poly), .reduced = c != 0 || !whole};
            if (tab.reduced) ++strip.reduced;
            taken.add({tab.polygon});
            strip.tabs.push_back(std::move(tab));
            return cands[c].area;
        }
        if (depth >= 2 || j - i < 2) return 0.0;
        const int mid = middle_point(edge, i, j);
        if (chord(i, mid) < p.min_hinge_mm || chord(mid, j) < p.min_hinge_mm) return 0.0;
        const double first = self(self, i, mid, depth + 1, candidates(edge, i, mid, p));
        return first + self(self, mid, j, depth + 1, candidates(edge, mid, j, p));
    };
    for (const auto& [i, j] : stretches) {
        if (chord(i, j) < p.min_hinge_mm) {
            ++strip.missing;
            continue;
        }
        const std::vector<Candidate> cands = candidates(edge, i, j, p);
        if (cands.empty()) {  // a hinge bulging out further than its slants leave room for
            ++strip.missing;
            continue;
        }
        strip.nominal_area += cands.front().area;
        const double placed = place(place, i, j, 0, cands);
        strip.area += placed;
        if (placed == 0.0) ++strip.missing;
    }
    return strip;
}

}  // namespace papercraft::layout_detail
