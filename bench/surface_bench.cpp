// Benchmarks of fit_surface (plane + cylinder + cone candidates, single thread) on generated
// patches with 0.1 % noise, and of the per-point kernels every later stage calls: projection
// onto a conic (Conic::project, the seams and the paper model) and its development
// (Development::develop and roll, the unfolding). Run in Release:
//   build/release/bin/bench_surface --benchmark_repetitions=5
//   --benchmark_report_aggregates_only=true
#include <benchmark/benchmark.h>

#include <cmath>
#include <numbers>

#include "papercraft/surface/development.hpp"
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

// Points scattered round a cone (half-angle 30°, heights 1–2), up to 0.05 off it.
std::vector<Vec3> points_near(const Conic& cone, int n) {
    std::vector<Vec3> pts;
    for (int k = 0; k < n; ++k) {
        const double a = 2.0 * std::numbers::pi * k / n, h = 1.0 + std::fmod(0.618 * k, 1.0);
        const double r = h * std::tan(std::numbers::pi / 6) + 0.05 * std::sin(7.0 * k);
        pts.emplace_back(r * std::cos(a), r * std::sin(a), h);
    }
    return pts;
}

const Conic kCone = Conic::cone(Vec3(0, 0, 1), Vec3::Zero(), std::numbers::pi / 6);

void BM_Project(benchmark::State& state) {
    const std::vector<Vec3> pts = points_near(kCone, 10000);
    for (auto _ : state)
        for (const Vec3& x : pts) benchmark::DoNotOptimize(kCone.project(x));
    state.SetItemsProcessed(state.iterations() * static_cast<long>(pts.size()));
}

void BM_Develop(benchmark::State& state) {
    const std::vector<Vec3> pts = points_near(kCone, 10000);
    const Development dev(kCone);
    for (auto _ : state)
        for (const Vec3& x : pts) benchmark::DoNotOptimize(dev.develop(x));
    state.SetItemsProcessed(state.iterations() * static_cast<long>(pts.size()));
}

void BM_Roll(benchmark::State& state) {
    const Development dev(kCone);
    std::vector<Vec2> flat;
    for (const Vec3& x : points_near(kCone, 10000)) flat.push_back(dev.develop(x));
    for (auto _ : state)
        for (const Vec2& p : flat) benchmark::DoNotOptimize(dev.roll(p));
    state.SetItemsProcessed(state.iterations() * static_cast<long>(flat.size()));
}

BENCHMARK(BM_Project);
BENCHMARK(BM_Develop);
BENCHMARK(BM_Roll);
BENCHMARK(BM_FitCone)->Arg(1000)->Arg(10000)->Arg(100000)->Unit(benchmark::kMillisecond);
BENCHMARK(BM_FitCylinder)->Arg(1000)->Arg(10000)->Arg(100000)->Unit(benchmark::kMillisecond);
BENCHMARK(BM_FitPlane)->Arg(1000)->Arg(10000)->Arg(100000)->Unit(benchmark::kMillisecond);

}  // namespace

BENCHMARK_MAIN();
