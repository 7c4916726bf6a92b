// Symmetry through the stages: a mirror-symmetric shape segmented by halves gives a segmentation
// that is its own mirror image, with parts crossing the plane kept whole, and mirrored parts
// whose flat outlines are congruent (the unfolder's own output, within 1e-6·L) and identical
// after mirror_unfold.
#include <gtest/gtest.h>

#include <Eigen/Dense>
#include <cmath>
#include <numeric>
#include <optional>

#include "papercraft/core/error.hpp"
#include "papercraft/core/geometry.hpp"
#include "papercraft/core/topology.hpp"
#include "papercraft/preprocess/symmetry.hpp"
#include "papercraft/seams/mirror.hpp"
#include "papercraft/seams/refine.hpp"
#include "papercraft/seams/seams.hpp"
#include "papercraft/segment/constrained.hpp"
#include "papercraft/surface/fit.hpp"
#include "papercraft/unfold/mirror.hpp"
#include "papercraft/unfold/unfold.hpp"
#include "support/shapes.hpp"

namespace papercraft {
namespace {

// Largest distance between loop a and loop b reflected (x ↦ −x, order reversed), after the best
// rigid motion and cyclic shift; +∞ if the point counts differ.
double congruence_error(const std::vector<Vec2>& a, const std::vector<Vec2>& b) {
    const size_t n = a.size();
    if (b.size() != n || n == 0) return std::numeric_limits<double>::infinity();
    std::vector<Vec2> r(n);
    for (size_t k = 0; k < n; ++k) r[k] = Vec2(-b[(n - k) % n].x(), b[(n - k) % n].y());
    Vec2 ca = Vec2::Zero(), cr = Vec2::Zero();
    for (size_t k = 0; k < n; ++k) ca += a[k], cr += r[k];
    ca /= n, cr /= n;
    double best = std::numeric_limits<double>::infinity();
    for (size_t s = 0; s < n; ++s) {
        Eigen::Matrix2d H = Eigen::Matrix2d::Zero();
        for (size_t k = 0; k < n; ++k) H += (r[(k + s) % n] - cr) * (a[k] - ca).transpose();
        const Eigen::JacobiSVD<Eigen::Matrix2d> svd(H, Eigen::ComputeFullU | Eigen::ComputeFullV);
        Eigen::Matrix2d R = svd.matrixV() * svd.matrixU().transpose();
        if (R.determinant() < 0) {
            Eigen::Matrix2d V = svd.matrixV();
            V.col(1) *= -1;
            R = V * svd.matrixU().transpose();
        }
        double worst = 0.0;
        for (size_t k = 0; k < n && worst < best; ++k)
            worst = std::max(worst, (R * (r[(k + s) % n] - cr) + ca - a[k]).norm());
        best = std::min(best, worst);
    }
    return best;
}

struct Kit {
    MirroredMesh mm;
    MirrorSegmentation ms;
    RefineResult refined;
    SeamResult seams;
    std::vector<int> seam_mirror;
    UnfoldResult raw;
    UnfoldResult mirrored;
    UnfoldResult half;  // only the primary parts developed, then mirrored
    double L = 0;
};

Kit make_kit() {
    test::Shape s = test::stadium_prism(1.0, 0.6, 2.5, 0.5);
    const Mat3 rot = Eigen::AngleAxisd(0.7, Vec3(1, 2, 3).normalized()).toRotationMatrix();
    for (Vec3& v : s.mesh.V) v = rot * v + Vec3(0.3, -0.2, 0.5);
    Kit k;
    const SymmetryResult sym = find_symmetry(s.mesh);
    EXPECT_TRUE(sym.found) << sym.message;
    k.mm = mirror_half(s.mesh, sym.plane);
    k.L = bounding_box(k.mm.mesh).longest_side();
    const MeshTopology topo(k.mm.mesh);
    k.ms = segment_mirrored(k.mm, topo, nullptr, 1, {.max_error = 0.01});
    k.refined = refine_boundaries(k.mm.mesh, topo, k.ms.result.segmentation);
    enforce_symmetry(k.mm, k.ms.part_mirror, k.refined.segmentation);
    k.seams = extract_seams(k.mm.mesh, topo, k.refined.segmentation);
    k.seam_mirror = mirror_seams(k.seams.graph, k.mm.plane, k.ms.part_mirror);
    k.raw = unfold(k.mm.mesh, k.refined.segmentation, k.seams.graph);
    k.mirrored = k.raw;
    std::vector<bool> primary;
    for (const Part& p : k.refined.segmentation.parts) primary.push_back(k.mm.in_half(p.faces.front()));
    std::vector<bool> develop;
    for (size_t i = 0; i < primary.size(); ++i)
        develop.push_back(primary[i] || k.ms.part_mirror[i] == static_cast<int>(i));
    k.half = unfold(k.mm.mesh, k.refined.segmentation, k.seams.graph, {.develop = develop});
    if (!k.seam_mirror.empty()) {
        mirror_unfold(k.mirrored, k.seams.graph, k.mm.plane, k.ms.part_mirror, k.seam_mirror, primary);
        mirror_unfold(k.half, k.seams.graph, k.mm.plane, k.ms.part_mirror, k.seam_mirror, primary);
    }
    return k;
}

const Kit& kit() {
    static const Kit k = make_kit();
    return k;
}

TEST(SymmetricKit, SegmentationIsItsOwnMirrorImage) {
    const Kit& k = kit();
    const Segmentation& seg = k.ms.result.segmentation;
    const MeshTopology topo(k.mm.mesh);
    EXPECT_EQ(check_segmentation(k.mm.mesh, topo, seg, 0.01 * k.L * (1 + 1e-9)), "");
    ASSERT_EQ(k.ms.part_mirror.size(), seg.parts.size());
    int pairs = 0;
    for (size_t i = 0; i < seg.parts.size(); ++i) {
        const int j = k.ms.part_mirror[i];
        EXPECT_EQ(k.ms.part_mirror[j], static_cast<int>(i));
        std::vector<int> mirrored;
        for (int f : seg.parts[i].faces) mirrored.push_back(k.mm.mirror_face(f));
        std::sort(mirrored.begin(), mirrored.end());
        EXPECT_EQ(mirrored, seg.parts[j].faces) << "part " << i;
        if (j != static_cast<int>(i)) ++pairs;
        // Mirrored surfaces: s_j(R x) = s_i(x) at every vertex of part i.
        for (int f : seg.parts[i].faces)
            for (int v : k.mm.mesh.F[f]) {
                const Vec3& x = k.mm.mesh.V[v];
                EXPECT_NEAR(seg.parts[j].conic.signed_distance(k.mm.plane.reflect(x)),
                            seg.parts[i].conic.signed_distance(x), 1e-9 * k.L);
            }
    }
    // The half-cylinder ends are a pair; the sides and caps cross the plane and are kept whole.
    EXPECT_GE(pairs, 2);
    EXPECT_GE(k.ms.crossing_whole, 4);
}

TEST(SymmetricKit, NoMorePartsThanWithoutSymmetry) {
    const Kit& k = kit();
    const MeshTopology topo(k.mm.mesh);
    const SegmentResult plain = segment(k.mm.mesh, topo, {.max_error = 0.01});
    EXPECT_LE(k.ms.result.segmentation.parts.size(), plain.segmentation.parts.size());
}

// The prism with noise, mirrored across the plane found (mirror_half makes the mesh exactly
// symmetric again).
MirroredMesh noisy_mirrored_prism() {
    test::Shape s = test::stadium_prism(1.0, 0.6, 2.5, 0.5);
    test::add_noise(s, {.amplitude = 0.002});
    const SymmetryResult sym = find_symmetry(s.mesh);
    EXPECT_TRUE(sym.found) << sym.message;
    return mirror_half(s.mesh, sym.plane);
}

TEST(SymmetricKit, RefiningWithTheMirrorIsRefiningTheWhole) {
    // The other half's parts held to their twins' reflections, and each pair of mirror-image
    // terms counted once, twice weighted: the optimum of the whole problem over symmetric kits,
    // with about half the terms. The whole problem's optimum is symmetric too, so the two agree;
    // and the other half's surfaces are exact reflections without enforce_symmetry.
    // The prism with noise, so that the surfaces have somewhere to move.
    const MirroredMesh mm = noisy_mirrored_prism();
    const double L = bounding_box(mm.mesh).longest_side();
    const MeshTopology topo(mm.mesh);
    const MirrorSegmentation ms = segment_mirrored(mm, topo, nullptr, 1, {.max_error = 0.01});
    const Segmentation& seg = ms.result.segmentation;
    const RefineMirror mirror{.plane = mm.plane, .twin = mirror_sources(mm, ms.part_mirror, seg)};
    int reflected = 0;
    for (size_t i = 0; i < seg.parts.size(); ++i) reflected += mirror.twin[i] != static_cast<int>(i);
    ASSERT_GT(reflected, 0);
    const RefineResult whole = refine_boundaries(mm.mesh, topo, seg);
    const RefineResult tied = refine_boundaries(mm.mesh, topo, seg, {}, &mirror);
    ASSERT_GT(tied.rounds, 0);
    EXPECT_EQ(tied.rounds, whole.rounds);
    EXPECT_GT(whole.rms_after, 1e-6 * L);
    EXPECT_NEAR(tied.rms_after, whole.rms_after, 1e-3 * whole.rms_after);
    EXPECT_NEAR(tied.gap_after.mean, whole.gap_after.mean, 1e-2 * whole.gap_after.mean);
    for (size_t i = 0; i < seg.parts.size(); ++i) {
        if (mirror.twin[i] == static_cast<int>(i)) continue;
        const Conic expected = reflect(tied.segmentation.parts[mirror.twin[i]].conic, mm.plane);
        for (const Vec3& x : {Vec3(0.1, 0.2, 0.3), Vec3(-0.4, 0.5, 0.0), Vec3(0.7, -0.3, 0.2)})
            EXPECT_NEAR(tied.segmentation.parts[i].conic.signed_distance(x), expected.signed_distance(x),
                        1e-12 * L);
    }
}

TEST(SymmetricKit, AMirroredPairSqueezedOffThePaperIsMergedAlike) {
    // One face inside a part off the plane made a part of its own, and its mirror face alike
    // (as the seams can squeeze a pair of mirrored parts to nothing): merged, the first goes
    // back into its part and its twin into the twin, and the mirror table is as before.
    const Kit& k = kit();
    const MeshTopology topo(k.mm.mesh);
    const Segmentation& seg0 = k.refined.segmentation;
    int face = -1;
    for (size_t i = 0; i < seg0.parts.size() && face < 0; ++i) {
        if (k.ms.part_mirror[i] == static_cast<int>(i)) continue;
        for (int f : seg0.parts[i].faces) {
            bool inner = f != seg0.parts[i].faces.front();
            for (int g : topo.neighbors(f))
                inner = inner && g >= 0 && seg0.face_part[g] == static_cast<int>(i);
            if (inner) {
                face = f;
                break;
            }
        }
    }
    ASSERT_GE(face, 0);
    const int twin_face = k.mm.mirror_face(face);
    Segmentation seg = seg0;
    const std::vector<int> one = {face}, other = {twin_face};
    ASSERT_TRUE(split_part(k.mm.mesh, topo, seg, seg.face_part[face], &one));
    ASSERT_TRUE(split_part(k.mm.mesh, topo, seg, seg.face_part[twin_face], &other));
    ASSERT_EQ(seg.parts.size(), seg0.parts.size() + 2);
    std::vector<int> pm(seg.parts.size());
    for (size_t i = 0; i < seg.parts.size(); ++i)
        pm[i] = seg.face_part[k.mm.mirror_face(seg.parts[i].faces.front())];
    const std::optional<int> merged =
        absorb_parts(k.mm.mesh, topo, seg, {face}, 0.01 * k.L, &k.mm, &pm);
    ASSERT_TRUE(merged);
    EXPECT_EQ(*merged, 2);
    EXPECT_EQ(seg.face_part, seg0.face_part);
    EXPECT_EQ(pm, k.ms.part_mirror);
}

TEST(SymmetricKit, SeamsAreMirroredAndStillAGraph) {
    const Kit& k = kit();
    ASSERT_FALSE(k.seam_mirror.empty());
    EXPECT_EQ(check_seam_graph(k.seams.graph, static_cast<int>(k.ms.part_mirror.size())), "");
    for (size_t s = 0; s < k.seam_mirror.size(); ++s) {
        const Seam& a = k.seams.graph.seams[s];
        const Seam& b = k.seams.graph.seams[k.seam_mirror[s]];
        ASSERT_EQ(a.points.size(), b.points.size());
        const bool rev = mirror_reverses(k.seams.graph, k.ms.part_mirror, k.seam_mirror, static_cast<int>(s));
        const size_t n = a.points.size();
        if (static_cast<int>(s) == k.seam_mirror[s]) continue;
        for (size_t i = 0; i < n; ++i)
            EXPECT_LT((k.mm.plane.reflect(a.points[i]) - b.points[rev ? n - 1 - i : i]).norm(), 1e-12 * k.L);
    }
}

// With the mirror in SeamOptions, one seam of each pair is solved and the other reflected: the
// graph is already its own mirror image, and after mirror_seams it is the graph solved whole.
TEST(SymmetricKit, SeamsSolvedOnOneSideAreTheSeamsSolvedWhole) {
    const Kit& k = kit();
    const MeshTopology topo(k.mm.mesh);
    SeamOptions o;
    o.mirror = SeamOptions::Mirror{
        .plane = k.mm.plane, .vertex = k.mm.mirror_vertex, .part = k.ms.part_mirror};
    SeamResult half = extract_seams(k.mm.mesh, topo, k.refined.segmentation, o);
    const SeamGraph& g = half.graph;
    ASSERT_EQ(g.seams.size(), k.seams.graph.seams.size());
    int reflected = 0;
    for (size_t s = 0; s < g.seams.size(); ++s) {
        const int t = k.seam_mirror[s];
        if (t == static_cast<int>(s)) continue;
        const Seam& a = g.seams[s];
        const Seam& b = g.seams[t];
        ASSERT_EQ(a.points.size(), b.points.size());
        const bool rev = mirror_reverses(g, k.ms.part_mirror, k.seam_mirror, static_cast<int>(s));
        const size_t n = a.points.size();
        double worst = 0.0;
        for (size_t i = 0; i < n; ++i)
            worst = std::max(worst, (k.mm.plane.reflect(a.points[i]) - b.points[rev ? n - 1 - i : i]).norm());
        EXPECT_LT(worst, 1e-12 * k.L) << "seam " << s;
        ++reflected;
    }
    EXPECT_GE(reflected, 2);
    EXPECT_EQ(mirror_seams(half.graph, k.mm.plane, k.ms.part_mirror), k.seam_mirror);
    for (size_t s = 0; s < g.seams.size(); ++s) {
        const Seam& a = g.seams[s];
        const Seam& b = k.seams.graph.seams[s];
        ASSERT_EQ(a.points.size(), b.points.size());
        for (size_t i = 0; i < a.points.size(); ++i)
            EXPECT_LT((a.points[i] - b.points[i]).norm(), 1e-9 * k.L) << "seam " << s;
    }
    // A mirror that does not match the mesh is refused.
    o.mirror->vertex.pop_back();
    EXPECT_THROW(extract_seams(k.mm.mesh, topo, k.refined.segmentation, o), InvalidOptionError);
}

TEST(SymmetricKit, MirroredPartsHaveEqualFlatOutlines) {
    const Kit& k = kit();
    int compared = 0;
    for (size_t i = 0; i < k.ms.part_mirror.size(); ++i) {
        const int j = k.ms.part_mirror[i];
        if (j == static_cast<int>(i) || !k.mm.in_half(k.ms.result.segmentation.parts[i].faces.front())) continue;
        ASSERT_EQ(k.raw.parts[i].loops.size(), k.raw.parts[j].loops.size());
        for (size_t l = 0; l < k.raw.parts[i].loops.size(); ++l) {
            // The unfolder's own development of the mirrored 3D data: congruent.
            const double e_raw = congruence_error(k.raw.parts[i].loops[l], k.raw.parts[j].loops[l]);
            EXPECT_LT(e_raw, 1e-6 * k.L) << "parts " << i << ", " << j;
            // After mirroring: identical up to the reflection.
            const double e = congruence_error(k.mirrored.parts[i].loops[l], k.mirrored.parts[j].loops[l]);
            EXPECT_LT(e, 1e-12 * k.L);
            ++compared;
        }
        EXPECT_NEAR(k.mirrored.parts[i].area, k.mirrored.parts[j].area, 1e-12 * k.L * k.L);
    }
    EXPECT_GE(compared, 1);  // the half-cylinder ends
    // Seam lengths still agree on both sides of every seam, as without mirroring.
    EXPECT_LE(k.mirrored.seam_mismatch_max, std::max(1e-6, k.raw.seam_mismatch_max * 1.01));
    // The paper model of a mirrored part is its twin's, reflected.
    auto faces_of = [](const UnfoldResult& u, int p) {
        return std::count(u.model.face_part.begin(), u.model.face_part.end(), p);
    };
    for (size_t i = 0; i < k.ms.part_mirror.size(); ++i)
        EXPECT_EQ(faces_of(k.mirrored, static_cast<int>(i)), faces_of(k.mirrored, k.ms.part_mirror[i]));
}

TEST(SymmetricKit, DevelopingOneHalfGivesTheSameKit) {
    // The mirrored parts need not be developed: mirror_unfold overwrites them.
    const Kit& k = kit();
    ASSERT_FALSE(k.seam_mirror.empty());
    int skipped = 0;
    for (size_t i = 0; i < k.ms.part_mirror.size(); ++i)
        skipped += k.ms.part_mirror[i] != static_cast<int>(i) &&
                   !k.mm.in_half(k.ms.result.segmentation.parts[i].faces.front());
    EXPECT_GE(skipped, 1);
    ASSERT_EQ(k.half.parts.size(), k.mirrored.parts.size());
    for (size_t i = 0; i < k.half.parts.size(); ++i) {
        EXPECT_EQ(k.half.parts[i].loops, k.mirrored.parts[i].loops) << "part " << i;
        EXPECT_EQ(k.half.parts[i].area, k.mirrored.parts[i].area);
    }
    EXPECT_EQ(k.half.model.mesh.V, k.mirrored.model.mesh.V);
    EXPECT_EQ(k.half.model.mesh.F, k.mirrored.model.mesh.F);
    EXPECT_EQ(k.half.seam_lengths, k.mirrored.seam_lengths);
    EXPECT_EQ(k.half.overlapping_parts, k.mirrored.overlapping_parts);
    EXPECT_EQ(k.half.ring_cuts, k.mirrored.ring_cuts);
    EXPECT_EQ(k.half.empty_parts, 0);
}

TEST(SymmetricKit, APartAcrossThePlaneThatAPlaneFitsButDoesNotDevelopGetsItsCylinder) {
    // A thin trough across the plane x = 0: 240° of a cylinder of radius 0.03 round the y axis,
    // 3 long. A plane is within the bound of 0.03 from every vertex (0.0225), but the trough's
    // sides fold over it, so the part does not develop on it; the cylinder fits exactly.
    test::CylinderPatch o;
    o.radius = 0.03;
    o.length = 3.0;
    o.angle_begin = -2.1;
    o.angle_end = 2.1;
    o.n_around = 48;
    o.n_along = 16;
    o.frame.axis = Vec3(0, 1, 0);
    o.frame.reference = Vec3(0, 0, -1);
    const MirroredMesh mm = mirror_half(test::cylinder_patch(o).mesh, {Vec3(1, 0, 0), 0.0});
    std::vector<int> faces(mm.mesh.num_faces());
    std::iota(faces.begin(), faces.end(), 0);
    const double bound = 0.01 * bounding_box(mm.mesh).longest_side();
    std::vector<int> half(mm.half_faces);
    std::iota(half.begin(), half.end(), 0);
    const Conic half_plane = fit_surface(mm.mesh, half, {.allow_conic = false}).conic;
    // What the union's own fit within the bound gives, and the half's plane made symmetric:
    // planes within the bound on which the trough does not develop.
    const FitResult fit = fit_surface(mm.mesh, faces, {.lambda = 5, .accept_error = bound});
    for (const Conic& c : {fit.conic, symmetric_conic(half_plane, mm.plane)}) {
        EXPECT_EQ(c.kind(), SurfaceKind::Plane);
        EXPECT_LE(vertex_error(c, mm.mesh, faces).max, bound);
        EXPECT_FALSE(has_development(c, mm.mesh, faces));
    }

    const std::optional<Conic> c =
        symmetric_surface(mm.mesh, faces, half_plane, mm.plane, 5.0, bound);
    ASSERT_TRUE(c.has_value());
    EXPECT_EQ(c->kind(), SurfaceKind::Cylinder);
    EXPECT_LE(vertex_error(*c, mm.mesh, faces).max, 1e-6);
    EXPECT_TRUE(has_development(*c, mm.mesh, faces));
}

// Going on from the half's stage 1 (HalfStart, which chose the half) gives the segmentation
// stage 1 run again would: the same parts, faces and surfaces, and the same segment count.
TEST(SymmetricKit, GoingOnFromTheHalfsStageOneIsSegmentingTheHalf) {
    const MirroredMesh mm = noisy_mirrored_prism();
    const MeshTopology topo(mm.mesh);
    const SegmentOptions options{.max_error = 0.01};
    const MirrorSegmentation plain = segment_mirrored(mm, topo, nullptr, 1, options);
    HalfStart start(mm, options);
    EXPECT_EQ(start.initial_segments(), plain.result.initial_segments);
    const MirrorSegmentation went_on = segment_mirrored(mm, topo, nullptr, 1, options, &start);
    EXPECT_EQ(went_on.result.initial_segments, plain.result.initial_segments);
    ASSERT_EQ(went_on.result.segmentation.parts.size(), plain.result.segmentation.parts.size());
    ASSERT_GT(plain.result.segmentation.parts.size(), 2u);
    for (size_t i = 0; i < plain.result.segmentation.parts.size(); ++i) {
        const Part& a = plain.result.segmentation.parts[i];
        const Part& b = went_on.result.segmentation.parts[i];
        EXPECT_EQ(a.faces, b.faces) << "part " << i;
        EXPECT_EQ(a.kind, b.kind) << "part " << i;
        EXPECT_EQ(a.max_error, b.max_error) << "part " << i;
    }
    EXPECT_EQ(went_on.part_mirror, plain.part_mirror);
}

}  // namespace
}  // namespace papercraft
