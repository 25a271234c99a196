# Articulated-chain dynamics (SPEC §3): chain model, dense O(n^3) reference, Featherstone's
# divide-and-conquer forward dynamics, Redon's adaptive forward dynamics, and the "articulated"
# dynamics provider for robots of type "chain". Tests and benchmarks link the core library
# (dynamics_articulated_core) directly.
protoplan_add_plugin(dynamics_articulated
  SOURCES chain_model.h chain_model.cpp dense_reference.h dense_reference.cpp dca.h dca.cpp dca_metrics.cpp
          adaptive.h adaptive.cpp chain_dynamics.h chain_dynamics.cpp arm_contacts.cpp
  PROVIDERS dynamics:articulated
  PROVIDER_CLASSES protoplan::plugins::dynamics_articulated::ChainDynamicsProvider
  PROVIDER_HEADERS chain_dynamics.h
  LIBRARIES Eigen3::Eigen)
