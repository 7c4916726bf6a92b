# Benchmarks (Google Benchmark micro-benchmarks and the quality/speed table) live here.
find_package(benchmark REQUIRED)

# bench_surface uses the shape generators of tests/support, so it needs the tests.
if(TARGET papercraft_test_support)
  add_executable(bench_surface surface_bench.cpp)
  target_link_libraries(bench_surface PRIVATE papercraft::surface papercraft_test_support
                        benchmark::benchmark papercraft_warnings)
else()
  message(STATUS "bench_surface skipped: it needs PAPERCRAFT_BUILD_TESTS (shape generators)")
endif()
