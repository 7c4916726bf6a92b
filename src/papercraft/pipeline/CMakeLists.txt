papercraft_add_library(pipeline
  SOURCES options.cpp run.cpp
  DEPS papercraft::core papercraft::io papercraft::preprocess papercraft::report
       papercraft::segment papercraft::seams papercraft::unfold papercraft::layout_unfold papercraft::assembly papercraft::render
  PRIVATE_DEPS TBB::tbb)
