# The options and their parsers are a library of their own so that the command-line fuzzer
# (fuzz/fuzz_command_line.cpp) links them without every stage.
papercraft_add_library(pipeline_options SOURCES options.cpp DEPS papercraft::core)
papercraft_add_library(pipeline
  SOURCES run.cpp
  DEPS papercraft::pipeline_options papercraft::core papercraft::io papercraft::preprocess
       papercraft::report papercraft::segment papercraft::seams papercraft::unfold
       papercraft::layout_unfold papercraft::assembly papercraft::render
  PRIVATE_DEPS TBB::tbb)
