protoplan_add_plugin(importer_assimp
  SOURCES assimp_importer.h assimp_importer.cpp
  PROVIDERS importer:assimp
  PROVIDER_CLASSES protoplan::plugins::importer_assimp::AssimpImporterProvider
  PROVIDER_HEADERS assimp_importer.h
  LIBRARIES assimp::assimp)
