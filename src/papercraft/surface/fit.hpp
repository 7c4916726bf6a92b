#pragma once
/// Fitting a plane, cylinder or cone to a segment of a mesh (paper eq. 5–6, DESIGN §3), and
/// the distances the segmentation measures with.

#include <span>
#include <string>
#include <utility>
#include <vector>

#include "papercraft/surface/conic.hpp"

namespace papercraft {

/// Eq. 5: dist(f, E) = NormDiff(f, E)·Σ_{v∈f} |s(v)| with
/// NormDiff(f, E) = 1 + λ·Σ_{v∈f} (1 − |<N(v), N_f>|), N_f the unit normal of face f (zero
/// for a degenerate face, so NormDiff = 1 + 3λ there). `face` indexes mesh.F (unchecked).
double face_distance(const Conic& conic, const TriMesh& mesh, int face, double lambda);

/// Distances of a segment's vertices to a conic.
struct VertexError {
    /// max_v |s(v)| over the vertices of the faces: what the segmentation's error bound
    /// bounds (DESIGN §5). Same units as the mesh.
    double max = 0;
    /// sqrt(Σ_v a_v·s(v)² / Σ_v a_v), a_v = a third of the area of v's faces in the set (all
    /// a_v equal if the set has no area). Same units as the mesh.
    double rms = 0;
};

/// The vertex errors of `faces` (indices into mesh.F, unchecked) with respect to `conic`.
VertexError vertex_error(const Conic& conic, const TriMesh& mesh, std::span<const int> faces);

/// The smooth eq. 6 objective fit_surface minimises, in mesh units²:
/// Σ_f (ω(f)·NormDiff(f))²·Σ_{v∈f} s(v)², ω(f) = area(f) / area of `faces`, with the exact s and
/// N (the solver blends N out within about an edge length of a cone's axis; FitOptions).
/// What FitCandidate::cost reports; for comparing surfaces on the same faces.
double surface_cost(const Conic& conic, const TriMesh& mesh, std::span<const int> faces,
                    double lambda);

/// Whether `faces` (indices into mesh.F, unchecked; a connected patch) can be the part of
/// `conic` that unrolls: false when the patch's boundary winds round the axis of a cylinder or
/// cone (the total winding of its boundary edges about the axis is not zero, as for a tube
/// closed at one end or a cap; a band's two loops cancel) and it does not reach the apex of a
/// cone (a cone's cap develops to a sector): it reaches it when a vertex lies within
/// max(2 × its largest vertex error, 2 % of its bounding-box diagonal). Such a surface fits a
/// thin closed shape, e.g. an ear, with the axis inside it. Also false when a vertex (not near
/// the apex) lies halfway or more from the surface towards the axis along the normal: the part
/// would be the surface's projection of a shape much narrower than its radius, magnified. And
/// false when a face's centroid lies farther from the surface than twice the largest vertex
/// distance plus 5 % of the patch's bounding-box diagonal: a surface through the vertices of
/// a coarse mesh that misses its faces (a tilted cylinder through a 20-sided cylinder's rims).
/// Planes: false when the patch folds over the plane, more than 5 % of its area projected onto
/// it facing the other way from the rest (both sides of a thin plate), since the projection of
/// its boundary would not cover it; otherwise true.
bool has_development(const Conic& conic, const TriMesh& mesh, std::span<const int> faces);

/// has_development() for one patch and many surfaces: the patch's boundary is gathered once,
/// and only for surfaces the patch goes all the way round. Keeps a pointer to the mesh; not
/// thread-safe (one per thread).
class DevelopmentCheck {
  public:
    DevelopmentCheck(const TriMesh& mesh, std::span<const int> faces);
    bool operator()(const Conic& conic) const;

  private:
    const std::vector<std::pair<int, int>>& boundary() const;  ///< computed when first needed

    const TriMesh* mesh_;
    std::vector<int> faces_;
    double diagonal_ = 0.0;
    mutable std::vector<std::pair<int, int>> boundary_;  ///< boundary half-edges (from, to)
    mutable bool boundary_ready_ = false;
};

/// Options of fit_surface().
struct FitOptions {
    /// λ of eq. 5, the weight of normal deviation in NormDiff; finite, ≥ 0. The paper uses 5.
    double lambda = 5.0;
    /// Also fit cylinders and cones; false fits planes only.
    bool allow_conic = true;
    /// Optional initial guess, e.g. the conic of the larger segment of a candidate merge. It is
    /// tried beside the closed-form guesses, never trusted blindly. Not owned; may be null.
    const Conic* warm_start = nullptr;
    /// Levenberg–Marquardt iteration limit of each solve; ≥ 1.
    int max_iterations = 50;
    /// Plane versus conic: the conic replaces the plane only if
    /// plane RMS > conic_gain × conic RMS + exact_tolerance × size; ≥ 1. Planes are much
    /// easier to build. With noise of RMS σ this keeps a plane while the noise-free surface is
    /// within about sqrt(conic_gain² − 1)·σ ≈ 1.1σ of a plane.
    double conic_gain = 1.5;
    /// Cylinder versus cone, the same rule: the cone is kept only if
    /// cylinder RMS > cone_gain × cone RMS + exact_tolerance × size; ≥ 1. Cylinders are only a
    /// little easier than cones, so the margin is smaller.
    double cone_gain = 1.2;
    /// Absolute length, ≥ 0; 0 turns it off. When set, the simplest surface (plane, then
    /// cylinder, then cone) whose max vertex error is at most this is chosen, whatever the
    /// gains say, and a plane within it skips the conic fits; the gains decide only when none
    /// is within it. The segmentation passes its error bound.
    double accept_error = 0.0;
    /// Fraction of the segment size (its bounding-box diagonal), ≥ 0: RMS errors this small
    /// count as exact, so an exact plane is never replaced by a conic and the conic fits are
    /// skipped for it.
    double exact_tolerance = 1e-9;
    /// ε of the smoothed radius used inside the solves (r = |w|²/sqrt(|w|² + ε²), exact on the
    /// axis, off by ε²/(2|w|) elsewhere), as a fraction of the segment size; > 0. It keeps
    /// derivatives finite on the axis; the reported errors use the exact r.
    double axis_smoothing = 1e-7;
    /// ε_N of the normal field used in NormDiff inside the solves, in units of the segment's
    /// typical edge length; > 0. At an apex the cone's normal jumps; within ~ε_N of the axis it
    /// is blended out, so the cost has no crease there for the solver to crawl along. Exact
    /// fits are unaffected (their residuals are 0 whatever the weights).
    double normal_smoothing = 0.5;
    /// How many axis directions the closed-form conic initialisation scans; ≥ 2.
    int axis_candidates = 16;
    /// Segments with fewer faces always get a plane; ≥ 1.
    int min_conic_faces = 3;
    /// Segments with more faces are solved first on this many (a fixed stride), then polished
    /// on all faces (the surfaces that could be chosen); 0 solves on all faces directly. The
    /// result is the optimum on all faces either way, up to the solver tolerances.
    int subsample_faces = 2000;
    /// Skip cylinders and cones `faces` does not develop on (has_development()). A caller
    /// fitting a subsample (whose boundary says nothing of the whole) turns it off and checks
    /// the whole itself.
    bool check_development = true;
    /// Relative decrease of the cost at which a solve stops (Ceres' function_tolerance); > 0.
    double function_tolerance = 1e-10;
    /// Relative step size at which a solve stops (Ceres' parameter_tolerance); > 0.
    double parameter_tolerance = 1e-10;

    /// Throws InvalidOptionError naming the first field out of range.
    void validate() const;
};

/// How a fit ended.
enum class FitStatus {
    Ok,            ///< converged, or exact in closed form
    NotConverged,  ///< hit max_iterations; the best parameters found are returned. (For a
                   ///< candidate also: abandoned early because it could not be chosen.)
    Degenerate,    ///< the faces do not determine a surface (none, zero area, on a line):
                   ///< a plane through them with a deterministic normal is returned
    Failed,        ///< a solve failed numerically; the parameters from before it are returned
                   ///< (for a plane the closed-form PCA plane). A candidate whose first solve
                   ///< fails is dropped.
};

/// "ok" | "not_converged" | "degenerate" | "failed".
const char* to_string(FitStatus status);

/// One surface fitted while choosing (FitResult::candidates).
struct FitCandidate {
    SurfaceKind kind = SurfaceKind::Plane;
    Conic conic;
    FitStatus status = FitStatus::Ok;
    double cost = 0;              ///< Σ_f (ω(f)·NormDiff(f))²·Σ_{v∈f} s(v)², mesh units²
    double max_vertex_error = 0;  ///< mesh units
    double rms_vertex_error = 0;  ///< mesh units
    /// Levenberg–Marquardt iterations spent on it (0 for the closed-form PCA plane, which is
    /// refined only if it could be chosen).
    int iterations = 0;
};

/// What fit_surface() returns. All lengths are in the units of the mesh.
struct FitResult {
    Conic conic;                            ///< canonical, gauge fixed at the area centroid
    SurfaceKind kind = SurfaceKind::Plane;  ///< the chosen kind; θ is exactly 0 or π/2 for
                                            ///< planes and cylinders
    FitStatus status = FitStatus::Ok;
    std::string message;          ///< one line: what was chosen and why
    double cost = 0;              ///< the chosen surface's smooth eq. 6 cost (see FitCandidate)
    double max_vertex_error = 0;  ///< vertex_error(conic, mesh, faces).max
    double rms_vertex_error = 0;  ///< vertex_error(conic, mesh, faces).rms
    int iterations = 0;           ///< Levenberg–Marquardt iterations of all solves together
    /// +1 if the mesh's face normals agree with the conic's N on the whole (area-weighted
    /// Σ <N(centroid f), N_f> ≥ 0), −1 if they point the other way (e.g. the inside of a tube).
    int orientation = 1;
    double size = 0;  ///< the segment's size: diagonal of its vertices' bounding box
    /// Every surface considered: the plane first, then the cone and the cylinder when they were
    /// fitted (a cone that comes out numerically a cylinder or plane is not listed).
    std::vector<FitCandidate> candidates;
    double time_s = 0;  ///< wall time of the call
};

/// Fits a plane and, unless disabled, a cylinder and a cone to `faces` (indices into mesh.F)
/// by minimising eq. 6 with area weights ω(f) = area(f) / segment area, and returns the
/// simplest surface that is not clearly worse (FitOptions::conic_gain, cone_gain,
/// accept_error; docs/surface.md states the rule). Deterministic: the same input
/// gives bit-identical results. Degenerate input gives a plane and a status, never NaN.
/// Throws InvalidOptionError for bad options, InvalidInputError if a face index is out of
/// range, a face refers to a missing vertex or a used vertex is not finite.
FitResult fit_surface(const TriMesh& mesh, std::span<const int> faces,
                      const FitOptions& options = {});

/// One Levenberg–Marquardt solve of eq. 6 on all of `faces` from `init`, keeping its kind
/// (no other starting guess, no subsample, no choice of kind): the local optimum near `init`,
/// e.g. to polish a surface a caller has constrained (and projects back onto its constraint).
/// Status Failed (and `init` returned) when the solve fails,
/// Degenerate when the faces have no area; the errors are those of the conic returned.
/// Throws as fit_surface() does.
FitCandidate solve_surface(const TriMesh& mesh, std::span<const int> faces, const Conic& init,
                           const FitOptions& options = {});

}  // namespace papercraft
