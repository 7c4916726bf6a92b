find_package(CLI11 REQUIRED)
# The command-line parser on its own, so that fuzz/ can link it without the pipeline.
add_library(papercraft_command_line STATIC command_line.cpp)
target_include_directories(papercraft_command_line PUBLIC ${CMAKE_CURRENT_SOURCE_DIR})
target_compile_definitions(papercraft_command_line PRIVATE PAPERCRAFT_VERSION="${PROJECT_VERSION}")
target_link_libraries(papercraft_command_line PUBLIC papercraft::pipeline_options
                      PRIVATE CLI11::CLI11 papercraft_warnings papercraft_sanitizers)

add_executable(papercraft main.cpp)
target_link_libraries(papercraft PRIVATE papercraft_command_line papercraft::pipeline
                      papercraft_warnings papercraft_sanitizers)
