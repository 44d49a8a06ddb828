# cmake/engine.cmake: the workflow engine (engine/), its tests and test-only stages.
uf_add_library(uf_engine
  SOURCES
    engine/error.c
    engine/registry.c
  DEPS PkgConfig::YAML PkgConfig::CJSON PkgConfig::CRYPTO)
target_compile_definitions(uf_engine PUBLIC UF_VERSION="${PROJECT_VERSION}")
