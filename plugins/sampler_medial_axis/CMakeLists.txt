protoplan_add_plugin(sampler_medial_axis
  SOURCES voxel_field.h voxel_field.cpp medial_path.h medial_path.cpp medial_axis_sampler.h medial_axis_sampler.cpp
  PROVIDERS sampler:medial_axis
  PROVIDER_CLASSES protoplan::plugins::sampler_medial_axis::MedialAxisSamplerProvider
  PROVIDER_HEADERS medial_axis_sampler.h)
