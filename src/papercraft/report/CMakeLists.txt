papercraft_add_library(report
  SOURCES report.cpp
  DEPS papercraft::core nlohmann_json::nlohmann_json)
