# cmake/mesh.cmake: the mesh type, mesh io and topology (stages/core/mesh*.c).
uf_add_library(uf_mesh
  SOURCES
  DEPS uf_engine)
