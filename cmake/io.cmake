# cmake/io.cmake: records, MAT and TIFF io, colormaps (stages/core/).
uf_add_library(uf_io
  SOURCES
  DEPS uf_engine PkgConfig::TIFF PkgConfig::MATIO)
