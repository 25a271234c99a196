# yaml-cpp rather than a hand-written reader or libyaml: MoveIt writes its planning scenes with
# yaml-cpp itself, it gives every node its line and column (node.Mark()), so a broken scene is
# an error at its place, and it is one small Debian package (libyaml-cpp-dev). Debian 12's
# 0.7 exports the target `yaml-cpp`; 0.8 renamed it `yaml-cpp::yaml-cpp`.
find_package(yaml-cpp REQUIRED)
if(TARGET yaml-cpp::yaml-cpp)
  set(_moveit_scene_yaml yaml-cpp::yaml-cpp)
else()
  set(_moveit_scene_yaml yaml-cpp)
endif()
protoplan_add_plugin(importer_moveit_scene
  SOURCES primitives.h primitives.cpp scene_reader.h scene_reader.cpp moveit_scene_importer.h moveit_scene_importer.cpp
  PROVIDERS importer:moveit_scene
  PROVIDER_CLASSES protoplan::plugins::importer_moveit_scene::MoveitSceneImporterProvider
  PROVIDER_HEADERS moveit_scene_importer.h
  LIBRARIES ${_moveit_scene_yaml})
