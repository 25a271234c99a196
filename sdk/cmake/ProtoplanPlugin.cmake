# protoplan_add_plugin(): builds a Protoplan plugin with generated metadata.
#
#   protoplan_add_plugin(<name>
#       SOURCES <files...>                     # Qt-free algorithm code
#       PROVIDERS <kind>:<provider> ...         # e.g. collision:fcl constraint:goal_attraction robot:chain
#       PROVIDER_CLASSES <C++ classes...>       # the sdk::*Provider subclasses, in any order
#       PROVIDER_HEADERS <headers...>           # where those classes are declared
#       [VERSION <x.y.z>]                       # library version (default: PROJECT_VERSION)
#       [LIBRARIES <targets...>]                # third-party libraries of the algorithm code
#       [OUTPUT_DIRECTORY <dir>] [NO_INSTALL])
#
# Creates <name>_core (static, position-independent: the algorithm code, linkable by unit
# tests without loading a plugin) and <name> (the MODULE library the host loads). Both the
# Qt factory class and the metadata JSON it embeds are generated here: the metadata holds the
# SDK major/minor, the ABI tag (from a probe compiled with this project's flags), library name
# and version, and PROVIDERS; the factory creates one object of each PROVIDER_CLASSES. Nobody
# writes either by hand. The host checks that the providers the classes report match PROVIDERS.
#
# The TESTING_* options exist only so that the test suite can build deliberately broken
# plugins (SDK or ABI mismatch in the metadata, metadata that lists providers the code does
# not have, undefined symbols). Never use them for a real plugin. (A wrong IID needs no
# option: it is whatever the factory's Q_PLUGIN_METADATA names.)



function(_protoplan_abi_tag out_var)
  if(CMAKE_CONFIGURATION_TYPES)
    message(FATAL_ERROR "protoplan_add_plugin: multi-config generators are not supported "
                        "(the ABI tag depends on the build type)")
  endif()
  string(TOUPPER "${CMAKE_BUILD_TYPE}" _cfg)
  string(SHA1 _key "${CMAKE_CXX_COMPILER};${CMAKE_CXX_FLAGS};${CMAKE_BUILD_TYPE};${CMAKE_CXX_FLAGS_${_cfg}};${PROTOPLAN_SDK_INCLUDE_DIR}")
  if(DEFINED CACHE{_PROTOPLAN_ABI_TAG_${_key}})
    set(${out_var} "${_PROTOPLAN_ABI_TAG_${_key}}" PARENT_SCOPE)
    return()
  endif()
  set(CMAKE_TRY_COMPILE_CONFIGURATION ${CMAKE_BUILD_TYPE})
  try_run(_run_rc _compile_ok
    ${CMAKE_BINARY_DIR}/protoplan_abi_probe
    ${CMAKE_CURRENT_FUNCTION_LIST_DIR}/abi_probe.cpp
    COMPILE_DEFINITIONS "-I${PROTOPLAN_SDK_INCLUDE_DIR}"
    LINK_LIBRARIES Eigen3::Eigen
    CXX_STANDARD 20
    COMPILE_OUTPUT_VARIABLE _compile_out
    RUN_OUTPUT_VARIABLE _tag)
  if(NOT _compile_ok OR NOT _run_rc EQUAL 0)
    message(FATAL_ERROR "protoplan_add_plugin: could not compute the ABI tag:\n${_compile_out}")
  endif()
  string(STRIP "${_tag}" _tag)
  set(_PROTOPLAN_ABI_TAG_${_key} "${_tag}" CACHE INTERNAL "Protoplan ABI tag")
  set(${out_var} "${_tag}" PARENT_SCOPE)
endfunction()

function(protoplan_add_plugin name)
  set(options NO_INSTALL TESTING_NO_DEFS)
  set(one VERSION OUTPUT_DIRECTORY TESTING_SDK_MAJOR TESTING_SDK_MINOR TESTING_ABI_TAG)
  set(multi SOURCES PROVIDERS PROVIDER_CLASSES PROVIDER_HEADERS LIBRARIES TESTING_EXTRA_PROVIDERS)
  cmake_parse_arguments(PARSE_ARGV 1 arg "${options}" "${one}" "${multi}")
  if(NOT arg_PROVIDER_CLASSES OR NOT arg_PROVIDER_HEADERS)
    message(FATAL_ERROR "protoplan_add_plugin(${name}): PROVIDER_CLASSES and PROVIDER_HEADERS are required")
  endif()
  if(NOT name MATCHES "^[A-Za-z_][A-Za-z0-9_]*$")
    message(FATAL_ERROR "protoplan_add_plugin(${name}): the name must be a C identifier")
  endif()
  if(NOT arg_PROVIDERS)
    message(FATAL_ERROR "protoplan_add_plugin(${name}): PROVIDERS is required")
  endif()
  if(NOT arg_VERSION)
    set(arg_VERSION "${PROJECT_VERSION}")
  endif()
  if(NOT arg_VERSION)
    set(arg_VERSION "0.0.0")
  endif()
  if(NOT arg_OUTPUT_DIRECTORY)
    if(DEFINED PROTOPLAN_PLUGIN_OUTPUT_DIR)
      set(arg_OUTPUT_DIRECTORY "${PROTOPLAN_PLUGIN_OUTPUT_DIR}")
    else()
      set(arg_OUTPUT_DIRECTORY "${CMAKE_CURRENT_BINARY_DIR}")
    endif()
  endif()

  _protoplan_abi_tag(abi_tag)
  set(sdk_major ${PROTOPLAN_SDK_VERSION_MAJOR})
  set(sdk_minor ${PROTOPLAN_SDK_VERSION_MINOR})
  if(DEFINED arg_TESTING_SDK_MAJOR)
    set(sdk_major ${arg_TESTING_SDK_MAJOR})
  endif()
  if(DEFINED arg_TESTING_SDK_MINOR)
    set(sdk_minor ${arg_TESTING_SDK_MINOR})
  endif()
  if(DEFINED arg_TESTING_ABI_TAG)
    set(abi_tag "${arg_TESTING_ABI_TAG}")
  endif()

  set(providers_json "")
  foreach(p IN LISTS arg_PROVIDERS arg_TESTING_EXTRA_PROVIDERS)
    string(REPLACE ":" ";" parts "${p}")
    list(LENGTH parts n)
    if(NOT n EQUAL 2)
      message(FATAL_ERROR "protoplan_add_plugin(${name}): provider '${p}' is not <kind>:<name>")
    endif()
    list(GET parts 0 kind)
    list(GET parts 1 pname)
    if(NOT kind MATCHES "^(importer|collision|dynamics|solver|constraint|sampler|robot)$")
      message(FATAL_ERROR "protoplan_add_plugin(${name}): unknown provider kind '${kind}'")
    endif()
    if(providers_json)
      string(APPEND providers_json ",\n")
    endif()
    string(APPEND providers_json
      "      {\"kind\": \"${kind}\", \"name\": \"${pname}\", \"version\": \"${arg_VERSION}\"}")
  endforeach()

  set(meta_dir "${CMAKE_CURRENT_BINARY_DIR}/${name}_metadata")
  file(CONFIGURE OUTPUT "${meta_dir}/protoplan_plugin_metadata.json" CONTENT
"{
  \"protoplan\": {
    \"sdk\": {\"major\": ${sdk_major}, \"minor\": ${sdk_minor}},
    \"abi\": \"${abi_tag}\",
    \"library\": {\"name\": \"${name}\", \"version\": \"${arg_VERSION}\"},
    \"providers\": [
${providers_json}
    ]
  }
}
" @ONLY)

  set(core_sources ${arg_SOURCES})
  if(core_sources)
    add_library(${name}_core STATIC ${core_sources})
    target_link_libraries(${name}_core PUBLIC protoplan::sdk ${arg_LIBRARIES})
    target_include_directories(${name}_core PUBLIC ${CMAKE_CURRENT_SOURCE_DIR})
    target_compile_definitions(${name}_core PUBLIC PROTOPLAN_PLUGIN_VERSION="${arg_VERSION}")
    set_target_properties(${name}_core PROPERTIES POSITION_INDEPENDENT_CODE ON
      CXX_VISIBILITY_PRESET hidden VISIBILITY_INLINES_HIDDEN ON)
  endif()

  set(_pp_name ${name})
  set(_pp_includes "")
  foreach(h IN LISTS arg_PROVIDER_HEADERS)
    string(APPEND _pp_includes "#include \"${h}\"\n")
  endforeach()
  list(JOIN arg_PROVIDER_CLASSES ", " _pp_classes)
  configure_file("${CMAKE_CURRENT_FUNCTION_LIST_DIR}/plugin_factory.h.in"
                 "${meta_dir}/protoplan_factory_${name}.h" @ONLY)
  file(CONFIGURE OUTPUT "${meta_dir}/protoplan_factory_${name}.cpp" CONTENT
       "#include \"protoplan_factory_${name}.h\"\n" @ONLY)
  add_library(${name} MODULE "${meta_dir}/protoplan_factory_${name}.h" "${meta_dir}/protoplan_factory_${name}.cpp")
  set_target_properties(${name} PROPERTIES
    AUTOMOC ON
    PREFIX ""
    LIBRARY_OUTPUT_DIRECTORY "${arg_OUTPUT_DIRECTORY}"
    CXX_VISIBILITY_PRESET hidden
    VISIBILITY_INLINES_HIDDEN ON
    BUILD_RPATH "$ORIGIN/../..;${PROTOPLAN_SDK_LIBRARY_DIR}"
    INSTALL_RPATH "$ORIGIN/../..")
  target_include_directories(${name} PRIVATE "${meta_dir}" ${CMAKE_CURRENT_SOURCE_DIR})
  target_compile_definitions(${name} PRIVATE PROTOPLAN_PLUGIN_VERSION="${arg_VERSION}")
  if(core_sources)
    target_link_libraries(${name} PRIVATE ${name}_core)
  endif()
  target_link_libraries(${name} PRIVATE protoplan::sdk_qt ${arg_LIBRARIES})
  # Not under sanitizers (this build's flags, or an installed SDK built with them, whose
  # target then asks for them): their runtime is linked into the executable, so a shared
  # library leaves its symbols undefined until it is loaded there.
  get_target_property(_protoplan_sdk_link protoplan::sdk INTERFACE_LINK_OPTIONS)
  if(NOT arg_TESTING_NO_DEFS AND NOT CMAKE_CXX_FLAGS MATCHES "-fsanitize=" AND NOT "${_protoplan_sdk_link}" MATCHES "-fsanitize=")
    target_link_options(${name} PRIVATE "LINKER:-z,defs")
  endif()
  if(NOT arg_NO_INSTALL AND DEFINED PROTOPLAN_PLUGIN_INSTALL_DIR)
    install(TARGETS ${name} LIBRARY DESTINATION "${PROTOPLAN_PLUGIN_INSTALL_DIR}")
  endif()
endfunction()
