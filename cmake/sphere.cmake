# cmake/sphere.cmake: Steps 2 and 3 — the iterative Tutte spherical map, the area and
# uniform distortion relaxations and the parameterisation distortion measures
# (stages/core/), with their kernel and stage tests.
uf_add_library(uf_sphere
  SOURCES
    stages/core/area_distortion_flow.c
    stages/core/param_distortion.c
    stages/core/tutte_sphere.c
    stages/core/uniform_distortion_flow.c
  DEPS uf_cmcf uf_mesh uf_engine)

# ---- kernel tests ----
uf_add_test(tutte_sphere_test SOURCES tests/core/tutte_sphere_test.c LIBS uf_sphere uf_cmcf uf_mesh uf_engine PkgConfig::MATIO)
uf_add_test(area_distortion_flow_test SOURCES tests/core/area_distortion_flow_test.c LIBS uf_sphere uf_cmcf uf_mesh uf_engine PkgConfig::MATIO)
uf_add_test(param_distortion_test SOURCES tests/core/param_distortion_test.c tests/core/pycheck.c LIBS uf_sphere uf_cmcf uf_mesh uf_engine PkgConfig::MATIO)
