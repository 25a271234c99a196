protoplan_add_plugin(constraints_standard
  FACTORY factory.h
  SOURCES goal_attraction.h goal_attraction.cpp
          non_penetration.h non_penetration.cpp
          motion.h motion.cpp
  PROVIDERS constraint:goal_attraction constraint:non_penetration)
