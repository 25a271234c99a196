#include "constant_force.h"

namespace example {

using namespace protoplan;

void ConstantForce::computeForces(const sdk::ForceContext&, std::span<sdk::Wrench> w) {
    w[body_].force += force_;
}

sdk::ProviderInfo ConstantForceProvider::info() const {
    sdk::ProviderInfo i;
    i.name = "constant_force";
    i.version = PROTOPLAN_PLUGIN_VERSION;
    i.summary = "soft: a constant world force on a robot";
    i.parameters = {
        sdk::param("robot", sdk::ParamType::RobotName, "the robot it pushes"),
        sdk::param("force", sdk::ParamType::Vec3, "force in world coordinates").inUnit("N"),
        sdk::param("priority", sdk::ParamType::Double, "scales the force").withDefault(1.0).range(0, 1)};
    return i;
}

std::unique_ptr<sdk::Constraint> ConstantForceProvider::create(const sdk::SceneModel& model,
                                                               const sdk::ParamValues& params,
                                                               sdk::Diagnostics&) const {
    const int robot = model.findRobot(params.getString("robot"));
    return std::make_unique<ConstantForce>(model.robots[robot].referenceBody, params.getVec3("force"),
                                           params.getDouble("priority"));
}

}  // namespace example
