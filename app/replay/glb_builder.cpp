#include "replay/glb_builder.h"

#include <algorithm>
#include <cstring>
#include <limits>

namespace protoplan::app {
namespace {

void put32(std::string& out, std::uint32_t v) {
    for (int k = 0; k < 4; ++k) out.push_back(char((v >> (8 * k)) & 0xff));
}

}  // namespace

GlbBuilder::GlbBuilder() {
    doc_["asset"] = {{"version", "2.0"}, {"generator", "protoplan"}};
    doc_["bufferViews"] = nlohmann::json::array();
    doc_["accessors"] = nlohmann::json::array();
}

int GlbBuilder::addView(const void* data, std::size_t bytes, Target target, int stride) {
    while (bin_.size() % 4) bin_.push_back('\0');
    nlohmann::json v = {{"buffer", 0}, {"byteOffset", bin_.size()}, {"byteLength", bytes}};
    if (target != kNoTarget) v["target"] = int(target);
    if (stride > 0) v["byteStride"] = stride;
    bin_.append(static_cast<const char*>(data), bytes);
    doc_["bufferViews"].push_back(std::move(v));
    return int(doc_["bufferViews"].size()) - 1;
}

int GlbBuilder::addAccessor(int view, Component component, std::size_t count, const char* type, const nlohmann::json& min,
                            const nlohmann::json& max, bool normalized) {
    nlohmann::json a = {{"bufferView", view}, {"componentType", int(component)}, {"count", count}, {"type", type}};
    if (!min.is_null()) a["min"] = min;
    if (!max.is_null()) a["max"] = max;
    if (normalized) a["normalized"] = true;
    doc_["accessors"].push_back(std::move(a));
    return int(doc_["accessors"].size()) - 1;
}

int GlbBuilder::addFloats(const std::vector<float>& values, const char* type, int perElement, Target target, bool bounds) {
    nlohmann::json lo = nullptr, hi = nullptr;
    if (bounds && !values.empty()) {
        std::vector<float> mn(std::size_t(perElement), std::numeric_limits<float>::infinity()), mx(std::size_t(perElement), -std::numeric_limits<float>::infinity());
        for (std::size_t i = 0; i < values.size(); ++i) {
            const std::size_t k = i % std::size_t(perElement);
            mn[k] = std::min(mn[k], values[i]);
            mx[k] = std::max(mx[k], values[i]);
        }
        lo = mn;
        hi = mx;
    }
    const int view = addView(values.data(), values.size() * sizeof(float), target);
    return addAccessor(view, kFloat, values.size() / std::size_t(perElement), type, lo, hi);
}

std::string GlbBuilder::finish() {
    while (bin_.size() % 4) bin_.push_back('\0');
    if (!bin_.empty()) doc_["buffers"] = nlohmann::json::array({{{"byteLength", bin_.size()}}});
    if (doc_["bufferViews"].empty()) doc_.erase("bufferViews");
    if (doc_["accessors"].empty()) doc_.erase("accessors");
    std::string text = doc_.dump();
    while (text.size() % 4) text.push_back(' ');
    std::string out;
    const std::size_t total = 12 + 8 + text.size() + (bin_.empty() ? 0 : 8 + bin_.size());
    out.reserve(total);
    out += "glTF";
    put32(out, 2);
    put32(out, std::uint32_t(total));
    put32(out, std::uint32_t(text.size()));
    out += "JSON";
    out += text;
    if (!bin_.empty()) {
        put32(out, std::uint32_t(bin_.size()));
        out.append("BIN\0", 4);
        out += bin_;
    }
    return out;
}

}  // namespace protoplan::app
