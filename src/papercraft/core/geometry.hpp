#pragma once
/// Geometric helpers on triangles, meshes and plane polylines.

#include <optional>
#include <vector>

#include "papercraft/core/mesh.hpp"

namespace papercraft {

/// Unnormalised normal (a−b)×(c−b) convention: (b−a)×(c−a); its norm is twice the area.
Vec3 face_cross(const TriMesh& mesh, int f);
/// Unit normal of face f; zero for a degenerate face.
Vec3 face_normal(const TriMesh& mesh, int f);
/// Area of face f.
double face_area(const TriMesh& mesh, int f);
/// Centroid of face f.
Vec3 face_centroid(const TriMesh& mesh, int f);
/// Bounding box of the vertices referenced by faces (all vertices if there are no faces).
BoundingBox bounding_box(const TriMesh& mesh);
/// Total surface area.
double surface_area(const TriMesh& mesh);
/// Points of a surface for distance measures (Metro's sampling): every vertex that a face uses,
/// plus about `target` points spread uniformly by area (each face gets its area's share,
/// fractions carried to the next face, placed on the R2 low-discrepancy sequence folded into
/// the triangle). Deterministic. `face_of`, if given, receives per point a face it lies on (for
/// a vertex, the first face that uses it).
std::vector<Vec3> sample_surface(const TriMesh& mesh, long long target,
                                 std::vector<int>* face_of = nullptr);

/// z of the 2D cross product.
inline double cross2(const Vec2& a, const Vec2& b) { return a.x() * b.y() - a.y() * b.x(); }
/// Signed area of a closed polygon (no repeated last point); positive counter-clockwise.
double signed_area(const std::vector<Vec2>& polygon);
/// The sum of the loops' signed areas (the paper's area when they do not cross).
double total_signed_area(const std::vector<std::vector<Vec2>>& loops);
/// Winding number of closed loops round x (each counter-clockwise turn +1).
int winding_number(const std::vector<std::vector<Vec2>>& loops, const Vec2& x);
/// The separate pieces of paper of closed loops whose outer loops run counter-clockwise and
/// holes clockwise: per piece, the index of its outer loop (largest first) and of the holes in
/// it (each with the smallest outer loop round the middle of its first edge). No piece when no
/// loop runs counter-clockwise.
std::vector<std::vector<int>> paper_pieces(const std::vector<std::vector<Vec2>>& loops);
/// Whether loops that do not cross cover some paper other than once: beside a loop, on its
/// left where it puts paper, all the loops together must wind exactly once (a loop inside
/// another the same way round is paper twice over; a hole outside every outer loop winds −1).
/// Probed beside up to 64 edges of each loop; a loop is wrong when over half of the probed
/// length is; loops of under `min_share` of the loops' area, or of next to no area for their
/// length, are not tested.
bool paper_not_once(const std::vector<std::vector<Vec2>>& loops, double min_share = 0.0);
/// The pieces a part is printed in: paper_pieces(loops), or all the loops as one region
/// (filled even-odd, as printed) when they cross, none runs counter-clockwise, or paper is
/// not covered once (paper_not_once). The layout labels each piece; the report counts them.
std::vector<std::vector<int>> printed_pieces(const std::vector<std::vector<Vec2>>& loops);
/// Whether segments p1p2 and q1q2 cross at a point inside both (touching and collinear
/// overlaps are not crossings).
bool segments_cross(const Vec2& p1, const Vec2& p2, const Vec2& q1, const Vec2& q2);
/// Two edges that cross: edge i (points i, i+1) of lines[line_i] and edge j of lines[line_j];
/// in one line i < j.
struct PolylineCrossing {
    int line_i, i, line_j, j;
};
/// The first crossing a sweep over x finds between edges of the polylines that do not share a
/// point, if any. `closed`: each line also has the edge from its last point to its first.
/// O(n log n + pairs of edges overlapping in x).
std::optional<PolylineCrossing> find_crossing(const std::vector<std::vector<Vec2>>& lines,
                                              bool closed);
/// Whether an edge of open polyline `a` crosses one of open polyline `b` (find_crossing's
/// sweep, crossings within either line not counted).
bool polylines_cross(const std::vector<Vec2>& a, const std::vector<Vec2>& b);
/// How many pairs of edges, one of open polyline `a` and one of open polyline `b`, cross (the
/// same sweep, to its end).
int polyline_crossings(const std::vector<Vec2>& a, const std::vector<Vec2>& b);

/// Douglas–Peucker: the points of `line` to keep so that every dropped point is within
/// `tolerance` of the kept chain. An open line keeps both end points. A closed line (last
/// point joined to the first) of more than 3 points is split at its first point and the point
/// farthest from it, both kept; one of 3 points or fewer is returned as it is.
std::vector<Vec2> simplify_polyline(const std::vector<Vec2>& line, double tolerance, bool closed);

}  // namespace papercraft
