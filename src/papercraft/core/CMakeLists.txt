papercraft_add_library(core
  SOURCES error.cpp geometry.cpp topology.cpp output_dir.cpp resources.cpp
  DEPS Eigen3::Eigen)
