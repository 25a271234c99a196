protoplan_add_plugin(sampler_raster
  SOURCES raster_layout.h raster_layout.cpp raster_sampler.h raster_sampler.cpp
  PROVIDERS sampler:raster_strokes
  PROVIDER_CLASSES protoplan::plugins::sampler_raster::RasterSamplerProvider
  PROVIDER_HEADERS raster_sampler.h)
