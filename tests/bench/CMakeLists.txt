# Benchmarks (Google Benchmark). Built with the project, run by hand; figures and the commands
# that reproduce them are in docs/benchmarks.md.
add_executable(bench_collision bench_collision.cpp)
target_compile_definitions(bench_collision PRIVATE PROTOPLAN_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
target_include_directories(bench_collision PRIVATE ${PROJECT_SOURCE_DIR}/sdk/testing/include)
target_link_libraries(bench_collision PRIVATE collision_fcl_core importer_assimp_core benchmark::benchmark)

# A deforming 320-triangle sphere against plates of 2k..80k triangles: BVH refit vs rebuild.
add_executable(bench_fcl_refit bench_fcl_refit.cpp)
target_include_directories(bench_fcl_refit PRIVATE ${PROJECT_SOURCE_DIR}/sdk/testing/include)
target_link_libraries(bench_fcl_refit PRIVATE collision_fcl_core benchmark::benchmark)

# The "overlap25d" backend (OSMesa occlusion queries) side by side with "fcl".
add_executable(bench_overlap25d bench_overlap25d.cpp)
target_include_directories(bench_overlap25d PRIVATE ${PROJECT_SOURCE_DIR}/sdk/testing/include)
target_link_libraries(bench_overlap25d PRIVATE collision_overlap25d_core collision_fcl_core benchmark::benchmark)

add_executable(bench_repulsion bench_repulsion.cpp)
target_compile_definitions(bench_repulsion PRIVATE PROTOPLAN_SOURCE_DIR="${PROJECT_SOURCE_DIR}" PROTOPLAN_BINARY_DIR="${PROJECT_BINARY_DIR}")
target_include_directories(bench_repulsion PRIVATE ${PROJECT_SOURCE_DIR}/sdk/testing/include)
target_link_libraries(bench_repulsion PRIVATE constraints_standard_core collision_fcl_core importer_procedural_core benchmark::benchmark)

add_executable(bench_relaxation bench_relaxation.cpp)
target_include_directories(bench_relaxation PRIVATE ${PROJECT_SOURCE_DIR}/sdk/testing/include ${PROJECT_SOURCE_DIR}/tests/plugins)
target_link_libraries(bench_relaxation PRIVATE constraints_standard_core collision_fcl_core dynamics_rigid_core
  solver_gauss_seidel_core benchmark::benchmark)

add_executable(bench_render bench_render.cpp)
target_link_libraries(bench_render PRIVATE protoplan_render protoplan_renderer benchmark::benchmark)

add_executable(bench_dca bench_dca.cpp)
target_link_libraries(bench_dca PRIVATE dynamics_articulated_core benchmark::benchmark)

# DCA side by side with DART's forward dynamics: only where Debian's libdart-dev is installed
# (apt install libdart-dev); a benchmark-only dependency, not needed to build or test.
find_package(DART 6 CONFIG QUIET)
if(DART_FOUND)
  add_executable(bench_dart bench_dart.cpp)
  target_link_libraries(bench_dart PRIVATE dynamics_articulated_core dart benchmark::benchmark)
  # One step of a study's cable (free head, 2-DOF joints) in ours vs DART, 280..5000 segments.
  add_executable(bench_cable_dart bench_cable_dart.cpp)
  target_link_libraries(bench_cable_dart PRIVATE dynamics_articulated_core dart benchmark::benchmark)
else()
  message(STATUS "libdart-dev not found: bench_dart, bench_cable_dart (DCA vs DART) are not built")
endif()

# prm_contact's plane clustering on a mesh file, and its on-disk cache (issue 22).
add_executable(bench_plane_clustering bench_plane_clustering.cpp)
target_link_libraries(bench_plane_clustering PRIVATE sampler_prm_contact_core importer_assimp_core)

# scenes/nut_unscrewing's pair under OMPL's RRTConnect (issue 17's side-by-side): only where
# Debian's libompl-dev is installed; a benchmark-only dependency.
find_package(ompl CONFIG QUIET)
if(OMPL_FOUND)
  add_executable(bench_nut_ompl bench_nut_ompl.cpp)
  target_compile_definitions(bench_nut_ompl PRIVATE PROTOPLAN_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
  target_include_directories(bench_nut_ompl PRIVATE ${OMPL_INCLUDE_DIRS})
  target_link_libraries(bench_nut_ompl PRIVATE importer_procedural_core ${OMPL_LIBRARIES} fcl)
else()
  message(STATUS "libompl-dev not found: bench_nut_ompl (the nut under RRTConnect) is not built")
endif()

# The MotionBenchMaker benchmark's "OMPL alone" and its path figures (mbm.py): the ompl sampler's
# planner and validity checker without the simulation.
add_executable(mbm_ompl mbm_ompl.cpp)
target_compile_definitions(mbm_ompl PRIVATE PROTOPLAN_PLUGIN_DIR="${PROTOPLAN_PLUGIN_OUTPUT_DIR}")
target_link_libraries(mbm_ompl PRIVATE protoplan_host sampler_ompl_core)
add_dependencies(mbm_ompl protoplan_plugins_all)
