# Articulated-chain dynamics core (SPEC §3): chain model, dense O(n^3) reference, Featherstone's
# divide-and-conquer forward dynamics and Redon's adaptive forward dynamics. Static library
# only; the dynamics provider (plugin) wrapping it comes later.
add_library(dynamics_articulated_core STATIC
  chain_model.h chain_model.cpp
  dense_reference.h dense_reference.cpp
  dca.h dca.cpp
  adaptive.h adaptive.cpp)
target_include_directories(dynamics_articulated_core PUBLIC ${CMAKE_CURRENT_SOURCE_DIR})
target_link_libraries(dynamics_articulated_core PUBLIC Eigen3::Eigen)
