protoplan_add_plugin(sampler_prm_contact
  SOURCES contact_roadmap.h contact_roadmap.cpp plane_cache.h plane_cache.cpp prm_contact_sampler.h prm_contact_sampler.cpp
  PROVIDERS sampler:prm_contact sampler:prm_random
  PROVIDER_CLASSES protoplan::plugins::sampler_prm_contact::PrmContactSamplerProvider
                   protoplan::plugins::sampler_prm_contact::PrmRandomSamplerProvider
  PROVIDER_HEADERS prm_contact_sampler.h)
