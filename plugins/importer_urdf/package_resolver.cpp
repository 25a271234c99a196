#include "package_resolver.h"

namespace protoplan::plugins::importer_urdf {

namespace fs = std::filesystem;

Resolved resolveUri(const std::string& uri, const fs::path& urdfDir, const std::vector<fs::path>& roots) {
    Resolved r;
    auto tryPath = [&](const fs::path& p) {
        r.tried.push_back(p.lexically_normal());
        std::error_code ec;
        if (!r.path && fs::is_regular_file(p, ec)) r.path = p.lexically_normal();
        return bool(r.path);
    };
    const std::string pkg = "package://", file = "file://";
    if (uri.rfind(pkg, 0) == 0) {
        const fs::path rest = fs::path(uri.substr(pkg.size()));
        std::vector<fs::path> parts(rest.begin(), rest.end());
        for (const auto& root : roots)
            for (std::size_t k = 0; k < parts.size(); ++k) {
                fs::path tail;
                for (std::size_t i = k; i < parts.size(); ++i) tail /= parts[i];
                if (tryPath(root / tail)) return r;
            }
        return r;
    }
    if (uri.rfind(file, 0) == 0) {
        tryPath(fs::path(uri.substr(file.size())));
        return r;
    }
    const fs::path p(uri);
    if (p.is_absolute()) {
        tryPath(p);
        return r;
    }
    if (tryPath(urdfDir / p)) return r;
    for (const auto& root : roots)
        if (tryPath(root / p)) return r;
    return r;
}

}  // namespace protoplan::plugins::importer_urdf
