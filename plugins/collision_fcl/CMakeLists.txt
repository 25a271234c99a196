protoplan_add_plugin(collision_fcl
  FACTORY factory.h
  SOURCES fcl_provider.h fcl_world.h fcl_world.cpp fcl_provider.cpp
  PROVIDERS collision:fcl
  LIBRARIES fcl ccd)
