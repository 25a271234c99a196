protoplan_add_plugin(robot_chain
  SOURCES chain_robot_builder.h chain_robot_builder.cpp
  PROVIDERS robot:chain robot:cable
  PROVIDER_CLASSES protoplan::plugins::robot_chain::ChainRobotBuilder protoplan::plugins::robot_chain::CableRobotBuilder
  PROVIDER_HEADERS chain_robot_builder.h)
