# OMPL (Debian libompl-dev, 1.5): its CMake config lists the Boost libraries libompl itself
# needs, whose development links Debian does not install with it (TOOLCHAIN.md); the plugin
# links libompl alone (the first entry of OMPL_LIBRARIES), whose own dependencies load with it.
find_package(ompl CONFIG REQUIRED)
list(GET OMPL_LIBRARIES 0 _sampler_ompl_lib)
protoplan_add_plugin(sampler_ompl
  SOURCES planners.h planners.cpp spaces.h spaces.cpp validity.h validity.cpp ompl_sampler.h ompl_sampler.cpp
  PROVIDERS sampler:ompl
  PROVIDER_CLASSES protoplan::plugins::sampler_ompl::OmplSamplerProvider
  PROVIDER_HEADERS ompl_sampler.h
  LIBRARIES ${_sampler_ompl_lib})
target_include_directories(sampler_ompl_core SYSTEM PUBLIC ${OMPL_INCLUDE_DIR})
