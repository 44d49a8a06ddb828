# cmake/volume.cmake: sources and tests of this area (list(APPEND UF_SOURCES ...), uf_add_test(...))
