protoplan_add_plugin(solver_gauss_seidel
  SOURCES gauss_seidel.h gauss_seidel.cpp
  PROVIDERS solver:gauss_seidel
  PROVIDER_CLASSES protoplan::plugins::solver_gauss_seidel::GaussSeidelProvider
  PROVIDER_HEADERS gauss_seidel.h)
