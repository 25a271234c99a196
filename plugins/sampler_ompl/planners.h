#pragma once

// The OMPL planners sampler_ompl offers by name, each made with its generator seeded from the
// plan's seed where OMPL keeps one in the planner (rng_), so that a seeded plan repeats.

#include <ompl/base/Planner.h>

#include <cstdint>
#include <string>
#include <vector>

namespace protoplan::plugins::sampler_ompl {

/// The names, RRTConnect first (the default).
const std::vector<std::string>& plannerNames();
/// Planners whose result may vary from run to run whatever the seed (OMPL runs them on two
/// threads: PRM and PRMstar grow the roadmap while another thread looks for a path).
bool plannerThreaded(const std::string& name);
/// A planner of that name (one of plannerNames()) over `si`, its generator seeded with `seed`.
ompl::base::PlannerPtr makePlanner(const std::string& name, const ompl::base::SpaceInformationPtr& si, std::uint32_t seed);

}  // namespace protoplan::plugins::sampler_ompl
