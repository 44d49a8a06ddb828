# cmake/uv.cmake: Step 4 — the weighted sphere rotation (LAPACK dsyevd), closest points on a
# triangle mesh, the uv grid with its aspect-ratio searches (stages/core/), the image
# artifact's PNG publishing (libpng), and their kernel tests and benchmark.
find_library(LAPACK_LIBRARY lapack REQUIRED)
uf_add_library(uf_uv
  SOURCES
    stages/core/artifact_image.c
    stages/core/mesh_locate.c
    stages/core/sphere_rotation.c
    stages/core/uv_aspect.c
    stages/core/uv_map.c
  DEPS uf_io uf_engine PkgConfig::CJSON PkgConfig::PNG PkgConfig::TIFF ${LAPACK_LIBRARY})

# ---- kernel tests ----
uf_add_test(sphere_rotation_test SOURCES tests/core/sphere_rotation_test.c tests/core/pycheck.c
            LIBS uf_uv uf_io uf_engine PkgConfig::MATIO)
uf_add_test(mesh_locate_test SOURCES tests/core/mesh_locate_test.c tests/core/pycheck.c LIBS uf_uv uf_engine)
uf_add_test(uv_map_test SOURCES tests/core/uv_map_test.c tests/core/pycheck.c LIBS uf_uv uf_engine PkgConfig::MATIO)
uf_add_test(uv_aspect_test SOURCES tests/core/uv_aspect_test.c tests/core/pycheck.c LIBS uf_uv uf_engine)
uf_add_test(artifact_image_test SOURCES tests/core/artifact_image_test.c tests/core/pycheck.c LIBS uf_uv uf_io uf_engine PkgConfig::PNG)

# ---- stage tests (the stage files are in cmake/stages.cmake) ----
foreach(t compute_mean_curvature curvature_weights optimize_sphere_rotation_from_weights
          apply_optimized_sphere_rotation_from_weights uv_map_sphere_surface_parameterization)
  uf_add_test(${t}_test SOURCES tests/stages/${t}_test.c tests/stages/stage_harness.c
              LIBS uf_stages uf_uv uf_io uf_mesh uf_engine PkgConfig::MATIO)
endforeach()
