# The host: libprotoplan_host (everything but main, linked by the tests) and `protoplan`.
configure_file(build_info.h.in ${CMAKE_CURRENT_BINARY_DIR}/generated/build_info.h @ONLY)

add_library(protoplan_host STATIC
  cli/cli.cpp
  cli/cmd_plugins.cpp
  cli/cmd_run.cpp
  cli/cmd_validate.cpp
  cli/cmd_verify.cpp
  cli/options.cpp
  engine/components.cpp
  engine/engine.cpp
  engine/force_field.cpp
  plugins/plugin_registry.cpp
  report/metrics.cpp
  report/provenance.cpp
  report/run_log.cpp
  report/trajectory.cpp
  study/study_compiler.cpp
  study/study_document.cpp
  verify/verifier.cpp)
target_include_directories(protoplan_host PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}
                                                 ${CMAKE_CURRENT_BINARY_DIR}/generated)
target_link_libraries(protoplan_host PUBLIC protoplan::sdk Qt6::Core)

add_executable(protoplan main.cpp)
target_link_libraries(protoplan PRIVATE protoplan_host)
set_target_properties(protoplan PROPERTIES INSTALL_RPATH "$ORIGIN/../${CMAKE_INSTALL_LIBDIR}")
install(TARGETS protoplan RUNTIME DESTINATION ${CMAKE_INSTALL_BINDIR})
