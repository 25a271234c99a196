protoplan_add_plugin(constraints_standard
  SOURCES goal_attraction.h goal_attraction.cpp
          non_penetration.h non_penetration.cpp
          motion.h motion.cpp
          point_constraints.h point_constraints.cpp
          distance_field.h distance_field.cpp
          surface_repulsion.h surface_repulsion.cpp
          path_following.h path_following.cpp
          pose_following.h pose_following.cpp
          joint_attraction.h joint_attraction.cpp
          joint_path_following.h joint_path_following.cpp
          joint_limits.h joint_limits.cpp
          aim.h aim.cpp
          torsion_springs.h torsion_springs.cpp
          cable_guidance.h cable_guidance.cpp
          saturate.h
  PROVIDERS constraint:goal_attraction constraint:non_penetration constraint:point_distance
            constraint:point_planar_angle constraint:joints constraint:surface_repulsion
            constraint:path_following constraint:joint_attraction
            constraint:joint_limits constraint:aim constraint:torsion_springs
            constraint:cable_guidance constraint:pose_following constraint:joint_path_following
  PROVIDER_CLASSES protoplan::plugins::constraints_standard::GoalAttractionProvider
                   protoplan::plugins::constraints_standard::NonPenetrationProvider
                   protoplan::plugins::constraints_standard::PointDistanceProvider
                   protoplan::plugins::constraints_standard::PointPlanarAngleProvider
                   protoplan::plugins::constraints_standard::JointsProvider
                   protoplan::plugins::constraints_standard::SurfaceRepulsionProvider
                   protoplan::plugins::constraints_standard::PathFollowingProvider
                   protoplan::plugins::constraints_standard::JointAttractionProvider
                   protoplan::plugins::constraints_standard::JointLimitsProvider
                   protoplan::plugins::constraints_standard::AimProvider
                   protoplan::plugins::constraints_standard::TorsionSpringsProvider
                   protoplan::plugins::constraints_standard::CableGuidanceProvider
                   protoplan::plugins::constraints_standard::PoseFollowingProvider
                   protoplan::plugins::constraints_standard::JointPathFollowingProvider
  PROVIDER_HEADERS goal_attraction.h non_penetration.h point_constraints.h surface_repulsion.h
                   path_following.h joint_attraction.h joint_limits.h aim.h torsion_springs.h
                   cable_guidance.h pose_following.h joint_path_following.h)
