#pragma once
/// Packing of true shapes onto pages: first-fit decreasing over pages, bottom-left-style
/// placement on a conservative raster (a cell is occupied when the shape grown by half the gap
/// could touch it), several rotations per shape; then a local search between the sheets for
/// fewer of them. Deterministic. Coordinates: millimetres, y up, origin at the page's
/// bottom-left corner.

#include <functional>
#include <memory>
#include <optional>
#include <vector>

#include "papercraft/layout/detail/polygon.hpp"

namespace papercraft::layout_detail {

/// Where an item goes on a page, among the free positions of all its rotations (page terms, y
/// down; ties go leftmost). Each rotation's candidate is its highest free position.
enum class PlaceRule {
    BottomEdge,  ///< the position whose bottom edge is highest
    Centroid,    ///< the position whose centroid is highest (the shape's mass, not its lowest point)
};

struct PackParams {
    double page_width_mm = 210.0;
    double page_height_mm = 297.0;
    double margin_mm = 10.0;
    double gap_mm = 2.0;             ///< shapes on a page end up at least this far apart
    double resolution_mm = 0.5;      ///< raster cell size
    double reserve_bottom_mm = 0.0;  ///< kept free at the bottom of the printable area
    /// Items placed before all others, in this order (indices into the items); the rest follow
    /// largest area first.
    std::vector<int> first;
    PlaceRule rule = PlaceRule::BottomEdge;
};

struct PackItem {
    /// The region to place, any position: loops filled even-odd (a part, its holes and its tabs,
    /// which only touch it); its exact points bound it on the page.
    Loops shape;
    std::vector<double> rotations;  ///< counter-clockwise, radians; tried in this order
    /// The shape's area, mm², which orders the packing; < 0: region_area(shape) is used.
    double area = -1.0;
    /// pack() tries the first this many rotations (< 0: all); Packer::refill, all of them.
    int packing_rotations = -1;
};

/// Where an item went: its points p go to rotate(p, rotation) + translation on page `page`.
struct Placement {
    int page = -1;
    double rotation = 0.0;
    Vec2 translation = Vec2::Zero();
    /// The packer's own record of it (which of the item's rotations, at which raster cell), so
    /// a sheet can be rebuilt by Packer::refill.
    int shape = -1;
    int cell_i = 0, cell_j = 0;
};

/// Places every item. Precondition: each item fits an empty page in one of its rotations
/// (checked by the caller); asserts otherwise. Items are placed largest area first (ties by
/// index); each goes on the first page where it fits, at the position params.rule picks over
/// its rotations.
std::vector<Placement> pack(const std::vector<PackItem>& items, const PackParams& params);

/// The same packing as a reusable object: every item is rasterised once in each of its
/// rotations that fit the page, then `pack()` may run as often as wanted (repacks in another
/// order cost only the search). `pack(items, p)` equals `Packer(items, p).pack(p.first, p.rule)`.
class Packer {
  public:
    /// Asserts when an item fits the page in none of its rotations.
    Packer(const std::vector<PackItem>& items, const PackParams& params);
    ~Packer();
    Packer(const Packer&) = delete;
    Packer& operator=(const Packer&) = delete;

    /// Places every item: those in `first` (indices, no repeats) first and in that order, then
    /// the rest largest area first (ties by index), each where `rule` puts it.
    std::vector<Placement> pack(const std::vector<int>& first = {},
                                PlaceRule rule = PlaceRule::BottomEdge) const;
    /// Sheet `page` of `placements` (this packer's) made again: its items not in `add` stay
    /// where they are, then the items of `add` (from any sheet, or from this one, to be placed
    /// again) are placed on it in that order, each where `rule` puts it. nullopt when one of
    /// them finds no room; else the placements with the items of `add` on `page`.
    /// With `spilled`, an item of `add` that finds no room is appended to it (its page −1)
    /// instead.
    std::optional<std::vector<Placement>> refill(const std::vector<Placement>& placements, int page,
                                                 const std::vector<int>& add, PlaceRule rule,
                                                 std::vector<int>* spilled = nullptr) const;
    /// The area the items' rasters take (each in its packing rotation with the fewest cells),
    /// mm²: the shapes grown by half the gap, and a little more.
    double raster_area() const;
    /// Width × height of the area the items are packed in on a sheet, mm².
    double printable_area() const;
    /// Area of item k's shape, mm² (the packing order's key: PackItem::area if given).
    double area(int k) const;
    /// The items largest area first, ties by index: the order pack() places the rest in.
    std::vector<int> largest_first() const;

  private:
    struct Impl;
    std::unique_ptr<Impl> impl_;
};

struct SheetSearchParams {
    int min_sheets = 1;  ///< stop there (the rasters' area at full use: none fewer)
    int max_tries = 3000;
    /// Stop after this many tries in a row without a better score. Session 21: 500 → 1500,
    /// bunny.obj 4 sheets → 3 again (its seams' prints reshaped, chain 1 finds them at try
    /// 2 483; of 16 seeds, 12 do within 3 000 tries, half of those within 850), libcgal-demo's
    /// dragknob 2 → 1; layout +2.2 s on bunny.obj, the 140 libcgal-demo kits' runs +9 %.
    int patience = 1500;
    size_t max_lift = 8;  ///< items of the receiving sheet placed again, at most
    /// No search when a sheet fewer would need the items' rasters (Packer::raster_area) to
    /// cover more than this fraction of those sheets' printable area. Measured on the 20 shared
    /// and 140 libcgal-demo kits (session 17): the search saved a sheet needing up to 0.720
    /// (bunny.obj at 200 mm), and none of the nine needing 0.727–0.750.
    double max_fill = 0.73;
    unsigned seed = 1;
    /// Called every 64 tries with the fraction of max_tries done; it may throw to stop the
    /// search (the layout's progress report, which throws CancelledError when asked to stop).
    std::function<void(double)> progress = {};
    /// Called before every try with the tries made; true stops the search (the layout's other
    /// chain, which saved as many sheets as may be saved in fewer tries: this one cannot win).
    std::function<bool(int)> give_up = {};
};

struct SheetSearch {
    std::vector<Placement> placements;
    double score = 0.0;  ///< Σ (shapes' area on a sheet)², mm⁴
    int tries = 0;
    /// It searched and stopped because a sheet fewer is out of reach: no search saves more.
    bool as_few = false;
};

/// The number of sheets `placements` use (the highest page, plus one).
int sheets_used(const std::vector<Placement>& placements);

/// Whether a sheet fewer than `sheets` is within the search's reach: more than
/// params.min_sheets, and the items' rasters would cover at most params.max_fill of the
/// sheets left. fewer_sheets() searches only if it is.
bool sheet_search_may_help(const Packer& packer, int sheets, const SheetSearchParams& params);

/// A local search for fewer sheets than `placements` (made by `packer`, or by one with the same
/// items and more rotations after theirs) use. Each try moves
/// one or two items from one sheet (the emptiest, half the time) to another, with up to
/// `max_lift` of that sheet's items lifted and placed again with them (largest first half the
/// time; one rule or the other); what finds no room there goes back to the sheet the items came
/// from.
/// A try is kept when the sum of the squares of the sheets' shape areas does not drop: full
/// sheets fill up and the emptiest empties (an empty sheet is dropped, the later ones move up).
/// No search where a sheet fewer is out of reach (sheet_search_may_help), and it stops where the
/// next sheet fewer is (at params.min_sheets at the latest), after max_tries, or after
/// `patience` tries without a higher score.
/// Deterministic for a seed.
SheetSearch fewer_sheets(const Packer& packer, std::vector<Placement> placements,
                         const SheetSearchParams& params);

/// True if `shape` rotated by `rotation` fits in the printable area (its bounding box does).
bool fits_page(const Loops& shape, double rotation, const PackParams& params);

}  // namespace papercraft::layout_detail
