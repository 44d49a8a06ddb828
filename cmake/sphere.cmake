# cmake/sphere.cmake: Steps 2 and 3 — the iterative Tutte spherical map, the area and
# uniform distortion relaxations and the parameterisation distortion measures
# (stages/core/), with their kernel and stage tests.
uf_add_library(uf_sphere
  SOURCES
    stages/core/area_distortion_flow.c
    stages/core/intrinsic_mass.c
    stages/core/param_distortion.c
    stages/core/sphere_solve.c
    stages/core/tutte_sphere.c
    stages/core/uniform_distortion_flow.c
  DEPS uf_cmcf uf_mesh uf_engine)

# ---- kernel tests ----
uf_add_test(tutte_sphere_test SOURCES tests/core/tutte_sphere_test.c LIBS uf_sphere uf_cmcf uf_mesh uf_engine PkgConfig::MATIO)
uf_add_test(area_distortion_flow_test SOURCES tests/core/area_distortion_flow_test.c LIBS uf_sphere uf_cmcf uf_mesh uf_engine PkgConfig::MATIO)
uf_add_test(param_distortion_test SOURCES tests/core/param_distortion_test.c tests/core/pycheck.c LIBS uf_sphere uf_cmcf uf_mesh uf_engine PkgConfig::MATIO)

# ---- stage tests (the stage files are in cmake/stages.cmake once registered) ----
set(UF_SPHERE_STAGE_LIBS uf_stages uf_sphere uf_cmcf uf_io uf_mesh uf_engine PkgConfig::MATIO)
uf_add_test(iterative_tutte_spherical_map_test
  SOURCES tests/stages/iterative_tutte_spherical_map_test.c
  LIBS ${UF_SPHERE_STAGE_LIBS})
uf_add_test(area_distortion_flow_relax_sphere_test
  SOURCES tests/stages/area_distortion_flow_relax_sphere_test.c
  LIBS ${UF_SPHERE_STAGE_LIBS})
uf_add_test(uniform_distortion_flow_relax_sphere_test
  SOURCES tests/stages/uniform_distortion_flow_relax_sphere_test.c
  LIBS ${UF_SPHERE_STAGE_LIBS})
uf_add_test(measure_parameterization_distortion_test
  SOURCES tests/stages/measure_parameterization_distortion_test.c
  LIBS ${UF_SPHERE_STAGE_LIBS})
