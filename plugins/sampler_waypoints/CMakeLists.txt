protoplan_add_plugin(sampler_waypoints
  SOURCES waypoint_sampler.h waypoint_sampler.cpp
  PROVIDERS sampler:waypoints sampler:screw
  PROVIDER_CLASSES protoplan::plugins::sampler_waypoints::WaypointSamplerProvider
                   protoplan::plugins::sampler_waypoints::ScrewSamplerProvider
  PROVIDER_HEADERS waypoint_sampler.h)
