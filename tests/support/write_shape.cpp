// Writes a generated shape (tests/support/shapes.hpp) as an OBJ file, for running the program on
// shapes with known answers and looking at their kits:
//   write_shape capped_cylinder|cone_with_base|cylinder_with_frustum|box OUT.obj
#include <cstdio>
#include <fstream>
#include <string>

#include "support/shapes.hpp"

int main(int argc, char** argv) {
    using namespace papercraft;
    if (argc != 3) {
        std::fprintf(stderr,
                     "usage: write_shape capped_cylinder|cone_with_base|cylinder_with_frustum|box "
                     "OUT.obj\n");
        return 2;
    }
    const std::string name = argv[1];
    // Axes along y: standing upright in viewers (and in the guide's previews), as OBJ models do.
    const test::AxisFrame up{
        .origin = Vec3(0, 0, 0), .axis = Vec3(0, 1, 0), .reference = Vec3(1, 0, 0)};
    test::Shape s;
    if (name == "capped_cylinder")
        s = test::capped_cylinder(1.0, 3.0, {}, up);
    else if (name == "cone_with_base")
        s = test::cone_with_base(1.0, 2.0, {}, up);
    else if (name == "cylinder_with_frustum")
        s = test::cylinder_with_frustum(1.0, 2.0, 0.5, 1.0, {}, up);
    else if (name == "box")
        s = test::closed_box(Vec3(2.0, 1.0, 1.5), 6);
    else {
        std::fprintf(stderr, "write_shape: unknown shape '%s'\n", name.c_str());
        return 2;
    }
    std::ofstream out(argv[2]);
    out.precision(17);
    for (const Vec3& v : s.mesh.V) out << "v " << v.x() << ' ' << v.y() << ' ' << v.z() << '\n';
    for (const Face& f : s.mesh.F)
        out << "f " << f[0] + 1 << ' ' << f[1] + 1 << ' ' << f[2] + 1 << '\n';
    out.flush();
    if (!out) {
        std::fprintf(stderr, "write_shape: cannot write %s\n", argv[2]);
        return 1;
    }
    return 0;
}
