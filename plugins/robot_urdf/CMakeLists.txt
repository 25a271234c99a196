protoplan_add_plugin(robot_urdf
  SOURCES articulated.h articulated.cpp urdf_robot_builder.h urdf_robot_builder.cpp
  PROVIDERS robot:urdf
  PROVIDER_CLASSES protoplan::plugins::robot_urdf::UrdfRobotBuilder
  PROVIDER_HEADERS urdf_robot_builder.h)
