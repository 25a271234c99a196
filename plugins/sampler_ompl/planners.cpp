#include "planners.h"

#include <ompl/geometric/planners/est/BiEST.h>
#include <ompl/geometric/planners/est/EST.h>
#include <ompl/geometric/planners/est/ProjEST.h>
#include <ompl/geometric/planners/fmt/BFMT.h>
#include <ompl/geometric/planners/fmt/FMT.h>
#include <ompl/geometric/planners/informedtrees/ABITstar.h>
#include <ompl/geometric/planners/informedtrees/BITstar.h>
#include <ompl/geometric/planners/kpiece/BKPIECE1.h>
#include <ompl/geometric/planners/kpiece/KPIECE1.h>
#include <ompl/geometric/planners/kpiece/LBKPIECE1.h>
#include <ompl/geometric/planners/pdst/PDST.h>
#include <ompl/geometric/planners/prm/LazyPRM.h>
#include <ompl/geometric/planners/prm/LazyPRMstar.h>
#include <ompl/geometric/planners/prm/PRM.h>
#include <ompl/geometric/planners/prm/PRMstar.h>
#include <ompl/geometric/planners/rrt/BiTRRT.h>
#include <ompl/geometric/planners/rrt/LazyRRT.h>
#include <ompl/geometric/planners/rrt/RRT.h>
#include <ompl/geometric/planners/rrt/RRTConnect.h>
#include <ompl/geometric/planners/rrt/RRTstar.h>
#include <ompl/geometric/planners/rrt/TRRT.h>
#include <ompl/geometric/planners/sbl/SBL.h>
#include <ompl/geometric/planners/stride/STRIDE.h>

#include <functional>
#include <map>
#include <stdexcept>

namespace protoplan::plugins::sampler_ompl {
namespace ob = ompl::base;
namespace og = ompl::geometric;
namespace {

// The planner with its own generator (a protected rng_, where OMPL has one) seeded. Cleared
// when it goes: OMPL 1.6's LazyPRM (and LazyPRMstar) destructor is `= default` and never frees
// the states of its roadmap (only clear() does), so each plan leaked them (found under asan);
// clear() frees what any planner holds, and the others free it again harmlessly.
template <class P>
class Seeded final : public P {
public:
    Seeded(const ob::SpaceInformationPtr& si, std::uint32_t seed) : P(si) {
        if constexpr (requires { this->rng_.setLocalSeed(seed); }) this->rng_.setLocalSeed(seed);
    }
    ~Seeded() override { this->clear(); }
};

using Factory = std::function<ob::PlannerPtr(const ob::SpaceInformationPtr&, std::uint32_t)>;

template <class P>
Factory make() {
    return [](const ob::SpaceInformationPtr& si, std::uint32_t seed) { return std::make_shared<Seeded<P>>(si, seed); };
}

const std::vector<std::pair<std::string, Factory>>& table() {
    static const std::vector<std::pair<std::string, Factory>> t = {
        {"RRTConnect", make<og::RRTConnect>()}, {"RRT", make<og::RRT>()},         {"RRTstar", make<og::RRTstar>()},
        {"LazyRRT", make<og::LazyRRT>()},       {"TRRT", make<og::TRRT>()},       {"BiTRRT", make<og::BiTRRT>()},
        {"PRM", make<og::PRM>()},               {"PRMstar", make<og::PRMstar>()}, {"LazyPRM", make<og::LazyPRM>()},
        {"LazyPRMstar", make<og::LazyPRMstar>()}, {"BITstar", make<og::BITstar>()}, {"ABITstar", make<og::ABITstar>()},
        {"FMT", make<og::FMT>()},               {"BFMT", make<og::BFMT>()},       {"KPIECE1", make<og::KPIECE1>()},
        {"BKPIECE1", make<og::BKPIECE1>()},     {"LBKPIECE1", make<og::LBKPIECE1>()}, {"EST", make<og::EST>()},
        {"BiEST", make<og::BiEST>()},           {"ProjEST", make<og::ProjEST>()}, {"SBL", make<og::SBL>()},
        {"STRIDE", make<og::STRIDE>()},         {"PDST", make<og::PDST>()}};
    return t;
}

}  // namespace

const std::vector<std::string>& plannerNames() {
    static const std::vector<std::string> names = [] {
        std::vector<std::string> n;
        for (const auto& [name, f] : table()) n.push_back(name);
        return n;
    }();
    return names;
}

bool plannerThreaded(const std::string& name) { return name == "PRM" || name == "PRMstar"; }

ob::PlannerPtr makePlanner(const std::string& name, const ob::SpaceInformationPtr& si, std::uint32_t seed) {
    for (const auto& [n, f] : table())
        if (n == name) return f(si, seed);
    throw std::invalid_argument("sampler_ompl: no planner \"" + name + "\"");
}

}  // namespace protoplan::plugins::sampler_ompl
