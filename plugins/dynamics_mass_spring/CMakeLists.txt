# Mass-spring dynamics for deformable robots (SPEC §4): model building (surface / lattice),
# semi-implicit Euler (position Verlet) integration, constraint projections (volume, surface
# tension, material limits, non-penetration) and the "mass_spring" dynamics provider for robots
# of type "deformable". Tests link the core library (dynamics_mass_spring_core) directly.
protoplan_add_plugin(dynamics_mass_spring
  SOURCES mass_spring_model.h mass_spring_model.cpp mass_spring_constraints.h mass_spring_constraints.cpp
          mass_spring_simulator.h mass_spring_simulator.cpp mass_spring_dynamics.h mass_spring_dynamics.cpp
  PROVIDERS dynamics:mass_spring
  PROVIDER_CLASSES protoplan::plugins::dynamics_mass_spring::MassSpringDynamicsProvider
  PROVIDER_HEADERS mass_spring_dynamics.h)
