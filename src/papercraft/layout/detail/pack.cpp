// Raster packing.
//
// Page and shapes live on one grid of square cells (resolution r). A shape's raster marks every
// cell whose centre lies inside the shape grown by gap/2 + r·√2/2: the shape grown by gap/2 is
// then inside the marked cells, so two shapes with disjoint rasters are at least `gap` apart.
// A placement is a whole-cell offset (i, j) of the raster on the page grid; the page border is
// tested exactly on the shape's bounding box, not on the raster, so shapes reach the margins.
//
// The search for one rotation scans rows from the top of the page down and, in each row,
// columns from the left; a collision of a raster run with an occupied page run skips the column
// past that page run (no position in between can be free for that run).
#include "papercraft/layout/detail/pack.hpp"

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <numeric>

#include "papercraft/core/error.hpp"

namespace papercraft::layout_detail {

namespace {

struct Run {
    int a, b;  // inclusive columns
};

struct Raster {
    int width = 0, height = 0;  // cells
    std::vector<std::vector<Run>> rows;
    long cells = 0;
    Box box;  // the rotated shape's exact bounds
    double rotation = 0.0;
};

class PageGrid {
  public:
    PageGrid(int cols, int rows)
        : cols_(cols), words_((cols + 63) / 64), bits_(static_cast<size_t>(rows) * words_, 0) {}

    // First set bit in [lo, hi] of row y, or −1.
    int first_set(int y, int lo, int hi) const {
        const uint64_t* row = &bits_[static_cast<size_t>(y) * words_];
        for (int w = lo >> 6; w <= (hi >> 6); ++w) {
            uint64_t v = row[w];
            if (w == (lo >> 6)) v &= ~uint64_t(0) << (lo & 63);
            if (w == (hi >> 6) && (hi & 63) != 63) v &= (uint64_t(1) << ((hi & 63) + 1)) - 1;
            if (v) return w * 64 + __builtin_ctzll(v);
        }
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
        for (int c = lo; c <= hi; ++c) row[c >> 6] |= uint64_t(1) << (c & 63);
    }

  private:
    int cols_;
    int words_;
    std::vector<uint64_t> bits_;
};

struct Page {
    PageGrid grid;
    long free_cells;
};

// Rasterises `shape` rotated by `rotation`; pad cells around the bounding box.
Raster rasterize(const Loops& shape, double rotation, const PackParams& p, int pad) {
    Raster r;
    r.rotation = rotation;
    Loops rotated;
    for (const Loop& l : shape) {
        Loop q;
        q.reserve(l.size());
        for (const Vec2& v : l) q.push_back(rotate(v, rotation));
        rotated.push_back(std::move(q));
    }
    r.box = bounds(rotated);
    const double res = p.resolution_mm;
    const Loops grown = offset(rotated, p.gap_mm / 2.0 + res * std::sqrt(0.5) + 1e-3);
    const double ox = r.box.x0 - pad * res, oy = r.box.y0 - pad * res;
    r.width = static_cast<int>(std::ceil(r.box.width() / res)) + 2 * pad;
    r.height = static_cast<int>(std::ceil(r.box.height() / res)) + 2 * pad;
    r.rows.assign(r.height, {});
    std::vector<double> xs;
    for (int v = 0; v < r.height; ++v) {
        const double y = oy + (v + 0.5) * res;
        xs.clear();
        for (const Loop& l : grown)
            for (size_t i = 0, k = l.size() - 1; i < l.size(); k = i++) {
                const Vec2& a = l[k];
                const Vec2& b = l[i];
                if ((a.y() > y) != (b.y() > y))
                    xs.push_back(a.x() + (y - a.y()) * (b.x() - a.x()) / (b.y() - a.y()));
            }
        std::sort(xs.begin(), xs.end());
        for (size_t k = 0; k + 1 < xs.size(); k += 2) {
            // Cells whose centre ox + (u + 0.5)·res lies in [xs[k], xs[k+1]].
            int u0 = static_cast<int>(std::ceil((xs[k] - ox) / res - 0.5));
            int u1 = static_cast<int>(std::floor((xs[k + 1] - ox) / res - 0.5));
            u0 = std::max(u0, 0);
            u1 = std::min(u1, r.width - 1);
            if (u0 > u1) continue;
            auto& row = r.rows[v];
            if (!row.empty() && row.back().b >= u0 - 1)
                row.back().b = std::max(row.back().b, u1);
            else
                row.push_back({u0, u1});
            r.cells += u1 - u0 + 1;
        }
    }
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
    Box b;
    for (const Loop& l : shape)
        for (const Vec2& v : l) b.add(rotate(v, rotation));
    return b.width() <= p.page_width_mm - 2 * p.margin_mm &&
           b.height() <= p.page_height_mm - 2 * p.margin_mm - p.reserve_bottom_mm;
}

std::vector<Placement> pack(const std::vector<PackItem>& items, const PackParams& p) {
    const double res = p.resolution_mm;
    const int pad = static_cast<int>(std::ceil((p.gap_mm / 2.0 + res * std::sqrt(0.5)) / res)) + 1;
    const double pw = p.page_width_mm - 2 * p.margin_mm;
    const double ph = p.page_height_mm - 2 * p.margin_mm - p.reserve_bottom_mm;
    const double y0 = p.margin_mm + p.reserve_bottom_mm;  // bottom of the packing area, y up
    const int cols = static_cast<int>(std::ceil(pw / res)) + 2 * pad + 2;
    const int rows = static_cast<int>(std::ceil(ph / res)) + 2 * pad + 2;

    std::vector<double> area(items.size());
    for (size_t k = 0; k < items.size(); ++k) area[k] = region_area(items[k].shape);
    std::vector<size_t> order(items.size());
    std::iota(order.begin(), order.end(), 0);
    std::stable_sort(order.begin(), order.end(),
                     [&](size_t a, size_t b) { return area[a] > area[b]; });
    if (!p.first.empty()) {
        std::vector<char> early(items.size(), 0);
        std::vector<size_t> front;
        for (int k : p.first) {
            PAPERCRAFT_ASSERT(k >= 0 && static_cast<size_t>(k) < items.size() && !early[k],
                              "pack: bad index in PackParams::first");
            early[k] = 1;
            front.push_back(static_cast<size_t>(k));
        }
        for (size_t k : order)
            if (!early[k]) front.push_back(k);
        order = std::move(front);
    }

    std::vector<Placement> out(items.size());
    std::vector<Page> pages;
    for (size_t k : order) {
        std::vector<Raster> rasters;
        for (double rot : items[k].rotations)
            if (fits_page(items[k].shape, rot, p))
                rasters.push_back(rasterize(items[k].shape, rot, p, pad));
        PAPERCRAFT_ASSERT(!rasters.empty(), "pack: an item fits no page");

        auto try_page = [&](const Page& page, Spot& best, int& best_r) {
            best = {};
            best_r = -1;
            for (size_t ri = 0; ri < rasters.size(); ++ri) {
                const Raster& r = rasters[ri];
                if (r.cells > page.free_cells) continue;
                const int imax = static_cast<int>(std::floor((pw - r.box.width()) / res + 1e-9));
                const int jmax = static_cast<int>(std::floor((ph - r.box.height()) / res + 1e-9));
                if (imax < 0 || jmax < 0) continue;
                const int min_j = best.found() ? best.j : 0;
                const int max_i = best.found() ? best.i : imax + 1;
                const Spot s =
                    search(page.grid, r, imax, jmax, min_j, best.found() ? max_i : imax + 1);
                if (s.found() &&
                    (!best.found() || s.j > best.j || (s.j == best.j && s.i < best.i))) {
                    best = s;
                    best_r = static_cast<int>(ri);
                }
            }
            return best.found();
        };

        Spot spot;
        int ri = -1;
        int page_index = -1;
        for (size_t pg = 0; pg < pages.size(); ++pg)
            if (try_page(pages[pg], spot, ri)) {
                page_index = static_cast<int>(pg);
                break;
            }
        if (page_index < 0) {
            pages.push_back({PageGrid(cols, rows), static_cast<long>(cols) * rows});
            page_index = static_cast<int>(pages.size()) - 1;
            const bool ok = try_page(pages.back(), spot, ri);
            PAPERCRAFT_ASSERT(ok, "pack: an item does not fit an empty page");
        }
        Page& page = pages[page_index];
        const Raster& r = rasters[ri];
        for (int v = 0; v < r.height; ++v)
            for (const Run& run : r.rows[v]) {
                page.grid.set(spot.j + v, spot.i + run.a, spot.i + run.b);
                page.free_cells -= run.b - run.a + 1;
            }
        Placement& pl = out[k];
        pl.page = page_index;
        pl.rotation = r.rotation;
        pl.translation = Vec2(p.margin_mm + spot.i * res - r.box.x0, y0 + spot.j * res - r.box.y0);
    }
    return out;
}

}  // namespace papercraft::layout_detail
