#pragma once
/// The segmentation under the preprocessing's constraints (paper §2 "Pre-processing"): fixed
/// cuts between meaningful components, and mirror symmetry (one half segmented, the result
/// mirrored onto the other).

#include <memory>
#include <optional>
#include <span>
#include <vector>

#include "papercraft/preprocess/symmetry.hpp"
#include "papercraft/segment/segmentation.hpp"

namespace papercraft {

/// Options with their lengths moved from a mesh of size `L_from` to one of size `L_to` (the
/// same absolute bounds; the relative ones clamped to their ranges, which only tightens them).
SegmentOptions rescale_options(const SegmentOptions& options, double L_from, double L_to);

/// Sets every part's `neighbors` from the face adjacency.
void update_neighbors(const MeshTopology& topology, Segmentation& seg);

/// The faces of the second of two connected halves of part `index`, grown across edges from
/// two of its faces far apart (the one farthest from its first face, then the one farthest from
/// that, distances summed between the centroids of faces sharing an edge), each face going to
/// the nearer (the first on ties); ascending. Empty for a part that cannot be split so.
/// With `along` (a value per mesh face, e.g. its place along the length of the part's print):
/// the faces above the area-weighted median of `along`, when both sides are connected (a
/// straight cut across the print); otherwise grown as above with |Δalong| for distances.
std::vector<int> split_halves(const TriMesh& mesh, const MeshTopology& topology,
                              const Segmentation& seg, int index,
                              const std::vector<double>* along = nullptr);

/// Splits part `index` in two on its surface: `second` (ascending face ids of the part; null:
/// split_halves()) becomes a new part with the same conic. Parts are then numbered by smallest
/// face id again and neighbours updated. Returns false, changing nothing, when either side would
/// be empty. For a part whose development overlaps itself (paper: split until no piece does).
bool split_part(const TriMesh& mesh, const MeshTopology& topology, Segmentation& seg, int index,
                const std::vector<int>* second = nullptr);

/// Splits the part of each of `faces` (one face per part; a part named twice is split once)
/// with split_part. With `mirrored`, whose segmentation `seg` is, and its table `part_mirror`
/// (updated): a part and its mirror image are split alike (the twin into the mirror images of
/// the first one's halves), a part that is its own mirror at the plane into two mirror halves,
/// and the table is read off the faces again after each. `along` as in split_halves(). Returns the parts added; nullopt, with
/// the splits made so far, if a part's faces stop mirroring into one part.
std::optional<int> split_parts(const TriMesh& mesh, const MeshTopology& topology,
                               Segmentation& seg, const std::vector<int>& faces,
                               const MirroredMesh* mirrored = nullptr,
                               std::vector<int>* part_mirror = nullptr,
                               const std::vector<double>* along = nullptr);

/// Merges the part of each of `faces` (one face per part) into the neighbour whose surface
/// passes nearest its vertices, at most `bound` (absolute: the segmentation's own bound) from
/// every one (then the one sharing more mesh edges with it), which keeps its surface;
/// neighbours being merged themselves are passed over, and a part with no such neighbour
/// stays. For parts the seams squeeze off the paper:
/// splitting cannot print them, and their neighbours' paper already covers them. With
/// `mirrored` and its table `part_mirror` (updated): the twin goes into the neighbour's twin,
/// and a part that is its own mirror image only into a neighbour that is too. Parts are then
/// numbered by smallest face id again. Returns the parts merged; nullopt, with the merges made,
/// if a part's faces stop mirroring into one part.
std::optional<int> absorb_parts(const TriMesh& mesh, const MeshTopology& topology,
                                Segmentation& seg, const std::vector<int>& faces, double bound,
                                const MirroredMesh* mirrored = nullptr,
                                std::vector<int>* part_mirror = nullptr);

/// Segments every label's faces separately (their boundaries are fixed cuts), with the bound of
/// `options` taken relative to the whole mesh's size. Parts are numbered by label, then by
/// smallest face id. `face_label` #F in [0, num_labels). A target part count is shared among
/// the labels by area. Throws InvalidOptionError.
SegmentResult segment_within(const TriMesh& mesh, const MeshTopology& topology,
                             const std::vector<int>& face_label, int num_labels,
                             const SegmentOptions& options = {});

/// The mirror image of a conic: s'(R x) = s(x).
Conic reflect(const Conic& conic, const SymmetryPlane& plane);

/// The nearest conic that is its own mirror image: the axis (plane normal) turned into the
/// plane, or onto its normal for a cylinder that is nearly orthogonal to it, and the centre
/// moved onto the plane.
Conic symmetric_conic(const Conic& conic, const SymmetryPlane& plane);

/// For a part across the plane: a surface that is its own mirror image under `plane`, within
/// `bound` (absolute) of every vertex of `faces` (a set that is its own mirror image) and that
/// develops on them; the candidate of lowest largest vertex error, or none. The candidates are
/// symmetric_conic() of `guess` (the half part's conic) and of the faces' own fit; when neither
/// is within the bound, also of every kind's fit, each solved again on the faces from its
/// projection and projected back, three times (the projection of an unconstrained optimum can
/// be far from the best symmetric surface: a cone tilted out of the plane).
std::optional<Conic> symmetric_surface(const TriMesh& mesh, std::span<const int> faces,
                                       const Conic& guess, const SymmetryPlane& plane,
                                       double lambda, double bound);

/// A segmentation of a MirroredMesh that is its own mirror image.
struct MirrorSegmentation {
    SegmentResult result;          ///< on the whole mirrored mesh
    std::vector<int> part_mirror;  ///< the mirror of every part (itself for a crossing part)
    std::vector<int> face_label;   ///< #F component label on the whole mesh (all 0 without)
    int half_parts = 0;            ///< parts of the half's segmentation
    int crossing_whole = 0;        ///< half parts touching the plane kept whole across it
    int crossing_split = 0;        ///< half parts touching the plane whose symmetric union did
                                   ///< not fit one surface within the bound: left as a pair
};

/// Stage 1 alone on the half of `mirrored`, with the options segment_mirrored() gives it, kept
/// for segment_mirrored() to go on from. `initial_segments()`: the number of segments it
/// leaves. Fewer predicts the half with fewer parts (beetle 47 against 58 segments, 28 against
/// 50 parts; spot 40 / 41, 17 / 23; ogre 440 / 441, 67 / 70 half parts), at a tenth of the
/// cost of segmenting it. `mirrored` must outlive it.
class HalfStart {
  public:
    HalfStart(const MirroredMesh& mirrored, const SegmentOptions& options = {});
    ~HalfStart();
    HalfStart(const HalfStart&) = delete;
    HalfStart& operator=(const HalfStart&) = delete;
    int initial_segments() const;

  private:
    friend MirrorSegmentation segment_mirrored(const MirroredMesh&, const MeshTopology&,
                                               const std::vector<int>*, int, const SegmentOptions&,
                                               HalfStart*);
    struct Impl;
    std::unique_ptr<Impl> impl_;
};

/// Segments the half of `mirrored` (faces [0, half_faces)), optionally within fixed cuts
/// (`half_labels`, one per half face, in [0, num_labels); null for none), and mirrors the
/// result: a half part and its mirror become a pair with reflected conics, except that a part
/// that touches the plane along an edge is joined with its mirror into one symmetric part when
/// a symmetric surface fits the union within the bound. The bound of `options` is relative to
/// the whole mirrored mesh. Throws InvalidOptionError.
/// With `start` (a HalfStart of the same `mirrored` and options, and no half_labels), the
/// segmentation goes on from its stage 1 instead of running it again; it is used up.
MirrorSegmentation segment_mirrored(const MirroredMesh& mirrored, const MeshTopology& topology,
                                    const std::vector<int>* half_labels, int num_labels,
                                    const SegmentOptions& options = {}, HalfStart* start = nullptr);

/// For every part, the part its surface comes from: itself for a part of the half and for a
/// part across the plane, its twin (part_mirror) for a part of the other half.
std::vector<int> mirror_sources(const MirroredMesh& mirrored, const std::vector<int>& part_mirror,
                                const Segmentation& seg);

/// Restores exact symmetry of the surfaces after a stage that moved them independently
/// (boundary refinement): the part of a pair that lies in the half keeps its conic and its
/// mirror gets the reflection; a crossing part gets symmetric_conic(). Errors re-measured.
void enforce_symmetry(const MirroredMesh& mirrored, const std::vector<int>& part_mirror,
                      Segmentation& seg);

}  // namespace papercraft
