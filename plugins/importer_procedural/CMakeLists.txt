protoplan_add_plugin(importer_procedural
  SOURCES shapes.h shapes.cpp thread.h thread.cpp procedural_importer.h procedural_importer.cpp
  PROVIDERS importer:procedural
  PROVIDER_CLASSES protoplan::plugins::importer_procedural::ProceduralImporterProvider
  PROVIDER_HEADERS procedural_importer.h)
