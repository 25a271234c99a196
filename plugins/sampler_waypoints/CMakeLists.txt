protoplan_add_plugin(sampler_waypoints
  FACTORY factory.h
  SOURCES waypoint_sampler.h waypoint_sampler.cpp
  PROVIDERS sampler:waypoints)
