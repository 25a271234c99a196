# Mass-spring dynamics for deformable robots (SPEC §4): model building (surface / lattice),
# semi-implicit Euler (position Verlet) integration in the "mass_spring" dynamics provider for
# robots of type "deformable", and the robot's hard constraints as constraint providers
# (volume_preservation, surface_tension, material_limits, deformable_non_penetration). Tests
# link the core library (dynamics_mass_spring_core) directly.
protoplan_add_plugin(dynamics_mass_spring
  SOURCES mass_spring_model.h mass_spring_model.cpp mass_spring_constraints.h mass_spring_constraints.cpp
          mass_spring_simulator.h mass_spring_simulator.cpp mass_spring_robot.h mass_spring_robot.cpp
          mass_spring_dynamics.h mass_spring_dynamics.cpp deformable_constraints.h deformable_constraints.cpp
  PROVIDERS dynamics:mass_spring constraint:volume_preservation constraint:surface_tension
            constraint:material_limits constraint:deformable_non_penetration
  PROVIDER_CLASSES protoplan::plugins::dynamics_mass_spring::MassSpringDynamicsProvider
                   protoplan::plugins::dynamics_mass_spring::VolumePreservationProvider
                   protoplan::plugins::dynamics_mass_spring::SurfaceTensionProvider
                   protoplan::plugins::dynamics_mass_spring::MaterialLimitsProvider
                   protoplan::plugins::dynamics_mass_spring::DeformableNonPenetrationProvider
  PROVIDER_HEADERS mass_spring_dynamics.h deformable_constraints.h)
