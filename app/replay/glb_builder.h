#pragma once

// A glTF 2.0 binary (GLB) assembled in memory: the JSON document and one binary buffer that
// views and accessors point into (each view 4-byte aligned, as the format requires). Knows
// the container, not what the scene means (replay_gltf.h does).

#include <nlohmann/json.hpp>

#include <cstddef>
#include <cstdint>
#include <optional>
#include <string>
#include <vector>

namespace protoplan::app {

class GlbBuilder {
public:
    enum Component : int { kUnsignedByte = 5121, kShort = 5122, kUnsignedShort = 5123, kUnsignedInt = 5125, kFloat = 5126 };
    enum Target : int { kNoTarget = 0, kArrayBuffer = 34962, kElementArrayBuffer = 34963 };

    GlbBuilder();
    /// The document; asset, buffers, bufferViews and accessors are filled in by this class.
    nlohmann::json& json() { return doc_; }

    /// Appends `bytes` to the binary buffer as a new view; its index. `stride` 0: tightly packed.
    int addView(const void* data, std::size_t bytes, Target target, int stride = 0);
    /// An accessor over a view; its index. `min`/`max` may be null (required for positions and
    /// animation inputs).
    int addAccessor(int view, Component component, std::size_t count, const char* type, const nlohmann::json& min = nullptr,
                    const nlohmann::json& max = nullptr, bool normalized = false);
    /// Floats as an accessor of `type` (VEC3: 3 per element, ...), min and max computed when
    /// asked; its index.
    int addFloats(const std::vector<float>& values, const char* type, int perElement, Target target, bool bounds);

    /// The GLB file: header, the JSON chunk (padded with spaces), the binary chunk.
    std::string finish();

private:
    nlohmann::json doc_;
    std::string bin_;
};

}  // namespace protoplan::app
