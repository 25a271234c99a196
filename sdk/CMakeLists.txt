# libprotoplan_sdk: the public headers and the SDK's own code. include/protoplan/ holds the
# contract (plugin kinds, scene model, run state, parameters, diagnostics, geometry and mesh
# values); include/protoplan/util/ the utilities beside it (hashes, atomic files and caches,
# JSON locations, poses in JSON, point-mesh queries, graphs). The only thing plugin authors
# depend on.
configure_file(include/protoplan/version.h.in
               ${CMAKE_CURRENT_BINARY_DIR}/include/protoplan/version.h @ONLY)

add_library(protoplan_sdk SHARED
  src/collision.cpp
  src/contracts.cpp
  src/diagnostics.cpp
  src/geometry.cpp
  src/interfaces.cpp
  src/mesh.cpp
  src/params.cpp
  src/point_system.cpp
  src/rng.cpp
  src/scene_model.cpp
  src/util/hash.cpp
  src/util/io.cpp
  src/util/json_locator.cpp
  src/util/json_text.cpp
  src/util/mesh_query.cpp
  src/util/pose_params.cpp
  src/util/appearance.cpp
  src/util/graph.cpp
  src/util/robot_kinematics.cpp)
add_library(protoplan::sdk ALIAS protoplan_sdk)
set_target_properties(protoplan_sdk PROPERTIES
  OUTPUT_NAME protoplan_sdk
  VERSION ${PROTOPLAN_SDK_VERSION_MAJOR}.${PROTOPLAN_SDK_VERSION_MINOR}.0
  SOVERSION ${PROTOPLAN_SDK_VERSION_MAJOR}
  EXPORT_NAME sdk)
target_include_directories(protoplan_sdk PUBLIC
  $<BUILD_INTERFACE:${CMAKE_CURRENT_SOURCE_DIR}/include>
  $<BUILD_INTERFACE:${CMAKE_CURRENT_BINARY_DIR}/include>
  $<INSTALL_INTERFACE:${CMAKE_INSTALL_INCLUDEDIR}>)
target_link_libraries(protoplan_sdk PUBLIC Eigen3::Eigen nlohmann_json::nlohmann_json)
target_compile_features(protoplan_sdk PUBLIC cxx_std_20)
if(NOT CMAKE_CXX_FLAGS MATCHES "-fsanitize=")  # see ProtoplanPlugin.cmake
  target_link_options(protoplan_sdk PRIVATE "LINKER:-z,defs")
endif()
if(PROTOPLAN_SANITIZE)
  # A sanitized SDK (the asan preset) needs the sanitizers' runtimes wherever it is linked; an
  # out-of-tree plugin or test built against the installed package gets the flag from it (and
  # must use the same compiler: tests/integration/out_of_tree.sh passes it on).
  target_link_options(protoplan_sdk INTERFACE -fsanitize=address,undefined)
endif()

# Qt behind an interface target of its own: only a plugin's generated factory (and the host)
# include protoplan/qt_plugin.h and so need Qt; algorithm code links protoplan::sdk alone.
add_library(protoplan_sdk_qt INTERFACE)
add_library(protoplan::sdk_qt ALIAS protoplan_sdk_qt)
set_target_properties(protoplan_sdk_qt PROPERTIES EXPORT_NAME sdk_qt)
target_link_libraries(protoplan_sdk_qt INTERFACE protoplan_sdk Qt6::Core)

# In-tree plugins use the same function the installed package provides.
set(PROTOPLAN_SDK_INCLUDE_DIR ${CMAKE_CURRENT_SOURCE_DIR}/include CACHE INTERNAL "")
set(PROTOPLAN_SDK_LIBRARY_DIR ${CMAKE_LIBRARY_OUTPUT_DIRECTORY} CACHE INTERNAL "")
include(cmake/ProtoplanPlugin.cmake)
set(PROTOPLAN_PLUGIN_CMAKE_DIR ${CMAKE_CURRENT_SOURCE_DIR}/cmake PARENT_SCOPE)

# Installable package: cmake --install, then find_package(protoplan_sdk) out of tree.
include(CMakePackageConfigHelpers)
set(cmake_dest ${CMAKE_INSTALL_LIBDIR}/cmake/protoplan_sdk)
install(TARGETS protoplan_sdk protoplan_sdk_qt EXPORT protoplan_sdkTargets
        LIBRARY DESTINATION ${CMAKE_INSTALL_LIBDIR}
        INCLUDES DESTINATION ${CMAKE_INSTALL_INCLUDEDIR})
install(DIRECTORY include/protoplan DESTINATION ${CMAKE_INSTALL_INCLUDEDIR}
        FILES_MATCHING PATTERN "*.h" PATTERN "*.inc")
install(FILES ${CMAKE_CURRENT_BINARY_DIR}/include/protoplan/version.h
        DESTINATION ${CMAKE_INSTALL_INCLUDEDIR}/protoplan)
install(DIRECTORY testing/include/protoplan/testing DESTINATION ${CMAKE_INSTALL_INCLUDEDIR}/protoplan
        FILES_MATCHING PATTERN "*.h")
install(EXPORT protoplan_sdkTargets NAMESPACE protoplan:: DESTINATION ${cmake_dest})
configure_package_config_file(cmake/protoplan_sdkConfig.cmake.in
  ${CMAKE_CURRENT_BINARY_DIR}/protoplan_sdkConfig.cmake
  INSTALL_DESTINATION ${cmake_dest}
  PATH_VARS CMAKE_INSTALL_INCLUDEDIR CMAKE_INSTALL_LIBDIR)
write_basic_package_version_file(${CMAKE_CURRENT_BINARY_DIR}/protoplan_sdkConfigVersion.cmake
  VERSION ${PROTOPLAN_SDK_VERSION_MAJOR}.${PROTOPLAN_SDK_VERSION_MINOR}
  COMPATIBILITY SameMajorVersion)
install(FILES ${CMAKE_CURRENT_BINARY_DIR}/protoplan_sdkConfig.cmake
              ${CMAKE_CURRENT_BINARY_DIR}/protoplan_sdkConfigVersion.cmake
              cmake/ProtoplanPlugin.cmake cmake/abi_probe.cpp cmake/plugin_factory.h.in
        DESTINATION ${cmake_dest})
