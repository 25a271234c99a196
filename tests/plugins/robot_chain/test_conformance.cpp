// The SDK's robot-builder conformance suite on the "chain" and "cable" robot kinds: a chain of
// four links and a cable of five segments, each with a dimension out of range.
#include "chain_robot_builder.h"

#include "protoplan/testing/robot_builder_conformance.h"

namespace {

namespace rc = protoplan::plugins::robot_chain;

protoplan::testing::RobotBuilderUnderTest chain() {
    return {"chain",
            [] { return std::make_unique<rc::ChainRobotBuilder>(); },
            {{"name", "snake"},
             {"chain", {{"links", 4}, {"link_length", 0.1}, {"radius", 0.01}}},
             {"goal", {{"position", {0.5, 0, 0}}}}},
            "chain",
            {{"links", 0}, {"link_length", 0.1}, {"radius", 0.01}},
            "\"links\" must be in [1, 100000]"};
}

protoplan::testing::RobotBuilderUnderTest cable() {
    return {"cable",
            [] { return std::make_unique<rc::CableRobotBuilder>(); },
            {{"name", "cable"},
             {"cable", {{"length", 1.0}, {"segments", 5}, {"radius", 0.01}}},
             {"goal", {{"position", {1.5, 0, 0}}}}},
            "cable",
            {{"length", -1.0}, {"segments", 5}, {"radius", 0.01}},
            "\"length\" must be in (0, inf)"};
}

}  // namespace

PROTOPLAN_ROBOT_BUILDER_CONFORMANCE(Chain, chain(), cable())
