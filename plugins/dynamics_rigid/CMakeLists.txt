protoplan_add_plugin(dynamics_rigid
  FACTORY factory.h
  SOURCES rigid_dynamics.h rigid_dynamics.cpp
  PROVIDERS dynamics:rigid)
