#pragma once

// The "chain" and "cable" robot kinds (SPEC §3, §2): equal links joined by hinges, simulated in
// reduced coordinates by the articulated (DCA) dynamics. A chain has a fixed base (or a free
// head) and may branch into a tree; a cable is led by a free head, its segments joined by
// two-DOF joints (two revolutes with a small knuckle body between). Both declare reduced
// coordinates and route metrics; the goal is a position of the tip (chain) or head (cable).

#include "protoplan/robot_builder.h"

namespace protoplan::plugins::robot_chain {

class ChainRobotBuilder final : public sdk::RobotBuilderProvider {
public:
    sdk::ProviderInfo info() const override;

protected:
    std::optional<sdk::RobotBuild> doBuild(const sdk::RobotBuildRequest& request) const override;
};

class CableRobotBuilder final : public sdk::RobotBuilderProvider {
public:
    sdk::ProviderInfo info() const override;

protected:
    std::optional<sdk::RobotBuild> doBuild(const sdk::RobotBuildRequest& request) const override;
};

}  // namespace protoplan::plugins::robot_chain
