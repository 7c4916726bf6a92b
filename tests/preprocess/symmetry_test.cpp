// Reflection symmetry on generated shapes with a known plane: the plane is found, refined
// within the bounds (0.5°, 1e-3·L), the bumped shape gets none, and the mirrored mesh
// is a clean closed manifold that is its own reflection.
#include <gtest/gtest.h>

#include <cmath>
#include <numbers>

#include "papercraft/core/error.hpp"
#include "papercraft/core/geometry.hpp"
#include "papercraft/core/topology.hpp"
#include "papercraft/preprocess/symmetry.hpp"
#include "support/shapes.hpp"

namespace papercraft {
namespace {

// The stadium prism moved by a generic rotation and translation, so that the plane is not
// axis-aligned; its true mirror plane is x = 0 in the shape's frame.
struct Placed {
    TriMesh mesh;
    SymmetryPlane truth;
    double L = 0.0;
};

Placed placed_prism(double bump) {
    test::Shape s = test::stadium_prism(1.0, 0.6, 2.5, 0.5, bump);
    const Mat3 rot = Eigen::AngleAxisd(0.7, Vec3(1, 2, 3).normalized()).toRotationMatrix();
    const Vec3 shift(0.3, -0.2, 0.5);
    for (Vec3& v : s.mesh.V) v = rot * v + shift;
    Placed p;
    p.mesh = s.mesh;
    p.truth.normal = rot * Vec3::UnitX();
    p.truth.offset = p.truth.normal.dot(shift);
    p.L = bounding_box(p.mesh).longest_side();
    return p;
}

double angle_between(const Vec3& a, const Vec3& b) {
    return std::acos(std::clamp(std::abs(a.dot(b)), 0.0, 1.0));
}

double offset_error(const SymmetryPlane& found, const SymmetryPlane& truth) {
    return found.normal.dot(truth.normal) >= 0 ? std::abs(found.offset - truth.offset)
                                               : std::abs(found.offset + truth.offset);
}

TEST(Symmetry, FindsThePlaneOfAMirrorSymmetricShape) {
    const Placed p = placed_prism(0.0);
    const SymmetryResult r = find_symmetry(p.mesh);
    ASSERT_TRUE(r.found) << r.message;
    const double angle_deg = angle_between(r.plane.normal, p.truth.normal) * 180.0 / std::numbers::pi;
    const double offset = offset_error(r.plane, p.truth) / p.L;
    RecordProperty("angle_error_deg", std::to_string(angle_deg));
    RecordProperty("offset_error_L", std::to_string(offset));
    EXPECT_LT(angle_deg, 0.5);
    EXPECT_LT(offset, 1e-3);
    EXPECT_LT(r.hausdorff, 1e-3) << r.message;
}

TEST(Symmetry, AShapeMadeAsymmetricByABumpGetsNoPlane) {
    const Placed p = placed_prism(0.2);  // 0.2 absolute ≈ 0.06 L
    const SymmetryResult r = find_symmetry(p.mesh);
    EXPECT_FALSE(r.found) << r.message;
    EXPECT_GT(r.hausdorff, SymmetryOptions{}.max_hausdorff);
    EXPECT_NE(r.message.find("no symmetry plane"), std::string::npos) << r.message;
    // A tolerance above the bump accepts the plane again, near the true one.
    const SymmetryResult loose = find_symmetry(p.mesh, {.max_hausdorff = 0.2});
    ASSERT_TRUE(loose.found);
    EXPECT_LT(angle_between(loose.plane.normal, p.truth.normal) * 180 / std::numbers::pi, 5.0);
}

TEST(Symmetry, RefinementRecoversATiltedStart) {
    // A plane 3° off and shifted by 0.02 L is far from a mirror plane; the refinement brings it
    // back to the true one, in fewer steps than its limit.
    const Placed p = placed_prism(0.0);
    const Vec3 axis = p.truth.normal.unitOrthogonal();
    const SymmetryPlane tilted{Eigen::AngleAxisd(3.0 * std::numbers::pi / 180, axis) * p.truth.normal,
                               p.truth.offset + 0.02 * p.L};
    EXPECT_GT(reflection_hausdorff(p.mesh, tilted) / p.L, 0.01);
    EXPECT_LT(reflection_hausdorff(p.mesh, p.truth) / p.L, 1e-9);
    int steps = 0;
    const SymmetryPlane refined = refine_symmetry_plane(p.mesh, tilted, {}, &steps);
    RecordProperty("steps", std::to_string(steps));
    EXPECT_LT(angle_between(refined.normal, p.truth.normal) * 180 / std::numbers::pi, 0.01);
    EXPECT_LT(offset_error(refined, p.truth) / p.L, 1e-5);
    EXPECT_LT(reflection_hausdorff(p.mesh, refined) / p.L, 1e-3);
    EXPECT_LT(steps, SymmetryOptions{}.refine_iterations);
}

TEST(Symmetry, QuickScoresBoundTheHausdorffDistance) {
    // The quick score is a maximum over a subset of the samples: never above the full measure,
    // and the full measure is taken for every candidate within the tolerance and for the best.
    for (double bump : {0.0, 0.2}) {
        const SymmetryResult r = find_symmetry(placed_prism(bump).mesh);
        ASSERT_EQ(r.candidates.size(), 3u);
        int measured = 0;
        for (const SymmetryCandidate& c : r.candidates) {
            if (c.quick <= SymmetryOptions{}.max_hausdorff) {
                EXPECT_GE(c.hausdorff, 0.0);
            }
            if (c.hausdorff >= 0.0) {
                ++measured;
                EXPECT_LE(c.quick, c.hausdorff + 1e-12);
                EXPECT_GE(c.hausdorff, r.hausdorff);
            }
        }
        EXPECT_GE(measured, 1);
    }
}

TEST(Symmetry, MirroredMeshIsAClosedManifoldAndItsOwnReflection) {
    const Placed p = placed_prism(0.0);
    // A plane slightly off the mesh's vertex columns, so faces get split.
    SymmetryPlane plane = p.truth;
    plane.offset += 0.013;
    const MirroredMesh mm = mirror_half(p.mesh, plane);
    EXPECT_GT(mm.split_faces, 0);
    EXPECT_EQ(mm.mesh.num_faces(), 2 * mm.half_faces);
    const MeshTopology topo(mm.mesh);
    EXPECT_EQ(topo.num_border_edges(), 0);
    EXPECT_EQ(topo.num_nonmanifold_edges(), 0);
    EXPECT_EQ(topo.num_misoriented_edges(), 0);
    EXPECT_EQ(topo.num_components(), 1);
    for (int f = 0; f < mm.half_faces; ++f) {
        const Face& a = mm.mesh.F[f];
        const Face& b = mm.mesh.F[mm.mirror_face(f)];
        EXPECT_EQ(b[0], mm.mirror_vertex[a[0]]);
        EXPECT_EQ(b[1], mm.mirror_vertex[a[2]]);
        EXPECT_EQ(b[2], mm.mirror_vertex[a[1]]);
        for (int v : a) EXPECT_GE(plane.signed_distance(mm.mesh.V[v]), -1e-12);
    }
    for (int v = 0; v < mm.mesh.num_vertices(); ++v)
        EXPECT_LT((mm.mesh.V[mm.mirror_vertex[v]] - plane.reflect(mm.mesh.V[v])).norm(), 1e-12);
    // On the exactly symmetric shape the mirrored mesh covers the same area as the input (the
    // offset plane makes a slightly different solid, so compare at the true plane).
    const MirroredMesh exact = mirror_half(p.mesh, p.truth);
    EXPECT_NEAR(surface_area(exact.mesh), surface_area(p.mesh), 1e-9 * surface_area(p.mesh));
}

TEST(Symmetry, BadInput) {
    const Placed p = placed_prism(0.0);
    EXPECT_THROW(find_symmetry(p.mesh, {.max_hausdorff = 0.0}), InvalidOptionError);
    EXPECT_THROW(find_symmetry(TriMesh{}), InvalidInputError);
    SymmetryPlane far{Vec3::UnitX(), 1e6};
    EXPECT_THROW(mirror_half(p.mesh, far), InvalidInputError);
}

}  // namespace
}  // namespace papercraft
