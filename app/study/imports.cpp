#include "study/imports.h"

#include "study/limits.h"

#include "protoplan/mesh.h"

#include <algorithm>
#include <cstdio>
#include <filesystem>

namespace protoplan::app {
namespace {

using sdk::param;
using sdk::ParamType;
namespace fs = std::filesystem;

std::string shortNumber(double x) {
    char b[32];
    std::snprintf(b, sizeof b, "%.4g", x);
    return b;
}

}  // namespace

std::shared_ptr<const sdk::Mesh> StudyImports::importMesh(const nlohmann::json& j, const std::string& ptr, const std::string& owner,
                                                          std::string& file) {
    sdk::ImportRequest req;
    if (j.is_string()) {
        file = j.get<std::string>();
    } else if (j.is_object()) {
        const std::vector<sdk::ParamSpec> specs = {
            param("file", ParamType::String, "mesh file, relative to the study"),
            param("scale", ParamType::Double, "file units to metres (0.001 for mm)").withDefault(1.0).range(kMinMeshScale, kMaxMeshScale),
            param("up_axis", ParamType::Enum, "axis that points up in the file").withDefault("z").oneOf({"z", "y"})};
        const int before = diag_.errorCount();
        sdk::ParamValues v = sdk::resolveParams(specs, j, ptr, {}, nullptr, owner + " mesh", diag_);
        if (diag_.errorCount() != before) return nullptr;
        file = v.getString("file");
        req.scale = v.getDouble("scale");
        req.upAxis = v.getString("up_axis") == "y" ? sdk::UpAxis::Y : sdk::UpAxis::Z;
    } else {
        diag_.error(ptr, owner + ": \"mesh\" must be a file name or {\"file\", \"scale\", \"up_axis\"}, got " +
                             std::string(j.type_name()));
        return nullptr;
    }
    fs::path p(file);
    if (p.is_relative()) p = fs::path(doc_.dir) / p;
    p = p.lexically_normal();
    req.file = p;
    req.searchRoots = {fs::path(doc_.dir)};
    const std::string key = p.string() + "|" + std::to_string(req.scale) + "|" + (req.upAxis == sdk::UpAxis::Y ? "y" : "z");
    if (auto it = meshes_.find(key); it != meshes_.end()) return it->second;
    std::error_code ec;
    if (const auto bytes = fs::file_size(p, ec); !ec && bytes > kMaxMeshFileBytes) {
        diag_.error(ptr, owner + ": mesh file \"" + file + "\" is " + std::to_string(bytes) + " bytes; mesh files of at most " +
                             std::to_string(kMaxMeshFileBytes >> 20) + " MiB are read");
        return nullptr;
    }
    std::string importer;
    std::vector<std::string> tried;
    sdk::ImportResult r = importAny(req, importer, tried, {});
    if (r.status == sdk::ImportStatus::NotFound) {
        diag_.error(ptr, owner + ": mesh file \"" + file + "\" does not exist (looked for " + p.string() + ")");
        return nullptr;
    }
    if (r.status == sdk::ImportStatus::NotHandled) {
        diag_.error(ptr, owner + ": no importer reads \"" + file + "\"; importers: " + sdk::joinNames(tried));
        return nullptr;
    }
    if (r.status != sdk::ImportStatus::Loaded) {
        reportImport(r.diagnostics, ptr, owner, file, importer, "mesh");
        if (!r.diagnostics.hasErrors())
            diag_.error(ptr, owner + ": mesh file \"" + file + "\" could not be imported by " + importer);
        return nullptr;
    }
    reportImport(r.diagnostics, ptr, owner, file, importer, "mesh");  // its warnings
    sdk::Mesh merged;
    for (const auto& b : r.scene.bodies) sdk::append(merged, sdk::transformed(b.mesh, b.pose));
    auto m = std::make_shared<const sdk::Mesh>(std::move(merged));
    meshes_[key] = m;
    return m;
}

sdk::ImportResult StudyImports::importAny(sdk::ImportRequest req, std::string& importerName, std::vector<std::string>& tried,
                                          const std::string& capability) {
    req.importNested = [this](const sdk::ImportRequest& nested) {
        // A budget for the whole study: includes that fan out (an SDF world of models that
        // include two models each, 24 deep) stop here rather than after hours.
        if (++imports_ > kMaxImports) {
            sdk::ImportResult refused;
            refused.status = sdk::ImportStatus::Error;
            refused.diagnostics.error("", "more than " + std::to_string(kMaxImports) + " nested imports in one study (includes that "
                                          "fan out?); refused at " + nested.file.string());
            return refused;
        }
        std::string name;
        std::vector<std::string> t;
        return importAny(nested, name, t, {});
    };
    {
        std::error_code ec;
        const std::string f = fs::absolute(req.file, ec).lexically_normal().string();
        if (std::find(files_.begin(), files_.end(), f) == files_.end()) files_.push_back(f);
    }
    for (const ProviderEntry* e : registry_.all(sdk::ProviderKind::Importer)) {
        auto* provider = dynamic_cast<const sdk::ImporterProvider*>(e->provider);
        if (!provider) continue;
        const auto caps = e->provider->info().capabilities;
        if (!capability.empty() && std::find(caps.begin(), caps.end(), capability) == caps.end()) continue;
        const auto configured = parameters.find(e->name);
        auto importer = provider->create(configured != parameters.end() ? configured->second : sdk::ParamValues());
        tried.push_back(e->name);
        if (!importer->canImport(req)) continue;
        sdk::ImportResult r = importer->import(req);
        if (r.status == sdk::ImportStatus::NotHandled) continue;
        importerName = e->name;
        if (r.status == sdk::ImportStatus::Loaded) checkImported(r, req);
        return r;
    }
    sdk::ImportResult none;
    std::error_code ec;
    if (!fs::exists(req.file, ec)) none.status = sdk::ImportStatus::NotFound;
    return none;
}

// What an importer returned, against the limits: triangles per mesh, finite vertices within
// kMaxMeshExtent, every index in range. A result past them becomes an error of that import.
void StudyImports::checkImported(sdk::ImportResult& r, const sdk::ImportRequest& req) const {
    auto refuse = [&](const std::string& why) {
        r.status = sdk::ImportStatus::Error;
        r.diagnostics.error("", why);
    };
    for (const auto& b : r.scene.bodies) {
        const std::string what = "\"" + req.file.filename().string() + "\"" + (b.name.empty() ? "" : " (body \"" + b.name + "\")");
        if (b.mesh.triangles.size() > kMaxMeshTriangles)
            return refuse(what + " has " + std::to_string(b.mesh.triangles.size()) + " triangles; a mesh has at most " +
                          std::to_string(kMaxMeshTriangles) + " (simplify it, or use a collision proxy)");
        for (std::size_t k = 0; k < b.mesh.vertices.size(); ++k) {
            const auto& v = b.mesh.vertices[k];
            if (!v.allFinite()) return refuse(what + ": vertex " + std::to_string(k) + " is not a finite number");
            if (v.cwiseAbs().maxCoeff() > kMaxMeshExtent)
                return refuse(what + ": vertex " + std::to_string(k) + " lies " + shortNumber(v.cwiseAbs().maxCoeff()) +
                              " m from the origin; meshes must lie within 1e5 m (check the scale and units)");
        }
        for (const auto& t : b.mesh.triangles)
            for (int k = 0; k < 3; ++k)
                if (t[k] < 0 || std::size_t(t[k]) >= b.mesh.vertices.size())
                    return refuse(what + ": a triangle refers to vertex " + std::to_string(t[k]) + " of " +
                                  std::to_string(b.mesh.vertices.size()));
        if (!b.pose.position.allFinite() || b.pose.position.cwiseAbs().maxCoeff() > kMaxMeshExtent)
            return refuse(what + ": placed " + shortNumber(b.pose.position.cwiseAbs().maxCoeff()) +
                          " m from the origin; at most 1e5 m");
    }
}

void StudyImports::reportImport(const sdk::Diagnostics& diagnostics, const std::string& ptr, const std::string& owner,
                                const std::string& file, const std::string& importer, const std::string& what) {
    for (auto d : diagnostics.items()) {
        if (d.file.empty()) {
            d.pointer = ptr;
            d.message = owner + ": " + d.message + " (file \"" + file + "\", importer " + importer + ")";
        } else {
            d.message = owner + " " + what + " (importer " + importer + "): " + d.message;
        }
        diag_.add(std::move(d));
    }
}


sdk::ImportResult StudyImports::importDescription(const sdk::ImportRequest& request, const std::string& capability,
                                                  std::string& importer, std::vector<std::string>& tried) {
    return importAny(request, importer, tried, capability);
}

}  // namespace protoplan::app
