# yaml-cpp reads MoveIt motion-plan requests (moveit_request.cpp), as importer_moveit_scene reads
# MoveIt's planning scenes; Debian 12's 0.7 exports the target `yaml-cpp`, 0.8 `yaml-cpp::yaml-cpp`.
find_package(yaml-cpp REQUIRED)
if(TARGET yaml-cpp::yaml-cpp)
  set(_robot_urdf_yaml yaml-cpp::yaml-cpp)
else()
  set(_robot_urdf_yaml yaml-cpp)
endif()
protoplan_add_plugin(robot_urdf
  SOURCES articulated.h articulated.cpp moveit_request.h moveit_request.cpp urdf_robot_builder.h urdf_robot_builder.cpp
  PROVIDERS robot:urdf
  PROVIDER_CLASSES protoplan::plugins::robot_urdf::UrdfRobotBuilder
  PROVIDER_HEADERS urdf_robot_builder.h
  LIBRARIES ${_robot_urdf_yaml})
