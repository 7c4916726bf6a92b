#pragma once
/// Stage 5a (DESIGN §8): every part's outline developed onto the plane by its surface's exact
/// development map, rings cut open along a generator, and the 3D paper model made by rolling a
/// triangulation of each flat outline back onto its surface.

#include <string>
#include <vector>

#include "papercraft/core/geometry.hpp"
#include "papercraft/core/mesh.hpp"
#include "papercraft/core/progress.hpp"
#include "papercraft/core/shared_map.hpp"
#include "papercraft/seams/seams.hpp"
#include "papercraft/segment/segmentation.hpp"

namespace papercraft {

/// A stretch of a flat loop that belongs to one seam (or to the ring cut).
struct FlatSeamPiece {
    int seam = -1;          ///< index into SeamGraph::seams; −1 for a ring cut
    int loop = 0;           ///< which loop of the flat part
    int begin = 0;          ///< first point index in the loop
    int count = 0;          ///< points in the piece (≥ 2), consecutive modulo the loop size
    bool reversed = false;  ///< runs against the seam's own direction
    int cut_twin = -1;      ///< for a ring-cut piece, the index of the other copy of the cut;
                        ///< −1 with seam −1: a free edge (a tube's closed end, glued to nothing)
};

/// One part, developed. Loops are closed polygons without a repeated last point; the outer loop
/// comes first and runs counter-clockwise (seen with the printed side up), holes clockwise.
struct FlatPart {
    int part = -1;
    SurfaceKind kind = SurfaceKind::Plane;
    std::vector<std::vector<Vec2>> loops;
    std::vector<FlatSeamPiece> pieces;
    bool ring_cut = false;       ///< cut open along a generator
    bool overlaps = false;       ///< the developed outline crosses itself
    std::string overlap_reason;  ///< why `overlaps`, for the report (empty when it does not)
    double area = 0.0;           ///< flat area, absolute
    int local_crossings_removed = 0;  ///< see remove_local_crossings()

    /// An outline that does not cross itself but runs clockwise as a whole (negative area): the
    /// paper it bounds is not the part's (a part wrapping a nearly closed surface, such as a
    /// tyre with one small hole, whose only loop is that hole; a mirrored half whose two ring
    /// seams print as two loops side by side).
    bool inside_out() const { return !overlaps && !loops.empty() && area < 0.0; }
};

/// The 3D paper model: one triangle mesh per part (vertices not shared across parts).
struct PaperModel {
    TriMesh mesh;
    std::vector<int> face_part;
    /// Largest relative difference between a 3D edge length and its flat length.
    double max_edge_change = 0.0;
    /// The same over edges farther than 2·min_edge·L from a cone's apex (within it the fan of
    /// triangles round the apex cannot follow the surface's curvature, which grows without
    /// bound there).
    double max_edge_change_off_apex = 0.0;
    /// Flat triangles (2D) with the same indices as mesh.F, for the layout.
    std::vector<Vec2> flat_vertices;
};

/// What a part's development reads (its faces; its surface, the options' sizes and its loops'
/// seam points; its kind, per loop its seams, per seam its points and direction), and what it
/// gives, with the seam of every use in its loops, in order, to renumber by.
struct UnfoldKey {
    std::vector<int> faces;
    std::vector<double> numbers;
    std::vector<int> shape;
    auto operator<=>(const UnfoldKey&) const = default;
};
struct UnfoldedPart {
    FlatPart flat;
    PaperModel model;
    std::vector<int> seams;
};
/// Parts developed by earlier unfold() calls on the same mesh, for the pipeline's split rounds
/// (parts split, seams and unfolding run again, most parts unchanged): a part whose development
/// has exactly the same inputs gets the flat part and paper model made before, with this call's
/// part and seam numbers: the same result as developing it again.
using UnfoldCache = SharedMap<UnfoldKey, UnfoldedPart>;

struct UnfoldOptions {
    /// Largest relative length change aimed at between a paper-model edge and its flat twin:
    /// it sets the triangle size from the surface's curvature (not reached within min_edge of a
    /// cone's apex, nor on a cylinder of radius below min_edge / sqrt(24·max_edge_change), nor
    /// where a part would need more than 20000 vertices). Range (0, 0.1].
    double max_edge_change = 5e-4;
    /// Largest flat triangle edge, fraction of L (keeps the paper model close to the surface on
    /// planes too, for the distance measure). Range (0, 1].
    double max_edge = 0.05;
    /// Smallest size bound of the triangulation, fraction of L: the finer rings around a cone's
    /// apex stop at this distance from it, and a cylinder's spacing does not go below it.
    /// Range (0, max_edge].
    double min_edge = 0.0001;
    /// The paper model's outline is the flat outline simplified within this, fraction of L
    /// (Douglas–Peucker; the flat outline the layout prints is not changed): the seams' points,
    /// a quarter of a millimetre apart on paper, are far denser than its triangles need.
    /// Range [0, 0.001]; 0 keeps every point.
    double model_outline_tolerance = 2e-5;
    /// The parts to develop (empty: every part). The others get a FlatPart with only their
    /// part id and nothing in the paper model: mirror_unfold() gives them their twins'.
    std::vector<bool> develop;
    ProgressCallback progress;
    /// Where developed parts are kept between calls, or null.
    UnfoldCache* cache = nullptr;

    /// Throws InvalidOptionError.
    void validate() const;
};

struct UnfoldResult {
    std::vector<FlatPart> parts;  ///< one per part, same order
    PaperModel model;
    /// Per seam, the flat length on part_a and on part_b (absolute; part_b's is 0 for borders).
    std::vector<std::array<double, 2>> seam_lengths;
    double seam_mismatch_max = 0.0;  ///< largest |l_a − l_b| / max(l_a, l_b)
    int overlapping_parts = 0;
    int inside_out_parts = 0;  ///< FlatPart::inside_out()
    /// Small loops cut out of flat outlines where they crossed themselves locally (at branch
    /// points, short zigzags of a seam); see unfold.cpp.
    int local_crossings_removed = 0;
    int empty_parts = 0;  ///< parts whose outline collapsed (no loop of three points): not printed
    int ring_cuts = 0;
    double seconds = 0.0;
};

/// Develops every part (every part options.develop names). Throws InvalidOptionError.
UnfoldResult unfold(const TriMesh& mesh, const Segmentation& segmentation, const SeamGraph& seams,
                    const UnfoldOptions& options = {});

/// Sets result's seam lengths, seam_mismatch_max and counts from its flat parts (in part order,
/// so the sums are the same for any thread count).
void tally_flat_parts(UnfoldResult& result, const SeamGraph& seams);

/// Settles where a flat outline crosses itself, first as a whole: the outline is replaced by
/// the boundary of its paper, where the loops' winding number is positive (paper twice over
/// printed once), if what is dropped as turned inside out is at most 10 % of what is kept and
/// no seam piece longer than 3 % of its loop's perimeter loses all its points (a ring cut's
/// copy may go, its twin then glued to nothing; a free edge never). A hole over the outline
/// becomes a notch in it, two holes over each other their union, and the paper may fall into
/// pieces (several outer loops, the largest first); slivers under 1 % of the paper go.
/// Where that is refused, loops are cut out one at a time where edges i and j of one loop cross:
/// the shorter way round between them (at most a quarter of the loop's points, or 8, and 2 % of
/// its area: a branch point a little off the seams' curves, a short zigzag of a seam); a way
/// round of any length that runs against its loop (turned inside out between two seams that
/// cross: no paper there) with at most 10 % of its loop's area; a way round through one branch
/// point (where one piece ends and the next begins) with at most 5 % of it (the corner's tip
/// over the part). The same rule for pieces left with no point. Where those cuts stop, the
/// paper's boundary is tried again on what is left. Returns the crossings removed (the
/// paper's boundary counts one). Where what is left has less paper than `min_paper` (absolute
/// area), nothing is removed (0): an outline whose crossings would leave only scraps of paper
/// stays as it is, over itself, for the pipeline to split the part.
int remove_local_crossings(FlatPart& part, double min_paper = 0.0);

/// True if any two non-adjacent edges of the polygons cross or touch.
bool polygons_self_intersect(const std::vector<std::vector<Vec2>>& loops);

}  // namespace papercraft
