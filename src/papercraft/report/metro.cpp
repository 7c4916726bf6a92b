// Metro-style sampling distance. Samples from sample_surface (core/geometry): every vertex,
// plus points uniform by area on a low-discrepancy sequence, deterministic. Closest points come
// from a small bounding-volume hierarchy (TriangleTree, core/closest_point).
//
// The vertices count in the maximum only. RMS and mean estimate area integrals, and vertices
// are not spread by area: the paper model is dense where it is far from the input (rings of
// vertices round a cone's apex), so counting them made the model-to-input RMS of bunny.obj
// depend on the sample count (0.0165 with 200 000 samples, 0.0132 with 10⁶, heading for the
// area value 0.0120), where the area samples alone agree to 0.1 % from 20 000 samples on.
#include "papercraft/report/metro.hpp"

#include <tbb/parallel_for.h>
#include <tbb/parallel_invoke.h>

#include <algorithm>
#include <cmath>
#include <vector>

#include "papercraft/core/closest_point.hpp"
#include "papercraft/core/error.hpp"
#include "papercraft/core/geometry.hpp"

namespace papercraft {

void MetroOptions::validate() const {
    if (samples < 1000 || samples > 100'000'000)
        throw InvalidOptionError("metro samples must be in [1000, 1e8]");
}

OneSidedDistance one_sided_distance(const TriMesh& from, const TriMesh& to,
                                    const MetroOptions& options,
                                    const std::vector<int>* face_group) {
    options.validate();
    if (face_group && face_group->size() != from.F.size())
        throw InvalidInputError("distance measure: one group per face expected");
    if (!(surface_area(to) > 0.0) || !(surface_area(from) > 0.0))
        throw InvalidInputError("distance measure: a surface has no face of positive area");
    int groups = 1;
    if (face_group)
        for (int g : *face_group) {
            if (g < 0) throw InvalidInputError("distance measure: negative face group");
            groups = std::max(groups, g + 1);
        }
    const TriangleTree tree(to);

    std::vector<int> face_of;
    const std::vector<Vec3> samples =
        sample_surface(from, options.samples, face_group ? &face_of : nullptr);
    auto group = [&](size_t i) { return face_group ? (*face_group)[face_of[i]] : 0; };
    // sample_surface puts the vertices a face uses first, in order.
    std::vector<bool> used(from.V.size(), false);
    for (const Face& t : from.F)
        for (int v : t) used[v] = true;
    const size_t vertices = static_cast<size_t>(std::count(used.begin(), used.end(), true));
    PAPERCRAFT_ASSERT(samples.size() > vertices, "sample_surface gave no area sample");
    // Fixed blocks of consecutive samples (near each other: sample_surface goes face by face),
    // each query starting from the previous one's closest triangle. d2 < 0: not measured.
    std::vector<double> d2(samples.size(), -1.0);
    constexpr size_t kBlock = 256;
    auto in_blocks = [&](size_t begin, size_t end, const auto& measure) {
        tbb::parallel_for(size_t{0}, (end - begin + kBlock - 1) / kBlock, [&](size_t b) {
            int hint = 0;
            for (size_t i = begin + b * kBlock; i < std::min(end, begin + (b + 1) * kBlock); ++i)
                measure(i, hint);
        });
    };
    // The area samples, every one.
    in_blocks(vertices, samples.size(),
              [&](size_t i, int& hint) { d2[i] = tree.closest(samples[i], hint).distance2; });
    // The vertices count in the maximum only (their group's, with groups): one within its
    // group's largest area-sample distance cannot raise it and is not measured.
    std::vector<double> area_max2(static_cast<size_t>(groups), 0.0);
    for (size_t i = vertices; i < samples.size(); ++i)
        area_max2[group(i)] = std::max(area_max2[group(i)], d2[i]);
    in_blocks(0, vertices, [&](size_t i, int& hint) {
        if (!tree.within(samples[i], area_max2[group(i)], hint))
            d2[i] = tree.closest(samples[i], hint).distance2;
    });
    OneSidedDistance out;
    if (face_group) out.max_by_group.assign(static_cast<size_t>(groups), 0.0);
    double sum = 0.0, sum2 = 0.0;
    for (size_t i = 0; i < d2.size(); ++i) {
        if (d2[i] < 0.0) continue;
        const double d = std::sqrt(d2[i]);
        out.max = std::max(out.max, d);
        if (face_group) {
            double& m = out.max_by_group[static_cast<size_t>(group(i))];
            m = std::max(m, d);
        }
        if (i < vertices) continue;
        sum += d;
        sum2 += d2[i];
    }
    out.vertices = static_cast<long long>(vertices);
    out.samples = static_cast<long long>(samples.size() - vertices);
    out.mean = sum / static_cast<double>(out.samples);
    out.rms = std::sqrt(sum2 / static_cast<double>(out.samples));
    return out;
}

SurfaceDistance metro_distance(const TriMesh& a, const TriMesh& b, const MetroOptions& options,
                               const std::vector<int>* a_face_group) {
    SurfaceDistance d;
    // The two directions side by side: each builds its own tree, serially, which the other's
    // queries then overlap.
    tbb::parallel_invoke([&] { d.a_to_b = one_sided_distance(a, b, options, a_face_group); },
                         [&] { d.b_to_a = one_sided_distance(b, a, options); });
    d.rms = std::max(d.a_to_b.rms, d.b_to_a.rms);
    d.mean = std::max(d.a_to_b.mean, d.b_to_a.mean);
    d.hausdorff = std::max(d.a_to_b.max, d.b_to_a.max);
    return d;
}

}  // namespace papercraft
