# A robot kind from outside the host (tests/integration/test_robot_kind.cpp): a plugin that adds
# the "box" robot entry; nothing in app/ knows it.
protoplan_add_plugin(test_robot_kind
  SOURCES box_robot_builder.h box_robot_builder.cpp
  PROVIDERS robot:box
  PROVIDER_CLASSES protoplan::tests::robot_kind::BoxRobotBuilder
  PROVIDER_HEADERS box_robot_builder.h
  OUTPUT_DIRECTORY ${CMAKE_CURRENT_BINARY_DIR}/../robot_kind_plugin NO_INSTALL)
