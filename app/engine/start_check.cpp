#include "engine/start_check.h"

#include <algorithm>
#include <map>

namespace protoplan::app {

bool checkStart(const sdk::SceneModel& model, sdk::CollisionWorld& world, const sdk::RunState& state, sdk::Diagnostics& diag,
                std::vector<std::string>& log) {
    const int before = diag.errorCount();
    world.update(state.poses());
    sdk::CollisionRequest req;
    req.computeContacts = false;
    sdk::CollisionResult res;
    world.collide(req, res);
    for (const auto& [a, b] : model.initialContactPairs) {
        const bool touching = std::find(res.collidingPairs.begin(), res.collidingPairs.end(), std::pair{a, b}) != res.collidingPairs.end();
        log.push_back("engine: \"" + model.bodies[a].name + "\" and \"" + model.bodies[b].name + "\" " +
                      (touching ? "start in contact (allowed until they separate)" : "start apart; their contact allowance is not needed"));
    }
    // One error per robot and obstacle, naming the robot's bodies in collision (a chain's links).
    std::map<std::pair<int, int>, std::vector<int>> starts;
    for (const auto& [a, b] : res.collidingPairs) {
        if (std::find(model.initialContactPairs.begin(), model.initialContactPairs.end(), std::pair{a, b}) !=
            model.initialContactPairs.end())
            continue;
        const int robotBody = model.bodies[a].role == sdk::BodyRole::Robot ? a : b;
        const int other = robotBody == a ? b : a;
        starts[{model.bodies[robotBody].robot, other}].push_back(robotBody);
    }
    for (auto& [key, bodies] : starts) {
        const auto [r, other] = key;
        std::sort(bodies.begin(), bodies.end());
        std::string which;
        if (model.robots[r].bodies.size() > 1) {
            which = bodies.size() > 1 ? " (bodies " : " (body ";
            for (std::size_t i = 0; i < bodies.size() && i < 5; ++i) which += (i ? ", \"" : "\"") + model.bodies[bodies[i]].name + "\"";
            if (bodies.size() > 5) which += " and " + std::to_string(bodies.size() - 5) + " more";
            which += ")";
        }
        diag.error("/scene/robots/" + std::to_string(r) + "/start",
                   "robot \"" + model.robots[r].name + "\" starts in collision with \"" + model.bodies[other].name + "\"" +
                       which + "; move its start pose, or list the pair in "
                       "/scene/allow_initial_contact (may touch until they separate) or /scene/allow_contact");
    }
    return diag.errorCount() == before;
}

}  // namespace protoplan::app
