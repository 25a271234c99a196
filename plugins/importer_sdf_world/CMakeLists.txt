# tinyxml2, not libsdformat: measured (docs/importers_libraries.md), libsdformat 12's
# Root::Load alone takes about 1.5 s on the small house (this reader: 4 ms, 14-22 ms with its
# meshes), fails that world on one link's inertia, resolves includes inside included models
# without the request's roots and drops their errors (printed on stderr, not returned), gives
# no line for malformed XML, and overflows its stack on a model that includes itself. tinyxml2
# reports the line of every element (a broken world, a missing model or mesh is an error at its
# line). Meshes are read by the host's other importers (ImportRequest::importNested), so assimp
# is not linked here.
find_package(tinyxml2 REQUIRED)
protoplan_add_plugin(importer_sdf_world
  SOURCES sdf_reader.h sdf_reader.cpp sdf_world_importer.h sdf_world_importer.cpp
  PROVIDERS importer:sdf_world
  PROVIDER_CLASSES protoplan::plugins::importer_sdf_world::SdfWorldImporterProvider
  PROVIDER_HEADERS sdf_world_importer.h
  LIBRARIES tinyxml2::tinyxml2)
