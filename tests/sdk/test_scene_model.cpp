// Joint angles and limit excess read back from body poses.
#include "protoplan/mesh.h"
#include "protoplan/scene_model.h"
#include "protoplan/testing/scene_builders.h"

#include <gtest/gtest.h>

#include <cmath>

namespace {

using namespace protoplan;

// A lid on a hinge along the world's x axis through `anchor`; the lid starts tilted by `tilt`
// about that axis, so the joint's zero is not the identity orientation.
struct Hinge {
    sdk::SceneModel model;
    sdk::Joint joint;
    sdk::Vec3 anchor{0.1, 0.2, 0.3};
    double tilt = 0.4;
    Hinge() {
        sdk::Pose start;
        start.orientation = sdk::Quat(Eigen::AngleAxisd(tilt, sdk::Vec3::UnitX()));
        start.position = anchor + start.orientation * sdk::Vec3(0, 0.1, 0);
        model.bodies.push_back(protoplan::testing::makeTestBody("lid", sdk::makeBox({0.2, 0.2, 0.01}), start, true));
        joint.type = sdk::JointType::Revolute;
        joint.child = 0;
        joint.origin.position = anchor;
        joint.axis = sdk::Vec3::UnitX();
        joint.limited = true;
        joint.lower = -0.1;
        joint.upper = 1.0;
    }
    // The lid turned by q about the hinge from its start.
    std::vector<sdk::Pose> turned(double q) const {
        const sdk::Quat r(Eigen::AngleAxisd(q, sdk::Vec3::UnitX()));
        const sdk::Pose& s = model.bodies[0].initialPose;
        sdk::Pose p;
        p.orientation = r * s.orientation;
        p.position = anchor + r * (s.position - anchor);
        return {p};
    }
};

TEST(SceneModel, JointAngleIsTheTurnAboutTheAxisSinceTheStart) {
    const Hinge h;
    for (double q : {-3.0, -1.2, -0.1, 0.0, 0.3, 1.0, 2.5, 3.1})
        EXPECT_NEAR(h.model.jointAngle(h.joint, h.turned(q)), q, 1e-12) << q;
}

TEST(SceneModel, JointLimitExcessIsTheDistanceOutsideTheLimits) {
    const Hinge h;
    EXPECT_EQ(h.model.jointLimitExcess(h.joint, h.turned(0.5)), 0.0);
    EXPECT_NEAR(h.model.jointLimitExcess(h.joint, h.turned(1.2)), 0.2, 1e-12);
    EXPECT_NEAR(h.model.jointLimitExcess(h.joint, h.turned(-0.4)), 0.3, 1e-12);
    sdk::Joint free = h.joint;
    free.limited = false;
    EXPECT_EQ(h.model.jointLimitExcess(free, h.turned(1.2)), 0.0);
    free.type = sdk::JointType::Continuous;
    free.limited = true;
    EXPECT_EQ(h.model.jointLimitExcess(free, h.turned(1.2)), 0.0);
}

}  // namespace
