# urdfdom (the ROS URDF parser, liburdfdom-dev) builds the model: the field's reading of URDF,
# mimic included. It keeps no positions, so tinyxml2 parses the text too: a malformed file is an
# error at tinyxml2's line, and every error (urdfdom's rejections and the checks urdfdom does not
# make) is placed at the element it is about. console_bridge is urdfdom's log, captured so that
# its messages become diagnostics instead of stderr. The SRDF is read with tinyxml2.
find_package(tinyxml2 REQUIRED)
find_package(urdfdom REQUIRED)
find_package(console_bridge REQUIRED)
protoplan_add_plugin(importer_urdf
  SOURCES urdf_model.h urdf_parser.cpp package_resolver.h package_resolver.cpp urdf_importer.h urdf_importer.cpp
  PROVIDERS importer:urdf
  PROVIDER_CLASSES protoplan::plugins::importer_urdf::UrdfImporterProvider
  PROVIDER_HEADERS urdf_importer.h
  LIBRARIES tinyxml2::tinyxml2 urdfdom::urdfdom_model console_bridge::console_bridge)
