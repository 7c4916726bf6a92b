// vsa_compare: runs CGAL's Variational Shape Approximation (Cohen-Steiner, Alliez, Desbrun 2004;
// L2,1 metric, plane proxies) on a mesh and prints one JSON line with its time and error, so the
// benchmark runner can set it beside papercraft at the same part count.
//
//   vsa_compare MESH --proxies N [--seeding hierarchical|incremental] [--iterations 20]
//               [--relaxations 5] [--repeat K] [--obj-from PATH]
//
// Output (stdout, one line):
//   {"mesh", "faces", "proxies", "seconds", "rms_error", "max_error", ...}
// `proxies` is the count VSA ended with (at least one per connected component, at most F/3);
// `requested_proxies` is N. `seconds` is the median over K runs of the
// approximate_triangle_mesh() call alone (seeding + iterations; no reading, no meshing, no error
// evaluation), steady_clock. The errors are those papercraft reports for its segmentation: over
// every (vertex, proxy containing one of its faces) incidence, the distance from the vertex to
// the proxy's plane, RMS and max, as fractions of L = the longest side of the bounding box of the
// vertices that faces use. An L2,1 proxy is only a normal; its plane is the one CGAL's own
// meshing step fits (area-weighted mean normal through the area-weighted centroid of the
// proxy's faces, CGAL's default `pca_plane = false`).
//
// Reading: CGAL::IO::read_polygon_mesh first; if that fails (non-manifold input, a soup), the
// polygon-soup path: read_polygon_soup, repair_polygon_soup, orient_polygon_soup,
// polygon_soup_to_polygon_mesh, then triangulate_faces if needed. CGAL cannot read a PLY that
// stores `tristrips` (igea.ply) or a little-endian `OFF BINARY` (amo.off); for those the caller
// converts the mesh to OBJ and passes it with --obj-from (MESH is then only the name printed).
//
// Exit codes: 0 done, 2 usage error, 3 unreadable or unusable input. Errors go to stderr as one
// line. This program is a benchmark tool, not part of the papercraft library.
#include <CGAL/Exact_predicates_inexact_constructions_kernel.h>
#include <CGAL/IO/polygon_soup_io.h>
#include <CGAL/Polygon_mesh_processing/orient_polygon_soup.h>
#include <CGAL/Polygon_mesh_processing/polygon_soup_to_polygon_mesh.h>
#include <CGAL/Polygon_mesh_processing/repair_polygon_soup.h>
#include <CGAL/Polygon_mesh_processing/triangulate_faces.h>
#include <CGAL/Surface_mesh.h>
#include <CGAL/Surface_mesh_approximation/approximate_triangle_mesh.h>
#include <CGAL/boost/graph/IO/polygon_mesh_io.h>
#include <CGAL/boost/graph/helpers.h>

#include <algorithm>
#include <array>
#include <chrono>
#include <cmath>
#include <cstdint>
#include <cstdio>
#include <cstdlib>
#include <fstream>
#include <iostream>
#include <limits>
#include <sstream>
#include <string>
#include <vector>

namespace {

using Kernel = CGAL::Exact_predicates_inexact_constructions_kernel;
using Point = Kernel::Point_3;
using Vector = Kernel::Vector_3;
using Mesh = CGAL::Surface_mesh<Point>;
using FaceIndex = Mesh::Face_index;
using VertexIndex = Mesh::Vertex_index;
namespace PMP = CGAL::Polygon_mesh_processing;
namespace VSA = CGAL::Surface_mesh_approximation;

constexpr int kExitOk = 0, kExitUsage = 2, kExitInput = 3;

struct Args {
    std::string mesh;      // name printed, and the file read unless obj_from is set
    std::string obj_from;  // read the geometry from this file instead
    std::size_t proxies = 0;
    VSA::Seeding_method seeding = VSA::HIERARCHICAL;
    std::size_t iterations = 20;
    std::size_t relaxations = 5;
    int repeat = 1;
};

[[noreturn]] void fail(int code, const std::string& message) {
    std::cerr << "vsa_compare: " << message << '\n';
    std::exit(code);
}

const char* kUsage =
    "usage: vsa_compare MESH --proxies N [--seeding hierarchical|incremental] "
    "[--iterations N] [--relaxations N] [--repeat K] [--obj-from PATH]";

std::size_t parse_count(const std::string& flag, const std::string& value, std::size_t min) {
    char* end = nullptr;
    const long long v = std::strtoll(value.c_str(), &end, 10);
    if (value.empty() || *end != '\0' || v < static_cast<long long>(min))
        fail(kExitUsage,
             flag + " needs an integer >= " + std::to_string(min) + ", got '" + value + "'");
    return static_cast<std::size_t>(v);
}

Args parse_args(int argc, char** argv) {
    Args a;
    for (int i = 1; i < argc; ++i) {
        const std::string arg = argv[i];
        auto value = [&]() -> std::string {
            if (i + 1 >= argc) fail(kExitUsage, arg + " needs a value\n" + kUsage);
            return argv[++i];
        };
        if (arg == "--help" || arg == "-h") {
            std::cout << kUsage << '\n';
            std::exit(kExitOk);
        } else if (arg == "--proxies") {
            a.proxies = parse_count(arg, value(), 1);
        } else if (arg == "--seeding") {
            const std::string s = value();
            if (s == "hierarchical")
                a.seeding = VSA::HIERARCHICAL;
            else if (s == "incremental")
                a.seeding = VSA::INCREMENTAL;
            else
                fail(kExitUsage, "--seeding is hierarchical or incremental, got '" + s + "'");
        } else if (arg == "--iterations") {
            a.iterations = parse_count(arg, value(), 0);
        } else if (arg == "--relaxations") {
            a.relaxations = parse_count(arg, value(), 0);
        } else if (arg == "--repeat") {
            a.repeat = static_cast<int>(parse_count(arg, value(), 1));
        } else if (arg == "--obj-from") {
            a.obj_from = value();
        } else if (!arg.empty() && arg[0] == '-') {
            fail(kExitUsage, "unknown option " + arg + "\n" + kUsage);
        } else if (a.mesh.empty()) {
            a.mesh = arg;
        } else {
            fail(kExitUsage, std::string("more than one MESH given\n") + kUsage);
        }
    }
    if (a.mesh.empty()) fail(kExitUsage, std::string("no MESH given\n") + kUsage);
    if (a.proxies == 0) fail(kExitUsage, std::string("--proxies N is required\n") + kUsage);
    return a;
}

// Reads `path` into `mesh`; returns how ("direct" or "soup"), or fails with exit code 3.
std::string read_mesh(const std::string& path, Mesh& mesh) {
    if (!std::ifstream(path, std::ios::binary).good())
        fail(kExitInput, path + ": cannot open the file");
    if (CGAL::IO::read_polygon_mesh(path, mesh, CGAL::parameters::verbose(false)) &&
        mesh.number_of_faces() > 0) {
        if (!CGAL::is_triangle_mesh(mesh)) PMP::triangulate_faces(mesh);
        return "direct";
    }
    mesh.clear();
    std::vector<Point> points;
    std::vector<std::vector<std::size_t>> polygons;
    if (!CGAL::IO::read_polygon_soup(path, points, polygons, CGAL::parameters::verbose(false)) ||
        polygons.empty())
        fail(kExitInput, path +
                             ": CGAL could not read this file (a PLY with tristrips or a "
                             "little-endian OFF BINARY is not supported); convert it to OBJ "
                             "and pass --obj-from");
    PMP::repair_polygon_soup(points, polygons);
    PMP::orient_polygon_soup(points, polygons);
    PMP::polygon_soup_to_polygon_mesh(points, polygons, mesh);
    if (mesh.number_of_faces() == 0) fail(kExitInput, path + ": no faces left after repair");
    if (!CGAL::is_triangle_mesh(mesh)) PMP::triangulate_faces(mesh);
    return "soup";
}

// The plane CGAL's VSA meshing fits to a proxy (fit_plane_area_averaged).
struct Plane {
    Vector normal = CGAL::NULL_VECTOR;    // accumulates area-weighted unit normals, then unit
    Vector centroid = CGAL::NULL_VECTOR;  // accumulates area-weighted centroids, then divided
    double area = 0.0;
};

struct Errors {
    double rms = 0.0;
    double max = 0.0;
    double model_size = 0.0;  // L
};

Errors measure(const Mesh& mesh, const std::vector<std::size_t>& face_proxy,
               std::size_t num_proxies) {
    std::vector<Plane> planes(num_proxies);
    std::vector<std::uint64_t> incidences;  // proxy << 32 | vertex, then sorted and made unique
    incidences.reserve(3 * mesh.number_of_faces());
    double lo[3] = {std::numeric_limits<double>::max(), std::numeric_limits<double>::max(),
                    std::numeric_limits<double>::max()};
    double hi[3] = {-lo[0], -lo[1], -lo[2]};
    for (FaceIndex f : mesh.faces()) {
        std::array<Point, 3> p;
        int k = 0;
        const std::size_t proxy = face_proxy[f.idx()];
        for (VertexIndex v : CGAL::vertices_around_face(mesh.halfedge(f), mesh)) {
            p[k++] = mesh.point(v);
            incidences.push_back(static_cast<std::uint64_t>(proxy) << 32 | v.idx());
            for (int d = 0; d < 3; ++d) {
                lo[d] = std::min(lo[d], mesh.point(v)[d]);
                hi[d] = std::max(hi[d], mesh.point(v)[d]);
            }
        }
        const double area = std::sqrt(CGAL::squared_area(p[0], p[1], p[2]));
        Plane& pl = planes[proxy];
        if (!CGAL::collinear(p[0], p[1], p[2]))
            pl.normal += area * CGAL::unit_normal(p[0], p[1], p[2]);
        pl.centroid += area * (CGAL::centroid(p[0], p[1], p[2]) - CGAL::ORIGIN);
        pl.area += area;
    }
    for (Plane& pl : planes) {
        const double len = std::sqrt(pl.normal.squared_length());
        pl.normal = len > 0.0 ? pl.normal / len : Vector(0, 0, 1);
        if (pl.area > 0.0) pl.centroid = pl.centroid / pl.area;
    }
    std::sort(incidences.begin(), incidences.end());
    incidences.erase(std::unique(incidences.begin(), incidences.end()), incidences.end());

    Errors e;
    e.model_size = std::max({hi[0] - lo[0], hi[1] - lo[1], hi[2] - lo[2]});
    double sum_sq = 0.0;
    for (std::uint64_t key : incidences) {
        const Plane& pl = planes[key >> 32];
        const Point& x = mesh.point(VertexIndex(static_cast<std::uint32_t>(key & 0xffffffffu)));
        const double d = std::abs(pl.normal * (x - CGAL::ORIGIN - pl.centroid));
        sum_sq += d * d;
        e.max = std::max(e.max, d);
    }
    e.rms = incidences.empty() ? 0.0 : std::sqrt(sum_sq / static_cast<double>(incidences.size()));
    if (e.model_size > 0.0) {
        e.rms /= e.model_size;
        e.max /= e.model_size;
    }
    return e;
}

std::string json_string(const std::string& s) {
    std::string out = "\"";
    for (char c : s) {
        if (c == '"' || c == '\\') {
            out += '\\';
            out += c;
        } else if (static_cast<unsigned char>(c) < 0x20) {
            char buf[8];
            std::snprintf(buf, sizeof buf, "\\u%04x", c);
            out += buf;
        } else {
            out += c;
        }
    }
    return out + "\"";
}

}  // namespace

int main(int argc, char** argv) {
    const Args args = parse_args(argc, argv);
    Mesh mesh;
    const std::string read_from = args.obj_from.empty() ? args.mesh : args.obj_from;
    const std::string how = read_mesh(read_from, mesh);
    for (VertexIndex v : mesh.vertices())
        for (int d = 0; d < 3; ++d)
            if (!std::isfinite(mesh.point(v)[d]))
                fail(kExitInput, read_from + ": non-finite vertex coordinates");

    const std::size_t num_faces = mesh.number_of_faces();
    // At F/3 proxies or more CGAL ignores the count and seeds by error drop instead.
    if (args.proxies >= num_faces / 3)
        fail(kExitUsage, "--proxies " + std::to_string(args.proxies) + " must be below F/3 = " +
                             std::to_string(num_faces / 3) + " for this mesh");

    auto face_proxy_pm = mesh.add_property_map<FaceIndex, std::size_t>("f:vsa_proxy", 0).first;
    std::vector<double> seconds;
    std::size_t num_proxies = 0;
    for (int r = 0; r < args.repeat; ++r) {
        std::vector<Vector> proxies;
        const auto t0 = std::chrono::steady_clock::now();
        VSA::approximate_triangle_mesh(mesh, CGAL::parameters::seeding_method(args.seeding)
                                                 .max_number_of_proxies(args.proxies)
                                                 .number_of_relaxations(args.relaxations)
                                                 .number_of_iterations(args.iterations)
                                                 .face_proxy_map(face_proxy_pm)
                                                 .proxies(std::back_inserter(proxies)));
        const auto t1 = std::chrono::steady_clock::now();
        seconds.push_back(std::chrono::duration<double>(t1 - t0).count());
        num_proxies = proxies.size();
    }
    std::sort(seconds.begin(), seconds.end());
    const std::size_t n = seconds.size();
    const double median = n % 2 ? seconds[n / 2] : 0.5 * (seconds[n / 2 - 1] + seconds[n / 2]);

    // Face indices of a freshly read Surface_mesh are 0..F-1 (nothing was removed).
    std::vector<std::size_t> face_proxy(num_faces);
    for (FaceIndex f : mesh.faces()) {
        if (f.idx() >= num_faces || face_proxy_pm[f] >= num_proxies)
            fail(kExitInput, read_from + ": unexpected face or proxy index after approximation");
        face_proxy[f.idx()] = face_proxy_pm[f];
    }
    const Errors err = measure(mesh, face_proxy, num_proxies);

    std::ostringstream out;
    out.precision(6);
    out << "{\"mesh\": " << json_string(args.mesh) << ", \"faces\": " << num_faces
        << ", \"proxies\": " << num_proxies << ", \"seconds\": " << median
        << ", \"rms_error\": " << err.rms << ", \"max_error\": " << err.max
        << ", \"requested_proxies\": " << args.proxies
        << ", \"vertices\": " << mesh.number_of_vertices()
        << ", \"seconds_min\": " << seconds.front() << ", \"seconds_max\": " << seconds.back()
        << ", \"repeat\": " << args.repeat << ", \"seeding\": \""
        << (args.seeding == VSA::HIERARCHICAL ? "hierarchical" : "incremental")
        << "\", \"iterations\": " << args.iterations << ", \"relaxations\": " << args.relaxations
        << ", \"model_size_abs\": " << err.model_size << ", \"read\": \"" << how
        << "\", \"read_from\": " << json_string(read_from) << "}";
    std::cout << out.str() << std::endl;
    return kExitOk;
}
