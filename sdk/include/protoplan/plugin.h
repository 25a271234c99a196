#pragma once

/// @file
/// The plugin contract: a plugin library exposes one PluginFactory, which creates the
/// library's providers. A provider is one named, versioned implementation of one plugin kind
/// (the collision backend "fcl", the solver "gauss_seidel", the constraint type
/// "goal_attraction"). A study names providers by kind and name only.
///
/// Loading rules (checked by the host, in order, before a provider is used): the library is
/// a Qt plugin; its IID equals PROTOPLAN_PLUGIN_IID; its metadata's SDK major equals the
/// host's and its minor is not newer; its ABI tag equals the host's; after instantiation the
/// compiled-in BuildInfo and providers equal the metadata; no (kind, name) is taken twice.
/// See docs/stability.md.

#include "protoplan/params.h"
#include "protoplan/version.h"

#include <memory>
#include <string>
#include <vector>

namespace protoplan::sdk {

/// The plugin kinds: the six of SDK 1 and, since SDK 3.0, robot builders (robot kinds).
enum class ProviderKind { Importer, Collision, Dynamics, Solver, Constraint, Sampler, RobotBuilder };

/// "importer", "collision", "dynamics", "solver", "constraint", "sampler", "robot".
const char* kindName(ProviderKind kind);
/// Inverse of kindName(); false for an unknown name.
bool kindFromName(const std::string& name, ProviderKind& kind);

/// What a provider declares about itself. Returned by value, computed without side effects.
struct ProviderInfo {
    std::string name;                   ///< lower_snake_case, unique within its kind
    std::string version;                ///< semantic version of the implementation
    std::string summary;                ///< one line: what it does
    std::vector<ParamSpec> parameters;  ///< what a study may set
    std::vector<std::string> capabilities;  ///< free-form flags, e.g. "exact", "distance"
};

/// Base of every provider. Providers are created once per process by the factory and live
/// until the host exits; their const methods are thread-safe.
class Provider {
public:
    virtual ~Provider();
    virtual ProviderKind kind() const = 0;
    virtual ProviderInfo info() const = 0;
};

/// What a library was compiled against. Filled in by PROTOPLAN_THIS_BUILD, which expands in
/// the plugin's own translation unit, so the values are the plugin's, not the host's.
struct BuildInfo {
    int sdkMajor = 0;
    int sdkMinor = 0;
    const char* abiTag = "";
    const char* libraryVersion = "";
};

/// The one object a plugin library exports. Implementations are the thin Qt factory class
/// of each plugin (see protoplan/qt_plugin.h); they do no work at load time.
class PluginFactory {
public:
    virtual ~PluginFactory();
    /// The SDK version and ABI tag this library was compiled with (use PROTOPLAN_THIS_BUILD).
    virtual BuildInfo buildInfo() const = 0;
    /// Creates the library's providers. Called once, after the metadata checks passed.
    virtual std::vector<std::unique_ptr<Provider>> createProviders() const = 0;
};

/// Creates one default-constructed provider of each listed type, for
/// PluginFactory::createProviders(): `return sdk::makeProviders<MyCollisionProvider>();`.
template <class... Providers>
std::vector<std::unique_ptr<Provider>> makeProviders() {
    std::vector<std::unique_ptr<Provider>> out;
    (out.push_back(std::make_unique<Providers>()), ...);
    return out;
}

}  // namespace protoplan::sdk

#include "protoplan/abi.h"

#ifndef PROTOPLAN_PLUGIN_VERSION
/// The library version, set by protoplan_add_plugin() for plugin targets.
#define PROTOPLAN_PLUGIN_VERSION PROTOPLAN_PROGRAM_VERSION_STRING
#endif

/// BuildInfo of the translation unit that expands it. Use it in PluginFactory::buildInfo().
#define PROTOPLAN_THIS_BUILD                                                               \
    ::protoplan::sdk::BuildInfo {                                                          \
        PROTOPLAN_SDK_VERSION_MAJOR, PROTOPLAN_SDK_VERSION_MINOR, PROTOPLAN_ABI_TAG,       \
            PROTOPLAN_PLUGIN_VERSION                                                       \
    }
