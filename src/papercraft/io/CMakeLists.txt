papercraft_add_library(io
  SOURCES read_mesh.cpp read_obj.cpp read_off.cpp read_ply.cpp read_stl.cpp
          detail/parse.cpp detail/polygon.cpp
  DEPS papercraft::core)
