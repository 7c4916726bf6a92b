// Benchmarks of the distance measure (report/metro) and its closest-point tree (core), one
// thread, on generated capped cylinders sized like bunny.obj's kit: an input of about 6 600
// faces and a paper model of about 66 000. Run in Release:
//   build/release/bin/bench_distance --benchmark_repetitions=5
//   --benchmark_report_aggregates_only=true
#include <benchmark/benchmark.h>
#include <tbb/global_control.h>

#include <cmath>

#include "papercraft/core/closest_point.hpp"
#include "papercraft/core/geometry.hpp"
#include "papercraft/report/metro.hpp"
#include "support/shapes.hpp"

namespace {

using namespace papercraft;

const tbb::global_control one_thread(tbb::global_control::max_allowed_parallelism, 1);

// A capped cylinder of radius 0.5 and length 2 with about `faces` faces.
test::Shape cylinder(int faces) {
    // faces ≈ 2·n_around·n_along + 2·n_around·(2·n_radial − 1), n_around = 4·n_along,
    // n_radial = n_along / 2.
    const int n = std::max(2, static_cast<int>(std::lround(std::sqrt(faces / 16.0))));
    return test::capped_cylinder(0.5, 2.0, {.n_around = 4 * n, .n_along = n, .n_radial = n / 2});
}

void BM_TreeBuild(benchmark::State& state) {
    const test::Shape s = cylinder(static_cast<int>(state.range(0)));
    for (auto _ : state) {
        const TriangleTree tree(s.mesh);
        benchmark::DoNotOptimize(&tree);
    }
    state.counters["faces"] = s.mesh.num_faces();
}

// Closest points of 100 000 samples of a coarser mesh of the same shape, consecutive queries
// starting from the previous one's triangle, as the distance measure does.
void BM_Closest(benchmark::State& state) {
    const test::Shape fine = cylinder(66000), coarse = cylinder(6600);
    const TriangleTree tree(fine.mesh);
    const std::vector<Vec3> pts = sample_surface(coarse.mesh, 100000);
    for (auto _ : state) {
        int hint = 0;
        for (const Vec3& p : pts) benchmark::DoNotOptimize(tree.closest(p, hint));
    }
    state.SetItemsProcessed(state.iterations() * static_cast<long>(pts.size()));
}

// The whole two-sided measure at its default 50 000 area samples a side.
void BM_Metro(benchmark::State& state) {
    const test::Shape input = cylinder(6600), model = cylinder(66000);
    SurfaceDistance d;
    for (auto _ : state) {
        d = metro_distance(input.mesh, model.mesh, {});
        benchmark::DoNotOptimize(d);
    }
    state.counters["hausdorff"] = d.hausdorff;
}

BENCHMARK(BM_TreeBuild)->Arg(6600)->Arg(66000)->Unit(benchmark::kMillisecond);
BENCHMARK(BM_Closest)->Unit(benchmark::kMillisecond);
BENCHMARK(BM_Metro)->Unit(benchmark::kMillisecond);

}  // namespace

BENCHMARK_MAIN();
