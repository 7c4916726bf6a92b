add_executable(papercraft main.cpp)
target_link_libraries(papercraft PRIVATE papercraft::core papercraft_warnings)
