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
/// A library that fails a check is rejected with the reason (`protoplan plugins` lists them),
/// never loaded half-way. See docs/stability.md.

#include "protoplan/params.h"
#include "protoplan/version.h"

#include <memory>
#include <string>
#include <vector>

namespace protoplan::sdk {

/// The plugin kinds: the six of SDK 1 and, since SDK 3.0, robot builders (robot kinds). Each
/// has its header (importer.h, collision.h, dynamics.h, solver.h, constraint.h, sampler.h,
/// robot_builder.h) with the provider base class of that kind.
enum class ProviderKind { Importer, Collision, Dynamics, Solver, Constraint, Sampler, RobotBuilder };

/// "importer", "collision", "dynamics", "solver", "constraint", "sampler", "robot": the names
/// used in metadata (protoplan_add_plugin's PROVIDERS kind:name), messages and
/// `protoplan plugins`; "?" for a value outside the enum.
const char* kindName(ProviderKind kind);
/// Inverse of kindName(); false for an unknown name (`kind` is then left unchanged).
bool kindFromName(const std::string& name, ProviderKind& kind);

/// What a provider declares about itself. Returned by value, computed without side effects;
/// the host calls info() when it loads the library and again whenever it needs the name or the
/// capabilities, so it must return the same every time.
struct ProviderInfo {
    /// lower_snake_case, unique within its kind (a second library with the same kind and name
    /// is rejected); how a study names the provider.
    std::string name;
    /// Semantic version of the implementation: must equal the library version in the metadata
    /// (use PROTOPLAN_PLUGIN_VERSION), or the library is rejected.
    std::string version;
    std::string summary;                ///< one line: what it does (`protoplan plugins`)
    /// What a study may set: the host checks the study's entry against it (resolveParams())
    /// before the provider sees it. A robot builder documents its entries' keys here and
    /// checks them itself (robot_builder.h).
    std::vector<ParamSpec> parameters;
    /// Free-form flags, e.g. "exact", "distance", shown by `protoplan plugins`. The host reads
    /// them only for importers ("robot", "scene": which importers a description is offered to);
    /// a collision backend's capabilities that the run relies on are CollisionCapabilities.
    std::vector<std::string> capabilities;
};

/// Base of every provider. Providers are created once per process by the factory and live
/// until the host exits (the host destroys them before it lets go of their library); their
/// const methods are thread-safe. Each kind's provider class (ImporterProvider,
/// CollisionProvider, ...) implements kind() and adds the create function of that kind.
class Provider {
public:
    virtual ~Provider();
    /// The kind, fixed by the kind's provider class (final there).
    virtual ProviderKind kind() const = 0;
    /// The provider's declaration: name, version, summary, parameters, capabilities.
    virtual ProviderInfo info() const = 0;
};

/// What a library was compiled against. Filled in by PROTOPLAN_THIS_BUILD, which expands in
/// the plugin's own translation unit, so the values are the plugin's, not the host's. The host
/// compares every field with the library's metadata before it creates any provider. The
/// strings are literals (static storage).
struct BuildInfo {
    int sdkMajor = 0;                 ///< PROTOPLAN_SDK_VERSION_MAJOR the library was built with
    int sdkMinor = 0;                 ///< PROTOPLAN_SDK_VERSION_MINOR the library was built with
    const char* abiTag = "";          ///< PROTOPLAN_ABI_TAG of the library's compiler flags
    const char* libraryVersion = "";  ///< PROTOPLAN_PLUGIN_VERSION
};

/// The one object a plugin library exports. Implementations are the thin Qt factory class
/// of each plugin (see protoplan/qt_plugin.h); they do no work at load time.
class PluginFactory {
public:
    virtual ~PluginFactory();
    /// The SDK version and ABI tag this library was compiled with (use PROTOPLAN_THIS_BUILD).
    /// Called by the host right after loading, before createProviders().
    virtual BuildInfo buildInfo() const = 0;
    /// Creates the library's providers (ownership passes to the host). Called once, after the
    /// metadata and buildInfo() checks passed; an exception thrown here rejects the library
    /// with its message.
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
/// The library version, set by protoplan_add_plugin() for plugin targets (its VERSION, default
/// the project's version); elsewhere (the host, tests) the program version.
#define PROTOPLAN_PLUGIN_VERSION PROTOPLAN_PROGRAM_VERSION_STRING
#endif

/// BuildInfo of the translation unit that expands it. Use it in PluginFactory::buildInfo().
#define PROTOPLAN_THIS_BUILD                                                               \
    ::protoplan::sdk::BuildInfo {                                                          \
        PROTOPLAN_SDK_VERSION_MAJOR, PROTOPLAN_SDK_VERSION_MINOR, PROTOPLAN_ABI_TAG,       \
            PROTOPLAN_PLUGIN_VERSION                                                       \
    }
