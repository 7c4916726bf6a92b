// Benchmarks of fit_surface (plane + cylinder + cone candidates, single thread) on generated
// patches with 0.1 % noise. Run in Release:
//   build/release/bin/bench_surface --benchmark_repetitions=5
//   --benchmark_report_aggregates_only=true
#include <benchmark/benchmark.h>

#include <cmath>
#include <numbers>

#include "papercraft/surface/fit.hpp"
#include "support/shapes.hpp"

namespace {

using namespace papercraft;

/// n_around = 2·n_along, so faces = 4·n_along² ≈ the requested count.
int along_for(int faces) {
    return std::max(2, static_cast<int>(std::lround(std::sqrt(faces / 4.0))));
}

test::Shape noisy(test::Shape s) {
    test::add_noise(s, {.amplitude = 0.001, .seed = 1});
    return s;
}

void run(benchmark::State& state, const test::Shape& s, SurfaceKind expected) {
    const std::vector<int> faces = s.all_faces();
    FitResult r;
    for (auto _ : state) {
        r = fit_surface(s.mesh, faces);
        benchmark::DoNotOptimize(r);
    }
    if (r.kind != expected) state.SkipWithError("fitted the wrong kind");
    state.counters["faces"] = static_cast<double>(faces.size());
    state.counters["iterations"] = r.iterations;
}

void BM_FitCone(benchmark::State& state) {
    const int n = along_for(static_cast<int>(state.range(0)));
    const test::Shape s = noisy(test::cone_patch({.half_angle = std::numbers::pi / 6,
                                                  .height_begin = 1.0,
                                                  .height_end = 2.0,
                                                  .angle_begin = 0.0,
                                                  .angle_end = 2 * std::numbers::pi / 3,
                                                  .n_around = 2 * n,
                                                  .n_along = n}));
    run(state, s, SurfaceKind::Cone);
}

void BM_FitCylinder(benchmark::State& state) {
    const int n = along_for(static_cast<int>(state.range(0)));
    const test::Shape s = noisy(test::cylinder_patch({.radius = 1.0,
                                                      .length = 2.0,
                                                      .angle_begin = 0.0,
                                                      .angle_end = 2 * std::numbers::pi / 3,
                                                      .n_around = 2 * n,
                                                      .n_along = n}));
    run(state, s, SurfaceKind::Cylinder);
}

void BM_FitPlane(benchmark::State& state) {
    const int n = along_for(static_cast<int>(state.range(0)));
    const test::Shape s =
        noisy(test::plane_patch(Vec3::Zero(), Vec3(2, 0, 0), Vec3(0, 1, 0.2), 2 * n, n));
    run(state, s, SurfaceKind::Plane);
}

BENCHMARK(BM_FitCone)->Arg(1000)->Arg(10000)->Arg(100000)->Unit(benchmark::kMillisecond);
BENCHMARK(BM_FitCylinder)->Arg(1000)->Arg(10000)->Arg(100000)->Unit(benchmark::kMillisecond);
BENCHMARK(BM_FitPlane)->Arg(1000)->Arg(10000)->Arg(100000)->Unit(benchmark::kMillisecond);

}  // namespace

BENCHMARK_MAIN();
