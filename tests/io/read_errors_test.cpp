// Every refusal is one line "<file>: <problem>" or "<file>:<line>: <problem>".
#include <gtest/gtest.h>
#include <unistd.h>

#include <fstream>

#include "io/io_test_util.hpp"
#include "support/test_paths.hpp"

namespace papercraft {
namespace {

using test::Bytes;
constexpr auto kObj = MeshFormat::Obj;
constexpr auto kOff = MeshFormat::Off;
constexpr auto kPly = MeshFormat::Ply;
constexpr auto kStl = MeshFormat::Stl;

std::string read_file_error(const std::filesystem::path& path) {
    try {
        read_mesh(path);
    } catch (const InvalidInputError& e) {
        return e.what();
    }
    return "";
}

TEST(ReadErrors, MissingDirectoryUnknownExtension) {
    const auto dir = test::temp_dir("read-errors");
    const std::string missing = (dir / "missing.obj").string();
    EXPECT_EQ(read_file_error(missing), missing + ": no such file");
    const auto sub = dir / "folder.ply";
    std::filesystem::create_directory(sub);
    EXPECT_EQ(read_file_error(sub), sub.string() + ": is a directory, not a mesh file");
    const auto txt = dir / "mesh.txt";
    std::ofstream(txt) << "v 0 0 0\n";
    EXPECT_EQ(read_file_error(txt),
              txt.string() + ": unknown file extension '.txt' (expected .obj, .off, .ply or .stl)");
    EXPECT_NE(read_file_error(dir / "noext").find("no file extension"), std::string::npos);
    std::filesystem::remove_all(dir);
}

TEST(ReadErrors, UnreadableFile) {
    if (::geteuid() == 0) GTEST_SKIP() << "running as root: permissions do not stop reading";
    const auto dir = test::temp_dir("read-errors");
    const auto path = dir / "locked.off";
    std::ofstream(path) << "OFF\n";
    std::filesystem::permissions(path, std::filesystem::perms::none);
    EXPECT_EQ(read_file_error(path), path.string() + ": cannot open: Permission denied");
    std::filesystem::permissions(path, std::filesystem::perms::owner_all);
    std::filesystem::remove_all(dir);
}

TEST(ReadErrors, Obj) {
    const std::string tri = "v 0 0 0\nv 1 0 0\nv 0 1 0\n";
    EXPECT_REFUSED("v 0 0 0\nv 1 x 0\n", kObj, "b.obj", "b.obj:2: ", "bad coordinate 'x'");
    EXPECT_REFUSED("v 0 0\n", kObj, "b.obj", "b.obj:1: ", "fewer than 3 coordinates");
    EXPECT_REFUSED("v 0 nan 0\n", kObj, "b.obj", "b.obj:1: ", "not finite");
    EXPECT_REFUSED("v 0 0 inf\n", kObj, "b.obj", "b.obj:1: ", "not finite");
    EXPECT_REFUSED("v 0 0 1e999\n", kObj, "b.obj", "b.obj:1: ", "not finite");
    EXPECT_REFUSED(tri + "f 1 2 4\n", kObj, "b.obj", "b.obj:4: ", "vertex index 4 out of range");
    EXPECT_REFUSED(tri + "f 1 2 -4\n", kObj, "b.obj", "b.obj:4: ", "vertex index -4 out of range");
    EXPECT_REFUSED(tri + "f 0 1 2\n", kObj, "b.obj", "b.obj:4: ", "index 0");
    EXPECT_REFUSED(tri + "f 1 2\n", kObj, "b.obj", "b.obj:4: ", "face with 2 corners");
    EXPECT_REFUSED(tri + "f 1 2 a\n", kObj, "b.obj", "b.obj:4: ", "bad face corner 'a'");
    EXPECT_REFUSED(tri + "f 1 2 99999999999999999999\n", kObj, "b.obj",
                   "b.obj:4: ", "bad face corner");
    EXPECT_REFUSED(tri, kObj, "b.obj", "b.obj: ", "no faces");
    EXPECT_REFUSED("", kObj, "b.obj", "b.obj: ", "empty mesh");
    // Forward references are refused too (a face may only use vertices defined above it).
    EXPECT_REFUSED("f 1 2 3\n" + tri, kObj, "b.obj", "b.obj:1: ", "out of range");
}

TEST(ReadErrors, OffAscii) {
    EXPECT_REFUSED("PLY\n", kOff, "b.off", "b.off:1: ", "not an OFF file");
    EXPECT_REFUSED("OFF\n3\n", kOff, "b.off", "b.off:", "file ends before the face count");
    EXPECT_REFUSED("OFF\n3 x 0\n", kOff, "b.off", "b.off:2: ", "bad face count 'x'");
    EXPECT_REFUSED("OFF\n-3 1 0\n", kOff, "b.off", "b.off:2: ", "bad vertex count -3");
    EXPECT_REFUSED("OFF\n3 1 0 7\n", kOff, "b.off", "b.off:2: ", "unexpected text");
    EXPECT_REFUSED("OFF\n3 1 0\n0 0 0\n1 0 0\n", kOff, "b.off",
                   "b.off:4: ", "file ends after 2 of 3 vertices");
    EXPECT_REFUSED("OFF\n3 1 0\n0 0 0\n1 0 0\n0 1\n3 0 1 2\n", kOff, "b.off",
                   "b.off:5: ", "fewer than 3 coordinates");
    EXPECT_REFUSED("OFF\n3 1 0\n0 0 0\n1 0 0\n0 nan 0\n3 0 1 2\n", kOff, "b.off",
                   "b.off:5: ", "not finite");
    EXPECT_REFUSED("OFF\n3 1 0\n0 0 0\n1 0 0\n0 1 0\n3 0 1 3\n", kOff, "b.off",
                   "b.off:6: ", "vertex index 3 out of range (3 vertices)");
    EXPECT_REFUSED("OFF\n3 1 0\n0 0 0\n1 0 0\n0 1 0\n2 0 1\n", kOff, "b.off",
                   "b.off:6: ", "face with 2 corners");
    EXPECT_REFUSED("OFF\n3 1 0\n0 0 0\n1 0 0\n0 1 0\n1000000000 0 1 2\n", kOff, "b.off",
                   "b.off:6: ", "fewer than the 1000000000 indices");
    EXPECT_REFUSED("OFF\n3 2 0\n0 0 0\n1 0 0\n0 1 0\n3 0 1 2\n", kOff, "b.off",
                   "b.off:", "file ends after 1 of 2 faces");
    EXPECT_REFUSED("OFF\n3 0 0\n0 0 0\n1 0 0\n0 1 0\n", kOff, "b.off", "b.off: ", "no faces");
    EXPECT_REFUSED("4OFF\n3 1 0\n0 0 0 0\n1 0 0 1\n0 1 0 1\n3 0 1 2\n", kOff, "b.off",
                   "b.off:3: ", "w = 0");
    EXPECT_REFUSED("nOFF 4\n", kOff, "b.off", "b.off:1: ", "only 3-dimensional");
    EXPECT_REFUSED("OFF\n2000000000 2000000000 0\n0 0 0\n", kOff, "b.off",
                   "b.off:", "file ends after 1 of 2000000000 vertices");
    EXPECT_REFUSED("", kOff, "b.off", "b.off: ", "empty file");
}

TEST(ReadErrors, OffBinary) {
    Bytes b;
    b.text("OFF BINARY\n").i32(3).i32(1).i32(0);
    for (float x : {0.f, 0.f, 0.f, 1.f, 0.f, 0.f}) b.f32(x);
    EXPECT_REFUSED(b.str(), kOff, "b.off", "b.off: ", "truncated binary OFF");
    for (float x : {0.f, 1.f, 0.f}) b.f32(x);
    Bytes bad_index = b;
    bad_index.i32(3).i32(0).i32(1).i32(7);
    EXPECT_REFUSED(bad_index.str(), kOff, "b.off", "b.off: ", "out of range");
    Bytes two_corners = b;
    two_corners.i32(2).i32(0).i32(1).i32(0);
    EXPECT_REFUSED(two_corners.str(), kOff, "b.off", "b.off: ", "corners (needs at least 3)");
    Bytes huge;
    huge.text("OFF BINARY\n").i32(2000000000).i32(2000000000).i32(0).f32(0);
    EXPECT_REFUSED(huge.str(), kOff, "b.off", "b.off: ", "truncated binary OFF");
    Bytes nan;
    nan.text("OFF BINARY\n").i32(3).i32(1).i32(0);
    for (float x : {0.f, 0.f, 0.f, 1.f, 0.f, 0.f, 0.f, 1.f}) nan.f32(x);
    nan.f32(std::numeric_limits<float>::quiet_NaN()).i32(3).i32(0).i32(1).i32(2);
    EXPECT_REFUSED(nan.str(), kOff, "b.off", "b.off: ", "non-finite");
}

const std::string kPlyHead =
    "ply\nformat ascii 1.0\nelement vertex 3\nproperty float x\nproperty float y\n"
    "property float z\nelement face 1\nproperty list uchar int vertex_indices\nend_header\n";

TEST(ReadErrors, PlyHeader) {
    EXPECT_REFUSED("plyx\n", kPly, "b.ply", "b.ply:1: ", "not a PLY file");
    EXPECT_REFUSED("ply\nformat ascii 1.0\nelement vertex 3\n", kPly, "b.ply",
                   "b.ply: ", "no end_header");
    EXPECT_REFUSED("ply\nformat text 1.0\nend_header\n", kPly, "b.ply",
                   "b.ply:2: ", "unknown PLY format 'text'");
    EXPECT_REFUSED("ply\nelement vertex 0\nend_header\n", kPly, "b.ply",
                   "b.ply: ", "no format line");
    EXPECT_REFUSED("ply\nformat ascii 1.0\nelement vertex -1\nend_header\n", kPly, "b.ply",
                   "b.ply:3: ", "bad element line");
    EXPECT_REFUSED("ply\nformat ascii 1.0\nelement vertex 1\nproperty quad x\nend_header\n", kPly,
                   "b.ply", "b.ply:4: ", "unknown property type 'quad'");
    EXPECT_REFUSED("ply\nformat ascii 1.0\nproperty float x\nend_header\n", kPly, "b.ply",
                   "b.ply:3: ", "property before any element");
    EXPECT_REFUSED("ply\nformat ascii 1.0\nbanana\nend_header\n", kPly, "b.ply",
                   "b.ply:3: ", "unknown header line");
    EXPECT_REFUSED(
        "ply\nformat ascii 1.0\nelement vertex 1\nproperty float x\nproperty float y\n"
        "end_header\n0 0\n",
        kPly, "b.ply", "b.ply:3: ", "no 'z' property");
    EXPECT_REFUSED(
        "ply\nformat ascii 1.0\nelement vertex 1\nproperty float x\nproperty float y\n"
        "property float z\nelement face 1\nproperty int vertex_indices\nend_header\n",
        kPly, "b.ply", "b.ply:7: ", "must be a list of integers");
}

TEST(ReadErrors, PlyBody) {
    EXPECT_REFUSED(kPlyHead + "0 0 0\n1 0 0\n0 y 0\n3 0 1 2\n", kPly, "b.ply",
                   "b.ply:12: ", "bad number 'y'");
    EXPECT_REFUSED(kPlyHead + "0 0 0\n1 0 0\n0 1 0\n3 0 1 3\n", kPly, "b.ply",
                   "b.ply:13: ", "out of range (3 vertices)");
    EXPECT_REFUSED(kPlyHead + "0 0 0\n1 0 0\n0 1 0\n2 0 1\n", kPly, "b.ply",
                   "b.ply:13: ", "face 0 with 2 corners");
    EXPECT_REFUSED(kPlyHead + "0 0 0\n1 0 0\n0 1 0\n", kPly, "b.ply",
                   "b.ply:", "file ends in element 'face'");
    EXPECT_REFUSED(kPlyHead + "0 0 0\n1 0 0\n0 inf 0\n3 0 1 2\n", kPly, "b.ply",
                   "b.ply:12: ", "non-finite");
    EXPECT_REFUSED(kPlyHead + "0 0 0\n1 0 0\n0 1 0\n200 0 1 2\n", kPly, "b.ply",
                   "b.ply:13: ", "runs past the end");
    EXPECT_REFUSED(kPlyHead + "0 0 0\n1 0 0\n0 1 0\n1e300 0 1 2\n", kPly, "b.ply",
                   "b.ply:13: ", "a list of 1.0000000000000001e+300 items");
    EXPECT_REFUSED(kPlyHead + "0 0 0\n1 0 0\n0 1 0\n3 0 1 2.5\n", kPly, "b.ply",
                   "b.ply:13: ", "vertex index 2.5 in element 'face' out of range");
    EXPECT_REFUSED(
        "ply\nformat ascii 1.0\nelement vertex 3\nproperty float x\nproperty float y\n"
        "property float z\nend_header\n0 0 0\n1 0 0\n0 1 0\n",
        kPly, "b.ply", "b.ply: ", "no faces");
}

TEST(ReadErrors, PlyBinaryTruncatedAndHugeCounts) {
    const std::string head =
        "ply\nformat binary_little_endian 1.0\nelement vertex 2000000000\nproperty float x\n"
        "property float y\nproperty float z\nelement face 1\n"
        "property list uchar int vertex_indices\nend_header\n";
    Bytes b;
    b.text(head).f32(0).f32(0);
    EXPECT_REFUSED(b.str(), kPly, "b.ply", "b.ply: ", "truncated binary PLY");
    Bytes list;
    list.text(
        "ply\nformat binary_big_endian 1.0\nelement vertex 3\nproperty float x\n"
        "property float y\nproperty float z\nelement face 1\n"
        "property list uint int vertex_indices\nend_header\n");
    for (int i = 0; i < 9; ++i) list.f32(0);
    list.u32(4000000000u).i32(0);
    EXPECT_REFUSED(list.str(), kPly, "b.ply", "b.ply: ", "runs past the end");
    Bytes skipped;
    skipped.text(
        "ply\nformat binary_little_endian 1.0\nelement junk 2000000000\nproperty double w\n"
        "end_header\n");
    EXPECT_REFUSED(skipped.str(), kPly, "b.ply", "b.ply: ", "file ends in element 'junk'");
}

TEST(ReadErrors, Stl) {
    Bytes shortb;
    shortb.text(std::string(80, ' ')).u32(3);
    shortb.text(std::string(60, '\0'));
    EXPECT_REFUSED(shortb.str(), kStl, "b.stl", "b.stl: ", "truncated binary STL");
    EXPECT_REFUSED("hello", kStl, "b.stl", "b.stl: ", "not an STL file");
    EXPECT_REFUSED(
        "solid x\nfacet normal 0 0 1\nouter loop\nvertex 0 0 0\nvertex 1 0\n"
        "endloop\nendfacet\n",
        kStl, "b.stl", "b.stl:6: ", "bad coordinate 'endloop'");
    EXPECT_REFUSED("solid x\nfacet normal 0 0 1\nouter loop\nvertex 0 0 nan\n", kStl, "b.stl",
                   "b.stl:4: ", "not finite");
    EXPECT_REFUSED(
        "solid x\nfacet normal 0 0 1\nouter loop\nvertex 0 0 0\nvertex 1 0 0\n"
        "endloop\nendfacet\nendsolid\n",
        kStl, "b.stl", "b.stl:2: ", "facet with 2 vertices");
    EXPECT_REFUSED("solid x\nfacet normal 0 0 1\nouter loop\nvertex 0 0 0\n", kStl, "b.stl",
                   "b.stl:", "found the end of the file");
    EXPECT_REFUSED("solid x\nfacet normal 0 0 1\ninner loop\n", kStl, "b.stl",
                   "b.stl:3: ", "expected 'outer'");
    EXPECT_REFUSED("solid x\nendsolid x\n", kStl, "b.stl", "b.stl: ", "empty mesh");
    Bytes zero;
    zero.text(std::string(80, ' ')).u32(0);
    EXPECT_REFUSED(zero.str(), kStl, "b.stl", "b.stl: ", "empty mesh");
    Bytes nan;
    nan.text(std::string(80, ' ')).u32(1);
    for (int i = 0; i < 11; ++i) nan.f32(0);
    nan.f32(std::numeric_limits<float>::infinity()).put<std::uint16_t>(0);
    EXPECT_REFUSED(nan.str(), kStl, "b.stl", "b.stl: ", "non-finite");
}

TEST(ReadErrors, FileNameWithControlCharactersStaysOneLine) {
    EXPECT_REFUSED("", kObj, "a\nb.obj", "a?b.obj: ", "empty");
    EXPECT_REFUSED("v 0 0 \x01\n", kObj, "x.obj", "x.obj:1: ", "'\\x01'");
}

}  // namespace
}  // namespace papercraft
