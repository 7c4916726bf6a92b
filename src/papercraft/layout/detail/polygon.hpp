#pragma once
/// Planar polygon helpers of the layout, in millimetres. Area tests, offsets and unions go
/// through Clipper on a 1 µm integer grid (exact there); nothing else sees Clipper's types.

#include <limits>
#include <memory>
#include <vector>

#include "papercraft/core/geometry.hpp"
#include "papercraft/core/mesh.hpp"

namespace papercraft::layout_detail {

using Loop = std::vector<Vec2>;   ///< closed polygon, no repeated last point
using Loops = std::vector<Loop>;  ///< a region: loops filled even-odd (outer + holes)

/// The Clipper grid: coordinates are rounded to this many units per millimetre (1 µm).
inline constexpr double kGridPerMm = 1000.0;
/// A finer grid (10 nm) for decisions that must see features under a micrometre, such as an
/// outline that doubles back on itself 0.3 µm away (the tab candidates' tests).
inline constexpr double kFineGridPerMm = 100000.0;

/// Axis-aligned box; empty until a point is added.
struct Box {
    double x0 = std::numeric_limits<double>::infinity();
    double y0 = std::numeric_limits<double>::infinity();
    double x1 = -std::numeric_limits<double>::infinity();
    double y1 = -std::numeric_limits<double>::infinity();

    void add(const Vec2& p);
    void add(const Loop& loop);
    void add(const Loops& loops);
    bool empty() const { return x0 > x1; }
    double width() const { return empty() ? 0.0 : x1 - x0; }
    double height() const { return empty() ? 0.0 : y1 - y0; }
    /// True if the closed boxes share a point.
    bool touches(const Box& o) const;
};
Box bounds(const Loops& loops);

// signed_area(): core/geometry.hpp.
/// Area of a region after even-odd normalisation, mm² (on the 1 µm grid).
double region_area(const Loops& region);
/// Area of a ∩ b, mm², on the 1 µm grid: 0 for regions that only touch.
double intersection_area(const Loops& a, const Loops& b);
/// Area of a \ b, mm².
double difference_area(const Loops& a, const Loops& b);
/// Union of regions, normalised: outer loops counter-clockwise, holes clockwise.
Loops unite(const std::vector<Loops>& regions);
/// Region grown (delta > 0) or shrunk (delta < 0) by |delta| mm; mitred corners (limit 2).
Loops offset(const Loops& region, double delta_mm);
/// Douglas–Peucker simplification of each loop with tolerance `tolerance_mm`: every input
/// point stays within the tolerance of its loop's simplified chain. A loop that collapses to a
/// segment is kept as its two end points (no area, but its points are still covered).
Loops simplify(const Loops& region, double tolerance_mm);

/// Even-odd point-in-region test.
bool contains(const Loops& region, const Vec2& p);
/// Distance from p to the nearest loop edge.
double boundary_distance(const Loops& region, const Vec2& p);

/// Centre and radius of (approximately) the largest circle inside the region: the pole of
/// inaccessibility by the polylabel algorithm (quadtree of cells, best-first), to `precision`.
struct Pole {
    Vec2 center = Vec2::Zero();
    double radius = 0.0;
};
Pole pole_of_inaccessibility(const Loops& region, double precision_mm);

/// Convex hull, counter-clockwise, without collinear points.
Loop convex_hull(std::vector<Vec2> points);
/// Rotations (radians, counter-clockwise) that bring each hull edge onto the x axis, sorted by
/// the area of the resulting bounding box, smallest first.
std::vector<double> hull_edge_rotations(const Loop& hull);

/// p rotated counter-clockwise by `angle` about the origin.
Vec2 rotate(const Vec2& p, double angle);

/// A region kept on the Clipper grid for repeated tests against small polygons (the tabs and
/// labels of one part). The results are those of Clipper on the whole region, but a test only
/// costs the edges near the polygon: the region's large pieces keep their edges indexed by
/// height, and a test uses the edges that come near the polygon's bounding box, joined outside
/// it with the winding the rest of the region has there. Adding is cheap (no union is formed);
/// copies share the pieces.
class Region {
  public:
    /// An empty region on a grid of `grid_per_mm` units per mm (> 0).
    explicit Region(double grid_per_mm = kGridPerMm);
    explicit Region(const Loops& region, double grid_per_mm = kGridPerMm);
    ~Region();
    Region(const Region&);
    Region& operator=(const Region&);

    /// Adds a region (union).
    void add(const Loops& region);
    /// Area of this ∩ other, mm².
    double intersection_area(const Loops& other) const;
    /// Area of this ∩ other, mm², looking only where both bounding boxes meet. Symmetric to
    /// the last bit: a.intersection_area(b) == b.intersection_area(a). Both on one grid.
    double intersection_area(const Region& other) const;
    /// Area of other \ this, mm².
    double area_outside(const Loops& other) const;
    const Box& box() const { return box_; }

  private:
    struct Piece;
    struct Impl;
    std::unique_ptr<Impl> impl_;
    Box box_;
};

}  // namespace papercraft::layout_detail
