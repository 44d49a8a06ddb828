# cmake/marching_cubes.cmake: marching cubes (stages/core/marching_cubes.c) and its tests.
uf_add_library(uf_mc
  SOURCES
    stages/core/marching_cubes.c
    stages/core/marching_cubes_tables.c
  DEPS uf_volume uf_mesh)
target_compile_options(uf_mc PRIVATE -O3 -ffp-contract=off)

uf_add_test(core_marching_cubes_test
  SOURCES tests/core/marching_cubes_test.c tests/core/pycheck.c
  LIBS uf_mc uf_volume uf_engine
  LABELS slow)
