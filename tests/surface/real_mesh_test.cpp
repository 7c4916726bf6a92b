// fit_surface on real meshes from ../shared/meshes: the cone and the capped cylinder, split into
// their parts by face normal, come back as a cone, a cylinder and planes. (A minimal OFF/OBJ
// reader for triangle meshes here: the io module is not this module's business.)
#include <gtest/gtest.h>

#include <fstream>
#include <map>
#include <sstream>

#include "papercraft/core/geometry.hpp"
#include "papercraft/surface/fit.hpp"
#include "support/test_paths.hpp"

namespace papercraft {
namespace {

TriMesh read_off(const std::filesystem::path& path) {
    std::ifstream in(path);
    std::string magic;
    in >> magic;
    int nv = 0, nf = 0, ne = 0;
    in >> nv >> nf >> ne;
    TriMesh m;
    m.V.resize(nv);
    for (Vec3& v : m.V) in >> v.x() >> v.y() >> v.z();
    for (int i = 0; i < nf; ++i) {
        int k = 0;
        Face f;
        in >> k >> f[0] >> f[1] >> f[2];
        if (k == 3) m.F.push_back(f);
    }
    return m;
}

TriMesh read_obj(const std::filesystem::path& path) {
    std::ifstream in(path);
    TriMesh m;
    std::string line;
    while (std::getline(in, line)) {
        std::istringstream ls(line);
        std::string tag;
        ls >> tag;
        if (tag == "v") {
            Vec3 v;
            ls >> v.x() >> v.y() >> v.z();
            m.V.push_back(v);
        } else if (tag == "f") {
            Face f;
            for (int& i : f) {
                std::string corner;
                ls >> corner;
                i = std::stoi(corner.substr(0, corner.find('/'))) - 1;
            }
            m.F.push_back(f);
        }
    }
    return m;
}

TEST(RealMeshes, ConeWithBase) {
    PAPERCRAFT_REQUIRE_SHARED_MESHES();
    const TriMesh m = read_off(test::shared_mesh("cone.off"));
    ASSERT_GT(m.num_faces(), 1000);
    // The base: the faces sharing the most common normal.
    std::map<std::array<long, 3>, int> count;
    for (int f = 0; f < m.num_faces(); ++f) {
        const Vec3 n = face_normal(m, f) * 1e3;
        ++count[{std::lround(n.x()), std::lround(n.y()), std::lround(n.z())}];
    }
    const auto top = std::max_element(count.begin(), count.end(),
                                      [](auto& a, auto& b) { return a.second < b.second; });
    const Vec3 base_normal = Vec3(top->first[0], top->first[1], top->first[2]).normalized();
    std::vector<int> base, side;
    for (int f = 0; f < m.num_faces(); ++f)
        (face_normal(m, f).dot(base_normal) > 1.0 - 1e-4 ? base : side).push_back(f);
    ASSERT_GT(base.size(), 10u);
    ASSERT_GT(side.size(), 10u);
    const double size = bounding_box(m).longest_side();

    const FitResult b = fit_surface(m, base);
    EXPECT_EQ(b.kind, SurfaceKind::Plane) << b.message;
    EXPECT_LT(b.max_vertex_error, 1e-4 * size);
    const FitResult s = fit_surface(m, side);
    EXPECT_EQ(s.kind, SurfaceKind::Cone) << s.message;
    EXPECT_LT(s.max_vertex_error, 1e-3 * size) << s.message;
    EXPECT_EQ(s.orientation, 1);
    // The cone's axis is the base's normal, its apex on the far side.
    EXPECT_GT(std::abs(s.conic.axis.dot(base_normal)), 1.0 - 1e-6);
    ASSERT_TRUE(s.conic.apex());
    EXPECT_LT((*s.conic.apex() - b.conic.center).dot(base_normal), 0.0);
}

TEST(RealMeshes, CappedCylinder) {
    PAPERCRAFT_REQUIRE_SHARED_MESHES();
    const TriMesh m = read_obj(test::shared_mesh("xcylinder.obj"));
    ASSERT_EQ(m.num_faces(), 80);
    std::vector<int> side, caps_low, caps_high;
    for (int f = 0; f < m.num_faces(); ++f) {
        const double nx = face_normal(m, f).x();
        (std::abs(nx) < 0.1 ? side : nx > 0 ? caps_high : caps_low).push_back(f);
    }
    const FitResult s = fit_surface(m, side);
    EXPECT_EQ(s.kind, SurfaceKind::Cylinder) << s.message;
    EXPECT_GT(std::abs(s.conic.axis.x()), 1.0 - 1e-6);
    EXPECT_LT(s.max_vertex_error, 1e-5);
    for (const std::vector<int>* cap : {&caps_low, &caps_high}) {
        const FitResult c = fit_surface(m, *cap);
        EXPECT_EQ(c.kind, SurfaceKind::Plane) << c.message;
        EXPECT_LT(c.max_vertex_error, 1e-9);
    }
}

}  // namespace
}  // namespace papercraft
