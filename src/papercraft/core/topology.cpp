// Edges are found by sorting the 3F directed edge slots by their undirected key, so the
// construction is O(F log F) with no hash map and deterministic.
#include "papercraft/core/topology.hpp"

#include <algorithm>
#include <cstdint>
#include <numeric>
#include <unordered_map>

namespace papercraft {

namespace {

struct Slot {
    std::uint64_t key;  // undirected edge (min, max)
    int face;
    int slot;
    bool forward;  // F[f][slot] < F[f][slot+1]
};

}  // namespace

MeshTopology::MeshTopology(const TriMesh& mesh) {
    const int nf = mesh.num_faces();
    neighbor_.assign(nf, {-1, -1, -1});
    std::vector<Slot> slots;
    slots.reserve(3 * static_cast<size_t>(nf));
    for (int f = 0; f < nf; ++f) {
        for (int i = 0; i < 3; ++i) {
            const auto a = static_cast<std::uint32_t>(mesh.F[f][i]);
            const auto b = static_cast<std::uint32_t>(mesh.F[f][(i + 1) % 3]);
            const std::uint64_t key = (std::uint64_t{std::min(a, b)} << 32) | std::max(a, b);
            slots.push_back({key, f, i, a < b});
        }
    }
    std::sort(slots.begin(), slots.end(), [](const Slot& x, const Slot& y) {
        return x.key != y.key ? x.key < y.key : x.face != y.face ? x.face < y.face : x.slot < y.slot;
    });

    // Border edges used by exactly one face, for counting boundary loops.
    std::vector<std::pair<int, int>> border;  // directed (from, to)
    for (size_t i = 0; i < slots.size();) {
        size_t j = i;
        while (j < slots.size() && slots[j].key == slots[i].key) ++j;
        const size_t count = j - i;
        if (count == 2 && slots[i].forward != slots[i + 1].forward) {
            neighbor_[slots[i].face][slots[i].slot] = slots[i + 1].face;
            neighbor_[slots[i + 1].face][slots[i + 1].slot] = slots[i].face;
        } else {
            border_edges_ += static_cast<int>(count);
            if (count > 2) ++nonmanifold_edges_;
            if (count == 2) ++misoriented_edges_;
            if (count == 1) {
                const Face& t = mesh.F[slots[i].face];
                border.emplace_back(t[slots[i].slot], t[(slots[i].slot + 1) % 3]);
            }
        }
        i = j;
    }

    // Boundary loops: connected components of the graph of single-use border edges.
    {
        std::unordered_map<int, int> index;
        std::vector<int> parent;
        auto id = [&](int v) {
            auto [it, inserted] = index.emplace(v, static_cast<int>(parent.size()));
            if (inserted) parent.push_back(it->second);
            return it->second;
        };
        auto find = [&](int x) {
            while (parent[x] != x) x = parent[x] = parent[parent[x]];
            return x;
        };
        for (auto [a, b] : border) {
            const int ia = id(a), ib = id(b);
            const int ra = find(ia), rb = find(ib);
            if (ra != rb) parent[std::max(ra, rb)] = std::min(ra, rb);
        }
        for (size_t i = 0; i < parent.size(); ++i)
            if (find(static_cast<int>(i)) == static_cast<int>(i)) ++boundary_loops_;
    }

    // Components by breadth-first search over adjacent faces.
    component_.assign(nf, -1);
    std::vector<int> queue;
    for (int seed = 0; seed < nf; ++seed) {
        if (component_[seed] >= 0) continue;
        const int c = num_components_++;
        component_[seed] = c;
        queue.assign(1, seed);
        for (size_t q = 0; q < queue.size(); ++q) {
            for (int g : neighbor_[queue[q]]) {
                if (g >= 0 && component_[g] < 0) {
                    component_[g] = c;
                    queue.push_back(g);
                }
            }
        }
    }
}

bool MeshTopology::connected(const std::vector<int>& faces) const {
    if (faces.empty()) return true;
    // 0: not in the set; 1: in it, not reached yet; 2: reached.
    std::vector<char> state(neighbor_.size(), 0);
    for (int f : faces) state[f] = 1;
    std::vector<int> stack = {faces.front()};
    state[faces.front()] = 2;
    size_t reached = 1;
    while (!stack.empty()) {
        const int f = stack.back();
        stack.pop_back();
        for (int g : neighbor_[f])
            if (g >= 0 && state[g] == 1) state[g] = 2, ++reached, stack.push_back(g);
    }
    return reached == faces.size();
}

}  // namespace papercraft
