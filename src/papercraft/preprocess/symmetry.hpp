#pragma once
/// Reflection symmetry (paper §2 "Pre-processing", DESIGN §1): finding a mirror plane of a mesh
/// and building the mirror-symmetric mesh (one half and its reflection) the rest of the
/// pipeline then works on.

#include <string>
#include <vector>

#include "papercraft/core/mesh.hpp"

namespace papercraft {

/// The plane <normal, x> = offset, |normal| = 1.
struct SymmetryPlane {
    Vec3 normal{1, 0, 0};
    double offset = 0.0;

    /// <normal, x> − offset.
    double signed_distance(const Vec3& x) const { return normal.dot(x) - offset; }
    /// The mirror image of a point.
    Vec3 reflect(const Vec3& x) const { return x - 2.0 * signed_distance(x) * normal; }
    /// The mirror image of a direction (a vector, not a point).
    Vec3 reflect_direction(const Vec3& v) const { return v - 2.0 * normal.dot(v) * normal; }
};

struct SymmetryOptions {
    /// A plane is accepted when the Hausdorff distance between the surface and its reflection
    /// is at most this fraction of L. Range (0, 1]. Mirroring one half onto the other moves the
    /// surface by up to this much, on top of the error the segmentation is allowed; the default,
    /// 0.025 L, is half the default --max-error (the pipeline uses half of its --max-error).
    double max_hausdorff = 0.025;
    /// Points sampled on the surface (besides its vertices) for the distance. Range [1000, 1e7].
    int samples = 20000;
    /// Of those, at most this many (a fixed stride) drive each refinement step and give the
    /// quick score: the largest distance over them is a lower bound of the Hausdorff distance,
    /// so a candidate above the tolerance there is refused without the full measure.
    /// Range [100, samples].
    int refine_samples = 4000;
    /// Most refinement steps per candidate plane, on a quarter of the refinement samples and
    /// then on all of them. Range [0, 200]. The steps on the quarter stop earlier when their
    /// trimmed mean distance has not improved by 0.1 % for three steps, those on all the
    /// refinement samples at the first such step.
    int refine_iterations = 40;

    /// Throws InvalidOptionError when a field is out of range.
    void validate() const;
};

/// One principal axis tried as a plane normal.
struct SymmetryCandidate {
    Vec3 axis = Vec3::Zero();    ///< principal axis (unit), as PCA gave it
    double variance = 0.0;       ///< area-weighted variance of the surface along it, absolute²
    SymmetryPlane plane;         ///< the kept plane: the refined one, or the PCA one if it scores better
    double quick_pca = 0.0;      ///< quick score (refinement samples) of the PCA plane, fraction of L
    double quick = 0.0;          ///< quick score of the kept plane, fraction of L
    /// Hausdorff distance of the kept plane over all samples, fraction of L; measured only when
    /// the quick score is within the tolerance or the candidate is the best (else −1).
    double hausdorff = -1.0;
    double turned = 0.0;         ///< angle between the PCA and the kept normal, radians
    int iterations = 0;          ///< refinement steps taken
};

struct SymmetryResult {
    bool found = false;
    SymmetryPlane plane;       ///< the accepted plane (meaningful when found)
    double hausdorff = 0.0;    ///< its Hausdorff distance, fraction of L (the best one if none)
    int chosen = -1;           ///< index into candidates, −1 if none accepted
    std::vector<SymmetryCandidate> candidates;  ///< by decreasing variance
    Vec3 centroid = Vec3::Zero();  ///< area centroid of the surface
    std::string message;       ///< one line: the plane found, or why none was accepted
    double seconds = 0.0;
};

/// Finds the best reflection plane: the area-weighted principal axes of the surface give three
/// planes through the area centroid; each is refined by point-to-plane ICP steps (each sample's
/// reflection matched to its closest surface point) and scored by the Hausdorff distance
/// between the surface and its reflection (one direction suffices: the reflection is an
/// isometry). The lowest score is accepted if within options.max_hausdorff. Deterministic.
/// Throws InvalidOptionError; InvalidInputError if the mesh has no area.
SymmetryResult find_symmetry(const TriMesh& mesh, const SymmetryOptions& options = {});

/// The refinement find_symmetry applies to each candidate, from any start plane: point-to-plane
/// ICP steps on (normal, offset) over options.refine_samples surface samples, returning the
/// plane of lowest trimmed mean distance seen. `steps` (optional) receives the steps taken.
SymmetryPlane refine_symmetry_plane(const TriMesh& mesh, const SymmetryPlane& start,
                                    const SymmetryOptions& options = {}, int* steps = nullptr);

/// Hausdorff distance (absolute) between the surface and its reflection in `plane`, measured at
/// every vertex and about `samples` area-uniform points.
double reflection_hausdorff(const TriMesh& mesh, const SymmetryPlane& plane, int samples = 20000);

/// The mirror-symmetric mesh: the half on the positive side of the plane (faces crossing it
/// split along it), then its reflection. Faces [0, half_faces) are the half, face
/// half_faces + i is the mirror of face i; vertices [0, half_vertices) are the half's, the
/// mirror copies of those off the plane follow (vertices on the plane are shared, so a closed
/// input gives a closed result).
struct MirroredMesh {
    TriMesh mesh;
    SymmetryPlane plane;
    int half_faces = 0;
    int half_vertices = 0;
    std::vector<int> mirror_vertex;  ///< #V the mirror of every vertex (itself on the plane)
    int split_faces = 0;             ///< input faces cut by the plane
    int dropped_faces = 0;           ///< input faces on the negative side or in the plane

    /// The mirror of face f.
    int mirror_face(int f) const { return f < half_faces ? f + half_faces : f - half_faces; }
    /// True for faces of the positive half.
    bool in_half(int f) const { return f < half_faces; }
    /// The half alone: its faces and vertices, numbered as in `mesh`.
    TriMesh half() const {
        TriMesh h;
        h.V.assign(mesh.V.begin(), mesh.V.begin() + half_vertices);
        h.F.assign(mesh.F.begin(), mesh.F.begin() + half_faces);
        return h;
    }
};

/// Cuts `mesh` by `plane` and mirrors the positive half. Vertices within snap·L of the plane are
/// moved onto it first, so that the cut makes no slivers. Throws InvalidInputError if no face
/// lies on the positive side.
MirroredMesh mirror_half(const TriMesh& mesh, const SymmetryPlane& plane, double snap = 1e-6);

/// The sub-mesh made of `faces` (indices into mesh.F), its vertices renumbered in order of
/// first use; `vertex_of` (optional) receives the original index of every new vertex.
TriMesh sub_mesh(const TriMesh& mesh, const std::vector<int>& faces,
                 std::vector<int>* vertex_of = nullptr);

}  // namespace papercraft
