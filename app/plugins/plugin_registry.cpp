#include "plugins/plugin_registry.h"

#include <QCoreApplication>
#include <QDir>
#include <QFileInfo>
#include <QJsonArray>
#include <QJsonObject>
#include <QPluginLoader>

#include <algorithm>
#include <cerrno>
#include <cstring>
#include <dirent.h>
#include <sys/stat.h>
#include <unistd.h>
#include <set>
#include <tuple>

#include "protoplan/qt_plugin.h"

namespace protoplan::app {

struct PluginRegistry::Loaded {
    std::unique_ptr<QPluginLoader> loader;
    std::vector<std::unique_ptr<sdk::Provider>> providers;
};

PluginRegistry::PluginRegistry() = default;

// Providers are destroyed before the registry lets go of the loaders; libraries stay mapped
// (QPluginLoader never unloads here), so no code is unmapped while objects still exist.
PluginRegistry::~PluginRegistry() {
    for (auto& l : loaded_) l->providers.clear();
}

std::vector<std::string> PluginRegistry::searchPath(const std::vector<std::string>& extraDirs) {
    std::vector<std::string> dirs;
    auto add = [&](const QString& d) {
        if (d.isEmpty()) return;
        const std::string abs = QDir(d).absolutePath().toStdString();
        if (std::find(dirs.begin(), dirs.end(), abs) == dirs.end()) dirs.push_back(abs);
    };
    if (QCoreApplication::instance())
        add(QCoreApplication::applicationDirPath() + "/../lib/protoplan/plugins");
    const QString env = qEnvironmentVariable("PROTOPLAN_PLUGIN_PATH");
    for (const QString& d : env.split(':', Qt::SkipEmptyParts)) add(d);
    for (const auto& d : extraDirs) add(QString::fromStdString(d));
    return dirs;
}

namespace {

// Why a directory entry named *.so cannot be a plugin library, before anything opens it: ""
// when it is a readable regular file (or a link to one).
std::string unusable(const std::string& path) {
    struct stat link {};
    if (::lstat(path.c_str(), &link) != 0) return std::string("cannot be examined: ") + std::strerror(errno);
    struct stat st {};
    if (::stat(path.c_str(), &st) != 0) {
        if (S_ISLNK(link.st_mode) && errno == ENOENT) return "a dangling symbolic link (its target does not exist)";
        if (errno == ELOOP) return "a loop of symbolic links";
        return std::string("cannot be examined: ") + std::strerror(errno);
    }
    if (!S_ISREG(st.st_mode))
        return std::string("not a regular file (") +
               (S_ISDIR(st.st_mode) ? "a directory" : S_ISFIFO(st.st_mode) ? "a FIFO" : S_ISSOCK(st.st_mode) ? "a socket"
                : S_ISCHR(st.st_mode) || S_ISBLK(st.st_mode) ? "a device" : "not a file") + ")";
    if (::access(path.c_str(), R_OK) != 0) return std::string("cannot be read: ") + std::strerror(errno);
    return {};
}

}  // namespace

void PluginRegistry::loadDirectories(const std::vector<std::string>& dirs) {
    for (const auto& d : dirs) {
        searched_.push_back(d);
        DIR* dir = ::opendir(d.c_str());
        if (!dir) continue;  // a folder of the search path that does not exist is no error
        std::vector<std::string> names;
        while (const dirent* e = ::readdir(dir)) {
            const std::string n = e->d_name;
            if (n.size() > 3 && n.compare(n.size() - 3, 3, ".so") == 0) names.push_back(n);
        }
        ::closedir(dir);
        std::sort(names.begin(), names.end());
        for (const auto& n : names) {
            const std::string path = QDir(QString::fromStdString(d)).absoluteFilePath(QString::fromStdString(n)).toStdString();
            loadLibrary(path);  // every entry is accounted for: loaded, or a rejection with its reason
        }
    }
}

void PluginRegistry::reject(const std::string& path, const std::string& reason) {
    rejections_.push_back({path, reason});
}

namespace {

std::string providerKey(const std::string& kind, const std::string& name, const std::string& version) {
    return kind + ":" + name + "@" + version;
}

std::string joinSet(const std::set<std::string>& s) {
    std::string out;
    for (const auto& x : s) out += (out.empty() ? "" : ", ") + x;
    return out.empty() ? "(none)" : out;
}

}  // namespace

bool PluginRegistry::loadLibrary(const std::string& pathIn) {
    const QString path = QFileInfo(QString::fromStdString(pathIn)).absoluteFilePath();
    const std::string p = path.toStdString();
    // A FIFO would block the reader, an unreadable file would pass for "not a Qt plugin".
    if (const std::string why = unusable(p); !why.empty()) {
        reject(p, "skipped: " + why);
        return false;
    }
    auto loader = std::make_unique<QPluginLoader>(path);
    // Bind every symbol at load time: a plugin with an undefined symbol fails here, not later.
    loader->setLoadHints(QLibrary::ResolveAllSymbolsHint);

    // 1. Metadata, read from the file without running plugin code.
    const QJsonObject meta = loader->metaData();
    if (meta.isEmpty()) {
        reject(p, "not a Qt plugin (the library has no Qt plugin metadata)");
        return false;
    }
    const std::string iid = meta.value("IID").toString().toStdString();
    if (iid != PROTOPLAN_PLUGIN_IID) {
        reject(p, "plugin IID is \"" + iid + "\", expected \"" PROTOPLAN_PLUGIN_IID "\"");
        return false;
    }
    const QJsonObject pm = meta.value("MetaData").toObject().value("protoplan").toObject();
    if (pm.isEmpty()) {
        reject(p, "plugin metadata has no \"protoplan\" section (was it built with protoplan_add_plugin()?)");
        return false;
    }
    const int major = pm.value("sdk").toObject().value("major").toInt(-1);
    const int minor = pm.value("sdk").toObject().value("minor").toInt(-1);
    const std::string sdkText = std::to_string(major) + "." + std::to_string(minor);
    if (major != PROTOPLAN_SDK_VERSION_MAJOR) {
        reject(p, "built for SDK " + sdkText + "; this host has SDK " PROTOPLAN_SDK_VERSION_STRING
                  " (the major version must match)");
        return false;
    }
    if (minor > PROTOPLAN_SDK_VERSION_MINOR) {
        reject(p, "built for SDK " + sdkText + ", newer than this host's SDK " PROTOPLAN_SDK_VERSION_STRING
                  " (a plugin's minor version must not exceed the host's)");
        return false;
    }
    const std::string abi = pm.value("abi").toString().toStdString();
    if (abi != PROTOPLAN_ABI_TAG) {
        reject(p, "ABI tag \"" + abi + "\" differs from the host's \"" PROTOPLAN_ABI_TAG
                  "\" (same compiler, standard library, build type and Eigen alignment required)");
        return false;
    }
    const std::string libVersion =
        pm.value("library").toObject().value("version").toString().toStdString();
    std::set<std::string> declared;
    for (const auto& v : pm.value("providers").toArray()) {
        const QJsonObject o = v.toObject();
        declared.insert(providerKey(o.value("kind").toString().toStdString(),
                                    o.value("name").toString().toStdString(),
                                    o.value("version").toString().toStdString()));
    }

    // 2. Load and instantiate; only now does plugin code run.
    QObject* instance = loader->instance();
    if (!instance) {
        reject(p, "cannot load: " + loader->errorString().toStdString());
        return false;
    }
    auto* factory = qobject_cast<sdk::PluginFactory*>(instance);
    if (!factory) {
        reject(p, "the plugin object does not implement protoplan::sdk::PluginFactory");
        return false;
    }

    // 3. Compiled-in values against the metadata.
    const sdk::BuildInfo bi = factory->buildInfo();
    if (bi.sdkMajor != major || bi.sdkMinor != minor || abi != bi.abiTag ||
        libVersion != bi.libraryVersion) {
        reject(p, "compiled-in SDK " + std::to_string(bi.sdkMajor) + "." +
                      std::to_string(bi.sdkMinor) + ", ABI \"" + bi.abiTag + "\", version " +
                      bi.libraryVersion + " disagree with the metadata (SDK " + sdkText +
                      ", ABI \"" + abi + "\", version " + libVersion + ")");
        return false;
    }
    auto loaded = std::make_unique<Loaded>();
    std::vector<ProviderEntry> entries;
    try {
        loaded->providers = factory->createProviders();
        std::set<std::string> compiled;
        for (const auto& prov : loaded->providers) {
            ProviderEntry e;
            e.kind = prov->kind();
            e.info = prov->info();
            e.name = e.info.name;
            e.version = e.info.version;
            e.library = p;
            e.provider = prov.get();
            compiled.insert(providerKey(sdk::kindName(e.kind), e.name, e.version));
            entries.push_back(std::move(e));
        }
        if (compiled != declared) {
            reject(p, "metadata lists providers {" + joinSet(declared) +
                          "} but the library provides {" + joinSet(compiled) + "}");
            return false;
        }
    } catch (const std::exception& ex) {
        reject(p, std::string("creating its providers threw: ") + ex.what());
        return false;
    }

    // 4. No (kind, name) twice.
    for (const auto& e : entries)
        if (const ProviderEntry* other = find(e.kind, e.name)) {
            reject(p, std::string("provider ") + sdk::kindName(e.kind) + " \"" + e.name +
                          "\" is already provided by " + other->library);
            return false;
        }
    for (auto& e : entries) providers_.push_back(std::move(e));
    loaded->loader = std::move(loader);
    loaded_.push_back(std::move(loaded));
    return true;
}

const ProviderEntry* PluginRegistry::find(sdk::ProviderKind kind, const std::string& name) const {
    for (const auto& e : providers_)
        if (e.kind == kind && e.name == name) return &e;
    return nullptr;
}

std::vector<std::string> PluginRegistry::names(sdk::ProviderKind kind) const {
    std::vector<std::string> out;
    for (const auto& e : providers_)
        if (e.kind == kind) out.push_back(e.name);
    std::sort(out.begin(), out.end());
    return out;
}

std::vector<const ProviderEntry*> PluginRegistry::all(sdk::ProviderKind kind) const {
    std::vector<const ProviderEntry*> out;
    for (const auto& e : providers_)
        if (e.kind == kind) out.push_back(&e);
    return out;
}

}  // namespace protoplan::app
