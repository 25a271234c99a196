#pragma once

// A trivial sampler provider for the deliberately broken test plugins. Its name comes from
// BROKEN_PROVIDER_NAME so each test plugin can provide a different (or a clashing) name.

#include "protoplan/sampler.h"

#ifndef BROKEN_PROVIDER_NAME
#define BROKEN_PROVIDER_NAME "broken"
#endif

#ifdef BROKEN_UNDEFINED_SYMBOL
extern "C" void protoplan_test_symbol_that_does_not_exist();
#endif

namespace protoplan::tests::broken {

class BrokenSamplerProvider final : public sdk::SamplerProvider {
public:
    sdk::ProviderInfo info() const override {
        sdk::ProviderInfo i;
        i.name = BROKEN_PROVIDER_NAME;
        i.version = PROTOPLAN_PLUGIN_VERSION;
        i.summary = "test plugin that must be rejected";
        return i;
    }
    std::unique_ptr<sdk::Sampler> create(const sdk::SceneModel&, const sdk::ParamValues&,
                                         sdk::Diagnostics&) const override {
#ifdef BROKEN_UNDEFINED_SYMBOL
        protoplan_test_symbol_that_does_not_exist();
#endif
        return nullptr;
    }
};

}  // namespace protoplan::tests::broken
