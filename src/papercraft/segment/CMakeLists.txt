papercraft_add_library(segment
  SOURCES segmentation.cpp constrained.cpp
  DEPS papercraft::core papercraft::surface papercraft::preprocess
  PRIVATE_DEPS TBB::tbb)
