// Benchmarks of the segmentation (paper stages 1 and 2), its kernels, the boundary refinement
// (stage 3), and the unfolding and the distance measure that issue 6 measures against stages 1
// and 2, on a real mesh, single thread, CPU time. The mesh is $PAPERCRAFT_BENCH_MESH, else
// ../shared/meshes/bunny.obj beside the source tree; λ is $PAPERCRAFT_BENCH_LAMBDA, else the
// default 5; the rounds per level are $PAPERCRAFT_BENCH_ROUNDS, else the default 10. Run in
// Release:
//   build/release/bin/bench_segment --benchmark_repetitions=3
//   --benchmark_report_aggregates_only=true
// Counters: parts, RMS vertex error (fraction of L), ranking fits and refits per run.
#include <benchmark/benchmark.h>
#include <tbb/global_control.h>

#include <cstdlib>

#include "papercraft/core/geometry.hpp"
#include "papercraft/core/topology.hpp"
#include "papercraft/io/read_mesh.hpp"
#include "papercraft/preprocess/repair.hpp"
#include "papercraft/preprocess/symmetry.hpp"
#include "papercraft/report/metro.hpp"
#include "papercraft/seams/refine.hpp"
#include "papercraft/seams/seams.hpp"
#include "papercraft/segment/constrained.hpp"
#include "papercraft/segment/segmentation.hpp"
#include "papercraft/unfold/unfold.hpp"
#include "support/test_paths.hpp"

namespace {

using namespace papercraft;

std::filesystem::path mesh_path() {
    if (const char* env = std::getenv("PAPERCRAFT_BENCH_MESH")) return env;
    if (!test::shared_meshes_dir().empty()) return test::shared_mesh("bunny.obj");
    return {};
}

struct Input {
    explicit Input(const std::filesystem::path& path)
        : ok(!path.empty()),
          mesh(ok ? repair(read_mesh(path)).mesh : TriMesh{}),
          topology(mesh),
          L(ok ? bounding_box(mesh).longest_side() : 1.0) {}
    bool ok;
    TriMesh mesh;
    MeshTopology topology;
    double L;
};

const Input& input() {
    static const Input in(mesh_path());
    return in;
}

// Single thread, so that CPU time is the work done (results do not depend on it).
const tbb::global_control one_thread(tbb::global_control::max_allowed_parallelism, 1);

SegmentOptions options() {
    SegmentOptions o;
    o.threads = 1;
    if (const char* e = std::getenv("PAPERCRAFT_BENCH_LAMBDA")) o.lambda = std::atof(e);
    if (const char* e = std::getenv("PAPERCRAFT_BENCH_ROUNDS")) o.max_rounds = std::atoi(e);
    return o;
}

// Stages 1 and 2 as the pipeline runs them.
void BM_Segment(benchmark::State& state) {
    const Input& in = input();
    if (!in.ok) return state.SkipWithError("no mesh: set PAPERCRAFT_BENCH_MESH or ../shared");
    SegmentResult r;
    for (auto _ : state) {
        r = segment(in.mesh, in.topology, options());
        benchmark::DoNotOptimize(r);
    }
    state.counters["faces"] = in.mesh.num_faces();
    state.counters["parts"] = static_cast<double>(r.segmentation.parts.size());
    state.counters["rms_L"] = r.rms_error / in.L;
    state.counters["ranking_fits"] = static_cast<double>(r.ranking_fits);
    state.counters["refits"] = static_cast<double>(r.refits);
    state.counters["assign_s"] = r.assign_seconds;
    state.counters["fit_s"] = r.fit_seconds;
    state.counters["merge_s"] = r.merge_seconds;
    state.counters["initial_segments"] = r.initial_segments;
    state.counters["merges"] = r.merges;
    state.counters["rejected_rounds"] = r.rejected_rounds;
}

// Stages 1 and 2 as `--symmetry auto` runs them on one half: the plane found, the positive half
// segmented and mirrored. Side by side with BM_Segment it says what symmetry saves.
void BM_SegmentMirrored(benchmark::State& state) {
    const Input& in = input();
    if (!in.ok) return state.SkipWithError("no mesh: set PAPERCRAFT_BENCH_MESH or ../shared");
    static const SymmetryResult sym = find_symmetry(in.mesh);
    if (!sym.found) return state.SkipWithError("the mesh has no symmetry plane");
    static const MirroredMesh mm = mirror_half(in.mesh, sym.plane);
    static const MeshTopology topology(mm.mesh);
    MirrorSegmentation r;
    for (auto _ : state) {
        r = segment_mirrored(mm, topology, nullptr, 1, options());
        benchmark::DoNotOptimize(r);
    }
    state.counters["half_faces"] = mm.half_faces;
    state.counters["parts"] = static_cast<double>(r.result.segmentation.parts.size());
    state.counters["half_parts"] = r.half_parts;
    state.counters["crossing_split"] = r.crossing_split;
    state.counters["rms_L"] = r.result.rms_error / in.L;
    state.counters["refits"] = static_cast<double>(r.result.refits);
    state.counters["fit_s"] = r.result.fit_seconds;
    state.counters["merge_s"] = r.result.merge_seconds;
    state.counters["initial_segments"] = r.result.initial_segments;
    state.counters["merges"] = r.result.merges;
    state.counters["rejected_rounds"] = r.result.rejected_rounds;
    state.counters["assign_s"] = r.result.assign_seconds;
}

// One flood redistribution over the stage-1 segments.
void BM_Assign(benchmark::State& state) {
    const Input& in = input();
    if (!in.ok) return state.SkipWithError("no mesh: set PAPERCRAFT_BENCH_MESH or ../shared");
    Segmenter s(in.mesh, in.topology, options());
    s.initial();
    for (auto _ : state) s.assign(0.01 * in.L);
    state.counters["parts"] = s.num_parts();
}

// Refitting every stage-1 segment.
void BM_Refit(benchmark::State& state) {
    const Input& in = input();
    if (!in.ok) return state.SkipWithError("no mesh: set PAPERCRAFT_BENCH_MESH or ../shared");
    Segmenter s(in.mesh, in.topology, options());
    s.initial();
    for (auto _ : state) s.fit(0.01 * in.L);
    state.counters["parts"] = s.num_parts();
}

// The first merge level after stage 1: every adjacent pair evaluated, then merged greedily.
void BM_MergeLevel(benchmark::State& state) {
    const Input& in = input();
    if (!in.ok) return state.SkipWithError("no mesh: set PAPERCRAFT_BENCH_MESH or ../shared");
    int merges = 0;
    for (auto _ : state) {
        state.PauseTiming();
        Segmenter s(in.mesh, in.topology, options());
        s.initial();
        state.ResumeTiming();
        merges = s.merge(0.004 * in.L);
    }
    state.counters["merges"] = merges;
}

// Stage 3 on the mesh's segmentation (made once), as the pipeline runs it.
void BM_Refine(benchmark::State& state) {
    const Input& in = input();
    if (!in.ok) return state.SkipWithError("no mesh: set PAPERCRAFT_BENCH_MESH or ../shared");
    static const Segmentation seg = segment(in.mesh, in.topology, options()).segmentation;
    RefineOptions ro;
    ro.lambda = options().lambda;
    RefineResult r;
    for (auto _ : state) {
        r = refine_boundaries(in.mesh, in.topology, seg, ro);
        benchmark::DoNotOptimize(r);
    }
    state.counters["parts"] = static_cast<double>(seg.parts.size());
    state.counters["rounds"] = r.rounds;
    state.counters["gap_before_L"] = r.gap_before.to_intersection_mean / in.L;
    state.counters["gap_after_L"] = r.gap_after.to_intersection_mean / in.L;
}

// The mesh's segmentation, refined, and its seams as the pipeline makes them at its default
// 200 mm (made once).
struct Seamed {
    Segmentation seg;
    SeamGraph graph;
};
const Seamed& seamed() {
    static const Seamed s = [] {
        const Input& in = input();
        Seamed out;
        RefineOptions ro;
        ro.lambda = options().lambda;
        out.seg = refine_boundaries(in.mesh, in.topology,
                                    segment(in.mesh, in.topology, options()).segmentation, ro)
                      .segmentation;
        constexpr double kSizeMm = 200.0;
        SeamOptions so;
        so.spacing = 0.25 / kSizeMm;
        so.min_length = 1.0 / kSizeMm;
        out.graph = extract_seams(in.mesh, in.topology, out.seg, so).graph;
        return out;
    }();
    return s;
}

// Stage 5a, the unfolding and the paper model, as the pipeline runs it (no cache).
void BM_Unfold(benchmark::State& state) {
    const Input& in = input();
    if (!in.ok) return state.SkipWithError("no mesh: set PAPERCRAFT_BENCH_MESH or ../shared");
    const Seamed& s = seamed();
    UnfoldResult r;
    for (auto _ : state) {
        r = unfold(in.mesh, s.seg, s.graph, {});
        benchmark::DoNotOptimize(r);
    }
    state.counters["parts"] = static_cast<double>(s.seg.parts.size());
    state.counters["model_faces"] = r.model.mesh.num_faces();
}

// The distance measure between the mesh and that paper model, as the pipeline runs it.
void BM_Metric(benchmark::State& state) {
    const Input& in = input();
    if (!in.ok) return state.SkipWithError("no mesh: set PAPERCRAFT_BENCH_MESH or ../shared");
    const Seamed& s = seamed();
    static const UnfoldResult unfolded = unfold(in.mesh, s.seg, s.graph, {});
    SurfaceDistance d;
    for (auto _ : state) {
        d = metro_distance(in.mesh, unfolded.model.mesh, {}, &s.seg.face_part);
        benchmark::DoNotOptimize(d);
    }
    state.counters["rms_L"] = d.rms / in.L;
}

}  // namespace

BENCHMARK(BM_Segment)->Unit(benchmark::kMillisecond)->Iterations(1);
BENCHMARK(BM_SegmentMirrored)->Unit(benchmark::kMillisecond)->Iterations(1);
BENCHMARK(BM_Assign)->Unit(benchmark::kMillisecond);
BENCHMARK(BM_Refit)->Unit(benchmark::kMillisecond);
BENCHMARK(BM_MergeLevel)->Unit(benchmark::kMillisecond)->Iterations(1);
BENCHMARK(BM_Refine)->Unit(benchmark::kMillisecond);
BENCHMARK(BM_Unfold)->Unit(benchmark::kMillisecond);
BENCHMARK(BM_Metric)->Unit(benchmark::kMillisecond);
