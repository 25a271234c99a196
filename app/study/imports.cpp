#include "study/imports.h"

#include "protoplan/mesh.h"

#include <algorithm>
#include <filesystem>

namespace protoplan::app {
namespace {

using sdk::param;
using sdk::ParamType;
namespace fs = std::filesystem;

}  // namespace

std::shared_ptr<const sdk::Mesh> StudyImports::importMesh(const nlohmann::json& j, const std::string& ptr, const std::string& owner,
                                                          std::string& file) {
    sdk::ImportRequest req;
    if (j.is_string()) {
        file = j.get<std::string>();
    } else if (j.is_object()) {
        const std::vector<sdk::ParamSpec> specs = {
            param("file", ParamType::String, "mesh file, relative to the study"),
            param("scale", ParamType::Double, "file units to metres (0.001 for mm)").withDefault(1.0).above(0),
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
        std::string name;
        std::vector<std::string> t;
        return importAny(nested, name, t, {});
    };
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
        return r;
    }
    sdk::ImportResult none;
    std::error_code ec;
    if (!fs::exists(req.file, ec)) none.status = sdk::ImportStatus::NotFound;
    return none;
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
