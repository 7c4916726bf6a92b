// Raster packing.
//
// Page and shapes live on one grid of square cells (resolution r). A shape's raster marks every
// cell whose centre lies within distance gap/2 + r·√2/2 of the shape (inside it, or near its
// boundary): every point of the shape grown by gap/2 is then in a marked cell, so two shapes
// with disjoint rasters are at least `gap` apart. A placement is a whole-cell offset (i, j) of
// the raster on the page grid; the page border is tested exactly on the shape's bounding box,
// not on the raster, so shapes reach the margins.
//
// Rasterising is direct, without polygon offsetting: per row of cell centres, the spans inside
// the shape (even-odd crossings of the row with every edge) and, per edge, the span of the row
// within the growth distance of the edge (the row's chord of the capsule round the segment:
// its two end discs and the band between them). The spans of a row are merged into runs. An
// edge only visits the rows it crosses or comes near, so a raster costs O(edges · rows near an
// edge), not O(edges · rows). The edges are those of the shape simplified by Douglas–Peucker
// within r/10, the growth larger by as much; the bounding box is the exact shape's. Each item is
// simplified once and rasterised once per rotation (`Packer`); the repacks reuse the rasters.
//
// The search for one rotation scans rows from the top of the page down and, in each row,
// columns from the left; a collision of a raster run with an occupied page run skips the column
// past that page run (no position in between can be free for that run). A row offset is skipped
// whole when some raster row is wider than the longest free run of the page row under it (kept
// per page row), which is what makes a nearly full page fail fast.
//
// A placement keeps its rotation's index and its cell offset, so `refill` rebuilds one sheet's
// grid from the placements that stay and searches it for the items to place again;
// `fewer_sheets` is a local search made of such refills, two sheets at a time.
#include "papercraft/layout/detail/pack.hpp"

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <limits>
#include <numeric>
#include <random>

#include "papercraft/core/error.hpp"

namespace papercraft::layout_detail {

namespace {

struct Run {
    int a, b;  // inclusive columns
};

struct Raster {
    int width = 0, height = 0;  // cells
    std::vector<std::vector<Run>> rows;
    std::vector<int> widest;  // per row, its longest run (0: none)
    long cells = 0;
    double centroid_row = 0.0;  // mean row of the marked cells
    Box box;  // the rotated shape's exact bounds
    double rotation = 0.0;
    bool packing = true;  // among the rotations pack() tries
};

class PageGrid {
  public:
    PageGrid(int cols, int rows)
        : cols_(cols),
          words_((cols + 63) / 64),
          bits_(static_cast<size_t>(rows) * words_, 0),
          longest_free_(rows, cols) {}

    // The bits of word w that lie in the columns [lo, hi].
    static uint64_t span(int w, int lo, int hi) {
        uint64_t v = ~uint64_t(0);
        if (w == (lo >> 6)) v &= ~uint64_t(0) << (lo & 63);
        if (w == (hi >> 6) && (hi & 63) != 63) v &= (uint64_t(1) << ((hi & 63) + 1)) - 1;
        return v;
    }
    // First set bit in [lo, hi] of row y, or −1.
    int first_set(int y, int lo, int hi) const {
        const uint64_t* row = &bits_[static_cast<size_t>(y) * words_];
        for (int w = lo >> 6; w <= (hi >> 6); ++w)
            if (const uint64_t v = row[w] & span(w, lo, hi)) return w * 64 + __builtin_ctzll(v);
        return -1;
    }
    // First clear bit at or after c in row y (cols_ if none).
    int first_clear(int y, int c) const {
        const uint64_t* row = &bits_[static_cast<size_t>(y) * words_];
        for (int w = c >> 6; w < words_; ++w) {
            uint64_t v = ~row[w];
            if (w == (c >> 6)) v &= ~uint64_t(0) << (c & 63);
            if (v) return std::min(cols_, w * 64 + __builtin_ctzll(v));
        }
        return cols_;
    }
    void set(int y, int lo, int hi) {
        uint64_t* row = &bits_[static_cast<size_t>(y) * words_];
        for (int w = lo >> 6; w <= (hi >> 6); ++w) row[w] |= span(w, lo, hi);
    }
    // The longest run of free cells in row y (as of the last update(y)).
    int longest_free(int y) const { return longest_free_[y]; }
    // Recounts longest_free(y) after set() on row y.
    void update(int y) {
        int longest = 0;
        for (int c = 0; c < cols_;) {
            const int taken = first_set(y, c, cols_ - 1);
            longest = std::max(longest, (taken < 0 ? cols_ : taken) - c);
            if (taken < 0) break;
            c = first_clear(y, taken);
        }
        longest_free_[y] = longest;
    }

  private:
    int cols_;
    int words_;
    std::vector<uint64_t> bits_;
    std::vector<int> longest_free_;
};

struct Page {
    PageGrid grid;
    long free_cells;
};

// rotate(·, angle) with the sine and cosine taken once: the same arithmetic, the same values.
struct Turn {
    double c, s;
    explicit Turn(double angle) : c(std::cos(angle)), s(std::sin(angle)) {}
    Vec2 operator()(const Vec2& p) const { return {c * p.x() - s * p.y(), s * p.x() + c * p.y()}; }
};

// The chord of the row y through the capsule of radius R round the segment [A, B]: false if
// the row misses it.
bool capsule_chord(const Vec2& A, const Vec2& B, double R, double y, double& lo, double& hi) {
    lo = std::numeric_limits<double>::infinity();
    hi = -lo;
    for (const Vec2* P : {&A, &B}) {
        const double dy = y - P->y();
        if (std::abs(dy) <= R) {
            const double h = std::sqrt(R * R - dy * dy);
            lo = std::min(lo, P->x() - h);
            hi = std::max(hi, P->x() + h);
        }
    }
    // The band: points X = (A.x + s, y) with 0 ≤ (X − A)·d ≤ |d|² and |(X − A) × d| ≤ R|d|,
    // each a linear condition α·s + β ∈ [c0, c1] on s.
    const Vec2 d = B - A;
    const double len2 = d.squaredNorm();
    if (len2 > 0.0) {
        const double len = std::sqrt(len2);
        const double ey = y - A.y();
        double s0 = -std::numeric_limits<double>::infinity(), s1 = -s0;
        bool empty = false;
        auto limit = [&](double alpha, double beta, double c0, double c1) {
            if (alpha == 0.0) {
                if (beta < c0 || beta > c1) empty = true;
                return;
            }
            double t0 = (c0 - beta) / alpha, t1 = (c1 - beta) / alpha;
            if (t0 > t1) std::swap(t0, t1);
            s0 = std::max(s0, t0);
            s1 = std::min(s1, t1);
        };
        limit(d.x(), ey * d.y(), 0.0, len2);
        limit(-d.y(), ey * d.x(), -R * len, R * len);
        if (!empty && s0 <= s1) {
            lo = std::min(lo, A.x() + s0);
            hi = std::max(hi, A.x() + s1);
        }
    }
    return lo <= hi;
}

// Rasterises `shape` rotated by `rotation`, from `coarse`, its simplification within `slack`;
// pad cells around the bounding box. Inside the coarse loops or within grow + slack of their
// edges covers everything within `grow` of the shape: a point of the shape outside the coarse
// loops lies in the slack-wide stadium round the coarse edge that replaced the points near it.
Raster rasterize(const Loops& shape, const Loops& coarse, double slack, double rotation,
                 const PackParams& p, int pad) {
    Raster r;
    r.rotation = rotation;
    const Turn turn(rotation);
    for (const Loop& l : shape)
        for (const Vec2& v : l) r.box.add(turn(v));
    Loops rotated;
    for (const Loop& l : coarse) {
        Loop q;
        q.reserve(l.size());
        for (const Vec2& v : l) q.push_back(turn(v));
        rotated.push_back(std::move(q));
    }
    const double res = p.resolution_mm;
    const double grow = p.gap_mm / 2.0 + res * std::sqrt(0.5) + slack + 1e-3;
    const double ox = r.box.x0 - pad * res, oy = r.box.y0 - pad * res;
    r.width = static_cast<int>(std::ceil(r.box.width() / res)) + 2 * pad;
    r.height = static_cast<int>(std::ceil(r.box.height() / res)) + 2 * pad;
    r.rows.assign(r.height, {});
    auto row_y = [&](int v) { return oy + (v + 0.5) * res; };
    // Rows whose centre may lie in [y0, y1] (a superset; callers test exactly).
    auto rows_of = [&](double y0, double y1, int& v0, int& v1) {
        v0 = std::max(0, static_cast<int>(std::floor((y0 - oy) / res - 0.5)));
        v1 = std::min(r.height - 1, static_cast<int>(std::ceil((y1 - oy) / res - 0.5)));
    };
    // Marked cells per row as +1 at a span's first cell and −1 after its last: the runs are
    // where the running sum is positive.
    const int stride = r.width + 1;
    std::vector<int> cover(static_cast<size_t>(r.height) * stride, 0);
    auto add_span = [&](int v, double x0, double x1) {
        // Cells whose centre ox + (u + 0.5)·res lies in [x0, x1].
        const int u0 = std::max(0, static_cast<int>(std::ceil((x0 - ox) / res - 0.5)));
        const int u1 = std::min(r.width - 1, static_cast<int>(std::floor((x1 - ox) / res - 0.5)));
        if (u0 > u1) return;
        ++cover[static_cast<size_t>(v) * stride + u0];
        --cover[static_cast<size_t>(v) * stride + u1 + 1];
    };
    // Inside: even-odd crossings of each row's centre line.
    std::vector<std::pair<int, double>> crossings;  // (row, x)
    for (const Loop& l : rotated)
        for (size_t i = 0, k = l.size() - 1; i < l.size(); k = i++) {
            const Vec2& a = l[k];
            const Vec2& b = l[i];
            if (a.y() == b.y()) continue;
            int v0, v1;
            rows_of(std::min(a.y(), b.y()), std::max(a.y(), b.y()), v0, v1);
            for (int v = v0; v <= v1; ++v) {
                const double y = row_y(v);
                if ((a.y() > y) != (b.y() > y))
                    crossings.emplace_back(v,
                                           a.x() + (y - a.y()) * (b.x() - a.x()) / (b.y() - a.y()));
            }
        }
    std::sort(crossings.begin(), crossings.end());
    for (size_t k = 0; k < crossings.size();) {
        size_t e = k;
        while (e < crossings.size() && crossings[e].first == crossings[k].first) ++e;
        for (size_t m = k; m + 1 < e; m += 2)
            add_span(crossings[k].first, crossings[m].second, crossings[m + 1].second);
        k = e;
    }
    // Near the boundary: each edge's capsule.
    for (const Loop& l : rotated)
        for (size_t i = 0, k = l.size() - 1; i < l.size(); k = i++) {
            const Vec2& a = l[k];
            const Vec2& b = l[i];
            int v0, v1;
            rows_of(std::min(a.y(), b.y()) - grow, std::max(a.y(), b.y()) + grow, v0, v1);
            for (int v = v0; v <= v1; ++v) {
                double x0, x1;
                if (capsule_chord(a, b, grow, row_y(v), x0, x1)) add_span(v, x0, x1);
            }
        }
    for (int v = 0; v < r.height; ++v) {
        const int* c = &cover[static_cast<size_t>(v) * stride];
        auto& row = r.rows[v];
        int sum = 0;
        for (int u = 0; u < r.width; ++u) {
            const bool was = sum > 0;
            sum += c[u];
            if (sum > 0 && !was) row.push_back({u, u});
            if (sum > 0) row.back().b = u;
        }
        r.widest.push_back(0);
        for (const Run& run : row) {
            r.cells += run.b - run.a + 1;
            r.centroid_row += static_cast<double>(v) * (run.b - run.a + 1);
            r.widest.back() = std::max(r.widest.back(), run.b - run.a + 1);
        }
    }
    if (r.cells > 0) r.centroid_row /= static_cast<double>(r.cells);
    return r;
}

struct Spot {
    int i = -1, j = -1;
    bool found() const { return i >= 0; }
};

// Lowest-then-leftmost free offset of `r` on `page` with j ≥ min_j (and i < max_i_at_min_j on
// row min_j), or none.
Spot search(const PageGrid& page, const Raster& r, int imax, int jmax, int min_j,
            int max_i_at_min_j) {
    int hint = 0;  // raster row that collided last
    for (int j = jmax; j >= std::max(min_j, 0); --j) {
        // No offset in this row can work if a raster row is wider than every free run of the
        // page row under it.
        bool possible = true;
        for (int t = 0; t < r.height && possible; ++t) {
            const int v = (hint + t) % r.height;
            if (r.widest[v] > page.longest_free(j + v)) {
                possible = false;
                hint = v;
            }
        }
        if (!possible) continue;
        const int ilimit = j == min_j ? std::min(imax, max_i_at_min_j - 1) : imax;
        int i = 0;
        while (i <= ilimit) {
            int skip = -1;
            for (int t = 0; t < r.height && skip < 0; ++t) {
                const int v = (hint + t) % r.height;
                for (const Run& run : r.rows[v]) {
                    const int c = page.first_set(j + v, i + run.a, i + run.b);
                    if (c >= 0) {
                        const int end = page.first_clear(j + v, c);
                        skip = std::max(i + 1, end - run.a);
                        hint = v;
                        break;
                    }
                }
            }
            if (skip < 0) return {i, j};
            i = skip;
        }
    }
    return {};
}

}  // namespace

bool fits_page(const Loops& shape, double rotation, const PackParams& p) {
    const Turn turn(rotation);
    Box b;
    for (const Loop& l : shape)
        for (const Vec2& v : l) b.add(turn(v));
    return b.width() <= p.page_width_mm - 2 * p.margin_mm &&
           b.height() <= p.page_height_mm - 2 * p.margin_mm - p.reserve_bottom_mm;
}

struct Packer::Impl {
    PackParams p;
    int pad = 0;
    double pw = 0.0, ph = 0.0;  // printable area
    double y0 = 0.0;            // bottom of the packing area, y up
    int cols = 0, rows = 0;     // page grid
    std::vector<double> area;
    std::vector<std::vector<Raster>> rasters;  // per item, its fitting rotations in order

    Page empty_page() const;
    // Item k's best position on `page` by `rule` over its packing rotations (`all`: all its
    // rotations): false if none is free.
    bool try_page(const Page& page, size_t k, PlaceRule rule, bool all, Spot& best,
                  int& best_r) const;
    // Marks item k's raster `ri` at `spot` taken on `page` (number `page_index`) and says so in
    // `pl`.
    void put(Page& page, int page_index, size_t k, int ri, Spot spot, Placement& pl) const;
};

Packer::Packer(const std::vector<PackItem>& items, const PackParams& p)
    : impl_(std::make_unique<Impl>()) {
    Impl& m = *impl_;
    m.p = p;
    const double res = p.resolution_mm;
    const double slack = res / 10.0;  // simplification of the shapes for their rasters
    m.pad = static_cast<int>(std::ceil((p.gap_mm / 2.0 + res * std::sqrt(0.5) + slack) / res)) + 1;
    m.pw = p.page_width_mm - 2 * p.margin_mm;
    m.ph = p.page_height_mm - 2 * p.margin_mm - p.reserve_bottom_mm;
    m.y0 = p.margin_mm + p.reserve_bottom_mm;
    m.cols = static_cast<int>(std::ceil(m.pw / res)) + 2 * m.pad + 2;
    m.rows = static_cast<int>(std::ceil(m.ph / res)) + 2 * m.pad + 2;
    m.area.resize(items.size());
    m.rasters.resize(items.size());
    for (size_t k = 0; k < items.size(); ++k) {
        m.area[k] = items[k].area >= 0.0 ? items[k].area : region_area(items[k].shape);
        const Loops coarse = simplify(items[k].shape, slack);
        const std::vector<double>& rots = items[k].rotations;
        const size_t packing = items[k].packing_rotations < 0
                                   ? rots.size()
                                   : static_cast<size_t>(items[k].packing_rotations);
        bool fits = false;
        for (size_t q = 0; q < rots.size(); ++q)
            if (fits_page(items[k].shape, rots[q], p)) {
                m.rasters[k].push_back(rasterize(items[k].shape, coarse, slack, rots[q], p, m.pad));
                m.rasters[k].back().packing = q < packing;
                fits |= q < packing;
            }
        PAPERCRAFT_ASSERT(fits, "pack: an item fits no page");
    }
}

Packer::~Packer() = default;

double Packer::area(int k) const { return impl_->area.at(k); }

double Packer::raster_area() const {
    const Impl& m = *impl_;
    double cells = 0.0;
    for (const std::vector<Raster>& rs : m.rasters) {
        long fewest = std::numeric_limits<long>::max();
        for (const Raster& r : rs)
            if (r.packing) fewest = std::min(fewest, r.cells);
        cells += static_cast<double>(fewest);
    }
    return cells * m.p.resolution_mm * m.p.resolution_mm;
}

double Packer::printable_area() const { return impl_->pw * impl_->ph; }

std::vector<int> Packer::largest_first() const {
    std::vector<int> order(impl_->area.size());
    std::iota(order.begin(), order.end(), 0);
    std::stable_sort(order.begin(), order.end(),
                     [&](int a, int b) { return impl_->area[a] > impl_->area[b]; });
    return order;
}

Page Packer::Impl::empty_page() const {
    return {PageGrid(cols, rows), static_cast<long>(cols) * rows};
}

bool Packer::Impl::try_page(const Page& page, size_t k, PlaceRule rule, bool all, Spot& best,
                            int& best_r) const {
    const std::vector<Raster>& rs = rasters[k];
    const double res = p.resolution_mm;
    // Each rotation's highest free position (y up: its largest row offset j), then the one
    // whose bottom row j (BottomEdge) or centroid row j + centroid_row (Centroid) is highest,
    // leftmost on ties. The search of a rotation starts no lower than the row that could still
    // beat the best so far.
    const bool by_centroid = rule == PlaceRule::Centroid;
    best = {};
    best_r = -1;
    double best_height = 0.0;
    for (size_t ri = 0; ri < rs.size(); ++ri) {
        const Raster& r = rs[ri];
        if ((!all && !r.packing) || r.cells > page.free_cells) continue;
        const int imax = static_cast<int>(std::floor((pw - r.box.width()) / res + 1e-9));
        const int jmax = static_cast<int>(std::floor((ph - r.box.height()) / res + 1e-9));
        if (imax < 0 || jmax < 0) continue;
        const double lift = by_centroid ? r.centroid_row : 0.0;
        const int min_j = best.found() ? static_cast<int>(std::floor(best_height - lift)) : 0;
        const bool same_row_only = best.found() && !by_centroid;
        const Spot s = search(page.grid, r, imax, jmax, min_j, same_row_only ? best.i : imax + 1);
        if (!s.found()) continue;
        const double height = s.j + lift;
        if (!best.found() || height > best_height || (height == best_height && s.i < best.i)) {
            best = s;
            best_r = static_cast<int>(ri);
            best_height = height;
        }
    }
    return best.found();
}

void Packer::Impl::put(Page& page, int page_index, size_t k, int ri, Spot spot,
                       Placement& pl) const {
    const Raster& r = rasters[k][ri];
    for (int v = 0; v < r.height; ++v) {
        for (const Run& run : r.rows[v]) {
            page.grid.set(spot.j + v, spot.i + run.a, spot.i + run.b);
            page.free_cells -= run.b - run.a + 1;
        }
        if (!r.rows[v].empty()) page.grid.update(spot.j + v);
    }
    const double res = p.resolution_mm;
    pl.page = page_index;
    pl.rotation = r.rotation;
    pl.translation = Vec2(p.margin_mm + spot.i * res - r.box.x0, y0 + spot.j * res - r.box.y0);
    pl.shape = ri;
    pl.cell_i = spot.i;
    pl.cell_j = spot.j;
}

std::vector<Placement> Packer::pack(const std::vector<int>& first, PlaceRule rule) const {
    const Impl& m = *impl_;
    const size_t n = m.area.size();
    std::vector<size_t> order;
    for (int k : largest_first()) order.push_back(static_cast<size_t>(k));
    if (!first.empty()) {
        std::vector<char> early(n, 0);
        std::vector<size_t> front;
        for (int k : first) {
            PAPERCRAFT_ASSERT(k >= 0 && static_cast<size_t>(k) < n && !early[k],
                              "pack: bad index in PackParams::first");
            early[k] = 1;
            front.push_back(static_cast<size_t>(k));
        }
        for (size_t k : order)
            if (!early[k]) front.push_back(k);
        order = std::move(front);
    }

    std::vector<Placement> out(n);
    std::vector<Page> pages;
    for (size_t k : order) {
        Spot spot;
        int ri = -1;
        int page_index = -1;
        for (size_t pg = 0; pg < pages.size(); ++pg)
            if (m.try_page(pages[pg], k, rule, false, spot, ri)) {
                page_index = static_cast<int>(pg);
                break;
            }
        if (page_index < 0) {
            pages.push_back(m.empty_page());
            page_index = static_cast<int>(pages.size()) - 1;
            const bool ok = m.try_page(pages.back(), k, rule, false, spot, ri);
            PAPERCRAFT_ASSERT(ok, "pack: an item does not fit an empty page");
        }
        m.put(pages[page_index], page_index, k, ri, spot, out[k]);
    }
    return out;
}

std::optional<std::vector<Placement>> Packer::refill(const std::vector<Placement>& placements,
                                                     int page, const std::vector<int>& add,
                                                     PlaceRule rule,
                                                     std::vector<int>* spilled) const {
    const Impl& m = *impl_;
    PAPERCRAFT_ASSERT(placements.size() == m.area.size(), "refill: one placement per item");
    std::vector<char> moving(placements.size(), 0);
    for (int k : add) moving.at(k) = 1;
    std::vector<Placement> out = placements;
    Page grid = m.empty_page();
    for (size_t k = 0; k < placements.size(); ++k)
        if (placements[k].page == page && !moving[k]) {
            const Placement& pl = placements[k];
            PAPERCRAFT_ASSERT(pl.shape >= 0, "refill: a placement not made by this packer");
            m.put(grid, page, k, pl.shape, {pl.cell_i, pl.cell_j}, out[k]);
        }
    for (int k : add) {
        Spot spot;
        int ri = -1;
        if (m.try_page(grid, static_cast<size_t>(k), rule, true, spot, ri)) {
            m.put(grid, page, static_cast<size_t>(k), ri, spot, out[k]);
        } else if (spilled) {
            spilled->push_back(k);
            out[k].page = -1;
        } else {
            return std::nullopt;
        }
    }
    return out;
}

int sheets_used(const std::vector<Placement>& placements) {
    int sheets = 0;
    for (const Placement& x : placements) sheets = std::max(sheets, x.page + 1);
    return sheets;
}

bool sheet_search_may_help(const Packer& packer, int sheets, const SheetSearchParams& params) {
    return sheets > std::max(params.min_sheets, 1) &&
           packer.raster_area() <= params.max_fill * (sheets - 1) * packer.printable_area();
}

SheetSearch fewer_sheets(const Packer& packer, std::vector<Placement> placements,
                         const SheetSearchParams& params) {
    const int n = static_cast<int>(placements.size());
    auto fills = [&](const std::vector<Placement>& pl) {
        std::vector<double> fill(sheets_used(pl), 0.0);
        for (int k = 0; k < n; ++k) fill[pl[k].page] += packer.area(k);
        return fill;
    };
    auto score = [&](const std::vector<Placement>& pl) {
        double s = 0.0;
        for (double f : fills(pl)) s += f * f;
        return s;
    };
    auto on = [&](const std::vector<Placement>& pl, int page) {
        std::vector<int> items;
        for (int k = 0; k < n; ++k)
            if (pl[k].page == page) items.push_back(k);
        return items;
    };
    auto by_area = [&](std::vector<int>& items) {
        std::stable_sort(items.begin(), items.end(),
                         [&](int a, int b) { return packer.area(a) > packer.area(b); });
    };
    auto take = [](std::vector<int>& from, size_t pick) {
        const int k = from[pick];
        from.erase(from.begin() + static_cast<std::ptrdiff_t>(pick));
        return k;
    };
    SheetSearch out;
    out.score = score(placements);
    const bool search = sheet_search_may_help(packer, sheets_used(placements), params);
    std::mt19937 rng(params.seed);
    for (int since = 0; search && out.tries < params.max_tries && since < params.patience;
         ++out.tries) {
        // Once a sheet is saved, the next one may be out of reach: the search stops then (it
        // would only fill the sheets left fuller, for as long as its patience lasts).
        const int sheets = sheets_used(placements);
        if (!sheet_search_may_help(packer, sheets, params)) break;
        if (params.give_up && params.give_up(out.tries)) break;
        ++since;
        if (params.progress && out.tries % 64 == 0)
            params.progress(static_cast<double>(out.tries) / params.max_tries);
        // From sheet `from` (the emptiest one half the time) to sheet `to`: one or two items,
        // with some of `to`'s lifted and placed again with them, the largest first half the
        // time, else with neighbours swapped now and then, or all shuffled. What finds no room
        // on `to` goes back to `from`.
        const std::vector<double> fill = fills(placements);
        const int emptiest =
            static_cast<int>(std::min_element(fill.begin(), fill.end()) - fill.begin());
        const int from = rng() % 2 ? emptiest : static_cast<int>(rng() % sheets);
        int to = static_cast<int>(rng() % (sheets - 1));
        if (to >= from) ++to;
        std::vector<int> there = on(placements, from), here = on(placements, to);
        std::vector<int> add;
        const int moving =
            std::min(static_cast<int>(there.size()), 1 + static_cast<int>(rng() % 2));
        for (int q = 0; q < moving; ++q) add.push_back(take(there, rng() % there.size()));
        const int lift = static_cast<int>(rng() % (std::min(here.size(), params.max_lift) + 1));
        for (int q = 0; q < lift; ++q) add.push_back(take(here, rng() % here.size()));
        by_area(add);
        const unsigned order = rng() % 4;
        if (order == 1)
            for (size_t q = 0; q + 1 < add.size(); ++q)
                if (rng() % 3 == 0) std::swap(add[q], add[q + 1]);
        if (order == 2)
            for (size_t q = add.size(); q > 1; --q) std::swap(add[q - 1], add[rng() % q]);
        const PlaceRule rule = rng() % 2 ? PlaceRule::Centroid : PlaceRule::BottomEdge;
        std::vector<int> spilled;
        std::optional<std::vector<Placement>> r =
            packer.refill(placements, to, add, rule, &spilled);
        if (spilled.size() == add.size()) continue;
        if (!spilled.empty()) {
            by_area(spilled);
            std::optional<std::vector<Placement>> back = packer.refill(*r, from, spilled, rule);
            if (!back) {  // the whole of `from` again
                spilled.insert(spilled.end(), there.begin(), there.end());
                by_area(spilled);
                back = packer.refill(*r, from, spilled, rule);
            }
            if (!back) continue;
            r = std::move(back);
        }
        // A sheet left empty: the later ones move up.
        if (on(*r, from).empty())
            for (Placement& x : *r)
                if (x.page > from) --x.page;
        const double s = score(*r);
        if (s < out.score) continue;
        if (s > out.score) since = 0;
        placements = std::move(*r);
        out.score = s;
    }
    out.as_few = search && !sheet_search_may_help(packer, sheets_used(placements), params);
    out.placements = std::move(placements);
    return out;
}

std::vector<Placement> pack(const std::vector<PackItem>& items, const PackParams& p) {
    return Packer(items, p).pack(p.first, p.rule);
}

}  // namespace papercraft::layout_detail
