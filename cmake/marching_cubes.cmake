# cmake/marching_cubes.cmake: marching cubes (stages/core/marching_cubes.c).
uf_add_library(uf_mc
  SOURCES
  DEPS uf_volume uf_mesh)
