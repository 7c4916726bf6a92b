find_package(GTest REQUIRED)
include(GoogleTest)

# Shared meshes live beside the project (../shared/meshes); tests that need them skip, saying
# so, when the folder is absent.
set(PAPERCRAFT_SHARED_DIR "${PROJECT_SOURCE_DIR}/../shared" CACHE PATH "The shared folder with test meshes")

# Test support: paths to shared meshes, mesh checks, and shape generators with ground truth
# (support/shapes.hpp, whose parts are Conics, hence papercraft::surface).
add_library(papercraft_test_support STATIC support/test_paths.cpp support/mesh_checks.cpp
            support/shapes.cpp)
target_include_directories(papercraft_test_support PUBLIC ${CMAKE_CURRENT_SOURCE_DIR})
target_link_libraries(papercraft_test_support PUBLIC papercraft::core papercraft::surface GTest::gtest
                      PRIVATE papercraft_warnings)
target_compile_definitions(papercraft_test_support PRIVATE
  PAPERCRAFT_SHARED_DIR="${PAPERCRAFT_SHARED_DIR}"
  PAPERCRAFT_BINARY_DIR="${CMAKE_BINARY_DIR}")

# papercraft_add_test(NAME SOURCES ... DEPS ...): one GoogleTest executable, its tests
# registered with CTest one by one.
function(papercraft_add_test name)
  cmake_parse_arguments(ARG "" "" "SOURCES;DEPS" ${ARGN})
  add_executable(${name} ${ARG_SOURCES})
  target_link_libraries(${name} PRIVATE ${ARG_DEPS} papercraft_test_support GTest::gtest_main
                        papercraft_warnings)
  gtest_discover_tests(${name} DISCOVERY_TIMEOUT 60 PROPERTIES TIMEOUT 300
    ENVIRONMENT "LSAN_OPTIONS=suppressions=${CMAKE_CURRENT_SOURCE_DIR}/lsan.supp:print_suppressions=0")
endfunction()

papercraft_add_test(core_test SOURCES core/topology_test.cpp core/output_dir_test.cpp core/geometry_test.cpp
  core/closest_point_test.cpp
  DEPS papercraft::core)

papercraft_add_test(cli_test SOURCES apps/cli_test.cpp DEPS nlohmann_json::nlohmann_json)
add_dependencies(cli_test papercraft)
target_compile_definitions(cli_test PRIVATE
  PAPERCRAFT_FUZZ_REGRESSIONS_DIR="${CMAKE_CURRENT_SOURCE_DIR}/data/fuzz-regressions")

papercraft_add_test(report_test SOURCES report/metro_test.cpp DEPS papercraft::report)
papercraft_add_test(io_test
  SOURCES io/read_mesh_test.cpp io/read_errors_test.cpp io/fuzz_regression_test.cpp
  DEPS papercraft::io papercraft::preprocess)
target_compile_definitions(io_test PRIVATE
  PAPERCRAFT_FUZZ_REGRESSIONS_DIR="${CMAKE_CURRENT_SOURCE_DIR}/data/fuzz-regressions")

papercraft_add_test(preprocess_test
  SOURCES preprocess/repair_test.cpp preprocess/shared_meshes_test.cpp
          preprocess/symmetry_test.cpp preprocess/components_test.cpp
  DEPS papercraft::preprocess papercraft::io papercraft::segment)

# Symmetry through segmentation, seams and unfolding on a generated mirror-symmetric shape.
papercraft_add_test(symmetric_kit_test
  SOURCES preprocess/symmetric_kit_test.cpp
  DEPS papercraft::unfold papercraft::seams papercraft::segment papercraft::preprocess)

papercraft_add_test(layout_test
  SOURCES layout/layout_test.cpp layout/detail_test.cpp
  DEPS papercraft::layout)

papercraft_add_test(render_test
  SOURCES render/pages_test.cpp render/guide_test.cpp
  DEPS papercraft::render nlohmann_json::nlohmann_json)

# A sample kit for looking at the pages and timing the layout (not a test).
add_executable(kit_demo render/kit_demo.cpp)
target_link_libraries(kit_demo PRIVATE papercraft::render papercraft_test_support papercraft_warnings)

papercraft_add_test(assembly_test SOURCES assembly/assembly_test.cpp DEPS papercraft::assembly)

# A generated shape as OBJ, for running the program on it (not a test).
add_executable(write_shape support/write_shape.cpp)
target_link_libraries(write_shape PRIVATE papercraft_test_support papercraft_warnings)

# The adapter from UnfoldResult/SeamGraph: needs the unfold library (io and surface merged).
papercraft_add_test(layout_unfold_test
  SOURCES layout/from_unfold_test.cpp
  DEPS papercraft::layout_unfold)

papercraft_add_test(segment_test SOURCES segment/segmentation_test.cpp
  DEPS papercraft::segment TBB::tbb)

# surface/: conic model, development, fitting. fit_cost_test includes the private Ceres cost.
papercraft_add_test(surface_test
  SOURCES surface/conic_test.cpp surface/development_test.cpp surface/plane_moments_test.cpp
          surface/fit_test.cpp surface/fit_cost_test.cpp surface/shapes_test.cpp
          surface/real_mesh_test.cpp
  DEPS papercraft::surface Ceres::ceres)

papercraft_add_test(seams_test SOURCES seams/seams_test.cpp DEPS papercraft::seams)
papercraft_add_test(refine_test SOURCES seams/refine_test.cpp DEPS papercraft::seams Ceres::ceres)
papercraft_add_test(unfold_test SOURCES unfold/unfold_test.cpp DEPS papercraft::unfold)

# The whole pipeline in-process on generated shapes: determinism, scale invariance, components,
# cancellation.
papercraft_add_test(pipeline_test SOURCES pipeline/pipeline_test.cpp DEPS papercraft::pipeline)
