protoplan_add_plugin(constraints_standard
  SOURCES goal_attraction.h goal_attraction.cpp
          non_penetration.h non_penetration.cpp
          motion.h motion.cpp
  PROVIDERS constraint:goal_attraction constraint:non_penetration
  PROVIDER_CLASSES protoplan::plugins::constraints_standard::GoalAttractionProvider
                   protoplan::plugins::constraints_standard::NonPenetrationProvider
  PROVIDER_HEADERS goal_attraction.h non_penetration.h)
