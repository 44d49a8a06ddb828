# cmake/stages.cmake: the stage files (stages/*.c), the registry, and their tests.
list(APPEND UF_SOURCES
  stages/registry.c
)
