#include "protoplan/util/graph.h"

#include <nlohmann/json.hpp>

namespace protoplan::sdk {

std::string Roadmap::serialize() const {
    nlohmann::json j;
    j["format"] = "protoplan-roadmap";
    j["version"] = 1;
    auto& nodesJ = j["nodes"] = nlohmann::json::array();
    for (const auto& p : nodes) nodesJ.push_back({p.x(), p.y(), p.z()});
    auto& edgesJ = j["edges"] = nlohmann::json::array();
    for (std::size_t a = 0; a < edges.size(); ++a)
        for (const auto& [b, len] : edges[a])
            if (int(a) < b) edgesJ.push_back({a, b});
    return j.dump() + "\n";
}

std::optional<Roadmap> Roadmap::deserialize(const std::string& text) {
    try {
        const auto j = nlohmann::json::parse(text);
        if (j.value("format", "") != "protoplan-roadmap" || j.value("version", 0) != 1) return std::nullopt;
        Roadmap m;
        for (const auto& p : j.at("nodes")) m.addNode({p.at(0).get<double>(), p.at(1).get<double>(), p.at(2).get<double>()});
        for (const auto& e : j.at("edges")) {
            const int a = e.at(0).get<int>(), b = e.at(1).get<int>();
            if (a < 0 || b < 0 || a >= int(m.nodes.size()) || b >= int(m.nodes.size()) || a == b) return std::nullopt;
            m.addEdge(a, b);
        }
        return m;
    } catch (const nlohmann::json::exception&) {
        return std::nullopt;
    }
}

}  // namespace protoplan::sdk
