// Benchmarks of the layout stage (tabs, labels, packing, check) and of its kernels, one thread,
// CPU time. Two inputs:
//  - a real kit: the mesh $PAPERCRAFT_BENCH_MESH, else ../shared/meshes/bunny.obj beside the
//    source tree, run through the default pipeline up to the layout input (segmentation, seams,
//    unfolding, assembly order) once, at --size 200mm on A4;
//  - a generated one (always there): a 6 × 4 jigsaw of 40 mm cells with wavy seams sampled
//    every 0.16 mm, as dense as real seams.
// Run in Release:
//   build/release/bin/bench_layout --benchmark_repetitions=3 --benchmark_report_aggregates_only
// Counters: pages, trapezoids, labels placed, overlaps found by check_layout.
#include <benchmark/benchmark.h>
#include <tbb/global_control.h>

#include <cmath>
#include <cstdlib>
#include <numbers>

#include "papercraft/assembly/assembly.hpp"
#include "papercraft/core/geometry.hpp"
#include "papercraft/core/topology.hpp"
#include "papercraft/io/read_mesh.hpp"
#include "papercraft/layout/detail/pack.hpp"
#include "papercraft/layout/detail/polygon.hpp"
#include "papercraft/layout/from_unfold.hpp"
#include "papercraft/layout/layout.hpp"
#include "papercraft/preprocess/repair.hpp"
#include "papercraft/seams/refine.hpp"
#include "papercraft/seams/seams.hpp"
#include "papercraft/segment/segmentation.hpp"
#include "papercraft/unfold/unfold.hpp"
#include "support/flat_shapes.hpp"
#include "support/test_paths.hpp"

namespace {

using namespace papercraft;
using namespace papercraft::layout_detail;

const tbb::global_control one_thread(tbb::global_control::max_allowed_parallelism, 1);

constexpr double kSizeMm = 200.0;

std::filesystem::path mesh_path() {
    if (const char* env = std::getenv("PAPERCRAFT_BENCH_MESH")) return env;
    if (!test::shared_meshes_dir().empty()) return test::shared_mesh("bunny.obj");
    return {};
}

struct Kit {
    bool ok = false;
    LayoutInput input;
    LayoutOptions options;
};

// The default pipeline (no symmetry, no components) up to the layout's input, as
// pipeline/run.cpp runs it.
Kit mesh_kit() {
    Kit kit;
    const std::filesystem::path path = mesh_path();
    if (path.empty()) return kit;
    const TriMesh mesh = repair(read_mesh(path)).mesh;
    const double L = bounding_box(mesh).longest_side();
    const MeshTopology topology(mesh);
    SegmentOptions segment_options;
    segment_options.threads = 1;
    const SegmentResult seg = segment(mesh, topology, segment_options);
    const RefineResult refined = refine_boundaries(mesh, topology, seg.segmentation, {});
    SeamOptions seam_options;
    seam_options.spacing = std::clamp(0.25 / kSizeMm, 1e-5, 0.1);  // 0.25 mm on paper
    const SeamResult seams = extract_seams(mesh, topology, refined.segmentation, seam_options);
    const UnfoldResult unfolded = unfold(mesh, refined.segmentation, seams.graph, {});
    // The assembly order (for the "step N" labels).
    const Segmentation& sg = refined.segmentation;
    std::vector<Vec3> centroid(sg.parts.size(), Vec3::Zero());
    std::vector<double> area(sg.parts.size(), 0.0);
    for (int f = 0; f < mesh.num_faces(); ++f) {
        const Face& F = mesh.F[f];
        const Vec3 &a = mesh.V[F[0]], &b = mesh.V[F[1]], &c = mesh.V[F[2]];
        const double A = 0.5 * (b - a).cross(c - a).norm();
        area[sg.face_part[f]] += A;
        centroid[sg.face_part[f]] += A * (a + b + c) / 3.0;
    }
    std::vector<char> printed(sg.parts.size(), 0);
    for (const FlatPart& fp : unfolded.parts) printed[fp.part] = !fp.loops.empty();
    AssemblyInput ai;
    for (size_t p = 0; p < sg.parts.size(); ++p)
        if (printed[p])
            ai.parts.push_back(
                {.id = static_cast<int>(p),
                 .area = sg.parts[p].area,
                 .centroid = area[p] > 0 ? Vec3(centroid[p] / area[p]) : Vec3::Zero()});
    for (size_t s = 0; s < seams.graph.seams.size(); ++s) {
        const Seam& sm = seams.graph.seams[s];
        if (sm.part_b < 0 || !printed[sm.part_a] || !printed[sm.part_b]) continue;
        ai.seams.push_back({.id = static_cast<int>(s),
                            .part_a = sm.part_a,
                            .part_b = sm.part_b,
                            .length = sm.length});
    }
    const AssemblyOrder order = plan_assembly(ai);
    kit.input = layout_input_from(unfolded, seams.graph);
    for (FlatOutline& p : kit.input.parts) p.step = order.step_of(p.id);
    kit.options.scale_mm_per_unit = kSizeMm / L;
    kit.options.size_mm = kSizeMm;
    kit.ok = true;
    return kit;
}

Kit jigsaw_kit() {
    Kit kit;
    kit.input = test::jigsaw(6, 4, 1.0, 0.12, 0.004);
    kit.options.scale_mm_per_unit = 40.0;
    kit.ok = true;
    return kit;
}

const Kit& kit(int which) {
    static const Kit mesh = mesh_kit();
    static const Kit jigsaw = jigsaw_kit();
    return which == 0 ? mesh : jigsaw;
}

const char* kNoMesh = "no mesh: set PAPERCRAFT_BENCH_MESH or put ../shared beside the source";

// The whole stage, as the pipeline calls it; the second argument 0 turns the search for fewer
// sheets off (its two chains run one after the other here, on one thread).
void BM_LayOut(benchmark::State& state) {
    const Kit& k = kit(static_cast<int>(state.range(0)));
    if (!k.ok) return state.SkipWithError(kNoMesh);
    LayoutOptions options = k.options;
    if (state.range(1) == 0) options.sheet_search_tries = 0;
    LayoutResult r;
    for (auto _ : state) {
        r = lay_out(k.input, options);
        benchmark::DoNotOptimize(r);
    }
    state.counters["parts"] = static_cast<double>(k.input.parts.size());
    state.counters["pages"] = r.metrics.pages;
    state.counters["trapezoids"] = r.metrics.tab_pieces;
    state.counters["labels"] = r.metrics.labels_placed;
    state.counters["overlaps"] = r.metrics.overlaps;
}

// The independent re-measure of a finished layout.
void BM_CheckLayout(benchmark::State& state) {
    const Kit& k = kit(static_cast<int>(state.range(0)));
    if (!k.ok) return state.SkipWithError(kNoMesh);
    const LayoutResult r = lay_out(k.input, k.options);
    LayoutCheck c;
    for (auto _ : state) {
        c = check_layout(r);
        benchmark::DoNotOptimize(c);
    }
    state.counters["overlaps"] = c.overlaps;
}

// The laid-out parts with their tabs (page frame) as packing items, 8 rotations each.
std::vector<PackItem> pack_items(const LayoutResult& r) {
    std::vector<PackItem> items;
    for (const PlacedPart& p : r.parts) {
        PackItem it;
        it.shape = p.loops;
        for (const Tab& t : p.tabs) it.shape.push_back(t.polygon);
        for (int q = 0; q < 8; ++q) it.rotations.push_back(2.0 * std::numbers::pi * q / 8);
        items.push_back(std::move(it));
    }
    return items;
}

const PackParams kA4{.page_width_mm = 210,
                     .page_height_mm = 297,
                     .margin_mm = 10,
                     .gap_mm = 2,
                     .resolution_mm = 0.5,
                     .reserve_bottom_mm = 5,
                     .first = {}};

// Rasterising every shape in every rotation, then one packing.
void BM_Pack(benchmark::State& state) {
    const Kit& k = kit(static_cast<int>(state.range(0)));
    if (!k.ok) return state.SkipWithError(kNoMesh);
    const std::vector<PackItem> items = pack_items(lay_out(k.input, k.options));
    int pages = 0;
    for (auto _ : state) {
        const std::vector<Placement> pl = Packer(items, kA4).pack();
        pages = 0;
        for (const Placement& x : pl) pages = std::max(pages, x.page + 1);
    }
    state.counters["pages"] = pages;
}

// One repack with the rasters kept (what the layout's repack rounds cost).
void BM_Repack(benchmark::State& state) {
    const Kit& k = kit(static_cast<int>(state.range(0)));
    if (!k.ok) return state.SkipWithError(kNoMesh);
    const std::vector<PackItem> items = pack_items(lay_out(k.input, k.options));
    const Packer packer(items, kA4);
    const std::vector<int> first = {static_cast<int>(items.size()) - 1};
    for (auto _ : state) benchmark::DoNotOptimize(packer.pack(first));
}

// 200 small boxes straddling a 2000-point outline, tested against it: with a Region (indexed,
// windowed) and with the whole outline each time.
struct Outline {
    Loops shape;
    std::vector<Loops> queries;
    Outline() {
        Loop l;
        for (int k = 0; k < 2000; ++k) {
            const double a = 2 * std::numbers::pi * k / 2000;
            const double r = 50 + 8 * std::sin(7 * a) + 3 * std::sin(23 * a);
            l.emplace_back(r * std::cos(a), r * std::sin(a));
        }
        shape = {l};
        for (int k = 0; k < 200; ++k) {
            const Vec2 c = l[k * 10];
            queries.push_back(
                {{c + Vec2(-2, -1), c + Vec2(2, -1), c + Vec2(2, 1), c + Vec2(-2, 1)}});
        }
    }
};

void BM_RegionTests(benchmark::State& state) {
    static const Outline o;
    const Region region(o.shape);
    for (auto _ : state)
        for (const Loops& q : o.queries) benchmark::DoNotOptimize(region.intersection_area(q));
    state.SetItemsProcessed(state.iterations() * static_cast<int64_t>(o.queries.size()));
}

void BM_WholeOutlineTests(benchmark::State& state) {
    static const Outline o;
    for (auto _ : state)
        for (const Loops& q : o.queries) benchmark::DoNotOptimize(intersection_area(o.shape, q));
    state.SetItemsProcessed(state.iterations() * static_cast<int64_t>(o.queries.size()));
}

}  // namespace

// Argument 0: the mesh kit; 1: the jigsaw.
BENCHMARK(BM_LayOut)->Args({0, 1})->Args({0, 0})->Args({1, 1})->Args({1, 0})->Unit(
    benchmark::kMillisecond);
BENCHMARK(BM_CheckLayout)->Arg(0)->Arg(1)->Unit(benchmark::kMillisecond);
BENCHMARK(BM_Pack)->Arg(0)->Arg(1)->Unit(benchmark::kMillisecond);
BENCHMARK(BM_Repack)->Arg(0)->Arg(1)->Unit(benchmark::kMillisecond);
BENCHMARK(BM_RegionTests)->Unit(benchmark::kMillisecond);
BENCHMARK(BM_WholeOutlineTests)->Unit(benchmark::kMillisecond);
