papercraft_add_library(segment
  SOURCES segmentation.cpp
  DEPS papercraft::core papercraft::surface
  PRIVATE_DEPS TBB::tbb)
