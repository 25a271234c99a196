protoplan_add_plugin(solver_gauss_seidel
  FACTORY factory.h
  SOURCES gauss_seidel.h gauss_seidel.cpp
  PROVIDERS solver:gauss_seidel)
