# Deliberately broken plugins, each of which the host must reject with a reason and survive.
set(dir ${CMAKE_CURRENT_BINARY_DIR}/../broken_plugins)

function(broken_plugin name provider)
  cmake_parse_arguments(arg "" "" "OPTIONS;DEFINES" ${ARGN})
  protoplan_add_plugin(${name}
    PROVIDERS sampler:${provider}
    PROVIDER_CLASSES protoplan::tests::broken::BrokenSamplerProvider
    PROVIDER_HEADERS broken_provider.h
    OUTPUT_DIRECTORY ${dir} NO_INSTALL ${arg_OPTIONS})
  target_compile_definitions(${name} PRIVATE BROKEN_PROVIDER_NAME="${provider}" ${arg_DEFINES})
  target_include_directories(${name} PRIVATE ${CMAKE_CURRENT_SOURCE_DIR})
endfunction()

broken_plugin(broken_wrong_iid wrong_iid DEFINES PROTOPLAN_FACTORY_IID="org.example.NotProtoplan/1")
math(EXPR _previous_major "${PROTOPLAN_SDK_VERSION_MAJOR} - 1")
broken_plugin(broken_sdk_major sdk_major OPTIONS TESTING_SDK_MAJOR ${_previous_major})
broken_plugin(broken_newer_minor newer_minor OPTIONS TESTING_SDK_MINOR 99)
broken_plugin(broken_abi_tag abi_tag OPTIONS TESTING_ABI_TAG "msvc19-msvcrt-debug-eigen32")
broken_plugin(broken_duplicate waypoints)
broken_plugin(broken_metadata_mismatch metadata_mismatch OPTIONS TESTING_EXTRA_PROVIDERS sampler:ghost)
broken_plugin(broken_undefined_symbol undefined_symbol OPTIONS TESTING_NO_DEFS DEFINES BROKEN_UNDEFINED_SYMBOL)
# Accepted: proves a good plugin in the same folder still loads.
broken_plugin(valid_test_plugin valid_test_sampler)

add_library(not_a_plugin SHARED not_a_plugin.cpp)
set_target_properties(not_a_plugin PROPERTIES PREFIX "" LIBRARY_OUTPUT_DIRECTORY ${dir})
file(MAKE_DIRECTORY ${dir})
file(WRITE ${dir}/garbage.so "this is not an ELF file\n")

add_custom_target(broken_plugins_all DEPENDS broken_wrong_iid broken_sdk_major broken_newer_minor
  broken_abi_tag broken_duplicate broken_metadata_mismatch broken_undefined_symbol valid_test_plugin
  not_a_plugin)
