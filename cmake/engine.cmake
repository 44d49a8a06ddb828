# cmake/engine.cmake: the workflow engine (engine/), its tests and test-only stages.
list(APPEND UF_SOURCES
  engine/error.c
  engine/registry.c
)
