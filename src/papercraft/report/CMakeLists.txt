papercraft_add_library(report
  SOURCES report.cpp metro.cpp
  DEPS papercraft::core nlohmann_json::nlohmann_json
  PRIVATE_DEPS TBB::tbb)
