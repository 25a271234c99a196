#pragma once

#include "constant_force.h"
#include "protoplan/qt_plugin.h"

#include <QObject>

namespace example {

class Factory : public QObject, public protoplan::sdk::PluginFactory {
    Q_OBJECT
    Q_PLUGIN_METADATA(IID PROTOPLAN_PLUGIN_IID FILE "protoplan_plugin_metadata.json")
    Q_INTERFACES(protoplan::sdk::PluginFactory)
public:
    protoplan::sdk::BuildInfo buildInfo() const override { return PROTOPLAN_THIS_BUILD; }
    std::vector<std::unique_ptr<protoplan::sdk::Provider>> createProviders() const override {
        return protoplan::sdk::makeProviders<ConstantForceProvider>();
    }
};

}  // namespace example
