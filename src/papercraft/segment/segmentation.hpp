#pragma once
/// Segmentation of a mesh into connected parts, each approximated by a plane, cylinder or cone
/// within an error bound (paper stages 1 and 2, DESIGN §4–§5).
///
/// Two levels of API: `segment()` runs everything for the pipeline; `Segmenter` exposes the
/// loop as verbs (initial(), assign(), fit(), merge(), step(), run()) for tests and debugging.

#include <memory>
#include <string>
#include <vector>

#include "papercraft/core/mesh.hpp"
#include "papercraft/core/progress.hpp"
#include "papercraft/core/topology.hpp"
#include "papercraft/surface/conic.hpp"

namespace papercraft {

struct SegmentOptions {
    /// Bound on every part's largest vertex distance from its surface, fraction of L, (0, 1].
    double max_error = 0.05;
    /// Normal weight λ of the face distance (eq. 5), ≥ 0.
    double lambda = 5.0;
    /// Stop merging once this many parts remain; 0 = merge while the bound allows.
    int target_parts = 0;
    /// Stage 1 merges planar segments while their plane fit's RMS distance stays under this
    /// fraction of L; 0 = max_error / 5. Range [0, max_error].
    double initial_error = 0.0;
    /// initial_error after defaulting.
    double effective_initial_error() const { return initial_error > 0.0 ? initial_error : max_error / 5.0; }
    /// Stage 1 also keeps every face within this angle (radians) of its segment's plane, so that
    /// sharp creases are not merged over. Range (0, π/2].
    double initial_max_angle = 0.45;
    /// Redistribute/refit rounds per error level (paper: 10). Range [0, 100].
    int max_rounds = 10;
    /// Faces used to fit a candidate merge when ranking it (the accepted merge is checked on
    /// every vertex). Range [16, ∞).
    int ranking_sample_faces = 384;
    /// A candidate merge whose least-squares plane keeps every vertex within this fraction of
    /// the current bound is taken as a plane without fitting a conic. Range [0, 1].
    double plane_shortcut = 0.25;
    /// A level's redistribute/refit rounds stop when eq. 4 changes by less than this relative
    /// amount. Range (0, 1).
    double settle_tolerance = 0.01;
    /// Worker threads; 0 = all cores. Results do not depend on it.
    int threads = 0;
    /// Progress and cancellation.
    ProgressCallback progress;

    /// Throws InvalidOptionError when a field is out of range.
    void validate() const;
};

/// One part of the segmentation with its approximation and how well it fits.
struct Part {
    std::vector<int> faces;  ///< face ids, ascending
    Conic conic;
    SurfaceKind kind = SurfaceKind::Plane;
    double area = 0.0;          ///< absolute
    double max_error = 0.0;     ///< largest |s(v)| over the part's vertices, absolute
    double rms_error = 0.0;     ///< RMS of s(v) over the part's vertices, absolute
    double sq_error = 0.0;      ///< Σ s(v)² over the part's vertices (eq. 4 term), absolute²
    std::vector<int> neighbors;  ///< ids of adjacent parts, ascending
};

/// The value stage 2 hands to the next stages.
struct Segmentation {
    std::vector<int> face_part;  ///< #F part id of every face
    std::vector<Part> parts;     ///< ordered by their smallest face id
};

enum class SegmentStatus {
    Ok,
    TargetNotReached,  ///< --parts asked for fewer parts than the bound allows
};

struct SegmentResult {
    Segmentation segmentation;
    SegmentStatus status = SegmentStatus::Ok;
    std::string message;
    int initial_segments = 0;      ///< after stage 1
    int levels = 0;                ///< error levels run in stage 2
    int merges = 0;                ///< merges done in stage 2
    int rejected_rounds = 0;       ///< redistributions undone because they broke the bound
    double total_sq_error = 0.0;   ///< eq. 4, absolute²
    double rms_error = 0.0;        ///< over all vertex-part incidences, absolute
    double initial_seconds = 0.0;  ///< stage 1
    double iterative_seconds = 0.0;  ///< stage 2
    long long ranking_fits = 0;     ///< candidate merges fitted
    long long plane_shortcuts = 0;  ///< candidate merges taken as planes from moments
    long long refits = 0;           ///< part refits in redistribution rounds
    double assign_seconds = 0.0;    ///< of stage 2: redistribution
    double fit_seconds = 0.0;       ///< of stage 2: refits
    double merge_seconds = 0.0;     ///< of stage 2: merging
};

/// The iterative loop as verbs. Holds references to the mesh and topology: they must outlive it.
class Segmenter {
public:
    Segmenter(const TriMesh& mesh, const MeshTopology& topology, const SegmentOptions& options);
    ~Segmenter();

    /// Stage 1: greedy merging of planar segments from one face each (DESIGN §4).
    void initial();
    /// Redistributes the faces by a flood from one seed per part (eq. 5 costs), keeping every
    /// part connected and, where possible, within `bound` (absolute).
    void assign(double bound);
    /// Refits every part's surface to its faces; a new surface is kept only when it lowers
    /// eq. 4 within `bound` (absolute), or brings a part that is outside the bound closer.
    void fit(double bound);
    /// Merges neighbouring parts, cheapest rise of eq. 4 first, while the merged part stays
    /// within `bound` (absolute) and the target count is not reached. Returns merges made.
    int merge(double bound);
    /// One assign + fit round at `bound` (absolute); undone, returning false, if it leaves a
    /// part outside the bound (or, for a part that already was, farther outside).
    bool round(double bound);
    /// One error level: assign/fit rounds (undone if they break the bound), then merge.
    void step(double bound);
    /// Stage 1 (unless initial() ran already) then every level up to max_error; returns the
    /// result.
    SegmentResult run();

    /// Current state.
    Segmentation segmentation() const;
    int num_parts() const;

private:
    struct State;
    std::unique_ptr<State> state_;
};

/// Runs stages 1 and 2. Throws InvalidOptionError.
SegmentResult segment(const TriMesh& mesh, const MeshTopology& topology,
                      const SegmentOptions& options = {});

/// Recomputes part.max_error, rms_error and sq_error from its conic and faces (every vertex of
/// the part once). Returns the number of vertices.
int measure_part(const TriMesh& mesh, Part& part);

/// Checks the invariants (partition, connectivity, non-empty parts, bound with tolerance):
/// returns an empty string when they hold, else what is wrong. For tests and assertions.
std::string check_segmentation(const TriMesh& mesh, const MeshTopology& topology,
                               const Segmentation& seg, double bound_abs);

}  // namespace papercraft
