# Writers: 3D meshes (PLY/OBJ) and the printable kit (PDF/PNG through Cairo, SVG and layout.json
# as text). Cairo lives here only.
find_package(PkgConfig REQUIRED)
pkg_check_modules(cairo REQUIRED IMPORTED_TARGET cairo)

papercraft_add_library(render
  SOURCES write_mesh.cpp canvas.cpp pages.cpp cairo_pages.cpp guide.cpp
  DEPS papercraft::core papercraft::layout nlohmann_json::nlohmann_json
  PRIVATE_DEPS PkgConfig::cairo)
