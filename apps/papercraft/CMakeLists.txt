find_package(CLI11 REQUIRED)
add_executable(papercraft main.cpp)
target_compile_definitions(papercraft PRIVATE PAPERCRAFT_VERSION="${PROJECT_VERSION}")
target_link_libraries(papercraft PRIVATE papercraft::pipeline CLI11::CLI11 papercraft_warnings
                      papercraft_sanitizers)
