#pragma once

#include <algorithm>

namespace protoplan::plugins::collision_overlap25d {

template <class Visit>
bool sweepAndPrune(const std::vector<TriBox>& a, const std::vector<TriBox>& b, double margin, Visit&& visit) {
    if (a.empty() || b.empty()) return false;
    // Sweep along the axis over which the boxes spread most (fewest false overlaps).
    sdk::Vec3 lo = a[0].min, hi = a[0].max;
    for (const auto& x : a) lo = lo.cwiseMin(x.min), hi = hi.cwiseMax(x.max);
    for (const auto& x : b) lo = lo.cwiseMin(x.min), hi = hi.cwiseMax(x.max);
    int axis = 0;
    (hi - lo).maxCoeff(&axis);
    const int u = (axis + 1) % 3, v = (axis + 2) % 3;
    // Endpoints: (coordinate, start?, side, index). Starts sort before ends at equal
    // coordinates so touching boxes overlap (closed intervals).
    struct End {
        double x;
        int start;  // 0 = start, 1 = end
        int side;   // 0 = a, 1 = b
        int index;
    };
    std::vector<End> ends;
    ends.reserve(2 * (a.size() + b.size()));
    for (int i = 0; i < int(a.size()); ++i) {
        ends.push_back({a[i].min[axis] - margin, 0, 0, i});
        ends.push_back({a[i].max[axis] + margin, 1, 0, i});
    }
    for (int j = 0; j < int(b.size()); ++j) {
        ends.push_back({b[j].min[axis] - margin, 0, 1, j});
        ends.push_back({b[j].max[axis] + margin, 1, 1, j});
    }
    std::sort(ends.begin(), ends.end(), [](const End& p, const End& q) {
        if (p.x != q.x) return p.x < q.x;
        if (p.start != q.start) return p.start < q.start;
        if (p.side != q.side) return p.side < q.side;
        return p.index < q.index;
    });
    std::vector<int> activeA, activeB;
    auto erase = [](std::vector<int>& v, int i) {
        auto it = std::find(v.begin(), v.end(), i);
        *it = v.back();
        v.pop_back();
    };
    auto cross = [&](const TriBox& p, const TriBox& q) {
        return p.min[u] - margin <= q.max[u] + margin && q.min[u] - margin <= p.max[u] + margin &&
               p.min[v] - margin <= q.max[v] + margin && q.min[v] - margin <= p.max[v] + margin;
    };
    for (const auto& e : ends) {
        if (e.start == 1) {
            erase(e.side == 0 ? activeA : activeB, e.index);
            continue;
        }
        if (e.side == 0) {
            for (int j : activeB)
                if (cross(a[e.index], b[j]) && visit(e.index, j)) return true;
            activeA.push_back(e.index);
        } else {
            for (int i : activeA)
                if (cross(a[i], b[e.index]) && visit(i, e.index)) return true;
            activeB.push_back(e.index);
        }
    }
    return false;
}

}  // namespace protoplan::plugins::collision_overlap25d
