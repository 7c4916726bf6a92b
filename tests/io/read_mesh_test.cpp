#include "papercraft/io/read_mesh.hpp"

#include <gtest/gtest.h>

#include <Eigen/Geometry>
#include <algorithm>
#include <cmath>
#include <fstream>

#include "io/io_test_util.hpp"
#include "papercraft/core/geometry.hpp"
#include "support/test_paths.hpp"

namespace papercraft {
namespace {

using test::Bytes;
using test::read;

/// Sum of the face normals' z components weighted by area (twice the projected area).
double projected_area_z(const TriMesh& m) {
    double a = 0;
    for (int f = 0; f < m.num_faces(); ++f) a += face_cross(m, f).z();
    return 0.5 * a;
}

TEST(ReadObj, TrianglesQuadsAndIgnoredLines) {
    const std::string obj =
        "# comment\n"
        "mtllib missing.mtl\n"
        "o thing\n"
        "v 0 0 0\n"
        "v 1 0 0 1.0\n"          // w ignored
        "v 1 1 0 0.5 0.5 0.5\n"  // colour ignored
        "v 0 1 0\n"
        "vt 0 0\nvn 0 0 1\nvp 0.5\n"
        "g group\nusemtl red\ns 1\n"
        "f 1 2 3\n"
        "f 1/1 3/1/1 4//1\n"
        "l 1 2\np 1\n"
        "weird line\n"
        "f 1 2 3 4\n";
    ReadStats stats;
    const TriMesh m = read(obj, MeshFormat::Obj, "a.obj", &stats);
    EXPECT_EQ(m.num_vertices(), 4);
    EXPECT_EQ(m.num_faces(), 4);
    EXPECT_EQ(stats.faces_in_file, 3);
    EXPECT_EQ(stats.polygons_triangulated, 1);
    EXPECT_EQ(stats.format, MeshFormat::Obj);
    EXPECT_FALSE(stats.binary);
    EXPECT_EQ(m.F[0], (Face{0, 1, 2}));
    EXPECT_EQ(m.F[1], (Face{0, 2, 3}));
    EXPECT_EQ(m.V[2], Vec3(1, 1, 0));
}

TEST(ReadObj, NegativeIndicesCountBackFromTheLastVertex) {
    const std::string obj =
        "v 0 0 0\nv 1 0 0\nv 0 1 0\nf -3 -2 -1\n"
        "v 1 1 0\nf -3/-1/-1 -1 -2\n";
    const TriMesh m = read(obj, MeshFormat::Obj);
    ASSERT_EQ(m.num_faces(), 2);
    EXPECT_EQ(m.F[0], (Face{0, 1, 2}));
    EXPECT_EQ(m.F[1], (Face{1, 3, 2}));
}

TEST(ReadObj, CrlfCommentsContinuationAndPlusSigns) {
    const std::string obj =
        "\xEF\xBB\xBFv +0 0 0\r\nv 1 0 0 # trailing comment\r\n\r\nv 0 \\\r\n 1 0\r\n"
        "f 1 2 \\\n 3\r\n";
    const TriMesh m = read(obj, MeshFormat::Obj);
    ASSERT_EQ(m.num_vertices(), 3);
    ASSERT_EQ(m.num_faces(), 1);
    EXPECT_EQ(m.V[2], Vec3(0, 1, 0));
    EXPECT_EQ(m.F[0], (Face{0, 1, 2}));
}

TEST(ReadObj, ConcaveQuadIsTriangulatedInside) {
    // Counter-clockwise dart whose reflex corner is corner 1: a fan from corner 0 would put a
    // triangle outside the polygon.
    const std::string obj = "v 0 0 0\nv 2 1 0\nv 4 0 0\nv 2 4 0\nf 1 2 3 4\n";
    const TriMesh m = read(obj, MeshFormat::Obj);
    ASSERT_EQ(m.num_faces(), 2);
    for (int f = 0; f < 2; ++f) EXPECT_GT(face_cross(m, f).z(), 0.0) << "face " << f;
    EXPECT_NEAR(surface_area(m), 6.0, 1e-12);
}

TEST(ReadObj, ConcavePolygonInATiltedPlane) {
    // A comb-like concave octagon in the plane z = 0, then rotated; its triangulation must
    // cover exactly its area with triangles all facing the polygon's normal.
    const double pts[8][2] = {{0, 0}, {6, 0}, {6, 3}, {4, 3}, {4, 1}, {2, 1}, {2, 3}, {0, 3}};
    const double area = 6 * 3 - 2 * 2;
    const Eigen::Matrix3d R =
        (Eigen::AngleAxisd(0.7, Vec3(1, 2, 3).normalized()).toRotationMatrix());
    std::string obj;
    for (const auto& p : pts) {
        const Vec3 q = R * Vec3(p[0], p[1], 0) + Vec3(5, -2, 1);
        obj += "v " + std::to_string(q.x()) + " " + std::to_string(q.y()) + " " +
               std::to_string(q.z()) + "\n";
    }
    obj += "f 1 2 3 4 5 6 7 8\n";
    const TriMesh m = read(obj, MeshFormat::Obj);
    ASSERT_EQ(m.num_faces(), 6);
    const Vec3 n = R * Vec3::UnitZ();
    double total = 0;
    for (int f = 0; f < m.num_faces(); ++f) {
        EXPECT_GT(face_normal(m, f).dot(n), 0.99) << "face " << f;
        total += face_area(m, f);
    }
    EXPECT_NEAR(total, area, 1e-4);
}

TEST(ReadObj, LargeCombPolygonIsEarClipped) {
    // A comb with 20 teeth (81 corners): a fan would leave the polygon, ear clipping must not.
    std::vector<Vec2> pts;
    const int teeth = 20;
    for (int i = 0; i < teeth; ++i) {
        pts.emplace_back(2 * i, 0);
        pts.emplace_back(2 * i + 1, 0);
        pts.emplace_back(2 * i + 1, 1);
        pts.emplace_back(2 * i + 2, 1);
    }
    pts.emplace_back(2 * teeth, 0);
    pts.emplace_back(2 * teeth, -1);
    pts.emplace_back(0, -1);
    std::reverse(pts.begin(), pts.end());           // counter-clockwise
    const double area = 2 * teeth * 1 + teeth * 1;  // the base plus the teeth
    std::string obj;
    for (const Vec2& p : pts) {
        obj += "v ";  // appended piecewise: GCC 12 warns falsely (-Wrestrict) on "v " + ...
        obj += std::to_string(p.x()) + " " + std::to_string(p.y()) + " 0\n";
    }
    obj += "f";
    for (size_t i = 0; i < pts.size(); ++i) {
        obj += ' ';
        obj += std::to_string(i + 1);
    }
    obj += "\n";
    const TriMesh m = read(obj, MeshFormat::Obj);
    ASSERT_EQ(m.num_faces(), static_cast<int>(pts.size()) - 2);
    for (int f = 0; f < m.num_faces(); ++f) EXPECT_GE(face_cross(m, f).z(), 0.0) << f;
    EXPECT_NEAR(projected_area_z(m), area, 1e-9);
    EXPECT_NEAR(surface_area(m), area, 1e-9);
}

TEST(ReadObj, ClockwisePolygonKeepsItsWinding) {
    const std::string obj = "v 0 0 0\nv 2 4 0\nv 4 0 0\nv 2 1 0\nf 1 2 3 4\n";
    const TriMesh m = read(obj, MeshFormat::Obj);
    ASSERT_EQ(m.num_faces(), 2);
    EXPECT_NEAR(projected_area_z(m), -6.0, 1e-12);
    for (int f = 0; f < 2; ++f) EXPECT_LT(face_cross(m, f).z(), 0.0);
}

TEST(ReadOff, AsciiWithCommentsCrlfAndColours) {
    const std::string off =
        "OFF\r\n# a comment\r\n\r\n4 2 5  \r\n0 0 0 \r\n1 0 0\r\n  1 1 0 # c\r\n0 1 0\r\n"
        "3 0 1 2 255 0 0\r\n3 0 2 3 0.5 0.5 0.5 1\r\n";
    ReadStats stats;
    const TriMesh m = read(off, MeshFormat::Off, "a.off", &stats);
    EXPECT_EQ(m.num_vertices(), 4);
    ASSERT_EQ(m.num_faces(), 2);
    EXPECT_EQ(m.F[1], (Face{0, 2, 3}));
    EXPECT_EQ(stats.format, MeshFormat::Off);
    EXPECT_EQ(stats.faces_in_file, 2);
}

TEST(ReadOff, CountsOnTheHeaderLineAndNoEdgeCount) {
    const TriMesh a = read("OFF 4 1 0\n0 0 0\n1 0 0\n1 1 0\n0 1 0\n4 0 1 2 3\n", MeshFormat::Off);
    EXPECT_EQ(a.num_faces(), 2);
    const TriMesh b = read("OFF\n3 1\n0 0 0\n1 0 0\n0 1 0\n3 0 1 2\n", MeshFormat::Off);
    EXPECT_EQ(b.num_faces(), 1);
}

TEST(ReadOff, HeaderVariants) {
    // COFF: vertex colours; NOFF: normals; STOFF: texture coordinates; 4OFF: homogeneous.
    const TriMesh c = read("COFF\n3 1 0\n0 0 0 1 0 0 1\n1 0 0 0 1 0 1\n0 1 0 0 0 1 1\n3 0 1 2\n",
                           MeshFormat::Off);
    EXPECT_EQ(c.V[1], Vec3(1, 0, 0));
    const TriMesh n =
        read("NOFF\n3 1 0\n0 0 0 0 0 1\n1 0 0 0 0 1\n0 1 0 0 0 1\n3 0 1 2\n", MeshFormat::Off);
    EXPECT_EQ(n.V[2], Vec3(0, 1, 0));
    const TriMesh st =
        read("STOFF\n3 1 0\n0 0 0 0 0\n1 0 0 1 0\n0 1 0 0 1\n3 0 1 2\n", MeshFormat::Off);
    EXPECT_EQ(st.num_faces(), 1);
    const TriMesh h = read("4OFF\n3 1 0\n0 0 0 1\n2 0 0 2\n0 3 0 0.5\n3 0 1 2\n", MeshFormat::Off);
    EXPECT_EQ(h.V[1], Vec3(1, 0, 0));
    EXPECT_EQ(h.V[2], Vec3(0, 6, 0));
    const TriMesh d = read("nOFF\n3\n3 1 0\n0 0 0\n1 0 0\n0 1 0\n3 0 1 2\n", MeshFormat::Off);
    EXPECT_EQ(d.num_faces(), 1);
}

std::string binary_off(bool big_endian, bool colour_count) {
    Bytes b(big_endian);
    b.text("OFF BINARY\n").i32(4).i32(2).i32(0);
    const float v[4][3] = {{0, 0, 0}, {1, 0, 0}, {1, 1, 0}, {0, 1, 0}};
    for (const auto& p : v) b.f32(p[0]).f32(p[1]).f32(p[2]);
    b.i32(3).i32(0).i32(1).i32(2);
    if (colour_count) b.i32(3).f32(1).f32(0).f32(0);
    b.i32(3).i32(0).i32(2).i32(3);
    if (colour_count) b.i32(0);
    return b.str();
}

TEST(ReadOff, BinaryLittleEndianWithoutColourCount) {
    ReadStats stats;
    const TriMesh m = read(binary_off(false, false), MeshFormat::Off, "b.off", &stats);
    EXPECT_TRUE(stats.binary);
    ASSERT_EQ(m.num_faces(), 2);
    EXPECT_EQ(m.F[1], (Face{0, 2, 3}));
    EXPECT_EQ(m.V[2], Vec3(1, 1, 0));
}

TEST(ReadOff, GeomviewBinaryBigEndianWithColourCount) {
    const TriMesh m = read(binary_off(true, true), MeshFormat::Off);
    ASSERT_EQ(m.num_faces(), 2);
    EXPECT_EQ(m.F[0], (Face{0, 1, 2}));
    EXPECT_EQ(m.V[3], Vec3(0, 1, 0));
}

TEST(ReadOff, BinaryOtherCombinationsAndAQuad) {
    EXPECT_EQ(read(binary_off(false, true), MeshFormat::Off).num_faces(), 2);
    EXPECT_EQ(read(binary_off(true, false), MeshFormat::Off).num_faces(), 2);
    Bytes b;
    b.text("OFF BINARY\r\n").i32(4).i32(1).i32(0);
    for (float x : {0.f, 0.f, 0.f, 1.f, 0.f, 0.f, 1.f, 1.f, 0.f, 0.f, 1.f, 0.f}) b.f32(x);
    b.i32(4).i32(0).i32(1).i32(2).i32(3).text("\n");
    ReadStats stats;
    const TriMesh m = read(b.str(), MeshFormat::Off, "q.off", &stats);
    EXPECT_EQ(m.num_faces(), 2);
    EXPECT_EQ(stats.polygons_triangulated, 1);
}

TEST(ReadPly, AsciiWithExtraPropertiesAndElements) {
    const std::string ply =
        "ply\r\nformat ascii 1.0\r\ncomment made by hand\r\nobj_info nothing\r\n"
        "element vertex 4\r\nproperty float x\r\nproperty float nx\r\nproperty float y\r\n"
        "property float z\r\nproperty uchar red\r\nproperty list uchar float texcoord\r\n"
        "element face 2\r\nproperty uchar flags\r\nproperty list uchar int vertex_indices\r\n"
        "property list int float uv\r\n"
        "element edge 1\r\nproperty int vertex1\r\nproperty int vertex2\r\n"
        "end_header\r\n"
        "0 9 0 0 255 2 0.1 0.2\r\n1 9 0 0 0 0\r\n1 9 1 0 0 1 7\r\n0 9 1 0 0 0\r\n"
        "0 3 0 1 2 2 0.5 0.5\r\n1 4 0 1 2 3 0\r\n"
        "0 1\r\n";
    ReadStats stats;
    const TriMesh m = read(ply, MeshFormat::Ply, "a.ply", &stats);
    EXPECT_EQ(m.num_vertices(), 4);
    EXPECT_EQ(m.num_faces(), 3);
    EXPECT_EQ(m.V[2], Vec3(1, 1, 0));
    EXPECT_EQ(stats.faces_in_file, 2);
    EXPECT_EQ(stats.polygons_triangulated, 1);
    EXPECT_FALSE(stats.binary);
}

/// A binary PLY with every scalar type in the vertex element, a uint16 `vertex_index` list
/// with an int8 count, skipped list and scalar properties, and an extra element.
std::string binary_ply(bool big_endian) {
    Bytes b(big_endian);
    b.text(std::string("ply\nformat ") +
           (big_endian ? "binary_big_endian" : "binary_little_endian") +
           " 1.0\n"
           "element material 2\nproperty uchar r\nproperty double shine\n"
           "element vertex 3\n"
           "property char c\nproperty uchar uc\nproperty short s\nproperty ushort us\n"
           "property int i\nproperty uint ui\nproperty double x\nproperty float32 y\n"
           "property int16 z\nproperty list uint8 float64 junk\n"
           "element face 1\nproperty list int8 uint16 vertex_index\nproperty float quality\n"
           "end_header\n");
    b.put<std::uint8_t>(1).put<double>(0.5).put<std::uint8_t>(2).put<double>(0.25);
    const double xyz[3][3] = {{0, 0, 0}, {1, 0, 0}, {0, 1, 0}};
    for (const auto& p : xyz) {
        b.put<std::int8_t>(-1).put<std::uint8_t>(200).put<std::int16_t>(-3);
        b.put<std::uint16_t>(60000).put<std::int32_t>(-5).put<std::uint32_t>(7);
        b.put<double>(p[0]).put<float>(static_cast<float>(p[1]));
        b.put<std::int16_t>(static_cast<std::int16_t>(p[2]));
        b.put<std::uint8_t>(1).put<double>(42.0);
    }
    b.put<std::int8_t>(3).put<std::uint16_t>(0).put<std::uint16_t>(1).put<std::uint16_t>(2);
    b.put<float>(1.0f);
    return b.str();
}

TEST(ReadPly, BinaryLittleAndBigEndianWithAllTypes) {
    for (bool big : {false, true}) {
        ReadStats stats;
        const TriMesh m = read(binary_ply(big), MeshFormat::Ply, "b.ply", &stats);
        ASSERT_EQ(m.num_vertices(), 3) << big;
        ASSERT_EQ(m.num_faces(), 1) << big;
        EXPECT_EQ(m.V[1], Vec3(1, 0, 0)) << big;
        EXPECT_EQ(m.V[2], Vec3(0, 1, 0)) << big;
        EXPECT_EQ(m.F[0], (Face{0, 1, 2})) << big;
        EXPECT_TRUE(stats.binary);
    }
}

TEST(ReadPly, TristripsAlternateWindingRestartAndSkipDegenerate) {
    // Strip 0 1 2 3 4 then -1 then strip 5 6 7 7 8 (7 7 is a degenerate joint).
    Bytes b;
    b.text(
        "ply\nformat binary_little_endian 1.0\nelement vertex 9\nproperty float x\n"
        "property float y\nproperty float z\nelement tristrips 1\n"
        "property list int int vertex_indices\nend_header\n");
    for (int i = 0; i < 9; ++i) b.f32(static_cast<float>(i % 2)).f32(static_cast<float>(i)).f32(0);
    const int strip[] = {0, 1, 2, 3, 4, -1, 5, 6, 7, 7, 8};
    b.i32(11);
    for (int s : strip) b.i32(s);
    ReadStats stats;
    const TriMesh m = read(b.str(), MeshFormat::Ply, "s.ply", &stats);
    // Strip one: (0,1,2) (2,1,3) (2,3,4); strip two: (5,6,7), then (7,6,7) and (7,7,8) have
    // a repeated index and are skipped.
    ASSERT_EQ(m.num_faces(), 4);
    EXPECT_EQ(m.F[0], (Face{0, 1, 2}));
    EXPECT_EQ(m.F[1], (Face{2, 1, 3}));
    EXPECT_EQ(m.F[2], (Face{2, 3, 4}));
    EXPECT_EQ(m.F[3], (Face{5, 6, 7}));
    EXPECT_EQ(stats.faces_in_file, 4);
    // A consistently wound strip: every triangle faces the same way.
    const double z0 = face_cross(m, 0).z();
    for (int f = 1; f < 3; ++f) EXPECT_GT(face_cross(m, f).z() * z0, 0.0) << f;
}

TEST(ReadPly, FacesBeforeVerticesAndAsciiTristrips) {
    const std::string ply =
        "ply\nformat ascii 1.0\nelement face 1\nproperty list uchar uint vertex_indices\n"
        "element vertex 4\nproperty double x\nproperty double y\nproperty double z\n"
        "element tristrips 1\nproperty list int int vertex_indices\nend_header\n"
        "4 0 1 2 3\n0 0 0\n1 0 0\n1 1 0\n0 1 0\n4 0 1 3 2\n";
    const TriMesh m = read(ply, MeshFormat::Ply);
    ASSERT_EQ(m.num_faces(), 4);
    EXPECT_NEAR(surface_area(m), 2.0, 1e-12);
}

std::string stl_binary(const std::string& header80, int n_tris, bool exact_size = true) {
    Bytes b;
    std::string h = header80;
    h.resize(80, ' ');
    b.text(h).u32(static_cast<std::uint32_t>(n_tris));
    const float tris[2][9] = {{0, 0, 0, 1, 0, 0, 0, 1, 0}, {1, 0, 0, 1, 1, 0, -0.0f, 1, 0}};
    for (int t = 0; t < n_tris; ++t) {
        b.f32(0).f32(0).f32(1);
        for (float x : tris[t % 2]) b.f32(x);
        b.put<std::uint16_t>(0);
    }
    if (!exact_size) b.text("x");
    return b.str();
}

TEST(ReadStl, BinaryWeldsExactlyIncludingNegativeZero) {
    ReadStats stats;
    const TriMesh m = read(stl_binary("binary", 2), MeshFormat::Stl, "b.stl", &stats);
    EXPECT_TRUE(stats.binary);
    EXPECT_EQ(stats.faces_in_file, 2);
    EXPECT_EQ(m.num_faces(), 2);
    EXPECT_EQ(m.num_vertices(), 4);  // (0,1,0) and (-0,1,0) are one vertex
}

TEST(ReadStl, BinaryWhoseHeaderStartsWithSolid) {
    ReadStats stats;
    const TriMesh m =
        read(stl_binary("solid looks like ascii", 2), MeshFormat::Stl, "s.stl", &stats);
    EXPECT_TRUE(stats.binary);
    EXPECT_EQ(m.num_faces(), 2);
}

TEST(ReadStl, AsciiWithSeveralSolidsAndUppercase) {
    const std::string stl =
        "solid one\n facet normal 0 0 1\n  outer loop\n   vertex 0 0 0\n   vertex 1 0 0\n"
        "   vertex 0 1 0\n  endloop\n endfacet\nendsolid one\n"
        "SOLID two\r\nFACET NORMAL 0 0 1\r\nOUTER LOOP\r\nVERTEX 1 0 0\r\nVERTEX 1 1 0\r\n"
        "VERTEX 0 1 0\r\nENDLOOP\r\nENDFACET\r\nENDSOLID two\r\n";
    ReadStats stats;
    const TriMesh m = read(stl, MeshFormat::Stl, "a.stl", &stats);
    EXPECT_FALSE(stats.binary);
    EXPECT_EQ(m.num_faces(), 2);
    EXPECT_EQ(m.num_vertices(), 4);
    EXPECT_EQ(m.F[1], (Face{1, 3, 2}));
}

TEST(ReadStl, AsciiWhoseSizeLooksBinaryIsStillAscii) {
    // An ASCII STL whose bytes 80..83 (on its "solid" line, which the ASCII reader skips)
    // spell a triangle count n, padded with blanks to exactly 84 + 50·n bytes: the size test
    // alone would take it for binary.
    const std::string facet =
        "facet normal 0 0 1\nouter loop\nvertex 1 0 0\nvertex 1 1 0\nvertex 0 1 0\n"
        "endloop\nendfacet\n";
    const std::uint32_t n = 3;
    std::string ascii = "solid pad" + std::string(71, ' ') +
                        std::string(reinterpret_cast<const char*>(&n), 4) + "\n" + facet +
                        "endsolid pad\n";
    ASSERT_LT(ascii.size(), 84 + 50 * n);
    ascii.insert(ascii.size() - 1, std::string(84 + 50 * n - ascii.size(), ' '));
    ASSERT_EQ(ascii.size(), 84 + 50 * n);
    ReadStats stats;
    const TriMesh m = read(ascii, MeshFormat::Stl, "pad.stl", &stats);
    EXPECT_FALSE(stats.binary);
    EXPECT_EQ(m.num_faces(), 1);
}

TEST(ReadMesh, ReadsFilesByExtension) {
    const auto dir = test::temp_dir("read-mesh");
    const auto path = dir / "Tri.OBJ";
    std::ofstream(path) << "v 0 0 0\nv 1 0 0\nv 0 1 0\nf 1 2 3\n";
    EXPECT_EQ(format_from_extension(path), MeshFormat::Obj);
    EXPECT_EQ(format_from_extension("x.stl"), MeshFormat::Stl);
    EXPECT_EQ(format_from_extension("x.Ply"), MeshFormat::Ply);
    EXPECT_EQ(format_from_extension("x.off"), MeshFormat::Off);
    EXPECT_EQ(read_mesh(path).num_faces(), 1);
    std::filesystem::remove_all(dir);
}

}  // namespace
}  // namespace papercraft
