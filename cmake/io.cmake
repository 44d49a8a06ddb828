# cmake/io.cmake: the volume and record types, MAT and TIFF io, colormaps, and the
# volume/record publish converters (stages/core/).
uf_add_library(uf_io
  SOURCES
    stages/core/artifact_record.c
    stages/core/artifact_volume.c
    stages/core/colormap.c
    stages/core/mat_io.c
    stages/core/record.c
    stages/core/record_json.c
    stages/core/tiff_io.c
    stages/core/volume.c
  DEPS uf_engine PkgConfig::TIFF PkgConfig::MATIO)
# No contraction into FMA: the colormap tables must equal matplotlib's bit for bit.
target_compile_options(uf_io PRIVATE -ffp-contract=off)

uf_add_test(volume_test SOURCES tests/core/volume_test.c LIBS uf_io)
uf_add_test(record_test SOURCES tests/core/record_test.c LIBS uf_io)
uf_add_test(mat_io_test SOURCES tests/core/mat_io_test.c LIBS uf_io)
uf_add_test(tiff_io_test SOURCES tests/core/tiff_io_test.c LIBS uf_io)
uf_add_test(colormap_test SOURCES tests/core/colormap_test.c LIBS uf_io)
