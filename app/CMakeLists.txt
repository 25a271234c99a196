# The host: libprotoplan_host (everything but main, linked by the tests) and `protoplan`.
configure_file(build_info.h.in ${CMAKE_CURRENT_BINARY_DIR}/generated/build_info.h @ONLY)

# Rendering: the scene snapshot, frames and video (OpenCV: only the components it needs — never
# highgui, which drags in libOpenGL; TOOLCHAIN.md, traps 1 and 7) and one renderer backend. They
# go into a module of their own, lib/protoplan/protoplan_render.so, that the host loads only
# when pictures are asked for: OSMesa (LLVM) and OpenCV's codecs are ~230 shared libraries,
# 80 ms of dynamic linking that every `protoplan` command would otherwise pay.
# The automatic view (framing) and the snapshot a frame is drawn from: plain geometry, shared by
# the rendering module and the host (whose replay.glb carries the same view).
add_library(protoplan_scene_view STATIC render/render_scene.cpp render/framing.cpp)
set_target_properties(protoplan_scene_view PROPERTIES POSITION_INDEPENDENT_CODE ON)
target_include_directories(protoplan_scene_view PUBLIC ${CMAKE_CURRENT_SOURCE_DIR})
target_link_libraries(protoplan_scene_view PUBLIC protoplan::sdk)

add_library(protoplan_render STATIC render/frames.cpp render/image_io.cpp)
set_target_properties(protoplan_render PROPERTIES POSITION_INDEPENDENT_CODE ON)
target_include_directories(protoplan_render PUBLIC ${CMAKE_CURRENT_SOURCE_DIR})
find_package(Threads REQUIRED)
target_link_libraries(protoplan_render PUBLIC protoplan::sdk protoplan_scene_view Threads::Threads PRIVATE opencv_core opencv_imgproc opencv_imgcodecs opencv_videoio)

add_library(protoplan_renderer_none STATIC render/renderer_none.cpp)
set_target_properties(protoplan_renderer_none PROPERTIES POSITION_INDEPENDENT_CODE ON)
target_include_directories(protoplan_renderer_none PUBLIC ${CMAKE_CURRENT_SOURCE_DIR})
target_link_libraries(protoplan_renderer_none PUBLIC protoplan::sdk)

option(PROTOPLAN_WITH_OSMESA "Render with OSMesa (off: every render request fails with a message)" ON)
if(PROTOPLAN_WITH_OSMESA)
  pkg_check_modules(OSMESA IMPORTED_TARGET osmesa)
  if(NOT OSMESA_FOUND)
    message(WARNING "OSMesa not found: building without rendering (install libosmesa6-dev)")
    set(PROTOPLAN_WITH_OSMESA OFF)
  endif()
endif()
if(PROTOPLAN_WITH_OSMESA)
  add_library(protoplan_renderer STATIC render/renderer_osmesa.cpp)
  set_target_properties(protoplan_renderer PROPERTIES POSITION_INDEPENDENT_CODE ON)
  target_include_directories(protoplan_renderer PUBLIC ${CMAKE_CURRENT_SOURCE_DIR})
  target_link_libraries(protoplan_renderer PUBLIC protoplan::sdk PRIVATE PkgConfig::OSMESA)
else()
  add_library(protoplan_renderer ALIAS protoplan_renderer_none)
endif()

add_library(protoplan_render_module MODULE render/render_module_entry.cpp)
target_include_directories(protoplan_render_module PRIVATE ${CMAKE_CURRENT_BINARY_DIR}/generated)
target_link_libraries(protoplan_render_module PRIVATE protoplan_render protoplan_renderer)
set_target_properties(protoplan_render_module PROPERTIES
  OUTPUT_NAME protoplan_render PREFIX ""
  LIBRARY_OUTPUT_DIRECTORY ${CMAKE_LIBRARY_OUTPUT_DIRECTORY}/protoplan
  CXX_VISIBILITY_PRESET hidden
  INSTALL_RPATH "$ORIGIN/..")
install(TARGETS protoplan_render_module LIBRARY DESTINATION ${CMAKE_INSTALL_LIBDIR}/protoplan)

add_library(protoplan_host STATIC
  cli/cli.cpp
  cli/cmd_inspect.cpp
  cli/cmd_plugins.cpp
  cli/cmd_render.cpp
  cli/cmd_report.cpp
  cli/cmd_run.cpp
  cli/cmd_validate.cpp
  cli/cmd_verify.cpp
  cli/cmd_sweep.cpp
  cli/cmd_collect.cpp
  cli/cmd_margin.cpp
  cli/executor_options.cpp
  cli/run_outputs.cpp
  cli/options.cpp
  cli/saved_run.cpp
  cli/signals.cpp
  cli/out_dir.cpp
  engine/components.cpp
  inspect/free_space.cpp
  inspect/mesh_inspection.cpp
  engine/engine.cpp
  engine/force_field.cpp
  engine/goal_tracker.cpp
  engine/path_check.cpp
  engine/recording_world.cpp
  engine/guide_planner.cpp
  engine/run_metrics.cpp
  engine/start_check.cpp
  engine/study_check.cpp
  engine/route_quality.cpp
  engine/sampler_comparison.cpp
  plugins/plugin_registry.cpp
  report/html_report.cpp
  report/replay_section.cpp
  replay/glb_builder.cpp
  replay/replay_gltf.cpp
  report/report_sections.cpp
  report/metrics.cpp
  report/coverage.cpp
  report/provenance.cpp
  report/run_log.cpp
  report/series.cpp
  report/svg_chart.cpp
  report/trajectory.cpp
  render/pictures.cpp
  render/render_module.cpp
  study/collision_pairs.cpp
  study/components_section.cpp
  study/imports.cpp
  study/obstacles.cpp
  study/robots.cpp
  study/scene_limits.cpp
  study/scene_section.cpp
  study/settings_section.cpp
  study/study_compiler.cpp
  study/study_document.cpp
  verify/verifier.cpp
  sweep/axis_values.cpp
  sweep/batch.cpp
  sweep/collect.cpp
  sweep/local_pool.cpp
  sweep/manifest.cpp
  sweep/margin_search.cpp
  sweep/run_folder.cpp
  sweep/slurm_backend.cpp
  sweep/study_pointer.cpp
  sweep/sweep_file.cpp
  sweep/sweep_page.cpp
  sweep/variants.cpp)
target_include_directories(protoplan_host PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}
                                                 ${CMAKE_CURRENT_BINARY_DIR}/generated)
find_package(Threads REQUIRED)
target_link_libraries(protoplan_host PUBLIC protoplan::sdk_qt protoplan_scene_view Threads::Threads)
target_compile_definitions(protoplan_host PRIVATE PROTOPLAN_INSTALL_LIBDIR="${CMAKE_INSTALL_LIBDIR}")

add_executable(protoplan main.cpp)
target_link_libraries(protoplan PRIVATE protoplan_host)
add_dependencies(protoplan protoplan_render_module protoplan_viewer)
set_target_properties(protoplan PROPERTIES INSTALL_RPATH "$ORIGIN/../${CMAKE_INSTALL_LIBDIR}")
install(TARGETS protoplan RUNTIME DESTINATION ${CMAKE_INSTALL_BINDIR})
