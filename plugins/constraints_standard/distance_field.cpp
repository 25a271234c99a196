#include "distance_field.h"

#include "protoplan/util/hash.h"
#include "protoplan/util/io.h"

#include <algorithm>
#include <cmath>
#include <cstring>

namespace protoplan::plugins::constraints_standard {

DistanceField DistanceField::build(const sdk::Mesh& mesh, double cell, double band) {
    DistanceField f;
    f.band_ = band;
    const sdk::Aabb box = sdk::bounds(mesh).grown(band + 2 * cell);
    f.cell_ = cell;
    for (int a = 0; a < 3; ++a) f.n_[a] = std::max(2, int(std::ceil(box.extents()[a] / cell)) + 1);
    f.origin_ = box.min;
    f.values_.assign(std::size_t(f.n_[0]) * f.n_[1] * f.n_[2], float(band));
    for (const auto& t : mesh.triangles) {
        const sdk::Vec3 &a = mesh.vertices[t[0]], &b = mesh.vertices[t[1]], &c = mesh.vertices[t[2]];
        sdk::Aabb tb;
        tb.extend(a);
        tb.extend(b);
        tb.extend(c);
        tb = tb.grown(band + cell);
        int lo[3], hi[3];
        for (int k = 0; k < 3; ++k) {
            lo[k] = std::clamp(int(std::floor((tb.min[k] - f.origin_[k]) / cell)), 0, f.n_[k] - 1);
            hi[k] = std::clamp(int(std::ceil((tb.max[k] - f.origin_[k]) / cell)), 0, f.n_[k] - 1);
        }
        for (int z = lo[2]; z <= hi[2]; ++z)
            for (int y = lo[1]; y <= hi[1]; ++y)
                for (int x = lo[0]; x <= hi[0]; ++x) {
                    const sdk::Vec3 p = f.origin_ + cell * sdk::Vec3(x, y, z);
                    const float d = float((sdk::closestPointOnTriangle(p, a, b, c) - p).norm());
                    float& v = f.values_[(std::size_t(z) * f.n_[1] + y) * f.n_[0] + x];
                    if (d < v) v = d;
                }
    }
    return f;
}

std::optional<DistanceField::Sample> DistanceField::sample(const sdk::Vec3& p) const {
    const sdk::Vec3 g = (p - origin_) / cell_;
    int i[3];
    double u[3];
    for (int a = 0; a < 3; ++a) {
        if (!(g[a] >= 0) || g[a] > n_[a] - 1) return std::nullopt;
        i[a] = std::min(int(g[a]), n_[a] - 2);
        u[a] = g[a] - i[a];
    }
    double c[2][2][2];
    for (int dz = 0; dz < 2; ++dz)
        for (int dy = 0; dy < 2; ++dy)
            for (int dx = 0; dx < 2; ++dx) c[dz][dy][dx] = at(i[0] + dx, i[1] + dy, i[2] + dz);
    auto lerp = [](double a, double b, double t) { return a + (b - a) * t; };
    const double x00 = lerp(c[0][0][0], c[0][0][1], u[0]), x01 = lerp(c[0][1][0], c[0][1][1], u[0]);
    const double x10 = lerp(c[1][0][0], c[1][0][1], u[0]), x11 = lerp(c[1][1][0], c[1][1][1], u[0]);
    const double y0 = lerp(x00, x01, u[1]), y1 = lerp(x10, x11, u[1]);
    Sample s;
    s.distance = lerp(y0, y1, u[2]);
    // Derivatives of the trilinear interpolant.
    const double dx00 = c[0][0][1] - c[0][0][0], dx01 = c[0][1][1] - c[0][1][0];
    const double dx10 = c[1][0][1] - c[1][0][0], dx11 = c[1][1][1] - c[1][1][0];
    const double gx = lerp(lerp(dx00, dx01, u[1]), lerp(dx10, dx11, u[1]), u[2]);
    const double gy = lerp(x01 - x00, x11 - x10, u[2]);
    const double gz = y1 - y0;
    s.gradient = sdk::Vec3(gx, gy, gz) / cell_;
    return s;
}

namespace {
constexpr char kMagic[8] = {'P', 'P', 'S', 'D', 'F', '0', '0', '1'};
}

std::string DistanceField::serialize() const {
    std::string out(kMagic, 8);
    auto put = [&](const void* p, std::size_t n) { out.append(static_cast<const char*>(p), n); };
    put(n_.data(), sizeof(int) * 3);
    put(origin_.data(), sizeof(double) * 3);
    put(&cell_, sizeof cell_);
    put(&band_, sizeof band_);
    put(values_.data(), sizeof(float) * values_.size());
    return out;
}

std::optional<DistanceField> DistanceField::deserialize(const std::string& bytes) {
    const std::size_t header = 8 + sizeof(int) * 3 + sizeof(double) * 5;
    if (bytes.size() < header || std::memcmp(bytes.data(), kMagic, 8) != 0) return std::nullopt;
    DistanceField f;
    const char* p = bytes.data() + 8;
    std::memcpy(f.n_.data(), p, sizeof(int) * 3);
    p += sizeof(int) * 3;
    std::memcpy(f.origin_.data(), p, sizeof(double) * 3);
    p += sizeof(double) * 3;
    std::memcpy(&f.cell_, p, sizeof(double));
    p += sizeof(double);
    std::memcpy(&f.band_, p, sizeof(double));
    p += sizeof(double);
    if (f.n_[0] < 2 || f.n_[1] < 2 || f.n_[2] < 2) return std::nullopt;
    const std::size_t count = std::size_t(f.n_[0]) * f.n_[1] * f.n_[2];
    if (bytes.size() != header + count * sizeof(float)) return std::nullopt;
    f.values_.resize(count);
    std::memcpy(f.values_.data(), p, count * sizeof(float));
    return f;
}

DistanceField DistanceField::cached(const sdk::Mesh& mesh, const std::string& meshHash, double cell, double band,
                                    bool* fromCache) {
    char key[160];
    std::snprintf(key, sizeof key, "%s|%.17g|%.17g|v1", meshHash.c_str(), cell, band);
    const std::string entry = sdk::sha256Hex(key);
    // The cache checks the entry's key and content hash; here, that it is the field these inputs
    // give (grid, origin, spacing and band as build() makes them, distances within the band).
    if (auto bytes = sdk::cacheRead("distance_fields", entry))
        if (auto f = deserialize(*bytes)) {
            const sdk::Aabb box = sdk::bounds(mesh).grown(band + 2 * cell);
            bool same = f->cell_ == cell && f->band_ == band && f->origin_ == box.min;
            for (int a = 0; a < 3; ++a) same = same && f->n_[a] == std::max(2, int(std::ceil(box.extents()[a] / cell)) + 1);
            for (const float v : f->values_) same = same && v >= 0 && v <= float(band);
            if (same) {
                if (fromCache) *fromCache = true;
                return *f;
            }
        }
    DistanceField f = build(mesh, cell, band);
    sdk::cacheWrite("distance_fields", entry, f.serialize());  // a cache that cannot be written costs only time
    if (fromCache) *fromCache = false;
    return f;
}

namespace {

// Splits a triangle at the midpoint of its longest edge until no edge is longer than the
// spacing, and samples each piece at its centroid: slivers get samples along their length
// only, as many as their length needs.
void sampleTriangle(const sdk::Vec3& a, const sdk::Vec3& b, const sdk::Vec3& c, double spacing, SurfaceSamples& out) {
    const double ab = (b - a).squaredNorm(), bc = (c - b).squaredNorm(), ca = (a - c).squaredNorm();
    const double longest = std::max({ab, bc, ca});
    if (longest <= spacing * spacing) {
        out.points.push_back((a + b + c) / 3.0);
        out.areas.push_back(0.5 * (b - a).cross(c - a).norm());
        return;
    }
    if (longest == ab) {
        const sdk::Vec3 m = 0.5 * (a + b);
        sampleTriangle(a, m, c, spacing, out);
        sampleTriangle(m, b, c, spacing, out);
    } else if (longest == bc) {
        const sdk::Vec3 m = 0.5 * (b + c);
        sampleTriangle(a, b, m, spacing, out);
        sampleTriangle(a, m, c, spacing, out);
    } else {
        const sdk::Vec3 m = 0.5 * (c + a);
        sampleTriangle(a, b, m, spacing, out);
        sampleTriangle(m, b, c, spacing, out);
    }
}

}  // namespace

SurfaceSamples sampleSurface(const sdk::Mesh& mesh, double spacing, std::size_t maxSamples) {
    for (;;) {
        SurfaceSamples s;
        for (const auto& t : mesh.triangles) {
            sampleTriangle(mesh.vertices[t[0]], mesh.vertices[t[1]], mesh.vertices[t[2]], spacing, s);
            if (s.points.size() > maxSamples) break;
        }
        if (s.points.size() <= maxSamples) return s;
        spacing *= 1.25;  // too many: coarsen
    }
}

std::vector<SampleCluster> clusterSamples(SurfaceSamples& samples_, double maxRadius) {
    std::vector<SampleCluster> clusters;
    // Recursive median splits along the longest axis down to 32 samples a cluster, no wider
    // than the threshold.
    std::vector<int> order(samples_.points.size());
    for (std::size_t i = 0; i < order.size(); ++i) order[i] = int(i);
    std::vector<std::pair<int, int>> todo{{0, int(order.size())}};
    std::vector<std::pair<int, int>> leaves;
    while (!todo.empty()) {
        const auto [first, count] = todo.back();
        todo.pop_back();
        sdk::Aabb box;
        for (int i = first; i < first + count; ++i) box.extend(samples_.points[order[i]]);
        // Small enough in number and in size: a cluster's radius stays within r.
        if (count == 1 || (count <= 32 && box.extents().norm() <= maxRadius)) {
            leaves.emplace_back(first, count);
            continue;
        }
        int axis;
        box.extents().maxCoeff(&axis);
        const int half = count / 2;
        std::nth_element(order.begin() + first, order.begin() + first + half, order.begin() + first + count,
                         [&](int a, int b) { return samples_.points[a][axis] < samples_.points[b][axis]; });
        todo.emplace_back(first, half);
        todo.emplace_back(first + half, count - half);
    }
    std::sort(leaves.begin(), leaves.end());
    SurfaceSamples sorted;
    for (const auto& [first, count] : leaves) {
        SampleCluster c;
        c.first = int(sorted.points.size());
        c.count = count;
        sdk::Aabb box;
        for (int i = first; i < first + count; ++i) box.extend(samples_.points[order[i]]);
        c.center = box.center();
        c.radius = 0;
        for (int i = first; i < first + count; ++i) {
            sorted.points.push_back(samples_.points[order[i]]);
            sorted.areas.push_back(samples_.areas[order[i]]);
            c.radius = std::max(c.radius, (sorted.points.back() - c.center).norm());
        }
        clusters.push_back(c);
    }
    samples_ = std::move(sorted);
    return clusters;
}

}  // namespace protoplan::plugins::constraints_standard
