protoplan_add_plugin(importer_assimp
  FACTORY factory.h
  SOURCES assimp_importer.h assimp_importer.cpp
  PROVIDERS importer:assimp
  LIBRARIES assimp::assimp)
