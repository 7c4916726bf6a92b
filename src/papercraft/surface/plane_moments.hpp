#pragma once
/// Area-weighted moments of a set of triangles and the least-squares plane they determine in
/// O(1): what stage 1's greedy merge keeps per segment (DESIGN §4).

#include "papercraft/core/mesh.hpp"

namespace papercraft {

/// The plane that best fits a surface in the area-weighted least-squares sense.
struct PlaneFit {
    Vec3 normal{0, 0, 1};  ///< unit normal, oriented along the surface's vector area
    Vec3 point{0, 0, 0};   ///< the area centroid (lies on the plane)
    /// RMS distance of the (continuous) surface to the plane, area-weighted: sqrt(λ_min).
    double rms_distance = 0;
    /// Eigenvalues of the area-normalised covariance, ascending (λ_min = eigenvalues[0]).
    Vec3 eigenvalues{0, 0, 0};
    /// True when the moments do not determine a normal (zero area, or points on a line:
    /// the two smallest eigenvalues tie); the normal is then the vector area direction if that
    /// is non-zero, else a fixed axis.
    bool degenerate = false;
};

/// Exact area-weighted zeroth, first and second moments of triangles (integrals over the
/// triangles, not sums over vertices): Σω, Σ∫x, Σ∫x xᵀ, plus the vector area Σ½(b−a)×(c−a)
/// for orienting the normal. Moments are taken about a fixed `origin`; choose one near the
/// data (e.g. the mesh's bounding-box centre) to keep the covariance accurate far from 0.
/// Adding moments is exact and associative up to rounding, so a union's fit costs O(1).
class PlaneMoments {
  public:
    /// Empty moments about `origin`.
    explicit PlaneMoments(const Vec3& origin = Vec3::Zero()) : origin_(origin) {}

    /// Adds the triangle (a, b, c), oriented counter-clockwise seen from outside.
    void add(const Vec3& a, const Vec3& b, const Vec3& c);
    /// Adds face f of mesh.
    void add(const TriMesh& mesh, int f);
    /// Adds other's moments. Precondition (asserted): both have the same origin.
    PlaneMoments& operator+=(const PlaneMoments& other);

    /// Total area.
    double area() const { return area_; }
    /// Area centroid (the origin for zero area).
    Vec3 centroid() const;
    /// Area-normalised covariance about the centroid (zero for zero area).
    Mat3 covariance() const;
    /// Σ of the triangles' vector areas.
    const Vec3& vector_area() const { return vector_area_; }
    const Vec3& origin() const { return origin_; }

    /// The least-squares plane: normal = eigenvector of the smallest covariance eigenvalue,
    /// through the centroid. Never throws; see PlaneFit::degenerate.
    PlaneFit fit() const;

  private:
    Vec3 origin_;
    double area_ = 0;
    Vec3 first_ = Vec3::Zero();   // ∫ (x − origin) dA
    Mat3 second_ = Mat3::Zero();  // ∫ (x − origin)(x − origin)ᵀ dA
    Vec3 vector_area_ = Vec3::Zero();
};

}  // namespace papercraft
