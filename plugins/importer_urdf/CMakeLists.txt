# tinyxml2 rather than urdfdom: it reports the line of every element (broken URDF is an error
# with its line), it is one small library, and urdfdom would add console_bridge and its own
# parse errors without positions.
find_package(tinyxml2 REQUIRED)
protoplan_add_plugin(importer_urdf
  SOURCES urdf_model.h urdf_parser.cpp package_resolver.h package_resolver.cpp urdf_importer.h urdf_importer.cpp
  PROVIDERS importer:urdf
  PROVIDER_CLASSES protoplan::plugins::importer_urdf::UrdfImporterProvider
  PROVIDER_HEADERS urdf_importer.h
  LIBRARIES tinyxml2::tinyxml2)
