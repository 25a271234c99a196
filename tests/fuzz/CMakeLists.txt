# libFuzzer targets (PROTOPLAN_FUZZ, the `asan` preset: clang with ASan, UBSan and libFuzzer's
# coverage on every library). One per reader of untrusted input; README.md says how to run them
# and where their seeds come from.
set(_fuzz_defs PROTOPLAN_SOURCE_DIR="${PROJECT_SOURCE_DIR}" PROTOPLAN_PLUGIN_DIR="${PROTOPLAN_PLUGIN_OUTPUT_DIR}")
function(protoplan_fuzz name)
  add_executable(${name} ${name}.cpp)
  target_compile_definitions(${name} PRIVATE ${_fuzz_defs})
  target_include_directories(${name} PRIVATE ${CMAKE_CURRENT_SOURCE_DIR})
  target_link_libraries(${name} PRIVATE ${ARGN})
  target_link_options(${name} PRIVATE -fsanitize=fuzzer)
  list(APPEND PROTOPLAN_FUZZ_TARGETS ${name})
  set(PROTOPLAN_FUZZ_TARGETS ${PROTOPLAN_FUZZ_TARGETS} PARENT_SCOPE)
endfunction()

protoplan_fuzz(fuzz_study protoplan_host)
protoplan_fuzz(fuzz_trajectory protoplan_host)
protoplan_fuzz(fuzz_metrics protoplan_host)
protoplan_fuzz(fuzz_urdf importer_urdf_core)
protoplan_fuzz(fuzz_sdf importer_sdf_world_core)
protoplan_fuzz(fuzz_moveit importer_moveit_scene_core)
protoplan_fuzz(fuzz_procedural importer_procedural_core)
protoplan_fuzz(fuzz_mesh importer_assimp_core)
# The study and trajectory targets load this build's plugins.
add_dependencies(fuzz_study protoplan_plugins_all)
add_dependencies(fuzz_trajectory protoplan_plugins_all)
add_custom_target(protoplan_fuzzers DEPENDS ${PROTOPLAN_FUZZ_TARGETS})
