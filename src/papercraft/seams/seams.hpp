#pragma once
/// Stage 4 (paper §5, DESIGN §7): the seams between neighbouring parts as smooth curves lying
/// on both parts' surfaces, the branch points where three or more parts meet, and every part's
/// outline as closed loops of seams.

#include <array>
#include <optional>
#include <string>
#include <vector>

#include "papercraft/core/mesh.hpp"
#include "papercraft/core/progress.hpp"
#include "papercraft/core/shared_map.hpp"
#include "papercraft/core/topology.hpp"
#include "papercraft/preprocess/symmetry.hpp"
#include "papercraft/segment/segmentation.hpp"

namespace papercraft {

/// What a seam curve's solve reads (both surfaces, its end points, reach, bending, tolerance
/// and spacing; the chain of mesh vertices, in the seam's direction; ring or not), and what it
/// gives.
struct SeamCurveKey {
    std::vector<double> numbers;
    std::vector<int> chain;
    bool closed = false;
    auto operator<=>(const SeamCurveKey&) const = default;
};
struct SeamCurve {
    std::vector<Vec3> points;
    bool replaced = false;
};
/// What moving a branch point to where two of its seams cross reads (the three seams' points
/// and directions, the three surfaces, reach, spacing, tolerance), and what it gives: the three
/// seams' new points and the branch point's place.
struct LensKey {
    std::vector<double> numbers;
    auto operator<=>(const LensKey&) const = default;
};
struct LensMove {
    std::array<std::vector<Vec3>, 3> points;  ///< the seams in, out and third
    Vec3 position = Vec3::Zero();
};
/// Seam curves solved and lens moves made by earlier extract_seams() calls on the same mesh,
/// for the pipeline's rounds (parts split, seams and unfolding run again, most seams
/// unchanged): a solve or a move with exactly the same inputs gets the result computed before,
/// so the result is the same as computing it again.
struct SeamCache {
    SharedMap<SeamCurveKey, SeamCurve> curves;
    SharedMap<LensKey, LensMove> lenses;
};

struct SeamOptions {
    /// Spacing of the resampled seam points, fraction of L, (0, 0.1]. The pipeline sets it from
    /// the print scale so that points are well under a millimetre apart on paper.
    double spacing = 1.0 / 400.0;
    ProgressCallback progress;
    /// Seams between two parts shorter than this, fraction of L, are contracted to a point
    /// where two junctions can merge (SeamResult::contracted); 0 keeps all but seams of no
    /// length (a contracted tip's middle seam, SeamResult::tips). [0, 0.1]. The
    /// pipeline sets 1 mm on paper: no tab fits there, and nobody glues such an edge.
    double min_length = 0.0;
    /// A mirror symmetry of the mesh and its segmentation (preprocessing): of two seams whose
    /// mesh boundaries are exact mirror images, only the lower-numbered one's curve is solved,
    /// and the other gets its reflection. Seams without such a twin are solved as usual.
    struct Mirror {
        SymmetryPlane plane;
        std::vector<int> vertex;  ///< the mirror of every mesh vertex
        std::vector<int> part;    ///< the mirror of every part
    };
    std::optional<Mirror> mirror;
    /// Where solved curves and lens moves are kept between calls, or null.
    SeamCache* cache = nullptr;

    /// Throws InvalidOptionError.
    void validate() const;
};

/// A point where three or more parts (or two parts and the mesh border) meet.
struct BranchPoint {
    Vec3 position = Vec3::Zero();
    std::vector<int> parts;  ///< ascending
    int mesh_vertex = -1;    ///< the mesh vertex it was solved from
    double residual = 0.0;   ///< largest |s_i(position)| over its parts, absolute
};

/// A seam: the curve between two parts (part_b = −1 for a seam along the mesh border of
/// part_a). Its points run from branch point `start` to branch point `end`; a closed ring has
/// start = end = −1 and its last point equals its first.
struct Seam {
    int part_a = -1;
    int part_b = -1;
    std::vector<Vec3> points;
    int start = -1;
    int end = -1;
    bool closed = false;
    double length = 0.0;      ///< absolute
    double residual_a = 0.0;  ///< largest |s_a| over its points, absolute
    double residual_b = 0.0;  ///< largest |s_b| over its points (0 for a border seam)
    int pulled_back =
        0;  ///< points off the exact intersection (the surfaces miss each other there)
    /// The curve solved onto both surfaces folded back on itself (their intersection does not
    /// follow the mesh boundary here); the smoothed mesh boundary was taken instead.
    bool replaced = false;
    /// Where `points` print to different lengths on the two surfaces (the curve lies off one
    /// or both: they miss each other there, and no place between them prints equally long on
    /// both), the curve part_a (prints[0]) or part_b (prints[1]) prints instead: its own print
    /// reshaped on its own surface so that both print equally long. Same ends as `points`.
    /// Empty: the part prints `points`.
    std::array<std::vector<Vec3>, 2> prints;
    /// The largest distance between a reshaped print and the print it replaces, absolute.
    double print_moved = 0.0;

    /// The curve `part` (part_a or part_b) prints.
    const std::vector<Vec3>& printed_by(int part) const {
        const std::vector<Vec3>& own = prints[part == part_a ? 0 : 1];
        return own.empty() ? points : own;
    }
};

/// One seam of a loop, in the direction the loop runs (the part on the left, seen from the
/// outside of the surface).
struct SeamUse {
    int seam = -1;
    bool reversed = false;
};

/// A part's outline: closed loops of seams, the outer loop first (the longest).
struct PartOutline {
    std::vector<std::vector<SeamUse>> loops;
};

/// What stage 4 hands the unfolding.
struct SeamGraph {
    std::vector<BranchPoint> branches;
    std::vector<Seam> seams;
    std::vector<PartOutline> outlines;  ///< one per part
};

struct SeamResult {
    SeamGraph graph;
    double max_residual =
        0.0;  ///< largest distance of a seam point from either of its surfaces, absolute
    int pulled_back = 0;  ///< seam points off the exact intersection
    int replaced = 0;     ///< seams whose solved curve folded (Seam::replaced)
    /// Branch points moved to where two of their seams cross just beside them (at a second
    /// triple point of the surfaces, or where they miss each other and the three seams' prints
    /// then agree better); the junction's third seam is extended.
    int lenses = 0;
    /// Tips contracted: a short seam whose two neighbours on one part's outline crossed beside
    /// it (the outline ran over itself round it), made a point where they cross.
    int tips = 0;
    /// Small loops cut out of seams whose print crossed itself on one of their surfaces, and
    /// spikes cut off seams that ran out from an end and back beside it.
    int loops = 0;
    /// Seams shorter than SeamOptions::min_length contracted to a point.
    int contracted = 0;
    /// Seams whose print on one or both parts was reshaped to even out the two (Seam::prints),
    /// and the farthest a reshaped print moved from the print it replaces, absolute.
    int reshaped = 0;
    double reshaped_max_move = 0.0;
    double seconds = 0.0;
};

/// Extracts branch points, seams and outlines from a segmentation whose surfaces have been
/// refined (stage 3). Throws InvalidOptionError.
SeamResult extract_seams(const TriMesh& mesh, const MeshTopology& topology,
                         const Segmentation& segmentation, const SeamOptions& options = {});

/// The length of a curve's print on `conic`: its points developed with the surface's
/// development map (the length of a part's flat edge along the seam, where the unfolding keeps
/// the whole curve). Needs two points or more.
double print_length(const Conic& conic, const std::vector<Vec3>& pts);

/// Checks the graph's topology: every loop closed, consecutive seams meeting at the same point,
/// every seam between two parts used once by each. Empty string when it holds.
std::string check_seam_graph(const SeamGraph& graph, int num_parts);

}  // namespace papercraft
