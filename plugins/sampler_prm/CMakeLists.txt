protoplan_add_plugin(sampler_prm
  SOURCES roadmap.h roadmap.cpp prm_sampler.h prm_sampler.cpp
  PROVIDERS sampler:prm
  PROVIDER_CLASSES protoplan::plugins::sampler_prm::PrmSamplerProvider
  PROVIDER_HEADERS prm_sampler.h)
