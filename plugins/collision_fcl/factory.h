#pragma once

#include "fcl_provider.h"
#include "protoplan/qt_plugin.h"

#include <QObject>

namespace protoplan::plugins::collision_fcl {

class Factory : public QObject, public sdk::PluginFactory {
    Q_OBJECT
    Q_PLUGIN_METADATA(IID PROTOPLAN_PLUGIN_IID FILE "protoplan_plugin_metadata.json")
    Q_INTERFACES(protoplan::sdk::PluginFactory)
public:
    sdk::BuildInfo buildInfo() const override { return PROTOPLAN_THIS_BUILD; }
    std::vector<std::unique_ptr<sdk::Provider>> createProviders() const override {
        return sdk::makeProviders<FclCollisionProvider>();
    }
};

}  // namespace protoplan::plugins::collision_fcl
