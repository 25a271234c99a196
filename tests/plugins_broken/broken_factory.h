#pragma once

#include "broken_provider.h"
#include "protoplan/qt_plugin.h"

#include <QObject>

#ifndef BROKEN_IID
#define BROKEN_IID PROTOPLAN_PLUGIN_IID
#endif

namespace protoplan::tests::broken {

class Factory : public QObject, public sdk::PluginFactory {
    Q_OBJECT
    Q_PLUGIN_METADATA(IID BROKEN_IID FILE "protoplan_plugin_metadata.json")
    Q_INTERFACES(protoplan::sdk::PluginFactory)
public:
    sdk::BuildInfo buildInfo() const override { return PROTOPLAN_THIS_BUILD; }
    std::vector<std::unique_ptr<sdk::Provider>> createProviders() const override {
        return sdk::makeProviders<BrokenSamplerProvider>();
    }
};

}  // namespace protoplan::tests::broken
