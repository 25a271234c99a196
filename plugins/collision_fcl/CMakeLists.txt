protoplan_add_plugin(collision_fcl
  SOURCES fcl_provider.h fcl_world.h fcl_world.cpp fcl_provider.cpp
  PROVIDERS collision:fcl
  PROVIDER_CLASSES protoplan::plugins::collision_fcl::FclCollisionProvider
  PROVIDER_HEADERS fcl_provider.h
  LIBRARIES fcl ccd)
