#pragma once

// Plugin discovery and checks. Libraries are found in the build's plugin folder, then the
// directories of PROTOPLAN_PLUGIN_PATH, then --plugin-dir; each is checked as
// docs/architecture.md describes (metadata before any code runs, then the compiled-in
// values after instantiation) and either contributes its providers or is recorded as a
// rejection with a one-line reason. Plugins are never unloaded.

#include "protoplan/plugin.h"

#include <memory>
#include <string>
#include <vector>

namespace protoplan::app {

struct ProviderEntry {
    sdk::ProviderKind kind;
    std::string name;
    std::string version;
    std::string library;  ///< absolute path of the library
    const sdk::Provider* provider = nullptr;
    sdk::ProviderInfo info;
};

struct Rejection {
    std::string path;
    std::string reason;
};

class PluginRegistry {
public:
    PluginRegistry();
    ~PluginRegistry();
    PluginRegistry(const PluginRegistry&) = delete;
    PluginRegistry& operator=(const PluginRegistry&) = delete;

    /// The search path: the plugin folder beside the executable, PROTOPLAN_PLUGIN_PATH
    /// (':'-separated), then `extraDirs` (from --plugin-dir), without duplicates.
    static std::vector<std::string> searchPath(const std::vector<std::string>& extraDirs);

    /// Loads every *.so of each directory (sorted by name).
    void loadDirectories(const std::vector<std::string>& dirs);
    /// Checks and loads one library; returns whether it was accepted.
    bool loadLibrary(const std::string& path);

    const std::vector<ProviderEntry>& providers() const { return providers_; }
    const std::vector<Rejection>& rejections() const { return rejections_; }
    const std::vector<std::string>& searchedDirectories() const { return searched_; }

    const ProviderEntry* find(sdk::ProviderKind kind, const std::string& name) const;
    /// Provider names of one kind, sorted.
    std::vector<std::string> names(sdk::ProviderKind kind) const;
    /// All providers of one kind, in load order.
    std::vector<const ProviderEntry*> all(sdk::ProviderKind kind) const;

    template <class T>
    const T* get(sdk::ProviderKind kind, const std::string& name) const {
        const ProviderEntry* e = find(kind, name);
        return e ? dynamic_cast<const T*>(e->provider) : nullptr;
    }

private:
    void reject(const std::string& path, const std::string& reason);
    struct Loaded;
    std::vector<std::unique_ptr<Loaded>> loaded_;
    std::vector<ProviderEntry> providers_;
    std::vector<Rejection> rejections_;
    std::vector<std::string> searched_;
};

}  // namespace protoplan::app
