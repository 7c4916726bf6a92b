# Benchmarks: the CGAL VSA comparison program, the Google Benchmark micro-benchmarks, and (in
# run_benchmarks.py) the quality/speed table of docs/benchmarks.md. This folder is only added
# when PAPERCRAFT_BUILD_BENCH is ON (top-level CMakeLists.txt), so nothing here is required to
# build the library or the program.

find_package(benchmark REQUIRED)
find_package(CGAL REQUIRED)

# vsa_compare: CGAL's Variational Shape Approximation on a mesh, one JSON line of time and error.
# CGAL is header-only and slow to compile: keep it to this one translation unit, and never link
# it into the library. Build alone with
#   cmake --build --preset release --target vsa_compare
add_executable(vsa_compare vsa_compare.cpp)
target_link_libraries(vsa_compare PRIVATE CGAL::CGAL papercraft_warnings)

# papercraft_add_benchmark(NAME SOURCES ... DEPS ...): one Google Benchmark executable in
# build/<preset>/bin, with benchmark_main (no main() needed in the sources).
function(papercraft_add_benchmark name)
  cmake_parse_arguments(ARG "" "" "SOURCES;DEPS" ${ARGN})
  add_executable(${name} ${ARG_SOURCES})
  target_link_libraries(${name} PRIVATE ${ARG_DEPS} benchmark::benchmark benchmark::benchmark_main
                        papercraft_warnings)
endfunction()

# Micro-benchmarks, one per stage. bench_surface uses the shape generators of tests/support, so
# it needs the tests.
if(TARGET papercraft_test_support)
  papercraft_add_benchmark(bench_surface SOURCES surface_bench.cpp
                           DEPS papercraft::surface papercraft_test_support)
  papercraft_add_benchmark(bench_segment SOURCES segment_bench.cpp
                           DEPS papercraft::segment papercraft::seams papercraft::unfold
                                papercraft::report papercraft::io papercraft::preprocess
                                papercraft_test_support TBB::tbb)
  # The distance measure and its closest-point tree, on generated capped cylinders.
  papercraft_add_benchmark(bench_distance SOURCES distance_bench.cpp
                           DEPS papercraft::report papercraft_test_support TBB::tbb)
  # The layout stage on a real kit (the mesh run up to the layout input) and on a generated one.
  papercraft_add_benchmark(bench_layout SOURCES layout_bench.cpp
                           DEPS papercraft::layout_unfold papercraft::assembly papercraft::segment
                                papercraft::io papercraft::preprocess papercraft_test_support
                                TBB::tbb)
else()
  message(STATUS "bench_surface, bench_segment, bench_layout, bench_distance skipped: they need PAPERCRAFT_BUILD_TESTS (shape generators)")
endif()
# Their results go in the hand-written section of docs/benchmarks.md (between the
# <!-- manual --> and <!-- /manual --> markers), which run_benchmarks.py keeps as it is.

# The runner's own tests (a fake papercraft; no build products needed).
if(PAPERCRAFT_BUILD_TESTS)
  find_package(Python3 COMPONENTS Interpreter)
  if(Python3_Interpreter_FOUND)
    add_test(NAME bench_runner_test
             COMMAND Python3::Interpreter -m unittest discover -s ${CMAKE_CURRENT_SOURCE_DIR}
                     -p "test_*.py")
  endif()
endif()
