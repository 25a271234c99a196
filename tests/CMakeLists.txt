# Test suite: unit tests per module (sdk/, plugins/, app/), the collision conformance suite,
# deliberately broken plugins for the loader, CLI integration tests on scenes/, the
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
  sdk/test_scene_model.cpp)
target_link_libraries(test_sdk PRIVATE protoplan::sdk protoplan_sdk_testing GTest::gtest_main)
gtest_discover_tests(test_sdk DISCOVERY_TIMEOUT 60)

add_executable(test_plugins
  plugins/test_collision_fcl.cpp
  plugins/test_importer_assimp.cpp
  plugins/test_importer_moveit_scene.cpp
  plugins/importer_sdf_world/test_sdf_claims.cpp
  plugins/test_dynamics_rigid.cpp
  plugins/test_constraints.cpp
  plugins/test_solver.cpp
  plugins/test_point_constraints.cpp
  plugins/test_soft_constraints.cpp
  plugins/test_prm.cpp
  plugins/test_sampler_raster.cpp
  plugins/test_sampler_medial_axis.cpp
  plugins/test_articulated_dynamics.cpp
  plugins/test_mass_spring.cpp
  plugins/test_deformable_constraints.cpp
  plugins/test_procedural_shapes.cpp
  plugins/test_sampler_prm_contact.cpp)
target_compile_definitions(test_plugins PRIVATE ${PROTOPLAN_TEST_DEFINES})
target_link_libraries(test_plugins PRIVATE collision_fcl_core importer_assimp_core dynamics_rigid_core
  constraints_standard_core solver_gauss_seidel_core sampler_waypoints_core sampler_prm_core sampler_raster_core sampler_medial_axis_core sampler_prm_contact_core importer_procedural_core dynamics_articulated_core dynamics_mass_spring_core
  importer_urdf_core importer_moveit_scene_core importer_sdf_world_core protoplan_sdk_testing GTest::gtest_main)
gtest_discover_tests(test_plugins DISCOVERY_TIMEOUT 60)

# The URDF and SDF importers, each alone with the assimp importer that reads their meshes, and
# the programs that time them and dump what they read (docs/importers_libraries.md).
add_executable(test_importer_urdf plugins/importer_urdf/test_importer_urdf.cpp)
target_compile_definitions(test_importer_urdf PRIVATE ${PROTOPLAN_TEST_DEFINES})
target_link_libraries(test_importer_urdf PRIVATE importer_urdf_core importer_assimp_core protoplan_sdk_testing GTest::gtest_main)
gtest_discover_tests(test_importer_urdf DISCOVERY_TIMEOUT 60)
add_executable(test_importer_sdf_world plugins/importer_sdf_world/test_importer_sdf_world.cpp)
target_compile_definitions(test_importer_sdf_world PRIVATE ${PROTOPLAN_TEST_DEFINES})
target_link_libraries(test_importer_sdf_world PRIVATE importer_sdf_world_core importer_assimp_core protoplan_sdk_testing
  GTest::gtest_main)
gtest_discover_tests(test_importer_sdf_world DISCOVERY_TIMEOUT 60)
add_executable(time_importer_urdf plugins/importer_urdf/time_importer_urdf.cpp)
target_link_libraries(time_importer_urdf PRIVATE importer_urdf_core importer_assimp_core)
add_executable(time_importer_sdf_world plugins/importer_sdf_world/time_importer_sdf_world.cpp)
target_link_libraries(time_importer_sdf_world PRIVATE importer_sdf_world_core importer_assimp_core)
# libsdformat against importer_sdf_world's own reader, for that choice; built only where
# libsdformat-dev is installed (nothing else uses it).
find_package(sdformat12 QUIET)
if(sdformat12_FOUND)
  add_executable(probe_sdformat plugins/importer_sdf_world/probe_sdformat.cpp)
  target_link_libraries(probe_sdformat PRIVATE importer_sdf_world_core sdformat12::sdformat12)
endif()

# The "overlap25d" backend (OSMesa occlusion queries) against the "fcl" backend.
add_executable(test_overlap25d plugins/test_overlap25d.cpp)
target_compile_definitions(test_overlap25d PRIVATE ${PROTOPLAN_TEST_DEFINES})
target_link_libraries(test_overlap25d PRIVATE collision_overlap25d_core collision_fcl_core importer_procedural_core
  protoplan_sdk_testing GTest::gtest_main)
gtest_discover_tests(test_overlap25d DISCOVERY_TIMEOUT 60)

add_executable(test_app
  app/test_study_loader.cpp
  app/test_plugin_registry.cpp
  app/test_verifier.cpp
  app/test_articulated.cpp
  app/test_chain.cpp
  app/test_chain_tree.cpp
  app/test_cable.cpp
  app/test_deformable.cpp
  app/test_coverage.cpp
  app/test_route_quality.cpp
  app/test_truth.cpp
  app/test_screw.cpp
  app/test_soup_contacts.cpp)
target_compile_definitions(test_app PRIVATE ${PROTOPLAN_TEST_DEFINES})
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
  integration/test_scenes.cpp
  integration/test_robot_kind.cpp)
target_compile_definitions(test_integration PRIVATE ${PROTOPLAN_TEST_DEFINES} PROTOPLAN_CHROMIUM="${PROTOPLAN_CHROMIUM}")
target_link_libraries(test_integration PRIVATE Qt6::Core nlohmann_json::nlohmann_json GTest::gtest_main opencv_core opencv_imgcodecs)
add_dependencies(test_integration protoplan protoplan_plugins_all broken_plugins_all test_robot_kind)
gtest_discover_tests(test_integration DISCOVERY_TIMEOUT 60 PROPERTIES TIMEOUT 300)

add_executable(test_render render/test_render.cpp)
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
          ${PROJECT_BINARY_DIR} ${PROJECT_SOURCE_DIR} ${CMAKE_BUILD_TYPE} ${CMAKE_GENERATOR})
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
