papercraft_add_library(seams
  SOURCES refine.cpp seams.cpp mirror.cpp detail/gap_cost.cpp
  DEPS papercraft::core papercraft::surface papercraft::segment papercraft::preprocess
  PRIVATE_DEPS Ceres::ceres TBB::tbb)
