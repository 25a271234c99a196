#include "plane_cache.h"

#include "protoplan/util/hash.h"
#include "protoplan/util/io.h"

#include <cstdio>
#include <cstring>
#include <optional>

namespace protoplan::plugins::sampler_prm_contact {
namespace {

constexpr char kMagic[8] = {'p', 'p', 'p', 'l', 'a', 'n', 'e', '1'};

template <typename T>
void put(std::string& out, const T& v) {
    out.append(reinterpret_cast<const char*>(&v), sizeof v);
}

template <typename T>
bool get(const std::string& in, std::size_t& at, T& v) {
    if (at + sizeof v > in.size()) return false;
    std::memcpy(&v, in.data() + at, sizeof v);
    at += sizeof v;
    return true;
}

// Planes as their normal, offset, area and the mesh's triangle indices of their patch.
std::string serialize(const std::vector<Plane>& planes, const std::vector<std::vector<std::int32_t>>& tris) {
    std::string out(kMagic, sizeof kMagic);
    put(out, std::uint64_t(planes.size()));
    for (std::size_t i = 0; i < planes.size(); ++i) {
        for (int k = 0; k < 3; ++k) put(out, planes[i].normal[k]);
        put(out, planes[i].offset);
        put(out, planes[i].area);
        put(out, std::uint64_t(tris[i].size()));
        out.append(reinterpret_cast<const char*>(tris[i].data()), tris[i].size() * sizeof(std::int32_t));
    }
    return out;
}

std::optional<std::vector<Plane>> deserialize(const std::string& in, const sdk::Mesh& mesh) {
    if (in.size() < sizeof kMagic || std::memcmp(in.data(), kMagic, sizeof kMagic) != 0) return std::nullopt;
    std::size_t at = sizeof kMagic;
    std::uint64_t n = 0;
    if (!get(in, at, n) || n > mesh.triangles.size()) return std::nullopt;
    std::vector<Plane> planes(n);
    for (auto& p : planes) {
        std::uint64_t count = 0;
        if (!get(in, at, p.normal[0]) || !get(in, at, p.normal[1]) || !get(in, at, p.normal[2]) || !get(in, at, p.offset) ||
            !get(in, at, p.area) || !get(in, at, count) || count > mesh.triangles.size())
            return std::nullopt;
        for (std::uint64_t k = 0; k < count; ++k) {
            std::int32_t t = 0;
            if (!get(in, at, t) || t < 0 || std::size_t(t) >= mesh.triangles.size()) return std::nullopt;
            const auto& tr = mesh.triangles[std::size_t(t)];
            const auto base = std::int32_t(p.patch.vertices.size());
            for (int c = 0; c < 3; ++c) {
                p.patch.vertices.push_back(mesh.vertices[tr[c]]);
                p.bounds.extend(mesh.vertices[tr[c]]);
            }
            p.patch.triangles.push_back({base, base + 1, base + 2});
        }
    }
    if (at != in.size()) return std::nullopt;
    return planes;
}

}  // namespace

std::vector<Plane> cachedPlanes(const sdk::Mesh& mesh, const PlaneOptions& o, bool* fromCache) {
    char key[256];
    std::snprintf(key, sizeof key, "%s|%.17g|%.17g|%.17g|planes-v1", sdk::contentHash(mesh).c_str(), o.angleTolerance, o.distanceTolerance,
                  o.minArea);
    const std::string entry = sdk::sha256Hex(key);
    if (auto bytes = sdk::cacheRead("planes", entry))
        if (auto planes = deserialize(*bytes, mesh)) {  // checked against the mesh as well
            if (fromCache) *fromCache = true;
            return *planes;
        }
    std::vector<std::vector<std::int32_t>> tris;
    std::vector<Plane> planes = extractPlanes(mesh, o, &tris);
    sdk::cacheWrite("planes", entry, serialize(planes, tris));  // a cache that cannot be written costs only time
    if (fromCache) *fromCache = false;
    return planes;
}

}  // namespace protoplan::plugins::sampler_prm_contact
