# cmake/volume.cmake: the volume type and kernels (EDT, Gaussian, gradient, morphology,
# interpolation) in stages/core/.
uf_add_library(uf_volume
  SOURCES
  DEPS uf_engine)
