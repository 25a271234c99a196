# An out-of-tree Protoplan plugin: a soft constraint that applies a constant force to a robot.
# Build against an installed SDK:
#   cmake -S . -B build -DCMAKE_PREFIX_PATH=<prefix> -DCMAKE_BUILD_TYPE=Release
#   cmake --build build
#   protoplan plugins --plugin-dir build
cmake_minimum_required(VERSION 3.25)
project(example_constant_force VERSION 1.2.0 LANGUAGES CXX)
set(CMAKE_CXX_STANDARD 20)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
if(NOT CMAKE_BUILD_TYPE)
  set(CMAKE_BUILD_TYPE Release)
endif()

find_package(protoplan_sdk 3.0 REQUIRED)

protoplan_add_plugin(example_constant_force
  SOURCES constant_force.h constant_force.cpp
  PROVIDERS constraint:constant_force
  PROVIDER_CLASSES example::ConstantForceProvider
  PROVIDER_HEADERS constant_force.h
  OUTPUT_DIRECTORY ${CMAKE_BINARY_DIR})

# Its conformance test: the SDK's soft-constraint suite (protoplan/testing/, installed with the
# SDK), built when GoogleTest is found. tests/integration/out_of_tree.sh builds and runs it.
find_package(GTest QUIET)
if(GTest_FOUND)
  add_executable(test_constant_force test_constant_force.cpp)
  target_link_libraries(test_constant_force PRIVATE example_constant_force_core GTest::gtest_main)
endif()
