// Moments of a triangle T = (a, b, c) with area A, vertices taken relative to the origin:
//   ∫_T dA = A,  ∫_T x dA = A·(a + b + c)/3,  ∫_T x xᵀ dA = A/12·(a aᵀ + b bᵀ + c cᵀ + s sᵀ),
// s = a + b + c (the exact second moment of the uniform density on T).
// The covariance is second/A − m mᵀ; it is symmetric, so Eigen's self-adjoint solver (the
// iterative one: computeDirect loses relative accuracy on the small eigenvalue) gives the
// normal. Everything is deterministic: no data-dependent ordering beyond the addition order.
#include "papercraft/surface/plane_moments.hpp"

#include <Eigen/Eigenvalues>
#include <cmath>

#include "papercraft/core/error.hpp"

namespace papercraft {

void PlaneMoments::add(const Vec3& a0, const Vec3& b0, const Vec3& c0) {
    const Vec3 a = a0 - origin_;
    const Vec3 b = b0 - origin_;
    const Vec3 c = c0 - origin_;
    const Vec3 cross = (b - a).cross(c - a);
    const double area = 0.5 * cross.norm();
    vector_area_ += 0.5 * cross;
    if (!(area > 0.0)) return;
    const Vec3 s = a + b + c;
    area_ += area;
    first_ += (area / 3.0) * s;
    second_ += (area / 12.0) *
               (a * a.transpose() + b * b.transpose() + c * c.transpose() + s * s.transpose());
}

void PlaneMoments::add(const TriMesh& mesh, int f) {
    const Face& t = mesh.F[f];
    add(mesh.V[t[0]], mesh.V[t[1]], mesh.V[t[2]]);
}

PlaneMoments& PlaneMoments::operator+=(const PlaneMoments& other) {
    PAPERCRAFT_ASSERT(other.origin_ == origin_, "PlaneMoments added about different origins");
    area_ += other.area_;
    first_ += other.first_;
    second_ += other.second_;
    vector_area_ += other.vector_area_;
    return *this;
}

Vec3 PlaneMoments::centroid() const {
    if (!(area_ > 0.0)) return origin_;
    return origin_ + first_ / area_;
}

Mat3 PlaneMoments::covariance() const {
    if (!(area_ > 0.0)) return Mat3::Zero();
    const Vec3 m = first_ / area_;
    Mat3 cov = second_ / area_ - m * m.transpose();
    return 0.5 * (cov + cov.transpose());
}

PlaneFit PlaneMoments::fit() const {
    PlaneFit out;
    out.point = centroid();
    const double va = vector_area_.norm();
    if (!(area_ > 0.0)) {
        out.degenerate = true;
        out.normal = va > 0.0 ? Vec3(vector_area_ / va) : Vec3(0, 0, 1);
        return out;
    }
    const Eigen::SelfAdjointEigenSolver<Mat3> eig(covariance());
    Vec3 lambda = eig.eigenvalues().cwiseMax(0.0);  // rounding can make λ_min slightly < 0
    Vec3 n = eig.eigenvectors().col(0);
    out.eigenvalues = lambda;
    out.rms_distance = std::sqrt(lambda[0]);
    out.degenerate = !(lambda[1] - lambda[0] > 1e-12 * lambda[2]);
    if (out.degenerate && va > 0.0) {
        n = vector_area_ / va;
    } else {
        const double along = n.dot(vector_area_);
        int big = 0;
        n.cwiseAbs().maxCoeff(&big);
        if (along < 0.0 || (along == 0.0 && n[big] < 0.0)) n = -n;
    }
    out.normal = n.normalized();
    return out;
}

}  // namespace papercraft
