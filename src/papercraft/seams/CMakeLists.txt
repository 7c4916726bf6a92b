papercraft_add_library(seams
  SOURCES refine.cpp seams.cpp
  DEPS papercraft::core papercraft::surface papercraft::segment
  PRIVATE_DEPS Ceres::ceres)
