# libFuzzer targets, one per reader: bytes → read_mesh_bytes → repair → invariant checks.
# Built by the `fuzz` preset (clang, ASan + UBSan); README.md says how to run them.
if(NOT CMAKE_CXX_COMPILER_ID STREQUAL "Clang")
  message(FATAL_ERROR "PAPERCRAFT_BUILD_FUZZ needs clang (use the fuzz preset)")
endif()

# Coverage instrumentation for everything the fuzzers reach (every papercraft library links
# papercraft_sanitizers); only the fuzz targets themselves link libFuzzer.
target_compile_options(papercraft_sanitizers INTERFACE -fsanitize=fuzzer-no-link)

foreach(format obj off ply stl)
  string(TOUPPER ${format} upper)
  add_executable(fuzz_read_${format} fuzz_read_mesh.cpp
                 ${PROJECT_SOURCE_DIR}/tests/support/mesh_checks.cpp)
  target_include_directories(fuzz_read_${format} PRIVATE ${PROJECT_SOURCE_DIR}/tests)
  target_compile_definitions(fuzz_read_${format} PRIVATE PAPERCRAFT_FUZZ_FORMAT=${upper})
  target_compile_options(fuzz_read_${format} PRIVATE -fsanitize=fuzzer)
  target_link_options(fuzz_read_${format} PRIVATE -fsanitize=fuzzer)
  target_link_libraries(fuzz_read_${format} PRIVATE papercraft::io papercraft::preprocess
                        papercraft_warnings)
endforeach()

# The command-line parser: NUL-separated arguments → parse_command_line → validated options.
add_executable(fuzz_command_line fuzz_command_line.cpp)
target_compile_options(fuzz_command_line PRIVATE -fsanitize=fuzzer)
target_link_options(fuzz_command_line PRIVATE -fsanitize=fuzzer)
target_link_libraries(fuzz_command_line PRIVATE papercraft_command_line papercraft_warnings)
