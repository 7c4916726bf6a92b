#pragma once
/// Generated test shapes with their ground truth: a triangle mesh sampling exact planes,
/// cylinders and cones, and for every face the exact surface it lies on. For the tests of every
/// stage (fitting, segmentation, seams, unfolding) and for benchmarks.
///
/// Conventions: all angles in radians; vertices lie exactly on their surfaces (up to rounding)
/// unless add_noise() moves them; closed shapes are watertight (vertices shared, every edge
/// used twice in opposite directions) and oriented with normals pointing outward; open patches
/// are oriented with normals pointing away from the axis (cylinders, cones) or along u × v
/// (planes). Everything is deterministic.

#include <cstdint>
#include <numbers>
#include <vector>

#include "papercraft/core/mesh.hpp"
#include "papercraft/surface/conic.hpp"

namespace papercraft::test {

/// A generated mesh and its ground truth.
struct Shape {
    TriMesh mesh;
    std::vector<int> face_part;  ///< per face: index into parts
    std::vector<Conic> parts;    ///< the exact surface each part samples
    /// Per part: +1 if the conic's N is the mesh's outward (front) side there, −1 if opposite.
    std::vector<int> part_orientation;

    /// Longest side of the bounding box (the model size L of DESIGN §5).
    double size() const;
    /// Indices of the faces of one part, ascending.
    std::vector<int> faces_of(int part) const;
    /// All face indices 0 … F−1.
    std::vector<int> all_faces() const;
};

/// Placement of a surface of revolution: profiles are given as (r, h), r the distance from
/// the axis line through `origin` along `axis`, h the height along it; angles are measured
/// counter-clockwise about `axis` from `reference` (made orthogonal to the axis).
struct AxisFrame {
    Vec3 origin{0, 0, 0};
    Vec3 axis{0, 0, 1};
    Vec3 reference{1, 0, 0};
};

/// A planar grid patch: points origin + (i/nu)·u + (j/nv)·v, 0 ≤ i ≤ nu, 0 ≤ j ≤ nv, two
/// triangles per cell, normal along u × v. One part.
Shape plane_patch(const Vec3& origin, const Vec3& u, const Vec3& v, int nu, int nv);

/// A patch or ring of a cylinder.
struct CylinderPatch {
    double radius = 1.0;
    double length = 1.0;  ///< heights 0 … length along the axis
    double angle_begin = 0.0;
    double angle_end = 2 * std::numbers::pi;  ///< a range ≥ 2π (less 1e-12) gives a closed ring
    int n_around = 32;                        ///< cells around (over the angle range)
    int n_along = 8;                          ///< cells along the axis
    AxisFrame frame{};                        ///< origin = centre of the circle at height 0
};
Shape cylinder_patch(const CylinderPatch& options);

/// A patch or ring of a cone (a frustum, or with the apex when height_begin = 0).
struct ConePatch {
    double half_angle = std::numbers::pi / 6;  ///< generator to axis, in (0, π/2)
    double height_begin = 0.5;  ///< distance from the apex along the axis where the patch starts
    double height_end = 1.5;    ///< … and ends; 0 ≤ height_begin < height_end
    double angle_begin = 0.0;
    double angle_end = 2 * std::numbers::pi;
    int n_around = 32;
    int n_along = 8;
    AxisFrame frame{};  ///< origin = apex, axis = direction from the apex into the cone
};
Shape cone_patch(const ConePatch& options);

/// The closed box [origin, origin + extent], each side an n×n grid (2n² triangles). Parts: the
/// six sides, in the order −x, +x, −y, +y, −z, +z.
Shape closed_box(const Vec3& extent, int n, const Vec3& origin = Vec3::Zero());

/// Resolution of the closed solids of revolution below.
struct RevolveResolution {
    int n_around = 32;  ///< cells around the axis
    int n_along = 8;    ///< cells along each side (cylinder or cone part)
    int n_radial = 4;   ///< rings on each end disc
};

/// Closed cylinder of the given radius and length with both end discs. Parts: bottom disc,
/// side, top disc.
Shape capped_cylinder(double radius, double length, const RevolveResolution& res = {},
                      const AxisFrame& frame = {});
/// Closed cone: base disc of the given radius at height 0, apex at `height` on the axis.
/// Parts: base disc, cone.
Shape cone_with_base(double radius, double height, const RevolveResolution& res = {},
                     const AxisFrame& frame = {});
/// Closed cylinder (radius, length) topped by a cone frustum from radius to top_radius over
/// frustum_height, with both end discs. Parts: bottom disc, cylinder, frustum, top disc.
Shape cylinder_with_frustum(double radius, double length, double top_radius, double frustum_height,
                            const RevolveResolution& res = {}, const AxisFrame& frame = {});
/// Open half-cylinder: angles 0 … π, heights 0 … length. One part.
Shape half_cylinder(double radius, double length, int n_around = 16, int n_along = 8,
                    const AxisFrame& frame = {});

/// A closed prism whose cross-section (in the xz-plane) is a stadium: straight sides z = ±R for
/// |x| ≤ a and half-circles of radius R about (±a, 0); it runs along y from the flat cap y = 0
/// to the sheared cap y = length + shear·z. Its one reflection symmetry is x ↦ −x (the shear
/// breaks the others). With bump > 0 a smooth bump of that height (absolute) rises from the
/// top side around (x, y) = (a/2, length/2), which breaks the symmetry too. Parts (for
/// face_part): bottom side, right half-cylinder, top side, left half-cylinder, cap y = 0,
/// sheared cap. `parts` and `part_orientation` are left empty.
Shape stadium_prism(double a, double R, double length, double shear, double bump = 0.0,
                    int n_arc = 12, int n_flat = 12, int n_along = 12);

/// Deterministic, roughly Gaussian vertex noise.
struct Noise {
    double amplitude = 0.001;  ///< standard deviation, as a fraction of Shape::size()
    std::uint32_t seed = 1;    ///< std::mt19937 seed
    /// true: along the vertex normal (area-weighted), so distances to the surface are
    /// ~N(0, σ); false: isotropic in 3D.
    bool along_normal = true;
};
/// Moves every vertex by the noise; the ground truth stays the exact surfaces.
void add_noise(Shape& shape, const Noise& noise);

/// Signed volume enclosed by a closed mesh (positive when oriented outward).
double signed_volume(const TriMesh& mesh);

}  // namespace papercraft::test
