// The whole pipeline on generated shapes: byte-identical outputs for the same input and options
// whatever the thread count, the same kit at any absolute size, many components numbered
// across them, and cancellation at every stage leaving no file behind.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <limits>
#include <map>
#include <nlohmann/json.hpp>
#include <set>
#include <sstream>
#include <string>
#include <vector>

#include "papercraft/core/error.hpp"
#include "papercraft/pipeline/run.hpp"
#include "support/shapes.hpp"
#include "support/test_paths.hpp"

namespace fs = std::filesystem;

namespace papercraft {
namespace {

using test::Shape;

// Writes the mesh as OBJ with every coordinate scaled by `scale`, printed exactly (%.17g).
fs::path write_obj(const fs::path& path, const TriMesh& mesh, double scale = 1.0) {
    std::ofstream out(path, std::ios::binary);
    char buf[128];
    for (const Vec3& p : mesh.V) {
        std::snprintf(buf, sizeof buf, "v %.17g %.17g %.17g\n", p.x() * scale, p.y() * scale,
                      p.z() * scale);
        out << buf;
    }
    for (const Face& f : mesh.F)
        out << "f " << f[0] + 1 << ' ' << f[1] + 1 << ' ' << f[2] + 1 << '\n';
    return path;
}

// A small shape with every surface kind (two discs, a cylinder, a frustum), a little noise so
// that no fit or merge is decided by an exact tie.
Shape test_shape() {
    Shape s = test::cylinder_with_frustum(0.5, 1.0, 0.25, 0.6,
                                          {.n_around = 16, .n_along = 3, .n_radial = 2});
    test::add_noise(s, {.amplitude = 0.001});
    return s;
}

std::string read_all(const fs::path& p) {
    std::ifstream in(p, std::ios::binary);
    std::ostringstream ss;
    ss << in.rdbuf();
    return ss.str();
}

// Every regular file in `dir`, name → bytes.
std::map<std::string, std::string> files_in(const fs::path& dir) {
    std::map<std::string, std::string> files;
    if (!fs::exists(dir)) return files;
    for (const auto& e : fs::directory_iterator(dir))
        files[e.path().filename().string()] = read_all(e.path());
    return files;
}

// report.json without what legitimately differs between two runs: timings (timings_s, the
// `*_s` keys of metrics.segmentation_stats), peak memory, the output folder and, when
// `drop_threads`, the thread count itself.
nlohmann::json comparable_report(const std::string& text, bool drop_threads) {
    nlohmann::json j = nlohmann::json::parse(text);
    j.erase("timings_s");
    j.erase("peak_memory_mb");
    j["options"].erase("output_dir");
    if (drop_threads) j["options"].erase("threads");
    nlohmann::json& stats = j["metrics"]["segmentation_stats"];
    for (auto it = stats.begin(); it != stats.end();) {
        const std::string& key = it.key();
        if (key.size() > 2 && key.compare(key.size() - 2, 2, "_s") == 0)
            it = stats.erase(it);
        else
            ++it;
    }
    return j;
}

PipelineOptions options_for(const fs::path& input, const fs::path& out, int threads) {
    PipelineOptions o;
    o.input = input;
    o.output_dir = out;
    o.threads = threads;
    o.formats = {"pdf", "svg", "obj", "ply"};
    o.size_mm = 80.0;  // every part of test_shape() fits an A4 page
    return o;
}

TEST(Pipeline, SameInputSameBytesWithOneAndTwoThreads) {
    const fs::path dir = test::temp_dir("pipeline-determinism");
    const fs::path input = write_obj(dir / "shape.obj", test_shape().mesh);
    std::vector<std::map<std::string, std::string>> runs;
    for (int threads : {1, 1, 2, 2}) {
        const fs::path out = dir / ("out-" + std::to_string(runs.size()));
        const RunResult r = run_pipeline(options_for(input, out, threads));
        ASSERT_EQ(r.status, RunStatus::Ok) << r.message;
        runs.push_back(files_in(out));
    }
    const auto& first = runs[0];
    for (const char* name : {"shape.pdf", "shape-page-01.svg", "shape-model.obj", "shape-seams.obj",
                             "shape-segments.ply", "layout.json", "report.json"})
        EXPECT_TRUE(first.count(name)) << name;
    for (size_t k = 1; k < runs.size(); ++k) {
        const auto& other = runs[k];
        ASSERT_EQ(first.size(), other.size()) << "run " << k;
        for (const auto& [name, bytes] : first) {
            ASSERT_TRUE(other.count(name)) << name << " missing from run " << k;
            if (name == "report.json") {
                // Runs 0/1 and 2/3 share the thread count: only timings may differ there.
                const bool same_threads = k == 1 || k == 3;
                const auto& base = same_threads ? runs[k - 1].at(name) : bytes;
                EXPECT_EQ(comparable_report(base, !same_threads),
                          comparable_report(other.at(name), !same_threads))
                    << "report.json of run " << k;
            } else {
                EXPECT_TRUE(bytes == other.at(name)) << name << " differs in run " << k;
            }
        }
    }
    EXPECT_EQ(first.at("shape.pdf").find("/CreationDate"), std::string::npos);
}

// Largest |a − b| over two layout.json documents of the same structure (every number
// compared); -1 if the structures differ.
double layout_difference(const nlohmann::json& a, const nlohmann::json& b) {
    if (a.type() != b.type()) return -1;
    if (a.is_number()) return std::abs(a.get<double>() - b.get<double>());
    if (a.is_array() || a.is_object()) {
        if (a.size() != b.size()) return -1;
        double worst = 0;
        auto ia = a.begin();
        auto ib = b.begin();
        for (; ia != a.end(); ++ia, ++ib) {
            if (a.is_object() && ia.key() != ib.key()) return -1;
            const double d = layout_difference(*ia, *ib);
            if (d < 0) return -1;
            worst = std::max(worst, d);
        }
        return worst;
    }
    return a == b ? 0 : -1;
}

// Largest distance from a vertex of one set of closed polylines (layout.json loops, in mm) to
// the other's matching loop, both ways; -1 if the loop counts differ. Two drawings of one curve
// may keep different points of it (Douglas–Peucker picks the farthest of nearly equal ones).
double loops_distance(const nlohmann::json& a, const nlohmann::json& b) {
    if (!a.is_array() || !b.is_array() || a.size() != b.size()) return -1;
    auto point = [](const nlohmann::json& p) { return Vec2(p[0].get<double>(), p[1].get<double>()); };
    auto one_way = [&](const nlohmann::json& from, const nlohmann::json& to) {
        double worst = 0;
        for (const auto& p : from) {
            double best = std::numeric_limits<double>::infinity();
            for (size_t k = 0; k < to.size(); ++k) {
                const Vec2 q0 = point(to[k]), q1 = point(to[(k + 1) % to.size()]), x = point(p);
                const Vec2 d = q1 - q0;
                const double t = d.squaredNorm() > 0 ? std::clamp((x - q0).dot(d) / d.squaredNorm(), 0.0, 1.0) : 0.0;
                best = std::min(best, (x - (q0 + t * d)).norm());
            }
            worst = std::max(worst, best);
        }
        return worst;
    };
    double worst = 0;
    for (size_t l = 0; l < a.size(); ++l) {
        if (a[l].empty() || b[l].empty()) return -1;
        worst = std::max({worst, one_way(a[l], b[l]), one_way(b[l], a[l])});
    }
    return worst;
}

TEST(Pipeline, AbsoluteSizeDoesNotChangeTheKit) {
    // Everything is relative to L: the shape at 1e-6 and 1e6 times its size gives the same
    // parts and the same printed layout (in mm), up to rounding.
    const fs::path dir = test::temp_dir("pipeline-scale");
    const Shape shape = test_shape();
    std::map<double, nlohmann::json> layout, report;
    for (double scale : {1.0, 1e-6, 1e6}) {
        const fs::path input = write_obj(dir / "shape.obj", shape.mesh, scale);
        const fs::path out = dir / ("out-" + std::to_string(report.size()));
        const RunResult r = run_pipeline(options_for(input, out, 1));
        ASSERT_EQ(r.status, RunStatus::Ok) << "scale " << scale << ": " << r.message;
        layout[scale] = nlohmann::json::parse(read_all(out / "layout.json"));
        report[scale] = nlohmann::json::parse(read_all(out / "report.json"));
        EXPECT_NEAR(report[scale]["input"]["model_size_abs"].get<double>(), shape.size() * scale,
                    1e-9 * shape.size() * scale);
    }
    for (double scale : {1e-6, 1e6}) {
        SCOPED_TRACE("scale " + std::to_string(scale));
        const nlohmann::json& a = report[1.0];
        const nlohmann::json& b = report[scale];
        ASSERT_EQ(a["parts"].size(), b["parts"].size());
        for (size_t i = 0; i < a["parts"].size(); ++i) {
            EXPECT_EQ(a["parts"][i]["surface"], b["parts"][i]["surface"]) << "part " << i;
            EXPECT_EQ(a["parts"][i]["faces"], b["parts"][i]["faces"]) << "part " << i;
        }
        EXPECT_EQ(a["metrics"]["pages"], b["metrics"]["pages"]);
        EXPECT_EQ(a["metrics"]["overlaps"], b["metrics"]["overlaps"]);
        EXPECT_EQ(a["metrics"]["unprinted_parts"], b["metrics"]["unprinted_parts"]);
        // The Metro estimate samples the paper model, whose triangulation may differ by a few
        // triangles (grid points at rounding distance from the outline): a relative bound.
        const double rms = a["metrics"]["rms_error"].get<double>();
        EXPECT_NEAR(b["metrics"]["rms_error"].get<double>(), rms, 0.05 * rms);
        for (size_t i = 0; i < a["seams"].size(); ++i)
            EXPECT_EQ(a["seams"][i]["points"], b["seams"][i]["points"]) << "seam " << i;
        // layout.json is in mm: every part at the same place with the same outline, every seam
        // drawn the same. (Tabs are left out: whether a tab is shortened is decided by a
        // clearance test that rounding can tip either way.)
        const nlohmann::json& la = layout[1.0];
        const nlohmann::json& lb = layout[scale];
        EXPECT_NEAR(la["scale_mm_per_unit"].get<double>() / lb["scale_mm_per_unit"].get<double>(),
                    scale, 1e-9 * scale);
        ASSERT_EQ(la["pages"].size(), lb["pages"].size());
        for (size_t k = 0; k < la["pages"].size(); ++k) {
            const nlohmann::json& pa = la["pages"][k]["parts"];
            const nlohmann::json& pb = lb["pages"][k]["parts"];
            ASSERT_EQ(pa.size(), pb.size()) << "page " << k;
            for (size_t i = 0; i < pa.size(); ++i) {
                EXPECT_EQ(pa[i]["id"], pb[i]["id"]);
                EXPECT_EQ(pa[i]["rotation_deg"], pb[i]["rotation_deg"]);
                // The same curve, within the drawing tolerance (0.001 mm) and the rounding of
                // the file (0.001 mm).
                const double d = loops_distance(pa[i]["outline"], pb[i]["outline"]);
                EXPECT_GE(d, 0.0) << "part " << pa[i]["id"] << ": outline of another shape";
                EXPECT_LE(d, 2.5e-3) << "part " << pa[i]["id"] << " (mm)";
            }
        }
        const double d = layout_difference(la["seams"], lb["seams"]);
        EXPECT_GE(d, 0.0) << "seams of another shape";
        EXPECT_LE(d, 1.5e-3) << "seams (mm, written to 0.001)";
    }
}

// Three separate closed boxes: 1 × 0.6 × 0.4 at the origin, a 0.5 cube at x = 2 (L = 2.5) and
// a 0.02 cube at y = 2 (0.64 mm at the tests' 80 mm).
TriMesh three_boxes() {
    TriMesh mesh;
    const std::vector<std::pair<Vec3, Vec3>> boxes = {{{1.0, 0.6, 0.4}, {0, 0, 0}},
                                                      {{0.5, 0.5, 0.5}, {2, 0, 0}},
                                                      {{0.02, 0.02, 0.02}, {0, 2, 0}}};
    for (const auto& [extent, origin] : boxes) {
        const Shape b = test::closed_box(extent, 2, origin);
        const int base = mesh.num_vertices();
        for (const Vec3& p : b.mesh.V) mesh.V.push_back(p);
        for (const Face& f : b.mesh.F) mesh.F.push_back({f[0] + base, f[1] + base, f[2] + base});
    }
    return mesh;
}

TEST(Pipeline, PiecesTooSmallToBuildAreLeftOutAndSaidSo) {
    // At 80 mm the 0.02 cube prints 0.64 mm across, under the default --min-component (3 mm):
    // it is left out, counted, and its distance from the paper model measured: its far corner
    // (0.02, 2.02, 0.02) is 1.42 from the big box's top face y = 0.6 (0.568·L), and that box's
    // paper is within --max-error (0.05·L) of its faces.
    const TriMesh mesh = three_boxes();
    const fs::path dir = test::temp_dir("pipeline-left-out");
    const fs::path input = write_obj(dir / "boxes.obj", mesh);
    const RunResult r = run_pipeline(options_for(input, dir / "out", 1));
    ASSERT_EQ(r.status, RunStatus::Ok) << r.message;
    const auto report = nlohmann::json::parse(read_all(dir / "out" / "report.json"));
    EXPECT_EQ(report["input"]["components"], 3);
    EXPECT_EQ(report["metrics"]["components_left_out"], 1);
    const auto& left = report["preprocess"]["left_out"];
    const int tiny_faces = test::closed_box({0.02, 0.02, 0.02}, 2, {0, 2, 0}).mesh.num_faces();
    EXPECT_EQ(left["components"], 1);
    EXPECT_EQ(left["faces"], tiny_faces);
    EXPECT_NEAR(left["largest_mm"].get<double>(), 0.02 / 2.5 * 80.0, 1e-9);
    EXPECT_NEAR(left["distance_max"].get<double>(), 1.42 / 2.5, 0.05);
    EXPECT_NE(report["message"].get<std::string>().find("left out 1 piece(s)"), std::string::npos);
    int faces = 0;
    for (const auto& part : report["parts"]) faces += part["faces"].get<int>();
    EXPECT_EQ(faces, mesh.num_faces() - tiny_faces);  // the parts cover the rest exactly
    EXPECT_EQ(report["metrics"]["unprinted_parts"], 0);
    // The paper model's distance from the input counts the piece left out.
    EXPECT_GE(report["metrics"]["hausdorff"].get<double>(), left["distance_max"].get<double>());

    // --min-component 0 keeps it; so does any bound when every piece is under it (the largest
    // stays).
    PipelineOptions keep = options_for(input, dir / "keep", 1);
    keep.min_component_mm = 0.0;
    const RunResult k = run_pipeline(keep);
    ASSERT_EQ(k.status, RunStatus::Ok) << k.message;
    EXPECT_EQ(k.report.metrics["components_left_out"], 0);
    EXPECT_FALSE(k.report.preprocess.contains("left_out"));
    PipelineOptions all = options_for(input, dir / "all", 1);
    all.min_component_mm = 1000.0;
    const RunResult a = run_pipeline(all);
    ASSERT_EQ(a.status, RunStatus::Ok) << a.message;
    EXPECT_EQ(a.report.metrics["components_left_out"], 2);  // the 1 × 0.6 × 0.4 box stays
}

TEST(Pipeline, PartsAreNumberedAcrossComponents) {
    // Three separate closed boxes of different sizes (and a tiny one, kept): each is segmented
    // on its own and the part ids run 0 … N−1 over all of them, every part printed once.
    const TriMesh mesh = three_boxes();
    const fs::path dir = test::temp_dir("pipeline-components");
    const fs::path input = write_obj(dir / "boxes.obj", mesh);
    PipelineOptions o = options_for(input, dir / "out", 1);
    o.min_component_mm = 0.0;
    const RunResult r = run_pipeline(o);
    ASSERT_EQ(r.status, RunStatus::Ok) << r.message;
    const auto report = nlohmann::json::parse(read_all(dir / "out" / "report.json"));
    EXPECT_EQ(report["input"]["components"], 3);
    EXPECT_EQ(report["input"]["faces"], mesh.num_faces());  // nothing dropped
    EXPECT_EQ(report["metrics"]["components_left_out"], 0);
    const size_t n = report["parts"].size();
    EXPECT_GE(n, 3u * 2u);  // a closed component is never one part
    int faces = 0;
    for (size_t i = 0; i < n; ++i) {
        EXPECT_EQ(report["parts"][i]["id"], i);
        faces += report["parts"][i]["faces"].get<int>();
    }
    EXPECT_EQ(faces, mesh.num_faces());
    const auto layout = nlohmann::json::parse(read_all(dir / "out" / "layout.json"));
    std::multiset<int> printed;
    for (const auto& page : layout["pages"])
        for (const auto& part : page["parts"]) printed.insert(part["id"].get<int>());
    EXPECT_EQ(printed.size(), n - report["metrics"]["unprinted_parts"].get<size_t>());
    for (int id : printed) EXPECT_EQ(printed.count(id), 1u) << "part " << id;
}

TEST(Pipeline, APartOverItselfIsSplitUntilNoPieceIs) {
    // spot_low_resolution.obj at 80 mm: one of its 24 parts unrolls onto itself (its outline
    // crosses itself) unless it is split; split once, in two on its own surface, none does.
    PAPERCRAFT_REQUIRE_SHARED_MESHES();
    const fs::path dir = test::temp_dir("pipeline-split");
    const RunResult r =
        run_pipeline(options_for(test::shared_mesh("spot_low_resolution.obj"), dir / "spot", 1));
    ASSERT_EQ(r.status, RunStatus::Ok) << r.message;
    const nlohmann::json& m = r.report.metrics;
    EXPECT_EQ(m["overlaps_in_parts"].get<int>(), 0);
    EXPECT_EQ(m["parts_inside_out"].get<int>(), 0);
    EXPECT_GE(m["parts_split"].get<int>(), 1);
    EXPECT_EQ(m["parts"].get<size_t>(), r.report.parts.size());
    EXPECT_EQ(m["parts"].get<int>(),
              24 + m["parts_split"].get<int>() - m["parts_absorbed"].get<int>());
    for (const auto& part : r.report.parts) EXPECT_FALSE(part["unrolls_onto_itself"].get<bool>());
    // The segments PLY numbers faces by the kit's parts, the split ones included.
    std::ifstream ply(dir / "spot" / "spot_low_resolution-segments.ply");
    std::string line;
    int vertices = 0;
    while (std::getline(ply, line) && line != "end_header")
        std::sscanf(line.c_str(), "element vertex %d", &vertices);
    for (int v = 0; v < vertices; ++v) std::getline(ply, line);
    std::vector<int> faces(r.report.parts.size(), 0);
    for (int n, a, b, c, red, green, blue, part; ply >> n >> a >> b >> c >> red >> green >> blue >> part;) {
        ASSERT_GE(part, 0);
        ASSERT_LT(part, static_cast<int>(faces.size()));
        ++faces[part];
    }
    for (const auto& part : r.report.parts)
        EXPECT_EQ(faces[part["id"].get<int>()], part["faces"].get<int>()) << "part " << part["id"];
}

TEST(Pipeline, SplitLargeCutsPartsTooBigForThePageIntoPiecesThatFit) {
    // A capped cylinder of length 3 printed 300 mm long: its side unrolls to about 314 × 300 mm,
    // more than an A4 page holds. Without --split-large the run fails (exit 4) saying so; with
    // it the side is cut on its own cylinder until every piece fits, and the seams between the
    // pieces print equally long on both.
    const fs::path dir = test::temp_dir("pipeline-split-large");
    const fs::path input = write_obj(
        dir / "long.obj",
        test::capped_cylinder(0.5, 3.0, {.n_around = 32, .n_along = 6, .n_radial = 3}).mesh);
    PipelineOptions o = options_for(input, dir / "plain", 1);
    o.size_mm = 300.0;
    const RunResult plain = run_pipeline(o);
    ASSERT_EQ(plain.status, RunStatus::Failed);
    EXPECT_NE(plain.message.find("not fit"), std::string::npos) << plain.message;
    EXPECT_NE(plain.message.find("--split-large"), std::string::npos) << plain.message;

    o.output_dir = dir / "split";
    o.split_large = true;
    const RunResult r = run_pipeline(o);
    ASSERT_EQ(r.status, RunStatus::Ok) << r.message;
    const nlohmann::json& m = r.report.metrics;
    EXPECT_GE(m["parts_split_to_fit"].get<int>(), 1);
    EXPECT_GE(m["parts_split"].get<int>(), m["parts_split_to_fit"].get<int>());
    EXPECT_EQ(m["overlaps"].get<int>(), 0);
    EXPECT_EQ(m["outside_margins"].get<int>(), 0);
    EXPECT_EQ(m["seams_without_tab"].get<int>(), 0);
    EXPECT_NE(r.report.message.find("--split-large"), std::string::npos) << r.report.message;
    int between_pieces = 0;
    for (const auto& seam : r.report.seams) {
        const auto& ends = seam["parts"];
        if (ends.size() != 2 || ends[0] == ends[1]) continue;
        const auto& a = r.report.parts[ends[0].get<int>()];
        const auto& b = r.report.parts[ends[1].get<int>()];
        if (a["conic"] != b["conic"]) continue;  // the pieces of one part share its surface
        ++between_pieces;
        const double la = seam["length_mm"][0].get<double>(), lb = seam["length_mm"][1].get<double>();
        EXPECT_NEAR(la, lb, 1e-3 * std::max(la, lb)) << "seam " << seam["id"];
    }
    EXPECT_GE(between_pieces, 1);
}

TEST(Pipeline, DrilledHolesPrintAtTheirSizeAndPinHolesAreClosed) {
    // plate_holes.STL: a 203 × 305 × 12.7 plate modelled by two planes, with four holes of
    // radius 3.378 drilled through it. Each hole's rim is a ring seam between the two planes,
    // which are parallel: they hold its points along the plate's normal only, so the ring keeps
    // the size of its spine, the hole's 24-gon smoothed (10 rounds shrink it by 4 %). At 200 mm
    // the 24-gon's perimeter prints 13.9 mm: each ring is that long on both planes and has a
    // tab. At 14 mm the same rings print under a millimetre, too short for a tab: they are
    // closed (the planes' paper covers the holes) and counted, so every seam left has a tab.
    PAPERCRAFT_REQUIRE_SHARED_MESHES();
    const fs::path dir = test::temp_dir("pipeline-pinholes");
    const double rim = 24 * 2 * 3.378 * std::sin(M_PI / 24);  // model units
    {
        PipelineOptions o = options_for(test::shared_mesh("plate_holes.STL"), dir / "plate", 1);
        o.size_mm = 200.0;
        const RunResult r = run_pipeline(o);
        ASSERT_EQ(r.status, RunStatus::Ok) << r.message;
        const double hole_mm = rim * 200.0 / 304.8;
        int holes = 0;
        for (const auto& seam : r.report.seams) {
            const double a = seam["length_mm"][0].get<double>(), b = seam["length_mm"][1].get<double>();
            EXPECT_NEAR(a, b, 1e-3 * std::max(a, b)) << "seam " << seam["id"];
            holes += std::abs(a - hole_mm) < 0.06 * hole_mm;
        }
        EXPECT_EQ(holes, 4) << "hole rims print " << hole_mm << " mm";
        EXPECT_EQ(r.report.metrics["seams_without_tab"].get<int>(), 0);
        EXPECT_EQ(r.report.metrics["tabs_dropped"].get<int>(), 0);
    }
    PipelineOptions o = options_for(test::shared_mesh("plate_holes.STL"), dir / "small", 1);
    o.size_mm = 14.0;
    const RunResult r = run_pipeline(o);
    ASSERT_EQ(r.status, RunStatus::Ok) << r.message;
    const nlohmann::json& m = r.report.metrics;
    EXPECT_GE(m["seams_contracted"].get<int>(), 4);
    EXPECT_EQ(m["seams_without_tab"].get<int>(), 0);
    EXPECT_EQ(m["tabs_dropped"].get<int>(), 0);
    for (const auto& seam : r.report.seams)
        EXPECT_GE(std::min(seam["length_mm"][0].get<double>(), seam["length_mm"][1].get<double>()), 1.0)
            << "seam " << seam["id"];
}

TEST(Pipeline, WithAMirrorPartsOverThemselvesAreSplitInMirrorPairs) {
    // beetle.obj with --symmetry auto at 80 mm: 3 of its 28 parts unroll onto themselves unless
    // split; each is split with its mirror image alike, and the kit stays its own mirror image.
    PAPERCRAFT_REQUIRE_SHARED_MESHES();
    const fs::path dir = test::temp_dir("pipeline-split-mirror");
    PipelineOptions o = options_for(test::shared_mesh("beetle.obj"), dir / "beetle", 1);
    o.symmetry = SymmetryMode::Auto;
    const RunResult r = run_pipeline(o);
    ASSERT_EQ(r.status, RunStatus::Ok) << r.message;
    const nlohmann::json& m = r.report.metrics;
    ASSERT_FALSE(r.report.preprocess["symmetry"].is_null());
    EXPECT_EQ(m["overlaps_in_parts"].get<int>(), 0);
    EXPECT_GE(m["parts_split"].get<int>(), 2);
    const nlohmann::json& parts = r.report.parts;
    for (const auto& part : parts) {
        const int id = part["id"].get<int>(), twin = part["mirror"].get<int>();
        ASSERT_GE(twin, 0);
        ASSERT_LT(twin, static_cast<int>(parts.size()));
        EXPECT_EQ(parts[twin]["mirror"].get<int>(), id);
        EXPECT_EQ(parts[twin]["faces"], part["faces"]) << "part " << id;
        EXPECT_EQ(parts[twin]["surface"], part["surface"]) << "part " << id;
    }
}

TEST(Pipeline, SaysSoWhenThePaperModelMissesTheInput) {
    // The message warns exactly when the input is farther than 2·max_error from the paper
    // model (metrics.distance_input_to_model.max): not on a fine box; not on xcylinder.obj (80
    // faces) either, since session 9: a cylinder through its vertices at a tilt, which missed
    // its faces and left half of it uncovered, is no longer accepted (its kit is its side and
    // two caps); on teapot.obj, where the seams of one of its cones enclose 14 % of its
    // faces' area; and it says at which parts' faces.
    PAPERCRAFT_REQUIRE_SHARED_MESHES();
    const fs::path dir = test::temp_dir("pipeline-coverage");
    const fs::path box = write_obj(dir / "box.obj", test::closed_box({1.0, 0.8, 0.6}, 4).mesh);
    const fs::path missed = test::shared_mesh("teapot.obj");
    for (const fs::path& input : {box, test::shared_mesh("xcylinder.obj"), missed}) {
        SCOPED_TRACE(input.string());
        const RunResult r = run_pipeline(options_for(input, dir / input.stem(), 1));
        ASSERT_EQ(r.status, RunStatus::Ok) << r.message;
        const double miss = r.report.metrics["distance_input_to_model"]["max"].get<double>();
        const bool warned = r.report.message.find("from the input") != std::string::npos;
        EXPECT_EQ(warned, miss > 2 * 0.05)
            << "distance " << miss << ", message: " << r.report.message;
        EXPECT_EQ(warned, input == missed);
        // Where: the parts whose faces are that far are named, the farthest first, and the
        // largest distance over the parts is the input-to-model maximum. The box's exact
        // planes print exactly their faces.
        double largest = 0.0;
        int farthest = -1;
        for (const auto& part : r.report.parts) {
            const double d = part["distance_to_model_max"].get<double>();
            if (d > largest) largest = d, farthest = part["id"].get<int>();
            if (input == box) {
                EXPECT_NEAR(part["paper_area_ratio"].get<double>(), 1.0, 1e-6);
            }
        }
        EXPECT_NEAR(largest, miss, 1e-12);
        EXPECT_EQ(warned, r.report.message.find("at the faces of part(s) " +
                                                std::to_string(farthest) + " (") !=
                              std::string::npos)
            << r.report.message;
    }
}

TEST(Pipeline, TheSheetSearchGivesTheSameKitWithOneAndTwoThreads) {
    // bunny.obj at 200 mm: the greedy packings fill 4 sheets and the search between sheets 3
    // (docs/pipeline.md, packing). Its two chains run side by side; the first to get as far as
    // the search may go wins (the other stops once it has made as many tries), so the kit must
    // not depend on which chain the threads finish first: with 2 threads (chain 1 gets there
    // at try 19, chain 2 gives up) and with 1.
    PAPERCRAFT_REQUIRE_SHARED_MESHES();
    const fs::path dir = test::temp_dir("pipeline-sheet-search");
    std::vector<std::map<std::string, std::string>> runs;
    for (int threads : {1, 2}) {
        PipelineOptions o =
            options_for(test::shared_mesh("bunny.obj"), dir / std::to_string(threads), threads);
        o.size_mm = 200.0;
        o.formats = {"pdf"};
        const RunResult r = run_pipeline(o);
        ASSERT_EQ(r.status, RunStatus::Ok) << r.message;
        EXPECT_EQ(r.report.metrics["pages"].get<int>(), 3);
        runs.push_back(files_in(dir / std::to_string(threads)));
    }
    for (const char* name : {"bunny.pdf", "layout.json"}) {
        ASSERT_TRUE(runs[0].count(name) && runs[1].count(name)) << name;
        EXPECT_TRUE(runs[0].at(name) == runs[1].at(name)) << name << " differs";
    }
}

TEST(Pipeline, SeamEdgesMatchOnTheBunny) {
    // The two printed edges of a seam have the lengths of one 3D curve developed on each of its
    // two surfaces: equal where the curve lies on both. On bunny.obj most seams do (measured:
    // median mismatch 0.3 %, 90th percentile 7 %; before the seams were solved on both
    // surfaces, 6 % and 19 %).
    PAPERCRAFT_REQUIRE_SHARED_MESHES();
    const fs::path dir = test::temp_dir("pipeline-bunny-seams");
    PipelineOptions o = options_for(test::shared_mesh("bunny.obj"), dir / "bunny", 0);
    o.size_mm = 200.0;
    o.formats = {"obj"};
    const RunResult r = run_pipeline(o);
    ASSERT_EQ(r.status, RunStatus::Ok) << r.message;
    std::vector<double> mismatch;
    for (const auto& s : r.report.seams) {
        if (s["parts"].size() < 2 || s["parts"][0] == s["parts"][1]) continue;
        const double a = s["flat_length_abs"][0].get<double>(),
                     b = s["flat_length_abs"][1].get<double>();
        mismatch.push_back(std::abs(a - b) / std::max({a, b, 1e-300}));
    }
    ASSERT_GE(mismatch.size(), 20u);
    // Every seam more than 0.1 % apart says why: its curve prints differently on the two
    // surfaces (and each flat edge is that print), or the unfolding cut some of it off one part
    // (that flat edge is shorter than the curve's print there).
    const size_t over = static_cast<size_t>(
        std::count_if(mismatch.begin(), mismatch.end(), [](double m) { return m > 1e-3; }));
    const auto& counts = r.report.metrics["seams_mismatched"];
    EXPECT_EQ(counts["total"].get<size_t>(), over);
    EXPECT_EQ(counts["surfaces_apart"].get<int>() + counts["cut_by_unfolding"].get<int>(),
              counts["total"].get<int>());
    int apart = 0, cut = 0;
    for (const auto& s : r.report.seams) {
        if (!s.contains("mismatch_cause")) continue;
        const double flat[2] = {s["flat_length_abs"][0], s["flat_length_abs"][1]};
        const double print[2] = {s["curve_print_length_abs"][0], s["curve_print_length_abs"][1]};
        if (s["mismatch_cause"] == "surfaces_apart") {
            ++apart;
            for (int k : {0, 1}) EXPECT_NEAR(flat[k], print[k], 5e-4 * print[k]) << s.dump();
            EXPECT_GT(std::abs(print[0] - print[1]), 5e-4 * std::max(print[0], print[1]));
        } else {
            ++cut;
            EXPECT_EQ(s["mismatch_cause"], "cut_by_unfolding");
            EXPECT_TRUE(flat[0] < print[0] * (1 - 5e-4) || flat[1] < print[1] * (1 - 5e-4))
                << s.dump();
        }
    }
    EXPECT_EQ(apart, counts["surfaces_apart"].get<int>());
    EXPECT_EQ(cut, counts["cut_by_unfolding"].get<int>());
    std::sort(mismatch.begin(), mismatch.end());
    EXPECT_LT(mismatch[mismatch.size() / 2], 0.01);
    EXPECT_LT(mismatch[mismatch.size() * 9 / 10], 0.10);
}

TEST(Pipeline, CancelledAtAnyStageLeavesNoFile) {
    const fs::path dir = test::temp_dir("pipeline-cancel");
    const fs::path input = write_obj(dir / "shape.obj", test_shape().mesh);
    // The stages that report progress, in order, from a run that is not cancelled.
    std::vector<std::string> stages;
    PipelineOptions o = options_for(input, dir / "full", 1);
    o.progress = [&](std::string_view stage, double) {
        if (stages.empty() || stages.back() != stage) stages.emplace_back(stage);
        return true;
    };
    ASSERT_EQ(run_pipeline(o).status, RunStatus::Ok);
    ASSERT_GE(stages.size(), 5u);
    for (const std::string& stop_at : stages) {
        SCOPED_TRACE("cancelled in " + stop_at);
        const fs::path out = dir / ("cancel-" + stop_at);
        fs::create_directories(out);
        std::ofstream(out / "report.json") << "{\"earlier\": true}\n";
        PipelineOptions c = options_for(input, out, 1);
        c.progress = [&](std::string_view stage, double) { return stage != stop_at; };
        EXPECT_THROW(run_pipeline(c), CancelledError);
        const auto left = files_in(out);
        ASSERT_EQ(left.size(), 1u) << "a file (or the staging folder) was left behind";
        EXPECT_EQ(left.begin()->second, "{\"earlier\": true}\n");
    }
}

TEST(Pipeline, SymmetrySegmentsTheHalfWithFewerStageOneSegments) {
    // beetle.obj: stage 1 leaves 58 segments on the positive side of the plane found and 47 on
    // the other; only the second half is segmented (28 parts mirrored, where the first gives
    // 50), and the report says so.
    PAPERCRAFT_REQUIRE_SHARED_MESHES();
    const fs::path dir = test::temp_dir("pipeline-symmetry-half");
    PipelineOptions o = options_for(test::shared_mesh("beetle.obj"), dir / "beetle", 1);
    o.symmetry = SymmetryMode::Auto;
    o.formats = {"obj"};
    const RunResult r = run_pipeline(o);
    ASSERT_EQ(r.status, RunStatus::Ok) << r.message;
    const auto& tried = r.report.preprocess["symmetry"]["halves_tried"];
    ASSERT_EQ(tried.size(), 2u);
    const auto& dropped = tried[0]["parts"].is_null() ? tried[0] : tried[1];
    const auto& kept = tried[0]["parts"].is_null() ? tried[1] : tried[0];
    ASSERT_TRUE(dropped["parts"].is_null());
    ASSERT_FALSE(kept["parts"].is_null());
    EXPECT_LT(kept["initial_segments"].get<int>(), dropped["initial_segments"].get<int>());
    EXPECT_GE(r.report.metrics["parts"].get<int>(), kept["parts"].get<int>());  // splits may add
    // Its seams pair with their mirror images, although two border branch points lie at one
    // place on the plane (a hole's border crosses it there).
    EXPECT_TRUE(r.report.preprocess["symmetry"]["seams_mirrored"].get<bool>());
}

TEST(Pipeline, SymmetryTriesBothHalvesOnATieAndKeepsTheOneWithFewerParts) {
    // A mirror-symmetric prism whose halves tie at stage 1: both halves are segmented and
    // mirrored, the report lists each half's part count, and the kit has the smaller one,
    // every part paired with its mirror.
    const fs::path dir = test::temp_dir("pipeline-symmetry");
    const fs::path input =
        write_obj(dir / "prism.obj", test::stadium_prism(1.0, 0.6, 2.5, 0.5).mesh);
    PipelineOptions o = options_for(input, dir / "out", 1);
    o.symmetry = SymmetryMode::Auto;
    o.formats = {"obj"};
    const RunResult r = run_pipeline(o);
    ASSERT_EQ(r.status, RunStatus::Ok) << r.message;
    const auto report = nlohmann::json::parse(read_all(dir / "out" / "report.json"));
    const auto& sym = report["preprocess"]["symmetry"];
    ASSERT_TRUE(sym.is_object()) << report["message"];
    const auto& tried = sym["halves_tried"];
    ASSERT_EQ(tried.size(), 2u);
    EXPECT_EQ(tried[0]["initial_segments"], tried[1]["initial_segments"]);
    EXPECT_EQ(tried[0]["side"], 1);
    EXPECT_EQ(tried[1]["side"], -1);
    const int fewest = std::min(tried[0]["parts"].get<int>(), tried[1]["parts"].get<int>());
    EXPECT_EQ(report["metrics"]["parts"].get<int>(), fewest);
    ASSERT_EQ(report["parts"].size(), static_cast<size_t>(fewest));
    for (const auto& p : report["parts"]) {
        const int m = p["mirror"].get<int>();
        ASSERT_GE(m, 0);
        ASSERT_LT(m, fewest);
        EXPECT_EQ(report["parts"][m]["mirror"], p["id"]);
    }
}

}  // namespace
}  // namespace papercraft
