papercraft_add_library(core
  SOURCES closest_point.cpp error.cpp geometry.cpp topology.cpp output_dir.cpp resources.cpp
  DEPS Eigen3::Eigen)
