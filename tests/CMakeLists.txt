# Test suite: unit tests per module (sdk/, app/, and one executable per plugin with its
# instantiations of the SDK's conformance suites), deliberately broken plugins for the loader, CLI integration tests on scenes/, the
# out-of-tree plugin build, and the JSON Schema check. Run with `ctest --preset release`.
include(GoogleTest)

set(PROTOPLAN_TEST_DEFINES
  PROTOPLAN_SOURCE_DIR="${PROJECT_SOURCE_DIR}"
  PROTOPLAN_BINARY_DIR="${PROJECT_BINARY_DIR}"
  PROTOPLAN_TEST_DATA_DIR="${CMAKE_CURRENT_SOURCE_DIR}/data"
  PROTOPLAN_PLUGIN_DIR="${PROTOPLAN_PLUGIN_OUTPUT_DIR}"
  PROTOPLAN_BROKEN_PLUGIN_DIR="${CMAKE_CURRENT_BINARY_DIR}/broken_plugins"
  PROTOPLAN_ROBOT_KIND_PLUGIN_DIR="${CMAKE_CURRENT_BINARY_DIR}/robot_kind_plugin"
  PROTOPLAN_EXECUTABLE="$<TARGET_FILE:protoplan>")

add_library(protoplan_sdk_testing INTERFACE)
target_include_directories(protoplan_sdk_testing INTERFACE ${PROJECT_SOURCE_DIR}/sdk/testing/include)
target_link_libraries(protoplan_sdk_testing INTERFACE protoplan::sdk GTest::gtest)

add_executable(test_sdk
  sdk/test_hash.cpp
  sdk/test_mesh.cpp
  sdk/test_params.cpp
  sdk/test_geometry.cpp
  sdk/test_io.cpp
  sdk/test_json_locator.cpp
  sdk/test_json_text.cpp
  sdk/test_scene_model.cpp)
target_link_libraries(test_sdk PRIVATE protoplan::sdk protoplan_sdk_testing GTest::gtest_main)
gtest_discover_tests(test_sdk DISCOVERY_TIMEOUT 60)

# One test executable per plugin, test_<plugin>, from tests/plugins/<plugin>/: the plugin's
# core library (and what a test of it truly needs: a collision world, the importer of its
# meshes), its unit tests and its instantiations of the SDK's conformance suites
# (sdk/testing/include/protoplan/testing/*_conformance.h).
function(protoplan_plugin_test plugin)
  cmake_parse_arguments(PARSE_ARGV 1 arg "" "" "SOURCES;LIBRARIES")
  set(target test_${plugin})
  add_executable(${target} ${arg_SOURCES})
  target_compile_definitions(${target} PRIVATE ${PROTOPLAN_TEST_DEFINES})
  target_include_directories(${target} PRIVATE ${CMAKE_CURRENT_SOURCE_DIR}/plugins ${CMAKE_CURRENT_SOURCE_DIR}/plugins/${plugin})
  target_link_libraries(${target} PRIVATE ${plugin}_core ${arg_LIBRARIES} protoplan_sdk_testing GTest::gtest_main)
  gtest_discover_tests(${target} DISCOVERY_TIMEOUT 60)
endfunction()

set(_p plugins)
protoplan_plugin_test(importer_assimp SOURCES ${_p}/importer_assimp/test_importer_assimp.cpp ${_p}/importer_assimp/test_conformance.cpp)
protoplan_plugin_test(importer_procedural SOURCES ${_p}/importer_procedural/test_procedural_shapes.cpp
  ${_p}/importer_procedural/test_conformance.cpp)
protoplan_plugin_test(importer_moveit_scene SOURCES ${_p}/importer_moveit_scene/test_importer_moveit_scene.cpp
  ${_p}/importer_moveit_scene/test_conformance.cpp)
# The URDF and SDF importers, each with the assimp importer that reads their meshes; their
# conformance instantiations are in plugins/importers/ beside the check across every importer.
protoplan_plugin_test(importer_urdf SOURCES ${_p}/importer_urdf/test_importer_urdf.cpp ${_p}/importers/test_urdf_conformance.cpp
  LIBRARIES importer_assimp_core)
protoplan_plugin_test(importer_sdf_world SOURCES ${_p}/importer_sdf_world/test_importer_sdf_world.cpp
  ${_p}/importers/test_sdf_world_conformance.cpp LIBRARIES importer_assimp_core)
# Across importers: the host's choice by extension (links every importer).
add_executable(test_importers ${_p}/importer_sdf_world/test_sdf_claims.cpp)
target_link_libraries(test_importers PRIVATE importer_sdf_world_core importer_assimp_core importer_urdf_core
  importer_moveit_scene_core importer_procedural_core GTest::gtest_main)
gtest_discover_tests(test_importers DISCOVERY_TIMEOUT 60)
# The programs that time the URDF and SDF importers and dump what they read
# (docs/importers_libraries.md).
add_executable(time_importer_urdf ${_p}/importer_urdf/time_importer_urdf.cpp)
target_link_libraries(time_importer_urdf PRIVATE importer_urdf_core importer_assimp_core)
add_executable(time_importer_sdf_world ${_p}/importer_sdf_world/time_importer_sdf_world.cpp)
target_link_libraries(time_importer_sdf_world PRIVATE importer_sdf_world_core importer_assimp_core)
# libsdformat against importer_sdf_world's own reader, for that choice; built only where
# libsdformat-dev is installed (nothing else uses it).
find_package(sdformat12 QUIET)
if(sdformat12_FOUND)
  add_executable(probe_sdformat ${_p}/importer_sdf_world/probe_sdformat.cpp)
  target_link_libraries(probe_sdformat PRIVATE importer_sdf_world_core sdformat12::sdformat12)
endif()

protoplan_plugin_test(collision_fcl SOURCES ${_p}/collision_fcl/test_collision_fcl.cpp ${_p}/collision_fcl/test_conformance.cpp
  LIBRARIES importer_assimp_core importer_procedural_core)
# The "overlap25d" backend (OSMesa occlusion queries) against the "fcl" backend.
protoplan_plugin_test(collision_overlap25d SOURCES ${_p}/collision_overlap25d/test_overlap25d.cpp
  ${_p}/collision_overlap25d/test_conformance.cpp LIBRARIES collision_fcl_core importer_procedural_core)

protoplan_plugin_test(dynamics_rigid SOURCES ${_p}/dynamics_rigid/test_dynamics_rigid.cpp ${_p}/dynamics_rigid/test_conformance.cpp)
# The rigid dynamics is the reference a locked chain is compared with (DynamicsAgreement).
protoplan_plugin_test(dynamics_articulated SOURCES ${_p}/dynamics_articulated/test_dca.cpp
  ${_p}/dynamics_articulated/test_free_base.cpp ${_p}/dynamics_articulated/test_tree.cpp
  ${_p}/dynamics_articulated/test_tree_rigid.cpp ${_p}/dynamics_articulated/test_adaptive.cpp
  ${_p}/dynamics_articulated/test_lock.cpp ${_p}/dynamics_articulated/test_conformance.cpp LIBRARIES dynamics_rigid_core)
# Its constraint providers run with the solver and a collision world.
protoplan_plugin_test(dynamics_mass_spring SOURCES ${_p}/dynamics_mass_spring/test_mass_spring.cpp
  ${_p}/dynamics_mass_spring/test_deformable_constraints.cpp ${_p}/dynamics_mass_spring/test_conformance.cpp
  LIBRARIES collision_fcl_core solver_gauss_seidel_core)
# The constraints run in sim_harness.h's loop: rigid dynamics, the solver, an FCL world.
protoplan_plugin_test(constraints_standard SOURCES ${_p}/constraints_standard/test_constraints.cpp
  ${_p}/constraints_standard/test_point_constraints.cpp ${_p}/constraints_standard/test_soft_constraints.cpp
  ${_p}/constraints_standard/test_conformance.cpp ${_p}/constraints_standard/test_joint_path_following.cpp
  LIBRARIES collision_fcl_core dynamics_rigid_core solver_gauss_seidel_core)
protoplan_plugin_test(solver_gauss_seidel SOURCES ${_p}/solver_gauss_seidel/test_solver.cpp
  ${_p}/solver_gauss_seidel/test_conformance.cpp)

protoplan_plugin_test(sampler_waypoints SOURCES ${_p}/sampler_waypoints/test_waypoint_sampler.cpp
  ${_p}/sampler_waypoints/test_conformance.cpp)
protoplan_plugin_test(sampler_prm SOURCES ${_p}/sampler_prm/test_prm.cpp ${_p}/sampler_prm/test_conformance.cpp)
protoplan_plugin_test(sampler_raster SOURCES ${_p}/sampler_raster/test_sampler_raster.cpp ${_p}/sampler_raster/test_conformance.cpp)
protoplan_plugin_test(sampler_medial_axis SOURCES ${_p}/sampler_medial_axis/test_sampler_medial_axis.cpp
  ${_p}/sampler_medial_axis/test_conformance.cpp LIBRARIES importer_assimp_core)
protoplan_plugin_test(sampler_prm_contact SOURCES ${_p}/sampler_prm_contact/test_sampler_prm_contact.cpp
  ${_p}/sampler_prm_contact/test_conformance.cpp)
# OMPL's planners through the run's collision world: an FCL world over hand-built arms.
protoplan_plugin_test(sampler_ompl SOURCES ${_p}/sampler_ompl/test_ompl_sampler.cpp
  LIBRARIES collision_fcl_core)

protoplan_plugin_test(robot_mesh SOURCES ${_p}/robot_mesh/test_conformance.cpp)
# The urdf builder imports its description through the urdf importer.
protoplan_plugin_test(robot_urdf SOURCES ${_p}/robot_urdf/test_conformance.cpp LIBRARIES importer_urdf_core)
protoplan_plugin_test(robot_chain SOURCES ${_p}/robot_chain/test_conformance.cpp)

add_executable(test_app
  app/test_study_loader.cpp
  app/test_plugin_registry.cpp
  app/test_verifier.cpp
  app/test_recording_world.cpp
  app/test_articulated.cpp
  app/test_chain.cpp
  app/test_chain_tree.cpp
  app/test_cable.cpp
  app/test_deformable.cpp
  app/test_coverage.cpp
  app/test_route_quality.cpp
  app/test_truth.cpp
  app/test_screw.cpp
  app/test_soup_contacts.cpp
  app/test_replay.cpp
  app/test_arm.cpp
  app/test_mbm.cpp)
target_compile_definitions(test_app PRIVATE ${PROTOPLAN_TEST_DEFINES}
  PROTOPLAN_NODE="${PROTOPLAN_NODE}" PROTOPLAN_VIEWER_MODULES="${PROTOPLAN_VIEWER_MODULES}")
target_link_libraries(test_app PRIVATE protoplan_host dynamics_articulated_core constraints_standard_core protoplan_sdk_testing GTest::gtest)
target_sources(test_app PRIVATE app/qt_main.cpp)
add_dependencies(test_app protoplan_plugins_all broken_plugins_all)
gtest_discover_tests(test_app DISCOVERY_TIMEOUT 60)

# The report is checked in Debian's headless Chromium.
find_program(PROTOPLAN_CHROMIUM chromium)
if(NOT PROTOPLAN_CHROMIUM)
  message(FATAL_ERROR "tests need Debian's chromium (headless) to check report.html (see .ci/packages.txt)")
endif()

add_executable(test_integration
  integration/cli_runner.cpp
  integration/test_cli.cpp
  integration/test_bad_input.cpp
  integration/test_bad_saved_run.cpp
  integration/test_confinement.cpp
  integration/test_inspect.cpp
  integration/test_bad_input_truth.cpp
  integration/test_scenes.cpp
  integration/test_robot_kind.cpp)
target_compile_definitions(test_integration PRIVATE ${PROTOPLAN_TEST_DEFINES} PROTOPLAN_CHROMIUM="${PROTOPLAN_CHROMIUM}"
  PROTOPLAN_NODE="${PROTOPLAN_NODE}" PROTOPLAN_VIEWER_MODULES="${PROTOPLAN_VIEWER_MODULES}")
target_link_libraries(test_integration PRIVATE Qt6::Core nlohmann_json::nlohmann_json GTest::gtest_main opencv_core opencv_imgcodecs)
add_dependencies(test_integration protoplan protoplan_plugins_all broken_plugins_all test_robot_kind)
gtest_discover_tests(test_integration DISCOVERY_TIMEOUT 60 PROPERTIES TIMEOUT 1200)

add_executable(test_render render/test_render.cpp render/test_framing.cpp)
target_compile_definitions(test_render PRIVATE ${PROTOPLAN_TEST_DEFINES})
target_link_libraries(test_render PRIVATE protoplan_render protoplan_renderer protoplan_sdk_testing GTest::gtest_main
  opencv_core opencv_videoio)
gtest_discover_tests(test_render DISCOVERY_TIMEOUT 60)

add_executable(test_render_none render/test_render_none.cpp)
target_link_libraries(test_render_none PRIVATE protoplan_render protoplan_renderer_none protoplan_sdk_testing GTest::gtest_main)
gtest_discover_tests(test_render_none DISCOVERY_TIMEOUT 60)

add_subdirectory(plugins_broken)
add_subdirectory(plugins_robot_kind)

# Install the SDK into a temporary prefix, build sdk/examples/constant_force against it with
# find_package(protoplan_sdk), load it with --plugin-dir and use it in a study.
add_test(NAME out_of_tree_plugin
  COMMAND ${CMAKE_COMMAND} -E env bash ${CMAKE_CURRENT_SOURCE_DIR}/integration/out_of_tree.sh
          ${PROJECT_BINARY_DIR} ${PROJECT_SOURCE_DIR} ${CMAKE_BUILD_TYPE} ${CMAKE_GENERATOR} ${CMAKE_CXX_COMPILER})
set_tests_properties(out_of_tree_plugin PROPERTIES TIMEOUT 600)

# The JSON Schema of study files against the shipped studies and the bad-input fixtures.
find_program(PROTOPLAN_DEBIAN_PYTHON python3 PATHS /usr/bin NO_DEFAULT_PATH)
if(NOT PROTOPLAN_DEBIAN_PYTHON)
  message(FATAL_ERROR "tests need /usr/bin/python3 with python3-jsonschema (see .ci/packages.txt)")
endif()
execute_process(COMMAND ${PROTOPLAN_DEBIAN_PYTHON} -c "import jsonschema" RESULT_VARIABLE _js_rc OUTPUT_QUIET ERROR_QUIET)
if(NOT _js_rc EQUAL 0)
  message(FATAL_ERROR "tests need the Debian package python3-jsonschema (see .ci/packages.txt)")
endif()
add_test(NAME study_schema
  COMMAND ${PROTOPLAN_DEBIAN_PYTHON} ${CMAKE_CURRENT_SOURCE_DIR}/schema/check_schema.py
          ${PROJECT_SOURCE_DIR} $<TARGET_FILE:protoplan> ${PROTOPLAN_PLUGIN_OUTPUT_DIR})

# Every public declaration of the SDK's headers has a doc comment (the script says what counts).
add_test(NAME sdk_docs COMMAND ${PROTOPLAN_DEBIAN_PYTHON} ${CMAKE_CURRENT_SOURCE_DIR}/sdk/check_sdk_docs.py ${PROJECT_SOURCE_DIR}/sdk/include/protoplan)

# Sweeps, tolerance Monte Carlo and margins (app/sweep/): sweep files, variants, the margin
# search, the Slurm script and answers (test_sweep); the CLI on a local pool, collect's page in
# Chromium and margin (test_integration's test_sweep.cpp); the sweep schema; a real
# single-node Slurm (skipped, with the reason, only when its daemons cannot start).
add_executable(test_sweep app/test_sweep_file.cpp app/test_sweep_exec.cpp app/qt_main.cpp)
target_compile_definitions(test_sweep PRIVATE ${PROTOPLAN_TEST_DEFINES})
target_link_libraries(test_sweep PRIVATE protoplan_host GTest::gtest)
add_dependencies(test_sweep protoplan_plugins_all)
gtest_discover_tests(test_sweep DISCOVERY_TIMEOUT 60)
target_sources(test_integration PRIVATE integration/test_sweep.cpp)
add_test(NAME sweep_schema
  COMMAND ${PROTOPLAN_DEBIAN_PYTHON} ${CMAKE_CURRENT_SOURCE_DIR}/schema/check_sweep_schema.py ${PROJECT_SOURCE_DIR} $<TARGET_FILE:protoplan>)
add_test(NAME slurm_sweep COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/integration/slurm_sweep.sh $<TARGET_FILE:protoplan> ${PROJECT_SOURCE_DIR})
set_tests_properties(slurm_sweep PROPERTIES SKIP_RETURN_CODE 77 TIMEOUT 300)
