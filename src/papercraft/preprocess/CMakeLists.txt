papercraft_add_library(preprocess
  SOURCES repair.cpp
  DEPS papercraft::core)
