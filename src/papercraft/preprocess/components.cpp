// Meaningful components from the shape-diameter function (Shapira, Shamir, Cohen-Or 2008, as
// implemented by CGAL's Surface_mesh_segmentation; see detail/cgal_backend). CGAL returns the
// connected pieces of a graph-cut clustering of the SDF values; those are often many small
// slivers along cluster borders. They are merged, smallest first, into the neighbour with which
// they share the longest boundary (edge length), until every piece is at least min_area of the
// surface (auto) or N pieces remain. A merge joins edge-adjacent pieces, so pieces stay
// connected.
#include "papercraft/preprocess/components.hpp"

#include <algorithm>
#include <chrono>
#include <map>
#include <numeric>
#include <sstream>

#include "papercraft/core/error.hpp"
#include "papercraft/core/geometry.hpp"
#include "papercraft/core/topology.hpp"
#include "papercraft/preprocess/detail/cgal_backend.hpp"

namespace papercraft {

void ComponentsOptions::validate() const {
    auto fail = [](const std::string& m) { throw InvalidOptionError(m); };
    if (count == 0 || count < -1) fail("--components must be auto, off or a count ≥ 1");
    if (clusters < 2 || clusters > 15) fail("components clusters must be in [2, 15]");
    if (!(smoothing >= 0.0 && smoothing <= 1.0)) fail("components smoothing must be in [0, 1]");
    if (!(min_area >= 0.0 && min_area <= 0.5)) fail("components min_area must be in [0, 0.5]");
}

ComponentsResult find_components(const TriMesh& mesh, const ComponentsOptions& options) {
    options.validate();
    if (mesh.num_faces() == 0) throw InvalidInputError("components: the mesh has no faces");
    const auto t0 = std::chrono::steady_clock::now();
    ComponentsResult result;
    const detail::SdfSegmentation sdf =
        detail::sdf_segmentation(mesh, options.clusters, options.smoothing);
    result.sdf_segments = sdf.num_segments;

    // Union–find over the SDF pieces, with areas and shared boundary lengths.
    const int n = sdf.num_segments;
    std::vector<int> parent(n);
    std::iota(parent.begin(), parent.end(), 0);
    auto find = [&](int a) {
        while (parent[a] != a) a = parent[a] = parent[parent[a]];
        return a;
    };
    std::vector<double> area(n, 0.0);
    double total = 0.0;
    for (int f = 0; f < mesh.num_faces(); ++f) {
        const double a = face_area(mesh, f);
        area[sdf.face_segment[f]] += a;
        total += a;
    }
    const MeshTopology topo(mesh);
    std::map<std::pair<int, int>, double> shared;  // (lo, hi) piece → boundary length
    for (int f = 0; f < mesh.num_faces(); ++f)
        for (int i = 0; i < 3; ++i) {
            const int g = topo.neighbor(f, i);
            if (g < f) continue;  // each edge once (and borders skipped)
            const int a = sdf.face_segment[f], b = sdf.face_segment[g];
            if (a == b) continue;
            const double len = (mesh.V[mesh.F[f][i]] - mesh.V[mesh.F[f][(i + 1) % 3]]).norm();
            shared[std::minmax(a, b)] += len;
        }
    int alive = n;
    std::vector<bool> stuck(n, false);  // no neighbour left to merge into
    for (;;) {
        // Smallest live piece that may still merge.
        int s = -1;
        for (int a = 0; a < n; ++a)
            if (find(a) == a && !stuck[a] && (s < 0 || area[a] < area[s])) s = a;
        if (s < 0) break;
        const bool want = options.count > 0 ? alive > options.count
                                            : area[s] < options.min_area * total;
        if (!want) break;
        int best = -1;
        double best_len = -1.0;
        for (const auto& [key, len] : shared) {
            if (key.first != s && key.second != s) continue;
            const int other = key.first == s ? key.second : key.first;
            if (len > best_len || (len == best_len && other < best)) best = other, best_len = len;
        }
        if (best < 0) {
            stuck[s] = true;
            continue;
        }
        // Merge s into best: move s's boundaries onto best.
        parent[s] = best;
        area[best] += area[s];
        std::map<std::pair<int, int>, double> next;
        for (const auto& [key, len] : shared) {
            int a = key.first == s ? best : key.first;
            int b = key.second == s ? best : key.second;
            if (a == b) continue;
            next[std::minmax(a, b)] += len;
        }
        shared.swap(next);
        std::fill(stuck.begin(), stuck.end(), false);
        --alive;
    }

    // Number the components by smallest face id.
    std::vector<int> id(n, -1);
    result.face_component.resize(mesh.num_faces());
    for (int f = 0; f < mesh.num_faces(); ++f) {
        const int r = find(sdf.face_segment[f]);
        if (id[r] < 0) id[r] = result.num_components++;
        result.face_component[f] = id[r];
    }
    result.area_fraction.assign(result.num_components, 0.0);
    result.mean_sdf.assign(result.num_components, 0.0);
    for (int f = 0; f < mesh.num_faces(); ++f) {
        const double a = face_area(mesh, f);
        result.area_fraction[result.face_component[f]] += a;
        result.mean_sdf[result.face_component[f]] += a * sdf.sdf[f];
    }
    for (int c = 0; c < result.num_components; ++c) {
        result.mean_sdf[c] /= std::max(result.area_fraction[c], 1e-300);
        result.area_fraction[c] /= std::max(total, 1e-300);
    }
    std::ostringstream msg;
    msg << result.num_components << " meaningful component(s) from " << n
        << " SDF piece(s) (CGAL Surface_mesh_segmentation, " << options.clusters
        << " clusters); ";
    if (options.count > 0) {
        msg << "asked for " << options.count;
        if (result.num_components > options.count)
            msg << " (more remain: the mesh has that many separate pieces)";
        else if (result.num_components < options.count)
            msg << " (the SDF segmentation found no more)";
    } else {
        msg << "auto: pieces below " << options.min_area * 100.0 << " % of the area merged";
    }
    result.message = msg.str();
    result.seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
    return result;
}

}  // namespace papercraft
