// Screw motions (issue 17): ISO threads from the procedural importer are closed and meet in phase
// with their play; the `screw` sampler lays a helical path of poses that `pose_following` follows
// turn after turn; and the exemption of an interference fit holds the pair to "may separate,
// never deepen": a nut pulled straight off its threads deepens into them and does not verify,
// the same nut unscrewed does.

#include "run_study.h"
#include "study/study_loader.h"
#include "verify/verifier.h"

#include "protoplan/mesh.h"

#include <gtest/gtest.h>
#include <nlohmann/json.hpp>

#include <cmath>
#include <filesystem>
#include <fstream>

namespace {

using namespace protoplan;

class Screw : public testing_support::StudyTest {
protected:
    Screw() : StudyTest("screw") {}

    // An M8 x 1.25 pair: a bolt of 6 pitches, a nut of 2 at 4 pitches up (in phase), with `play`.
    void threads(double play) {
        const std::string common = R"("diameter": 0.008, "pitch": 0.00125, "segments": 24, "play": )" + std::to_string(play);
        std::ofstream(dir_ / "bolt.shape.json") << R"({"protoplan_shape": 1, "parts": [{"threaded_rod": {)" << common
                                                 << R"(, "length": 0.0075}}]})";
        std::ofstream(dir_ / "nut.shape.json") << R"({"protoplan_shape": 1, "parts": [{"threaded_nut": {)" << common
                                                << R"(, "length": 0.0025, "outer_radius": 0.0065}}]})";
    }

    nlohmann::json study(const nlohmann::json& sampler, const nlohmann::json& follow, const nlohmann::json& scene = {}) {
        nlohmann::json j = {
            {"protoplan", 1},
            {"name", "screw"},
            {"scene",
             {{"obstacles", {{{"name", "bolt"}, {"mesh", "bolt.shape.json"}}}},
              {"robots",
               {{{"name", "nut"},
                 {"mesh", "nut.shape.json"},
                 {"density", 7850},
                 {"start", {{"position", {0, 0, 0.005}}}},
                 {"goal", {{"position", {0, 0, 0.0115}}, {"tolerance", 0.0005}}}}}}}},
            {"constraints", {{{"type", "non_penetration"}}, follow}},
            {"components", {{"dynamics", {{"name", "rigid"}, {"linear_damping", 1}, {"angular_damping", 1}}},
                            {"collision", "fcl"}, {"solver", "gauss_seidel"}, {"sampler", sampler}}},
            {"simulation", {{"time_step", 0.002}, {"max_steps", 3000}, {"milestone_tolerance", 0.0005}}},
            {"outputs", {{"clearance_every", 0}}}};
        for (auto& [k, v] : scene.items()) j["scene"][k] = v;
        return j;
    }

    app::LoadedStudy load(const nlohmann::json& j) {
        std::ofstream(dir_ / "study.json") << j.dump(2);
        auto s = app::loadStudy((dir_ / "study.json").string(), *registry_);
        EXPECT_TRUE(s.ok()) << s.diagnostics.format();
        return s;
    }

    static nlohmann::json screwSampler(double turns) {
        return {{"name", "screw"}, {"axis", {0, 0, 1}}, {"point", {0, 0, 0}}, {"pitch", 0.00125}, {"turns", turns}, {"step_deg", 10}};
    }
    static nlohmann::json poseFollowing() {
        return {{"type", "pose_following"}, {"robot", "nut"}, {"speed", 0.02}, {"angular_speed", 6}, {"gain", 20},
                {"max_acceleration", 2}, {"max_angular_acceleration", 200}};
    }
};

// The pair is closed, and at the authored pose (a whole number of pitches up) apart by about the
// play: half of it along the flanks' normals (60 degree flanks: play / 2 radially per part ...
// times cos 60), never touching.
TEST_F(Screw, ThreadsAreClosedAndMeetInPhaseWithTheirPlay) {
    threads(1e-4);
    auto s = load(study(screwSampler(2.2), poseFollowing()));
    ASSERT_TRUE(s.ok());
    const auto& m = *s.model;
    for (const auto& b : m.bodies) EXPECT_TRUE(sdk::isClosed(*b.mesh)) << b.name << ": " << sdk::surfaceReport(*b.mesh).describe();
    sdk::Diagnostics diag;
    auto c = app::createComponents(m, *registry_, diag);
    ASSERT_TRUE(c) << diag.format();
    c->collision->update(m.initialPoses());
    sdk::CollisionResult res;
    c->collision->collide({{}, false}, res);
    EXPECT_FALSE(res.colliding());
    sdk::DistanceResult d;
    c->collision->distance({}, d);
    ASSERT_EQ(d.pairs.size(), 1u);
    // Flanks: play cos(60) = 50 um apart; faceting (24 meridians) may bring them a little closer.
    EXPECT_GT(d.pairs[0].distance, 0.3e-4);
    EXPECT_LT(d.pairs[0].distance, 0.55e-4);
}

// The screw path: milestones every 10 degrees for 2.2 turns, advancing one pitch per turn, then
// the goal; the nut follows it off the bolt and the path verifies — no exemption needed.
TEST_F(Screw, ANutIsUnscrewedAlongAHelicalPathOfPoses) {
    threads(1e-4);
    const auto s = load(study(screwSampler(2.2), poseFollowing()));
    ASSERT_TRUE(s.ok());
    const app::RunResult r = testing_support::runStudy(s, *registry_);
    EXPECT_EQ(r.status, "reached_goal") << r.reason;
    ASSERT_FALSE(r.trajectory.guides.empty());
    EXPECT_EQ(r.trajectory.guides[0].size(), std::size_t(std::ceil(2.2 * 36 - 1e-9)) + 1);
    ASSERT_TRUE(r.verification);
    EXPECT_TRUE(r.verification->valid());
    // It turned: the nut's orientation wound about z more than two turns on the way (summed).
    double wound = 0;
    for (std::size_t i = 1; i < r.trajectory.states.size(); ++i) {
        const sdk::Quat d = r.trajectory.states[i].poses[0].orientation * r.trajectory.states[i - 1].poses[0].orientation.conjugate();
        const Eigen::AngleAxisd aa(d);
        wound += aa.angle() * aa.axis().z();
    }
    EXPECT_GT(wound, 2 * 2 * M_PI);
}

// An interference fit (the nut authored 20 um into its bolt's threads) under the exemption: the
// nut pulled straight up deepens into the threads and does not verify; unscrewed, it does.
TEST_F(Screw, AnExemptPairMaySeparateButNeverDeepen) {
    threads(-4e-5);
    const nlohmann::json exempt = {{"allow_initial_contact", nlohmann::json::array({nlohmann::json::array({"nut", "bolt"})})},
                                   {"initial_contact_tolerance", 5e-5}};
    const nlohmann::json pull = {{"type", "goal_attraction"}, {"robot", "nut"}, {"stiffness", 200}, {"damping", 30}, {"max_acceleration", 2}};
    {
        const auto s = load(study("waypoints", pull, exempt));
        ASSERT_TRUE(s.ok());
        const app::RunResult r = testing_support::runStudy(s, *registry_);
        EXPECT_NE(r.status, "reached_goal") << r.reason;
        ASSERT_TRUE(r.verification);
        ASSERT_FALSE(r.verification->details.empty());
        EXPECT_EQ(r.verification->details.front().kind, app::Violation::Kind::Exemption) << r.verification->details.front().text;
        ASSERT_EQ(r.verification->exemptions.size(), 1u);
        EXPECT_GT(r.verification->exemptions[0].initialDepth, 0);
        EXPECT_GT(r.verification->exemptions[0].largestGrowth, 5e-5);
    }
    {
        const auto s = load(study(screwSampler(2.2), poseFollowing(), exempt));
        ASSERT_TRUE(s.ok());
        const app::RunResult r = testing_support::runStudy(s, *registry_);
        EXPECT_EQ(r.status, "reached_goal") << r.reason;
        ASSERT_TRUE(r.verification);
        ASSERT_EQ(r.verification->exemptions.size(), 1u);
        EXPECT_GE(r.verification->exemptions[0].releasedAt, 0);  // off the bolt: apart, then enforced
        EXPECT_LE(r.verification->exemptions[0].largestGrowth, 5e-5);
    }
}

}  // namespace
