cmake_minimum_required(VERSION 3.25)
project(papercraft VERSION 0.1.0 LANGUAGES CXX)

# Build options. The presets in CMakePresets.json set the common combinations.
option(PAPERCRAFT_WERROR "Treat compiler warnings as errors" OFF)
option(PAPERCRAFT_SANITIZE "Build with AddressSanitizer and UndefinedBehaviorSanitizer" OFF)
option(PAPERCRAFT_BUILD_TESTS "Build the GoogleTest suite" ON)
option(PAPERCRAFT_BUILD_BENCH "Build the benchmarks under bench/" ON)
option(PAPERCRAFT_BUILD_FUZZ "Build libFuzzer targets (needs clang)" OFF)

set(CMAKE_CXX_STANDARD 20)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
set(CMAKE_CXX_EXTENSIONS OFF)
set(CMAKE_EXPORT_COMPILE_COMMANDS ON)
set(CMAKE_RUNTIME_OUTPUT_DIRECTORY ${CMAKE_BINARY_DIR}/bin)

find_program(PAPERCRAFT_CCACHE ccache)
if(PAPERCRAFT_CCACHE)
  set(CMAKE_CXX_COMPILER_LAUNCHER ${PAPERCRAFT_CCACHE})
endif()

include(cmake/papercraft_targets.cmake)

find_package(Eigen3 3.4 REQUIRED NO_MODULE)
find_package(nlohmann_json 3.10 REQUIRED)
find_package(Threads REQUIRED)
find_package(TBB REQUIRED)
find_package(Ceres REQUIRED)
find_package(CGAL REQUIRED)

add_subdirectory(src/papercraft)
add_subdirectory(apps/papercraft)

if(PAPERCRAFT_BUILD_TESTS)
  enable_testing()
  add_subdirectory(tests)
endif()
if(PAPERCRAFT_BUILD_BENCH)
  add_subdirectory(bench)
endif()
if(PAPERCRAFT_BUILD_FUZZ)
  add_subdirectory(fuzz)
endif()
