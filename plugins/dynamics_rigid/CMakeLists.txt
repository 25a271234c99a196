protoplan_add_plugin(dynamics_rigid
  SOURCES rigid_dynamics.h rigid_dynamics.cpp
  PROVIDERS dynamics:rigid
  PROVIDER_CLASSES protoplan::plugins::dynamics_rigid::RigidDynamicsProvider
  PROVIDER_HEADERS rigid_dynamics.h)
