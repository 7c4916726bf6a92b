// Closest points on a triangle mesh (see closest_point.hpp).
#include "papercraft/core/closest_point.hpp"

#include <algorithm>

#include "papercraft/core/error.hpp"
#include "papercraft/core/geometry.hpp"

namespace papercraft {

Vec3 closest_point_on_triangle(const Vec3& p, const Vec3& a, const Vec3& b, const Vec3& c) {
    const Vec3 ab = b - a, ac = c - a, ap = p - a;
    const double d1 = ab.dot(ap), d2 = ac.dot(ap);
    if (d1 <= 0 && d2 <= 0) return a;
    const Vec3 bp = p - b;
    const double d3 = ab.dot(bp), d4 = ac.dot(bp);
    if (d3 >= 0 && d4 <= d3) return b;
    const double vc = d1 * d4 - d3 * d2;
    if (vc <= 0 && d1 >= 0 && d3 <= 0) return a + d1 / (d1 - d3) * ab;
    const Vec3 cp = p - c;
    const double d5 = ab.dot(cp), d6 = ac.dot(cp);
    if (d6 >= 0 && d5 <= d6) return c;
    const double vb = d5 * d2 - d1 * d6;
    if (vb <= 0 && d2 >= 0 && d6 <= 0) return a + d2 / (d2 - d6) * ac;
    const double va = d3 * d6 - d5 * d4;
    if (va <= 0 && (d4 - d3) >= 0 && (d5 - d6) >= 0)
        return b + (d4 - d3) / ((d4 - d3) + (d5 - d6)) * (c - b);
    const double denom = 1.0 / (va + vb + vc);
    return a + ab * (vb * denom) + ac * (vc * denom);
}

TriangleTree::TriangleTree(const TriMesh& mesh, int leaf_size) : leaf_size_(leaf_size) {
    if (leaf_size < 1) throw InvalidInputError("closest points: leaf size below 1");
    // The faces of positive area and their centroids; the triangles are copied once, in the
    // tree's order, after the build.
    std::vector<int> order;
    std::vector<Vec3> centroid;
    order.reserve(mesh.F.size());
    centroid.reserve(mesh.F.size());
    for (int f = 0; f < mesh.num_faces(); ++f) {
        if (!(face_area(mesh, f) > 0.0)) continue;
        const Face& t = mesh.F[f];
        centroid.push_back((mesh.V[t[0]] + mesh.V[t[1]] + mesh.V[t[2]]) / 3.0);
        order.push_back(static_cast<int>(order.size()));
        face_.push_back(f);
    }
    if (order.empty()) throw InvalidInputError("closest points: the mesh has no face of positive area");
    nodes_.reserve(4 * order.size() / leaf_size_ + 2);
    nodes_.emplace_back();
    build(0, mesh, order, centroid, 0, static_cast<int>(order.size()));
    tri_.resize(order.size());
    std::vector<int> face(order.size());
    for (size_t i = 0; i < order.size(); ++i) {
        const Face& t = mesh.F[face_[order[i]]];
        tri_[i] = {mesh.V[t[0]], mesh.V[t[1]], mesh.V[t[2]]};
        face[i] = face_[order[i]];
    }
    face_ = std::move(face);
}

inline double TriangleTree::box_distance2(const Node& n, const Vec3& p) {
    const Vec3 d = (n.lo - p).cwiseMax(p - n.hi).cwiseMax(0.0);
    return d.squaredNorm();
}

TriangleTree::Hit TriangleTree::closest(const Vec3& p, int& hint) const {
    auto at = [&](int i) { return closest_point_on_triangle(p, tri_[i][0], tri_[i][1], tri_[i][2]); };
    hint = std::clamp(hint, 0, static_cast<int>(tri_.size()) - 1);
    Vec3 q = at(hint);
    double best = (p - q).squaredNorm();
    // Boxes as near as the best so far are visited too: they may hold a tie of lower index.
    int stack[64];
    int top = 0;
    stack[top++] = 0;
    while (top > 0) {
        const Node& n = nodes_[stack[--top]];
        if (box_distance2(n, p) > best) continue;
        if (n.count > 0) {
            for (int i = n.first; i < n.first + n.count; ++i) {
                const Vec3 x = at(i);
                const double d = (p - x).squaredNorm();
                if (d < best || (d == best && face_[i] < face_[hint])) best = d, q = x, hint = i;
            }
            continue;
        }
        const int l = n.first, r = n.first + 1;
        const double dl = box_distance2(nodes_[l], p), dr = box_distance2(nodes_[r], p);
        // Push the farther first so the nearer is visited first.
        if (dl < dr) {
            if (dr <= best) stack[top++] = r;
            if (dl <= best) stack[top++] = l;
        } else {
            if (dl <= best) stack[top++] = l;
            if (dr <= best) stack[top++] = r;
        }
    }
    return {q, face_[hint], best};
}

bool TriangleTree::within(const Vec3& p, double distance2, int& hint) const {
    auto d2 = [&](int i) {
        return (p - closest_point_on_triangle(p, tri_[i][0], tri_[i][1], tri_[i][2])).squaredNorm();
    };
    hint = std::clamp(hint, 0, static_cast<int>(tri_.size()) - 1);
    if (d2(hint) <= distance2) return true;
    int stack[64];
    int top = 0;
    stack[top++] = 0;
    while (top > 0) {
        const Node& n = nodes_[stack[--top]];
        if (box_distance2(n, p) > distance2) continue;
        if (n.count > 0) {
            for (int i = n.first; i < n.first + n.count; ++i)
                if (d2(i) <= distance2) {
                    hint = i;
                    return true;
                }
            continue;
        }
        stack[top++] = n.first + 1;
        stack[top++] = n.first;
    }
    return false;
}


void TriangleTree::build(int id, const TriMesh& mesh, std::vector<int>& order,
                         const std::vector<Vec3>& centroid, int begin, int end) {
    if (end - begin <= leaf_size_) {
        Node& node = nodes_[id];
        node.lo = node.hi = mesh.V[mesh.F[face_[order[begin]]][0]];
        for (int i = begin; i < end; ++i)
            for (int v : mesh.F[face_[order[i]]]) {
                node.lo = node.lo.cwiseMin(mesh.V[v]);
                node.hi = node.hi.cwiseMax(mesh.V[v]);
            }
        node.first = begin;
        node.count = end - begin;
        return;
    }
    // Median splits keep the depth below log2(n / leaf_size) + 2, far under the query's stack.
    Vec3 clo = centroid[order[begin]], chi = clo;
    for (int i = begin; i < end; ++i) {
        clo = clo.cwiseMin(centroid[order[i]]);
        chi = chi.cwiseMax(centroid[order[i]]);
    }
    int axis = 0;
    (chi - clo).maxCoeff(&axis);
    const int mid = begin + (end - begin) / 2;
    std::nth_element(order.begin() + begin, order.begin() + mid, order.begin() + end,
                     [&](int a, int b) {
                         const double ca = centroid[a][axis], cb = centroid[b][axis];
                         return ca < cb || (ca == cb && a < b);
                     });
    const int left = static_cast<int>(nodes_.size());
    nodes_.emplace_back();  // the children are adjacent: left, then right
    nodes_.emplace_back();
    nodes_[id].first = left;
    build(left, mesh, order, centroid, begin, mid);
    build(left + 1, mesh, order, centroid, mid, end);
    // A box is the union of its children's (exact: min and max round nothing).
    nodes_[id].lo = nodes_[left].lo.cwiseMin(nodes_[left + 1].lo);
    nodes_[id].hi = nodes_[left].hi.cwiseMax(nodes_[left + 1].hi);
}

}  // namespace papercraft
