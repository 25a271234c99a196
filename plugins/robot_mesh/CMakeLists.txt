protoplan_add_plugin(robot_mesh
  SOURCES mesh_robot_builder.h mesh_robot_builder.cpp
  PROVIDERS robot:mesh
  PROVIDER_CLASSES protoplan::plugins::robot_mesh::MeshRobotBuilder
  PROVIDER_HEADERS mesh_robot_builder.h)
