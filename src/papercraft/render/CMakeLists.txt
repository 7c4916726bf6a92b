papercraft_add_library(render
  SOURCES write_mesh.cpp
  DEPS papercraft::core)
