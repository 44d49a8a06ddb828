# cmake/mesh.cmake: the mesh type, mesh readers/writers, artifacts (stages/core/).
list(APPEND UF_SOURCES
  stages/core/artifact.c
)
