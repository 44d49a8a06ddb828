# cmake/volume.cmake: the volume kernels (EDT, signed distance, Gaussian, gradient,
# morphology, interpolation) in stages/core/, and their tests.  The geo_volume type itself
# (stages/core/volume.c) is built in uf_io; these kernels work on plain arrays + dims.
uf_add_library(uf_volume
  SOURCES
    stages/core/edt.c
    stages/core/gaussian.c
    stages/core/gradient.c
    stages/core/interp3.c
    stages/core/morphology.c
    stages/core/signed_distance.c
  DEPS uf_engine)
# No contraction into FMA: results must not depend on the CPU the build runs on.
target_compile_options(uf_volume PRIVATE -O3 -ffp-contract=off)
find_package(OpenMP COMPONENTS C)
if(OpenMP_C_FOUND)
  target_link_libraries(uf_volume PUBLIC OpenMP::OpenMP_C)
endif()

foreach(t edt signed_distance gaussian gradient morphology interp3)
  uf_add_test(core_${t}_test
    SOURCES tests/core/${t}_test.c tests/core/pycheck.c
    LIBS uf_volume uf_engine)
endforeach()
