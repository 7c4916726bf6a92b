// Closed-form guesses. Why these:
// - The normal of a cone makes the constant angle θ with the axis, so every deviation of a
//   face normal from the mean normal is orthogonal to the axis: the axis is the null vector
//   of the normals' centred covariance. On a narrow patch (normals along a short arc) that
//   covariance has one large eigenvalue (along the arc) and two small ones, and normal noise
//   (which grows as faces get smaller) biases the two small ones by the same order as their
//   gap, so the smallest eigenvector alone is unreliable. The largest one is robust, and the
//   axis is orthogonal to it: scanning a half-circle of directions orthogonal to it, and
//   scoring each by the exact geometric fit for that direction, finds the axis without trusting
//   the small eigenvalues.
// - Given the axis direction, a cone satisfies r = A − B·h with r the distance to the axis
//   line, so |p − c|² = (A − B h)² is linear in (c, |c|² − A², A·B, B²) — a 5-parameter linear
//   least squares that is exact for exact data (the cone version of the Kåsa circle fit).
//   Its c is then kept and the generator line is fitted by total least squares in (r, h).
#include "papercraft/surface/detail/initial_guess.hpp"

#include <Eigen/Dense>
#include <algorithm>
#include <cmath>
#include <numbers>

#include "papercraft/surface/detail/frame.hpp"

namespace papercraft::detail {

namespace {

template <int D>
Eigen::Matrix<double, D, 1> solve_ridged(Eigen::Matrix<double, D, D> A,
                                         const Eigen::Matrix<double, D, 1>& b) {
    const double ridge = 1e-12 * (A.trace() / D) + 1e-300;
    A.diagonal().array() += ridge;
    return A.ldlt().solve(b);
}

}  // namespace

Sample make_sample(const FitData& data, int max_faces) {
    Sample out;
    const int nf = data.num_faces();
    const int stride = std::max(1, (nf + max_faces - 1) / std::max(1, max_faces));
    double total = 0.0;
    for (int f = 0; f < nf; f += stride) {
        for (int k = 0; k < 3; ++k) {
            out.x.push_back(data.X[data.F[f][k]]);
            out.w.push_back(data.w[f] / 3.0);
        }
        total += data.w[f];
    }
    if (total > 0.0) {
        for (double& w : out.w) w /= total;
    } else if (!out.w.empty()) {
        std::fill(out.w.begin(), out.w.end(), 1.0 / static_cast<double>(out.w.size()));
    }
    return out;
}

double sample_score(const Conic& conic, const Sample& sample) {
    const SinCos t = sin_cos(conic.angle);
    double sum = 0.0;
    for (size_t i = 0; i < sample.x.size(); ++i) {
        const Vec3 q = sample.x[i] - conic.center;
        const double h = q.dot(conic.axis);
        const double r = (q - h * conic.axis).norm();
        const double s = r * t.s + h * t.c - conic.offset;
        sum += sample.w[i] * s * s;
    }
    return std::isfinite(sum) ? sum : std::numeric_limits<double>::infinity();
}

Guess cone_given_axis(const Vec3& n, const Sample& sample) {
    const Vec3 e1 = perpendicular(n);
    const Vec3 e2 = n.cross(e1);
    Eigen::Matrix<double, 5, 5> A = Eigen::Matrix<double, 5, 5>::Zero();
    Eigen::Matrix<double, 5, 1> rhs = Eigen::Matrix<double, 5, 1>::Zero();
    for (size_t i = 0; i < sample.x.size(); ++i) {
        const Vec3& x = sample.x[i];
        const double px = x.dot(e1);
        const double py = x.dot(e2);
        const double h = x.dot(n);
        Eigen::Matrix<double, 5, 1> phi;
        phi << 2.0 * px, 2.0 * py, 1.0, h, h * h;
        A.noalias() += sample.w[i] * phi * phi.transpose();
        rhs.noalias() += (sample.w[i] * (px * px + py * py)) * phi;
    }
    const Eigen::Matrix<double, 5, 1> sol = solve_ridged<5>(A, rhs);
    if (!sol.allFinite()) return {};
    const Vec3 center = sol[0] * e1 + sol[1] * e2;

    // Total least squares of the points (r, h) in the meridian half-plane.
    double sw = 0.0, mr = 0.0, mh = 0.0;
    std::vector<double> rs(sample.x.size());
    for (size_t i = 0; i < sample.x.size(); ++i) {
        const Vec3 q = sample.x[i] - center;
        const double h = sample.x[i].dot(n);
        rs[i] = (q - q.dot(n) * n).norm();
        sw += sample.w[i];
        mr += sample.w[i] * rs[i];
        mh += sample.w[i] * h;
    }
    if (!(sw > 0.0)) return {};
    mr /= sw;
    mh /= sw;
    Eigen::Matrix2d cov = Eigen::Matrix2d::Zero();
    for (size_t i = 0; i < sample.x.size(); ++i) {
        const Eigen::Vector2d v(rs[i] - mr, sample.x[i].dot(n) - mh);
        cov.noalias() += sample.w[i] * v * v.transpose();
    }
    const Eigen::SelfAdjointEigenSolver<Eigen::Matrix2d> eig(cov);
    double ur = eig.eigenvectors()(0, 0);
    double uh = eig.eigenvectors()(1, 0);
    if (ur < 0.0) {
        ur = -ur;
        uh = -uh;
    }
    Vec3 axis = n;
    if (uh < 0.0) {
        axis = -n;
        uh = -uh;
        mh = -mh;
    }
    Guess g;
    g.conic.axis = axis;
    g.conic.center = center;
    g.conic.angle = std::atan2(ur, uh);
    g.conic.offset = ur * mr + uh * mh;
    if (!g.conic.center.allFinite() || !std::isfinite(g.conic.offset) ||
        !std::isfinite(g.conic.angle))
        return {};
    g.score = sample_score(g.conic, sample);
    return g;
}

Guess cylinder_given_axis(const Vec3& n, const Sample& sample) {
    const Vec3 e1 = perpendicular(n);
    const Vec3 e2 = n.cross(e1);
    Eigen::Matrix3d A = Eigen::Matrix3d::Zero();
    Eigen::Vector3d rhs = Eigen::Vector3d::Zero();
    for (size_t i = 0; i < sample.x.size(); ++i) {
        const Vec3& x = sample.x[i];
        const double px = x.dot(e1);
        const double py = x.dot(e2);
        const Eigen::Vector3d phi(2.0 * px, 2.0 * py, 1.0);
        A.noalias() += sample.w[i] * phi * phi.transpose();
        rhs.noalias() += (sample.w[i] * (px * px + py * py)) * phi;
    }
    const Eigen::Vector3d sol = solve_ridged<3>(A, rhs);
    if (!sol.allFinite()) return {};
    const Vec3 center = sol[0] * e1 + sol[1] * e2;
    double sw = 0.0, radius = 0.0;
    for (size_t i = 0; i < sample.x.size(); ++i) {
        const Vec3 q = sample.x[i] - center;
        radius += sample.w[i] * (q - q.dot(n) * n).norm();
        sw += sample.w[i];
    }
    if (!(sw > 0.0) || !std::isfinite(radius)) return {};
    Guess g;
    g.conic.axis = n;
    g.conic.center = center;
    g.conic.angle = std::numbers::pi / 2;
    g.conic.offset = radius / sw;
    g.score = sample_score(g.conic, sample);
    return g;
}

Guess flat_cylinder_given_axis(const Vec3& n, const Vec3& normal, const Sample& sample) {
    Vec3 zdir = normal - normal.dot(n) * n;
    if (!(zdir.norm() > 1e-6)) return {};
    zdir.normalize();
    const Vec3 udir = n.cross(zdir);
    Eigen::Matrix3d A = Eigen::Matrix3d::Zero();
    Eigen::Vector3d rhs = Eigen::Vector3d::Zero();
    for (size_t i = 0; i < sample.x.size(); ++i) {
        const double u = sample.x[i].dot(udir);
        const double z = sample.x[i].dot(zdir);
        const Eigen::Vector3d phi(1.0, u, 0.5 * u * u);
        A.noalias() += sample.w[i] * phi * phi.transpose();
        rhs.noalias() += (sample.w[i] * z) * phi;
    }
    const Eigen::Vector3d sol = solve_ridged<3>(A, rhs);
    if (!sol.allFinite()) return {};
    constexpr double kMaxRadius = 1e6;  // segment sizes
    const double kappa = sol[2];
    const double radius = std::abs(kappa) > 1.0 / kMaxRadius ? 1.0 / std::abs(kappa) : kMaxRadius;
    // The circle through (0, z0) with slope m there, curving towards sign(κ)·z.
    const double z0 = sol[0], m = sol[1];
    const double sign = kappa < 0.0 ? -1.0 : 1.0;
    const double len = std::sqrt(1.0 + m * m);
    const Vec3 center = z0 * zdir + sign * radius * (-m * udir + zdir) / len;
    double sw = 0.0, mean_r = 0.0;
    for (size_t i = 0; i < sample.x.size(); ++i) {
        const Vec3 q = sample.x[i] - center;
        mean_r += sample.w[i] * (q - q.dot(n) * n).norm();
        sw += sample.w[i];
    }
    if (!(sw > 0.0) || !std::isfinite(mean_r)) return {};
    Guess g;
    g.conic.axis = n;
    g.conic.center = center;
    g.conic.angle = std::numbers::pi / 2;
    g.conic.offset = mean_r / sw;
    g.conic.fix_gauge(Vec3::Zero());
    g.score = sample_score(g.conic, sample);
    return g;
}

std::vector<Vec3> candidate_axes(const FitData& data, int count) {
    Vec3 mean = Vec3::Zero();
    Mat3 second = Mat3::Zero();
    for (int f = 0; f < data.num_faces(); ++f) {
        mean += data.w[f] * data.N[f];
        second.noalias() += data.w[f] * data.N[f] * data.N[f].transpose();
    }
    const Mat3 centred = second - mean * mean.transpose();
    const Eigen::SelfAdjointEigenSolver<Mat3> ec(0.5 * (centred + centred.transpose()));
    const Eigen::SelfAdjointEigenSolver<Mat3> eu(0.5 * (second + second.transpose()));
    const Vec3 a = ec.eigenvectors().col(0);
    const Vec3 b = ec.eigenvectors().col(1);
    std::vector<Vec3> axes;
    axes.reserve(count + 1);
    for (int k = 0; k < count; ++k) {
        const double beta = std::numbers::pi * k / count;
        axes.push_back((std::cos(beta) * a + std::sin(beta) * b).normalized());
    }
    axes.push_back(eu.eigenvectors().col(0).normalized());
    return axes;
}

}  // namespace papercraft::detail
