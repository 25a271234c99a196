#pragma once

// Where a URDF's mesh URI points: `package://PKG/a/b/c.stl` is looked for under each search
// root as ROOT/PKG/a/b/c.stl, ROOT/a/b/c.stl, ROOT/b/c.stl, ROOT/c.stl (the longest tail
// first, roots in order) — so a root may be the package's directory, its parent, or a copy of
// the mesh folder alone. `file:///abs` is that path; a plain relative name is relative to the
// URDF's directory, then to each root.

#include <filesystem>
#include <optional>
#include <string>
#include <vector>

namespace protoplan::plugins::importer_urdf {

struct Resolved {
    std::optional<std::filesystem::path> path;  ///< the existing file, when found
    std::vector<std::filesystem::path> tried;   ///< every candidate, in order
};

Resolved resolveUri(const std::string& uri, const std::filesystem::path& urdfDir,
                    const std::vector<std::filesystem::path>& roots);

}  // namespace protoplan::plugins::importer_urdf
