protoplan_add_plugin(sampler_waypoints
  SOURCES waypoint_sampler.h waypoint_sampler.cpp
  PROVIDERS sampler:waypoints
  PROVIDER_CLASSES protoplan::plugins::sampler_waypoints::WaypointSamplerProvider
  PROVIDER_HEADERS waypoint_sampler.h)
