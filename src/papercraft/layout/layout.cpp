// Stage 5b: tabs, packing, labels (DESIGN §9).
//
// Order of work, all deterministic:
// 1. Every part is scaled to millimetres (y up, in its own frame).
// 2. Tabs: glued seams in id order, then ring cuts in part order. For each, the strip is built
//    on both candidate edges against that part's outline and its tabs so far; the edge printed
//    much more curved wins (the tab folds onto its partner's paper), unless it keeps a quarter
//    less of its tab; else the edge keeping more of its nominal tab area, ties going to the
//    part with fewer tabs so far, then to part_a. A strip that loses trapezoids is counted
//    (shortened / dropped), never silent.
// 3. The fit test: a part whose shape (outline + tabs) fits the printable area in none of its
//    orientations (nor at any half-degree) fails the stage with a message saying which --size
//    or --paper would do.
// 4. Packing of the shapes (detail/pack): tabs are packed with their part, so they cannot
//    meet another part; the raster keeps `gap_mm` between shapes. First fit decreasing with
//    repacks and orders near it, then a local search between sheets for one sheet fewer.
// 5. Labels are placed per part in page orientation (the part number horizontal, seam labels
//    readable), then everything is turned into page coordinates (y down). The tabs are tested
//    again there, as check_layout tests them; one that overlaps there (a detail finer than the
//    grids, or the page grid's rounding) is left out and counted.
// 6. Metrics, with overlaps re-measured by check_layout().
#include "papercraft/layout/layout.hpp"

#include <tbb/parallel_for.h>

#include <algorithm>
#include <array>
#include <atomic>
#include <cmath>
#include <limits>
#include <map>
#include <mutex>
#include <numbers>
#include <random>
#include <set>
#include <sstream>
#include <tuple>

#include "papercraft/core/error.hpp"
#include "papercraft/core/geometry.hpp"
#include "papercraft/core/resources.hpp"
#include "papercraft/layout/detail/labels.hpp"
#include "papercraft/layout/detail/pack.hpp"
#include "papercraft/layout/detail/polygon.hpp"
#include "papercraft/layout/detail/tabs.hpp"

namespace papercraft {

using namespace layout_detail;

void LayoutOptions::validate() const {
    auto fail = [](const std::string& what) { throw InvalidOptionError("layout: " + what); };
    if (!(scale_mm_per_unit > 0.0) || !std::isfinite(scale_mm_per_unit))
        fail("scale_mm_per_unit must be > 0");
    if (!(size_mm >= 0.0)) fail("size_mm must be ≥ 0");
    if (!(page_width_mm > 0.0) || !(page_height_mm > 0.0)) fail("page size must be > 0");
    if (!(margin_mm >= 0.0 && 2.0 * margin_mm < std::min(page_width_mm, page_height_mm)))
        fail("margin_mm must be ≥ 0 and less than half the shorter page side");
    if (!(tab_width_mm > 0.0 && tab_width_mm <= 50.0)) fail("tab_width_mm must be in (0, 50]");
    if (!(tab_angle >= std::numbers::pi / 8 && tab_angle < std::numbers::pi / 2))
        fail("tab_angle must be in [π/8, π/2)");
    if (!(tab_max_sagitta_mm > 0.0 && tab_max_sagitta_mm <= 2.0))
        fail("tab_max_sagitta_mm must be in (0, 2]");
    if (!(gap_mm >= 0.0 && gap_mm <= 20.0)) fail("gap_mm must be in [0, 20]");
    if (!(seam_label_min_mm > 0.0 && seam_label_min_mm <= seam_label_mm && seam_label_mm <= 20.0))
        fail("seam label sizes must satisfy 0 < seam_label_min_mm ≤ seam_label_mm ≤ 20");
    if (!(part_label_min_mm > 0.0 && part_label_min_mm <= part_label_max_mm &&
          part_label_max_mm <= 100.0))
        fail("part label sizes must satisfy 0 < part_label_min_mm ≤ part_label_max_mm ≤ 100");
    if (!(label_gap_mm >= 0.0 && label_gap_mm <= 5.0)) fail("label_gap_mm must be in [0, 5]");
    if (!(label_inset_mm >= 0.0 && label_inset_mm <= 2.0)) fail("label_inset_mm must be in [0, 2]");
    if (!(pack_resolution_mm >= 0.1 && pack_resolution_mm <= 5.0))
        fail("pack_resolution_mm must be in [0.1, 5]");
    if (!(rotations >= 1 && rotations <= 72)) fail("rotations must be in [1, 72]");
    if (!(search_rotations >= 1 && search_rotations <= 72))
        fail("search_rotations must be in [1, 72]");
    if (sheet_search_tries < 0) fail("sheet_search_tries must be >= 0");
    if (!(legend_mm >= 0.0 && legend_mm <= 30.0)) fail("legend_mm must be in [0, 30]");
    if (!(page_height_mm - 2.0 * margin_mm - legend_mm > 0.0))
        fail("no room left on the page for parts (margins and legend)");
}

int pdf_page_count(const LayoutResult& layout) {
    return layout.metrics.pages * (layout.instructions == InstructionSide::Back ? 2 : 1);
}

namespace {

constexpr double kTwoPi = 2.0 * std::numbers::pi;

// A tab of the work in progress, in the part's frame.
struct WorkTab {
    int seam;
    int piece;
    LocalTab tab;  // first/last index into the piece's points
    int strip;     // index of its StripRecord
};

// A strip as committed, for its counts and its entry in tab_issues.
struct StripRecord {
    int seam;                   // −1 for a ring cut
    int part;                   // part index
    std::string what;           // "seam 12", "ring cut of part 3"
    int made = 0;               // trapezoids
    int issue = -1;             // index in tab_issues, −1 none
    int lost = 0;               // trapezoids left out once placed (see lay_out, step 5)
    double lost_overlap = 0.0;  // the largest overlap that made one go, mm²
};

struct WorkPart {
    Loops loops;  // mm, y up, part frame
    Region blocked;
    std::vector<WorkTab> tabs;
    std::vector<char> piece_has_tab;
    double tab_area = 0.0;
    double lost_tab_area = 0.0;  // of trapezoids left out once placed
};

std::vector<Vec2> piece_points(const Loops& loops, const OutlinePiece& pc) {
    const Loop& loop = loops[pc.loop];
    std::vector<Vec2> pts;
    pts.reserve(pc.count);
    for (int t = 0; t < pc.count; ++t) pts.push_back(loop[(pc.begin + t) % loop.size()]);
    return pts;
}

void check_input(const LayoutInput& in) {
    auto bad = [](const std::string& what) { throw InvalidInputError("layout input: " + what); };
    std::set<int> ids;
    for (const FlatOutline& p : in.parts) {
        const std::string name = "part " + std::to_string(p.id);
        if (p.id < 0) bad("negative part id");
        if (p.step < 0) bad(name + " has a negative step");
        if (!ids.insert(p.id).second) bad("duplicate part id " + std::to_string(p.id));
        if (p.loops.empty() || p.loops[0].size() < 3) bad(name + " has no outline");
        for (const Loop& l : p.loops) {
            if (l.size() < 3) bad(name + " has a loop with fewer than 3 points");
            for (const Vec2& v : l)
                if (!v.allFinite()) bad(name + " has a non-finite point");
        }
        std::vector<long> covered(p.loops.size(), 0);
        for (size_t k = 0; k < p.pieces.size(); ++k) {
            const OutlinePiece& pc = p.pieces[k];
            if (pc.loop < 0 || pc.loop >= static_cast<int>(p.loops.size()))
                bad(name + ": piece " + std::to_string(k) + " names a missing loop");
            const int n = static_cast<int>(p.loops[pc.loop].size());
            if (pc.count < 2 || pc.begin < 0 || pc.begin >= n)
                bad(name + ": piece " + std::to_string(k) + " has a bad range");
            covered[pc.loop] += pc.count - 1;
            if (pc.seam >= static_cast<int>(in.seams.size()))
                bad(name + ": piece " + std::to_string(k) + " names unknown seam " +
                    std::to_string(pc.seam));
            if (pc.seam < 0 && pc.cut_twin < 0) {
                if (pc.neighbor != -1)
                    bad(name + ": free edge " + std::to_string(k) + " names a neighbour");
            } else if (pc.seam < 0) {
                if (pc.cut_twin >= static_cast<int>(p.pieces.size()) ||
                    p.pieces[pc.cut_twin].seam >= 0 ||
                    p.pieces[pc.cut_twin].cut_twin != static_cast<int>(k))
                    bad(name + ": ring-cut piece " + std::to_string(k) + " has no twin");
                if (pc.neighbor != p.id)
                    bad(name + ": ring-cut piece " + std::to_string(k) + " names neighbour " +
                        std::to_string(pc.neighbor) + ", not its own part");
            } else {
                const LayoutSeam& s = in.seams[pc.seam];
                if (s.part_a != p.id && s.part_b != p.id)
                    bad(name + " uses seam " + std::to_string(pc.seam) + " of other parts");
                const int other = s.part_b < 0 ? -1 : (s.part_a == p.id ? s.part_b : s.part_a);
                if (pc.neighbor != other)
                    bad(name + ": piece " + std::to_string(k) + " of seam " +
                        std::to_string(pc.seam) + " names neighbour " +
                        std::to_string(pc.neighbor) + ", the seam says " + std::to_string(other));
            }
        }
        for (size_t l = 0; l < p.loops.size(); ++l)
            if (covered[l] != static_cast<long>(p.loops[l].size()))
                bad(name + ": the pieces do not cover loop " + std::to_string(l) + " exactly");
    }
    for (size_t s = 0; s < in.seams.size(); ++s)
        if (in.seams[s].id != static_cast<int>(s)) bad("seam ids must equal their index");
}

// Which copy wins. A tab folds onto its partner's paper: along an edge printed straight whose
// partner is printed curved (a cylinder's rim against its disc), one long trapezoid could not
// lie on the partner, the row of short ones on the curved edge can. So the side whose edge is
// much more curved (twice the stretches, and two more) wins unless it keeps a quarter less of
// its tab; then the one keeping more of its tab, then the one of the part with fewer tabs.
bool much_more_curved(const Strip& x, const Strip& y) {
    return x.stretches >= 2 * y.stretches && x.stretches >= y.stretches + 2;
}

bool prefer_first(const Strip& a, const Strip& b, size_t tabs_a, size_t tabs_b) {
    const double ka = a.kept(), kb = b.kept();
    if (much_more_curved(a, b) && ka > 0.0 && ka >= kb - 0.25) return true;
    if (much_more_curved(b, a) && kb > 0.0 && kb >= ka - 0.25) return false;
    if (std::abs(ka - kb) > 0.02) return ka > kb;
    if (tabs_a != tabs_b) return tabs_a < tabs_b;
    return true;
}

std::string fmt_mm(double v, int digits = 0) {
    std::ostringstream s;
    s.setf(std::ios::fixed);
    s.precision(digits);
    s << v;
    return s.str();
}

Loops transformed(const Loops& loops, double rot, const Vec2& t) {
    Loops out;
    for (const Loop& l : loops) {
        Loop q;
        q.reserve(l.size());
        for (const Vec2& v : l) q.push_back(rotate(v, rot) + t);
        out.push_back(std::move(q));
    }
    return out;
}

}  // namespace

LayoutResult lay_out(const LayoutInput& in, const LayoutOptions& o) {
    o.validate();
    check_input(in);
    const Stopwatch clock;
    report_progress(o.progress, "layout", 0.0);

    LayoutResult res;
    res.scale_mm_per_unit = o.scale_mm_per_unit;
    res.page_width_mm = o.page_width_mm;
    res.page_height_mm = o.page_height_mm;
    res.margin_mm = o.margin_mm;
    res.legend_mm = o.legend_mm;
    res.instructions = o.instructions;

    const int np = static_cast<int>(in.parts.size());
    std::map<int, int> index_of;  // part id → index
    for (int i = 0; i < np; ++i) index_of[in.parts[i].id] = i;

    // 1. Parts in millimetres.
    std::vector<WorkPart> work(np);
    for (int i = 0; i < np; ++i) {
        for (const Loop& l : in.parts[i].loops) {
            Loop q;
            q.reserve(l.size());
            for (const Vec2& v : l) q.push_back(v * o.scale_mm_per_unit);
            work[i].loops.push_back(std::move(q));
        }
        // Tab candidates are tested on the fine grid: an outline that runs back along itself
        // within a micrometre must block a tab over it (the page grid would see the overlap).
        work[i].blocked = Region(work[i].loops, kFineGridPerMm);
        work[i].piece_has_tab.assign(in.parts[i].pieces.size(), 0);
    }

    // 2. Tabs.
    const TabParams tp{.width_mm = o.tab_width_mm,
                       .angle = o.tab_angle,
                       .max_sagitta_mm = o.tab_max_sagitta_mm,
                       .min_hinge_mm = 0.5};  // a shorter hinge: a speck, nothing to glue
    struct Side {
        std::vector<std::pair<int, int>> pieces;  // (part index, piece index)
    };
    std::vector<std::array<Side, 2>> sides(in.seams.size());
    for (int i = 0; i < np; ++i)
        for (size_t k = 0; k < in.parts[i].pieces.size(); ++k) {
            const OutlinePiece& pc = in.parts[i].pieces[k];
            if (pc.seam < 0) continue;
            const LayoutSeam& s = in.seams[pc.seam];
            const int id = in.parts[i].id;
            const bool on_a = s.part_a == id && (s.part_b != id || !pc.reversed);
            sides[pc.seam][on_a ? 0 : 1].pieces.emplace_back(i, static_cast<int>(k));
        }
    int strips_made = 0, strips_shortened = 0, strips_dropped = 0, trapezoids = 0;
    std::vector<StripRecord> strip_records;
    auto side_points = [&](const Side& side) {
        std::vector<std::vector<Vec2>> pts;
        for (const auto& [pi, k] : side.pieces)
            pts.push_back(piece_points(work[pi].loops, in.parts[pi].pieces[k]));
        return pts;
    };
    // With `other` (the seam's other side), no hinge is longer than the other side's edge
    // allows a tab folding onto it (longest_hinge_onto).
    auto build_side = [&](const Side& side, const Side* other = nullptr) {
        std::vector<Strip> strips;
        Strip total;
        const std::vector<std::vector<Vec2>> edges = side_points(side);
        double max_hinge = std::numeric_limits<double>::infinity();
        if (other) {
            double length = 0.0;
            for (const std::vector<Vec2>& e : edges)
                for (size_t m = 1; m < e.size(); ++m) length += (e[m] - e[m - 1]).norm();
            max_hinge = longest_hinge_onto(side_points(*other), length, tp.max_sagitta_mm);
        }
        // The pieces of one side are all on one part (two pieces when a ring cut splits it);
        // each piece's strip also keeps clear of the strips of the side's earlier pieces.
        Region blocked = work[side.pieces.front().first].blocked;
        for (const std::vector<Vec2>& e : edges) {
            Strip s = build_strip(e, blocked, tp, max_hinge);
            for (const LocalTab& t : s.tabs) blocked.add({t.polygon});
            total.nominal_area += s.nominal_area;
            total.area += s.area;
            total.missing += s.missing;
            total.reduced += s.reduced;
            total.stretches += s.stretches;
            strips.push_back(std::move(s));
        }
        return std::make_pair(total, strips);
    };
    auto commit = [&](int seam, const Side& side, std::vector<Strip>& strips, const Strip& total,
                      const std::string& what) {
        const int pi = side.pieces.front().first;
        const int record = static_cast<int>(strip_records.size());
        strip_records.push_back({.seam = seam, .part = pi, .what = what});
        int made = 0;
        for (size_t m = 0; m < side.pieces.size(); ++m) {
            const int k = side.pieces[m].second;
            for (LocalTab& t : strips[m].tabs) {
                work[pi].blocked.add({t.polygon});
                work[pi].tab_area += std::abs(signed_area(t.polygon));
                work[pi].tabs.push_back({seam, k, std::move(t), record});
                work[pi].piece_has_tab[k] = 1;
                ++made;
            }
        }
        trapezoids += made;
        strip_records[record].made = made;
        const int id = in.parts[pi].id;
        if (made == 0) {
            ++strips_dropped;
            res.tab_issues.push_back(
                {seam, id, true,
                 total.nominal_area > 0.0
                     ? what + ": no room for a tab on either side (" +
                           std::to_string(total.stretches) + " stretch(es), all blocked)"
                     : what + ": the edge is too short for a tab (hinges under " +
                           fmt_mm(tp.min_hinge_mm, 1) + " mm)"});
            return;
        }
        ++strips_made;
        if (total.missing > 0 || total.reduced > 0) {
            ++strips_shortened;
            strip_records[record].issue = static_cast<int>(res.tab_issues.size());
            res.tab_issues.push_back({seam, id, false,
                                      what + ": " + std::to_string(total.reduced) +
                                          " trapezoid(s) narrowed, " +
                                          std::to_string(total.missing) + " left out (no room)"});
        }
    };

    // A seam the unfolding cut out of one part's outline has no edge to meet on the other:
    // no tab, and no label (below).
    auto printed_on_both = [&](int s) { return !sides[s][0].pieces.empty() && !sides[s][1].pieces.empty(); };
    res.seams.resize(in.seams.size());
    for (size_t s = 0; s < in.seams.size(); ++s) {
        SeamEdges& se = res.seams[s];
        se.id = static_cast<int>(s);
        se.part_a = in.seams[s].part_a;
        se.part_b = in.seams[s].part_b;
        if (in.seams[s].part_b < 0) continue;  // mesh border: no tab
        const std::string what = "seam " + std::to_string(s);
        Side& A = sides[s][0];
        Side& B = sides[s][1];
        if (!printed_on_both(static_cast<int>(s))) {
            ++strips_dropped;
            res.tab_issues.push_back(
                {static_cast<int>(s), -1, true, what + " is printed on one part only: no tab, no label"});
            continue;
        }
        auto [ta, sa] = build_side(A);
        auto [tb, sb] = build_side(B);
        const size_t na = work[A.pieces.front().first].tabs.size();
        const size_t nb = work[B.pieces.front().first].tabs.size();
        // Where the winning edge prints much straighter than its partner (no room on the
        // curved one: a hole's rim), its strip is made again with hinges no longer than the
        // partner's stretches, so each trapezoid can lie on the partner's paper; kept unless
        // that leaves no tab at all.
        auto follow = [&](const Side& side, const Side& other, Strip& total,
                          std::vector<Strip>& strips) {
            auto [t, st] = build_side(side, &other);
            if (t.area > 0.0) std::tie(total, strips) = std::tie(t, st);
        };
        if (prefer_first(ta, tb, na, nb)) {
            if (much_more_curved(tb, ta)) follow(A, B, ta, sa);
            commit(static_cast<int>(s), A, sa, ta, what);
            if (ta.area > 0.0) se.tab_part = se.part_a;
        } else {
            if (much_more_curved(ta, tb)) follow(B, A, tb, sb);
            commit(static_cast<int>(s), B, sb, tb, what);
            if (tb.area > 0.0) se.tab_part = se.part_b;
        }
    }
    for (int i = 0; i < np; ++i)
        for (size_t k = 0; k < in.parts[i].pieces.size(); ++k) {
            const OutlinePiece& pc = in.parts[i].pieces[k];
            if (pc.seam >= 0 || pc.cut_twin < static_cast<int>(k)) continue;
            Side A, B;
            A.pieces.emplace_back(i, static_cast<int>(k));
            B.pieces.emplace_back(i, pc.cut_twin);
            auto [ta, sa] = build_side(A);
            auto [tb, sb] = build_side(B);
            const std::string what = "ring cut of part " + std::to_string(in.parts[i].id);
            if (prefer_first(ta, tb, 0, 0))
                commit(-1, A, sa, ta, what);
            else
                commit(-1, B, sb, tb, what);
        }
    report_progress(o.progress, "layout", 0.3);

    // 3. Shapes and the fit test.
    const PackParams pp{.page_width_mm = o.page_width_mm,
                        .page_height_mm = o.page_height_mm,
                        .margin_mm = o.margin_mm,
                        .gap_mm = o.gap_mm,
                        .resolution_mm = o.pack_resolution_mm,
                        .reserve_bottom_mm = o.legend_mm,
                        .first = {}};
    const double pw = o.page_width_mm - 2 * o.margin_mm;
    const double ph = o.page_height_mm - 2 * o.margin_mm - o.legend_mm;
    std::vector<PackItem> items(np);
    std::vector<std::vector<double>> search_turns(np);  // tried by the search between sheets only
    std::vector<std::string> too_big;
    double best_shrink = 1.0;  // smallest factor of --size making every too-big part fit
    std::vector<std::array<double, 2>> too_big_extent;
    for (int i = 0; i < np; ++i) {
        // The exact loops (not a Clipper union, whose 1 µm rounding could push a shape placed
        // against the margin past it): the part and its tabs only touch, so even-odd is right.
        items[i].shape = work[i].loops;
        for (const WorkTab& t : work[i].tabs) items[i].shape.push_back(t.tab.polygon);
        // The tabs only touch the part and each other: the areas add up.
        items[i].area = region_area(work[i].loops) + work[i].tab_area;
        std::vector<Vec2> all;
        for (const Loop& l : items[i].shape) all.insert(all.end(), l.begin(), l.end());
        const Loop hull = convex_hull(all);
        std::vector<double> rots;
        for (int r = 0; r < o.rotations; ++r) rots.push_back(kTwoPi * r / o.rotations);
        const std::vector<double> edges = hull_edge_rotations(hull);
        if (!edges.empty())
            for (int q = 0; q < 4; ++q) rots.push_back(edges.front() + q * std::numbers::pi / 2);
        auto norm_angle = [](double a) {
            a = std::fmod(a, kTwoPi);
            return a < 0 ? a + kTwoPi : a;
        };
        for (double& a : rots) a = norm_angle(a);
        auto among = [](const std::vector<double>& angles, double a) {
            return std::any_of(angles.begin(), angles.end(), [&](double b) {
                const double d = std::abs(a - b);
                return std::min(d, kTwoPi - d) < 1e-6;
            });
        };
        std::vector<double> uniq;
        for (double a : rots)
            if (!among(uniq, a)) uniq.push_back(a);
        const bool fits = std::any_of(uniq.begin(), uniq.end(),
                                      [&](double a) { return fits_page(items[i].shape, a, pp); });
        if (!fits) {
            // Any orientation at all? Try every hull edge and every half degree.
            std::vector<double> probe = edges;
            for (int d = 0; d < 360; ++d) probe.push_back(d * std::numbers::pi / 360.0);
            bool found = false;
            for (double a : probe) {
                for (double b : {a, a + std::numbers::pi / 2}) {
                    if (!found && fits_page(items[i].shape, b, pp)) {
                        uniq.push_back(norm_angle(b));
                        uniq.push_back(norm_angle(b + std::numbers::pi));
                        found = true;
                    }
                }
                if (found) break;
            }
        }
        items[i].rotations = uniq;
        for (int r = 0; r < o.search_rotations; ++r)
            if (!among(uniq, kTwoPi * r / o.search_rotations))
                search_turns[i].push_back(kTwoPi * r / o.search_rotations);
        if (std::none_of(uniq.begin(), uniq.end(),
                         [&](double a) { return fits_page(items[i].shape, a, pp); })) {
            // What would fit: the outline scales with --size, the tabs do not.
            std::vector<Vec2> outline_pts;
            for (const Loop& l : work[i].loops)
                outline_pts.insert(outline_pts.end(), l.begin(), l.end());
            const Loop ohull = convex_hull(outline_pts);
            std::vector<double> probe = hull_edge_rotations(ohull);
            for (int d = 0; d < 360; ++d) probe.push_back(d * std::numbers::pi / 360.0);
            double f = 0.0;
            const double room_w = pw - 2 * o.tab_width_mm - o.gap_mm,
                         room_h = ph - 2 * o.tab_width_mm - o.gap_mm;
            for (double a : probe) {
                Box b;
                for (const Vec2& v : ohull) b.add(rotate(v, a));
                if (b.width() > 0 && b.height() > 0 && room_w > 0 && room_h > 0)
                    f = std::max(f, std::min(room_w / b.width(), room_h / b.height()));
            }
            best_shrink = std::min(best_shrink, f);
            // Its extent with tabs, in the orientation with the smallest box.
            Box best;
            for (double a : probe) {
                Box b;
                for (const Loop& l : items[i].shape)
                    for (const Vec2& v : l) b.add(rotate(v, a));
                if (best.empty() || b.width() * b.height() < best.width() * best.height()) best = b;
            }
            double w = best.width(), h = best.height();
            if (w > h) std::swap(w, h);
            too_big_extent.push_back({w, h});
            res.too_big.push_back(in.parts[i].id);
            too_big.push_back("part " + std::to_string(in.parts[i].id) + " (" + fmt_mm(w) + " × " +
                              fmt_mm(h) + " mm with its tabs)");
        }
    }
    if (!too_big.empty()) {
        res.status = LayoutStatus::PartTooBig;
        std::ostringstream m;
        for (size_t k = 0; k < too_big.size(); ++k) m << (k ? ", " : "") << too_big[k];
        m << (too_big.size() == 1 ? " does" : " do") << " not fit the " << fmt_mm(pw) << " × "
          << fmt_mm(ph) << " mm free on a page of " << o.paper_name << " paper ("
          << fmt_mm(o.margin_mm) << " mm margins" << (o.legend_mm > 0 ? ", legend strip" : "")
          << "), even rotated";
        if (o.size_mm > 0) m << ", at --size " << fmt_mm(o.size_mm) << "mm";
        m << ". ";
        if (o.size_mm > 0 && best_shrink > 0)
            m << "Use --size " << static_cast<int>(std::floor(o.size_mm * best_shrink * 0.98))
              << "mm or less";
        else if (best_shrink > 0)
            m << "Scale the model down to " << static_cast<int>(std::floor(best_shrink * 98))
              << " %";
        // Larger paper at this size.
        double need_w = 0, need_h = 0;
        for (const auto& e : too_big_extent) {
            need_w = std::max(need_w, e[0]);
            need_h = std::max(need_h, e[1]);
        }
        need_w += 2 * o.margin_mm + 1;
        need_h += 2 * o.margin_mm + o.legend_mm + 1;
        if (need_w <= 297 && need_h <= 420 && o.page_width_mm * o.page_height_mm < 297.0 * 420.0)
            m << ", or --paper a3";
        else
            m << ", or a paper of at least --paper " << static_cast<int>(std::ceil(need_w)) << "x"
              << static_cast<int>(std::ceil(need_h));
        m << ".";
        res.message = m.str();
        std::sort(res.too_big.begin(), res.too_big.end());
        res.seconds = clock.seconds();
        return res;
    }
    if (o.fit_test_only) {
        res.seconds = clock.seconds();
        return res;
    }
    report_progress(o.progress, "layout", 0.4);

    // 4. Packing.
    // First fit decreasing; then, while that leaves more sheets than the shapes' rasters need at
    // full use (no packing has fewer: the rasters do not overlap), up to three repacks that place
    // the parts of the last sheet first (the hardest to fit, as it turned out) before the rest by
    // area. All of it once with each placement rule (the highest bottom edge, then the highest
    // centroid: neither packs tighter on every mesh), keeping the packing with the fewest sheets
    // (the first on ties). A fixed sequence: deterministic. Every shape is rasterised once, in all
    // its rotations; the repacks reuse the rasters.
    const Packer packer(items, pp);
    // The rasters, each in its rotation with the fewest cells, and not the shapes' own area:
    // ogre's symmetric kit, whose shapes fill 0.99 of a sheet and rasters 1.14, was shuffled
    // 64 times for the one sheet it could not get (layout 0.53 → 0.97 s). The same packings.
    const int full_use = std::max(
        1, static_cast<int>(std::ceil(packer.raster_area() / packer.printable_area() - 1e-9)));
    std::vector<Placement> places;
    for (const PlaceRule rule : {PlaceRule::BottomEdge, PlaceRule::Centroid}) {
        if (!places.empty() && sheets_used(places) <= full_use) break;
        std::vector<Placement> best = packer.pack({}, rule);
        std::vector<Placement> current = best;
        std::vector<int> first;
        for (int round = 0; round < 3 && sheets_used(best) > full_use; ++round) {
            const int last = sheets_used(current) - 1;
            std::vector<int> moved;
            for (int i = 0; i < np; ++i)
                if (current[i].page == last &&
                    std::find(first.begin(), first.end(), i) == first.end())
                    moved.push_back(i);
            if (moved.empty()) break;
            first.insert(first.end(), moved.begin(), moved.end());
            current = packer.pack(first, rule);
            if (sheets_used(current) < sheets_used(best)) best = current;
        }
        if (places.empty() || sheets_used(best) < sheets_used(places)) places = std::move(best);
    }
    // Then, while that still leaves more sheets than full use, orders near the largest-first
    // one: each part swapped at random (one in three) with one of the next three, a fixed
    // seed per try, both rules, a batch of tries at a time in parallel; the packing with the
    // fewest sheets, the lowest try on ties (the same whatever the threads). Session 13, of
    // 200 such tries: fandisk 4 sheets → 3 in 7, truck 4 → 3 in 25, the bunnies, igea and
    // armadillo in none (their largest parts fill their sheets); 32 tries (64 packings) find
    // fandisk's and truck's, for 0.1–0.5 s more layout (bunny.obj 0.22 → 0.31 s).
    // `Layout.OrdersNearLargestFirstFillFewerSheets`.
    constexpr int kShuffleBatch = 16, kShuffleBatches = 2;
    const std::vector<int> by_area = packer.largest_first();
    for (int batch = 0; batch < kShuffleBatches && sheets_used(places) > full_use; ++batch) {
        std::vector<std::vector<Placement>> tried(2 * kShuffleBatch);
        tbb::parallel_for(0, 2 * kShuffleBatch, [&](int k) {
            const int t = batch * kShuffleBatch + k / 2;
            std::mt19937 rng(static_cast<unsigned>(1 + t));
            std::vector<int> order = by_area;
            for (int i = 0; i + 1 < np; ++i)
                if (rng() % 3 == 0)
                    std::swap(order[i], order[std::min(np - 1, i + 1 + static_cast<int>(rng() % 3))]);
            tried[k] = packer.pack(order, k % 2 == 0 ? PlaceRule::BottomEdge : PlaceRule::Centroid);
        });
        for (std::vector<Placement>& c : tried)
            if (sheets_used(c) < sheets_used(places)) places = std::move(c);
    }
    // Then, while that still leaves more sheets than full use, a local search that moves parts
    // between sheets (fewer_sheets), where a sheet fewer is within its reach, with the search
    // rotations too (a second Packer: the first one's rasters again, the same placements, and
    // the others after them): two chains side by side, seeds 1 and 2. The packing with the
    // fewest sheets wins; on a tie, where both got as few as the search may reach
    // (SheetSearch::as_few) the one with fewer tries, else the one with the higher score; the
    // first chain on ties. The same whatever the threads: a chain that stops early (give_up)
    // is one that cannot win, and fewer tries, unlike the score, does not depend on whether
    // the other chain stopped.
    const SheetSearchParams search{.min_sheets = full_use, .max_tries = o.sheet_search_tries};
    if (o.sheet_search_tries > 0 && sheet_search_may_help(packer, sheets_used(places), search)) {
        std::vector<PackItem> turned = items;
        for (int i = 0; i < np; ++i) {
            turned[i].packing_rotations = static_cast<int>(turned[i].rotations.size());
            turned[i].rotations.insert(turned[i].rotations.end(), search_turns[i].begin(),
                                       search_turns[i].end());
        }
        const Packer searching(turned, pp);
        // Progress from both chains, one report at a time and never backwards; a cancel thrown
        // by either ends the search (parallel_for passes the exception on).
        std::mutex progress_lock;
        double shown = 0.0;
        std::array<SheetSearch, 2> chains;
        // Of two chains that save as many sheets as may be saved, the one that took fewer tries
        // wins (the first on ties): once the other has done so in fewer tries than this one has
        // made, this one cannot win, and stops.
        std::array<std::atomic<int>, 2> as_few_after = {std::numeric_limits<int>::max(),
                                                        std::numeric_limits<int>::max()};
        tbb::parallel_for(0, 2, [&](int c) {
            SheetSearchParams chain = search;
            chain.seed = static_cast<unsigned>(c + 1);
            chain.give_up = [&, c](int tries) { return as_few_after[1 - c].load() <= tries; };
            if (o.progress)
                chain.progress = [&](double fraction) {
                    const std::lock_guard<std::mutex> hold(progress_lock);
                    shown = std::max(shown, fraction);
                    report_progress(o.progress, "layout", 0.4 + 0.4 * shown);
                };
            chains[c] = fewer_sheets(searching, places, chain);
            if (chains[c].as_few) as_few_after[c] = chains[c].tries;
        });
        // Equal sheets mean both as few or neither (as_few is that sheet count).
        const int s0 = sheets_used(chains[0].placements), s1 = sheets_used(chains[1].placements);
        const SheetSearch* best_chain = &chains[0];
        if (s1 < s0 || (s1 == s0 && (chains[0].as_few ? chains[1].tries < chains[0].tries
                                                      : chains[1].score > chains[0].score)))
            best_chain = &chains[1];
        if (sheets_used(best_chain->placements) < sheets_used(places))
            places = best_chain->placements;
    }
    report_progress(o.progress, "layout", 0.8);

    // 5. Placed parts, labels, page coordinates.
    const double H = o.page_height_mm;
    auto to_page = [&](const Vec2& p) { return Vec2(p.x(), H - p.y()); };
    auto to_page_dir_angle = [](const Vec2& d) { return std::atan2(-d.y(), d.x()); };
    // Seams each pair of parts shares, to drop the seam id where it is unambiguous.
    std::map<std::pair<int, int>, int> shared;
    for (const LayoutSeam& s : in.seams)
        if (s.part_b >= 0) ++shared[{std::min(s.part_a, s.part_b), std::max(s.part_a, s.part_b)}];
    const LabelParams lp{.seam_size_mm = o.seam_label_mm,
                         .seam_min_mm = o.seam_label_min_mm,
                         .part_max_mm = o.part_label_max_mm,
                         .part_min_mm = o.part_label_min_mm,
                         .gap_mm = o.label_gap_mm,
                         .inset_mm = o.label_inset_mm};
    int labels_placed = 0, labels_skipped = 0, labels_shrunk = 0, edges_unlabelled = 0;
    res.parts.resize(np);
    for (int i = 0; i < np; ++i) {
        const FlatOutline& part = in.parts[i];
        const Placement& pl = places[i];
        PlacedPart& out = res.parts[i];
        out.id = part.id;
        out.page = pl.page;
        out.rotation = -pl.rotation;
        const Loops sheet = transformed(work[i].loops, pl.rotation, pl.translation);
        auto sheet_pt = [&](const Vec2& p) -> Vec2 {
            return rotate(p, pl.rotation) + pl.translation;
        };
        for (const Loop& l : sheet) {
            Loop q;
            for (const Vec2& v : l) q.push_back(to_page(v));
            out.loops.push_back(std::move(q));
        }

        // The tabs again where they are printed, with check_layout's own test: in page
        // coordinates the 1 µm grid rounds differently from the part's frame, and a detail of
        // the outline finer than the grids (the outline doubling back on itself within a few
        // nm) or that rounding of edges that only touch can then show a tab overlapping its
        // part or a neighbouring tab. Such a trapezoid is left out and counted; leaving out only
        // shrinks the packed shape.
        {
            const Region part_region(out.loops);
            std::vector<WorkTab> kept;
            std::vector<Region> kept_regions;
            for (WorkTab& wt : work[i].tabs) {
                Loop poly;
                for (const Vec2& v : wt.tab.polygon) poly.push_back(to_page(sheet_pt(v)));
                Region r({poly});
                double overlap = part_region.intersection_area(r);
                for (size_t u = 0; u < kept_regions.size() && overlap <= 0.0; ++u)
                    overlap = kept_regions[u].intersection_area(r);
                if (overlap > 0.0) {
                    StripRecord& sr = strip_records[wt.strip];
                    ++sr.lost;
                    sr.lost_overlap = std::max(sr.lost_overlap, overlap);
                    work[i].lost_tab_area += std::abs(signed_area(wt.tab.polygon));
                    continue;
                }
                kept.push_back(std::move(wt));
                kept_regions.push_back(std::move(r));
            }
            work[i].tabs = std::move(kept);
            std::fill(work[i].piece_has_tab.begin(), work[i].piece_has_tab.end(), 0);
            for (const WorkTab& wt : work[i].tabs) work[i].piece_has_tab[wt.piece] = 1;
        }

        // Labels (sheet frame, y up).
        std::vector<TextBox> extra_numbers;  // the part number in its other pieces
        std::vector<EdgeLabelRequest> requests;
        std::vector<int> request_piece;
        for (size_t k = 0; k < part.pieces.size(); ++k) {
            const OutlinePiece& pc = part.pieces[k];
            if (pc.neighbor < 0) continue;  // mesh border or free edge: nothing to glue
            // No label sends the builder looking for an edge the other part does not print.
            if (pc.seam >= 0 && !printed_on_both(pc.seam)) continue;
            EdgeLabelRequest r;
            for (const Vec2& v : piece_points(sheet, pc)) r.points.push_back(v);
            const std::string arrow = "\u2192";
            if (pc.seam >= 0) {
                r.texts.push_back(arrow + std::to_string(pc.neighbor) + " s" +
                                  std::to_string(pc.seam));
                if (shared[{std::min(part.id, pc.neighbor), std::max(part.id, pc.neighbor)}] == 1)
                    r.texts.push_back(arrow + std::to_string(pc.neighbor));
            } else {
                r.texts.push_back(arrow + std::to_string(part.id) + " c");
            }
            requests.push_back(std::move(r));
            request_piece.push_back(static_cast<int>(k));
        }
        // A part printed in pieces (unfold: its paper fell apart where its outline turned
        // inside out) gets its number in every piece, with that piece's edges; the step goes
        // with the first (largest) piece. An outline that still crosses itself, has no loop
        // running counter-clockwise, or has a loop the wrong way round (unfold flags it: paper
        // twice over) is one region, filled even-odd, as it is printed and checked
        // (printed_pieces).
        PartLabels labels;
        labels.edge_labels.resize(requests.size());
        const std::vector<std::vector<int>> groups = printed_pieces(sheet);
        for (size_t g = 0; g < groups.size(); ++g) {
            Loops piece_loops;
            for (int l : groups[g]) piece_loops.push_back(sheet[l]);
            std::vector<EdgeLabelRequest> mine;
            std::vector<size_t> which;
            for (size_t r = 0; r < requests.size(); ++r)
                if (std::find(groups[g].begin(), groups[g].end(),
                              part.pieces[request_piece[r]].loop) != groups[g].end()) {
                    mine.push_back(requests[r]);
                    which.push_back(r);
                }
            const PartLabels got = place_labels(
                piece_loops, std::to_string(part.id),
                part.step > 0 && g == 0 ? "step " + std::to_string(part.step) : std::string(), mine,
                lp);
            labels_shrunk += got.shrunk;
            for (size_t r = 0; r < which.size(); ++r) labels.edge_labels[which[r]] = got.edge_labels[r];
            if (g == 0) {
                labels.has_part_label = got.has_part_label;
                labels.part_label = got.part_label;
                labels.has_step_label = got.has_step_label;
                labels.step_label = got.step_label;
            } else if (got.has_part_label) {
                extra_numbers.push_back(got.part_label);
            } else {
                ++labels_skipped;
            }
        }
        auto emit = [&](LabelKind kind, int seam, const TextBox& b) {
            Label L;
            L.kind = kind;
            L.text = b.text;
            L.seam = seam;
            L.center = to_page(b.center);
            L.angle = to_page_dir_angle(b.dir);
            L.size_mm = b.size_mm;
            const std::array<Vec2, 4> c = b.corners();
            Box box;
            for (int q = 0; q < 4; ++q) {
                L.corners[q] = to_page(c[q]);
                box.add(L.corners[q]);
            }
            L.box = {box.x0, box.y0, box.x1, box.y1};
            out.labels.push_back(std::move(L));
        };
        for (const TextBox& b : extra_numbers) {
            emit(LabelKind::Part, -1, b);
            ++labels_placed;
        }
        if (labels.has_part_label) {
            emit(LabelKind::Part, -1, labels.part_label);
            if (labels.has_step_label) emit(LabelKind::Step, -1, labels.step_label);
            ++labels_placed;
        } else {
            ++labels_skipped;
        }
        // An edge (a seam, or the ring cut: seam −1) may come in several pieces, one label
        // request each; it is unlabelled when none of them got its label.
        std::map<int, bool> edge_labelled;
        for (size_t r = 0; r < requests.size(); ++r) {
            const int seam = part.pieces[request_piece[r]].seam;
            const bool placed = labels.edge_labels[r].size_mm > 0.0;
            edge_labelled[seam] = edge_labelled[seam] || placed;
            if (placed) {
                emit(LabelKind::Seam, seam, labels.edge_labels[r]);
                ++labels_placed;
            } else {
                ++labels_skipped;
            }
        }
        for (const auto& [seam, labelled] : edge_labelled) edges_unlabelled += labelled ? 0 : 1;

        // Tabs, edges in page coordinates.
        for (size_t k = 0; k < part.pieces.size(); ++k) {
            const OutlinePiece& pc = part.pieces[k];
            PlacedEdge e;
            e.seam = pc.seam;
            e.piece = static_cast<int>(k);
            e.neighbor = pc.neighbor;
            for (const Vec2& v : piece_points(sheet, pc)) e.points.push_back(to_page(v));
            e.has_tab = work[i].piece_has_tab[k] != 0;
            out.edges.push_back(std::move(e));
        }
        // Tabs, and for the cut contours: at which loop index a tab starts and what it splices in.
        std::vector<std::map<int, std::pair<int, std::array<Vec2, 2>>>> splice(part.loops.size());
        int last_fold_piece = -1;
        for (const WorkTab& wt : work[i].tabs) {
            Tab t;
            t.seam = wt.seam;
            t.piece = wt.piece;
            t.reduced = wt.tab.reduced;
            t.hinge_points = wt.tab.last - wt.tab.first + 1;
            for (const Vec2& v : wt.tab.polygon) t.polygon.push_back(to_page(sheet_pt(v)));
            const OutlinePiece& pc = part.pieces[wt.piece];
            const int n = static_cast<int>(part.loops[pc.loop].size());
            const int start = (pc.begin + wt.tab.first) % n;
            const size_t m = t.polygon.size();
            // polygon = hinge..., far corner (near the hinge's end), near corner (its start)
            splice[pc.loop][start] = {wt.tab.last - wt.tab.first,
                                      {t.polygon[m - 1], t.polygon[m - 2]}};
            // Fold line: the hinge, joined to the previous one when they meet.
            std::vector<Vec2> hinge(t.polygon.begin(), t.polygon.begin() + t.hinge_points);
            if (!out.fold_lines.empty() && wt.piece == last_fold_piece &&
                (out.fold_lines.back().back() - hinge.front()).norm() == 0.0)
                out.fold_lines.back().insert(out.fold_lines.back().end(), hinge.begin() + 1,
                                             hinge.end());
            else
                out.fold_lines.push_back(std::move(hinge));
            last_fold_piece = wt.piece;
            out.tabs.push_back(std::move(t));
        }
        for (size_t l = 0; l < out.loops.size(); ++l) {
            const Loop& loop = out.loops[l];
            const int n = static_cast<int>(loop.size());
            int start = 0;  // a piece boundary: never inside a hinge
            for (const OutlinePiece& pc : part.pieces)
                if (pc.loop == static_cast<int>(l)) {
                    start = pc.begin;
                    break;
                }
            Loop contour;
            int walked = 0;
            int k = start;
            while (walked < n) {
                contour.push_back(loop[k]);
                const auto it = splice[l].find(k);
                if (it != splice[l].end()) {
                    contour.push_back(it->second.second[0]);
                    contour.push_back(it->second.second[1]);
                    const int step = it->second.first;  // hinge length in points − 1, ≥ 1
                    walked += step;
                    k = (k + step) % n;
                } else {
                    ++walked;
                    k = (k + 1) % n;
                }
            }
            out.cut_contours.push_back(std::move(contour));
        }
    }

    // Seam edges on both parts.
    for (int i = 0; i < np; ++i)
        for (const PlacedEdge& e : res.parts[i].edges) {
            if (e.seam < 0) continue;
            SeamEdges& se = res.seams[e.seam];
            const OutlinePiece& pc = in.parts[i].pieces[e.piece];
            const bool on_a =
                se.part_a == res.parts[i].id && (se.part_b != se.part_a || !pc.reversed);
            std::vector<Vec2>& dst = on_a ? se.on_a : se.on_b;
            double& len = se.length_mm[on_a ? 0 : 1];
            dst.insert(dst.end(), e.points.begin(), e.points.end());
            for (size_t k = 1; k < e.points.size(); ++k)
                len += (e.points[k] - e.points[k - 1]).norm();
        }

    // Strips that lost trapezoids once placed: counted, and said why.
    for (const StripRecord& sr : strip_records) {
        if (sr.lost == 0) continue;
        trapezoids -= sr.lost;
        std::ostringstream why;
        why << sr.lost << " trapezoid(s) left out where printed (overlapping the part or its "
            << "other tabs by " << sr.lost_overlap
            << " mm² at the page's 1 µm grid, though not in the part's own frame: a detail of "
            << "the outline finer than the grids, or the grid's rounding of edges that touch)";
        const int id = in.parts[sr.part].id;
        if (sr.lost == sr.made) {
            --strips_made;
            ++strips_dropped;
            if (sr.issue >= 0) --strips_shortened;
            if (sr.seam >= 0) res.seams[sr.seam].tab_part = -1;
            const TabIssue issue{sr.seam, id, true, sr.what + ": no tab: " + why.str()};
            if (sr.issue >= 0)
                res.tab_issues[sr.issue] = issue;
            else
                res.tab_issues.push_back(issue);
        } else if (sr.issue >= 0) {
            res.tab_issues[sr.issue].reason += "; " + why.str();
        } else {
            ++strips_shortened;
            res.tab_issues.push_back({sr.seam, id, false, sr.what + ": " + why.str()});
        }
    }

    // 6. Metrics.
    LayoutMetrics& m = res.metrics;
    for (const PlacedPart& p : res.parts) m.pages = std::max(m.pages, p.page + 1);
    double used = 0.0;
    for (int i = 0; i < np; ++i) used += packer.area(i) - work[i].lost_tab_area;
    m.paper_used = m.pages > 0 ? used / (m.pages * o.page_width_mm * o.page_height_mm) : 0.0;
    m.tabs = strips_made;
    m.tab_pieces = trapezoids;
    m.tabs_shortened = strips_shortened;
    m.tabs_dropped = strips_dropped;
    m.labels_placed = labels_placed;
    m.labels_skipped = labels_skipped;
    m.edges_without_label = edges_unlabelled;
    m.labels_shrunk = labels_shrunk;
    const LayoutCheck check = check_layout(res);
    m.overlaps = check.overlaps + check.labels_outside;
    m.outside_margins = check.outside_margins;
    m.seam_print_mismatch_max = check.seam_print_mismatch_max;
    m.seams_without_tab = check.seams_without_tab;
    report_progress(o.progress, "layout", 1.0);
    res.seconds = clock.seconds();
    return res;
}

}  // namespace papercraft
