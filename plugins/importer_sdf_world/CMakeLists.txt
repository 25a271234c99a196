# tinyxml2, as importer_urdf: it reports the line of every element (a broken world, a missing
# model or mesh is an error at its line) and is already a dependency. libsdformat would add
# ignition-math and its own model-path lookup; meshes are read by the host's other importers
# (ImportRequest::importNested), so assimp is not linked here.
find_package(tinyxml2 REQUIRED)
protoplan_add_plugin(importer_sdf_world
  SOURCES sdf_reader.h sdf_reader.cpp sdf_world_importer.h sdf_world_importer.cpp
  PROVIDERS importer:sdf_world
  PROVIDER_CLASSES protoplan::plugins::importer_sdf_world::SdfWorldImporterProvider
  PROVIDER_HEADERS sdf_world_importer.h
  LIBRARIES tinyxml2::tinyxml2)
