# cmake/binary.cmake: mesh → binary volume and binary → curvature kernels (Step 0).
uf_add_library(uf_binary
  SOURCES
    stages/core/voxelize.c
    stages/core/binary_curvature.c
  DEPS uf_volume uf_mesh uf_engine)

uf_add_test(voxelize_test SOURCES tests/core/voxelize_test.c LIBS uf_binary)
uf_add_test(binary_curvature_test SOURCES tests/core/binary_curvature_test.c LIBS uf_binary)
