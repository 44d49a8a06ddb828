# cmake/shrinkwrap.cmake: the genus-0 shrinkwrap family (spec step1b): the attraction field,
# the active contour with its kd-tree chamfer, the punch-out detector and repair, the driver.
# One block per library; each block is added once its sources exist and compile.

# ---- uf_attract: stages/core/attract_field.c ----
uf_add_library(uf_attract SOURCES stages/core/attract_field.c DEPS uf_volume uf_engine)
# As uf_volume: no FMA contraction, so the field does not depend on the build machine's CPU.
target_compile_options(uf_attract PRIVATE -O3 -ffp-contract=off)
find_package(OpenMP COMPONENTS C)
if(OpenMP_C_FOUND)
  target_link_libraries(uf_attract PUBLIC OpenMP::OpenMP_C)
endif()
uf_add_test(core_attract_field_test
  SOURCES tests/core/attract_field_test.c tests/core/pycheck.c
  LIBS uf_attract uf_volume uf_engine)

# ---- uf_contour: stages/core/active_contour.c, stages/core/kdtree.c ----
uf_add_library(uf_contour SOURCES stages/core/kdtree.c stages/core/active_contour.c DEPS uf_attract uf_cmcf uf_engine)
# No FMA contraction (results independent of the build CPU); the kd-tree queries run in
# parallel with OpenMP (each query by one thread: identical results for any thread count).
target_compile_options(uf_contour PRIVATE -O3 -ffp-contract=off)
find_package(OpenMP COMPONENTS C)
if(OpenMP_C_FOUND)
  target_link_libraries(uf_contour PUBLIC OpenMP::OpenMP_C)
endif()
uf_add_test(kdtree_test SOURCES tests/core/kdtree_test.c tests/core/pycheck.c LIBS uf_contour uf_engine)
uf_add_test(active_contour_test SOURCES tests/core/active_contour_test.c
  LIBS uf_contour uf_binary uf_attract uf_cmcf uf_engine)

# ---- uf_punchout: remove_nonshrinkwrap_triangles kernels ----
uf_add_library(uf_punchout
  SOURCES
    stages/core/hole_patch.c
    stages/core/nonshrinkwrap.c
    stages/core/nonshrinkwrap_voxels.c
    stages/core/principal_curvature.c
  DEPS uf_cmcf uf_volume uf_mesh uf_engine)
# No FMA contraction (results independent of the CPU); the curvature fits run in parallel
# (each vertex by one thread: bit-identical for any thread count).
target_compile_options(uf_punchout PRIVATE -O3 -ffp-contract=off)
find_package(OpenMP COMPONENTS C)
if(OpenMP_C_FOUND)
  target_link_libraries(uf_punchout PUBLIC OpenMP::OpenMP_C)
endif()
uf_add_test(punchout_test SOURCES tests/core/punchout_test.c tests/core/pycheck.c LIBS uf_punchout uf_mesh uf_engine)

# ---- uf_shrinkwrap: stages/core/shrinkwrap.c ----
uf_add_library(uf_shrinkwrap
  SOURCES stages/core/shrinkwrap.c stages/core/alphawrap_genus0.c stages/core/field_weight.c
  DEPS uf_contour uf_attract uf_sphere uf_geom uf_binary uf_mesh uf_engine)  # uf_sphere: the surface centroid
uf_add_test(shrinkwrap_test SOURCES tests/core/shrinkwrap_test.c LIBS uf_shrinkwrap uf_mc uf_engine LABELS slow)
uf_add_test(field_weight_test SOURCES tests/core/field_weight_test.c tests/core/pycheck.c LIBS uf_shrinkwrap uf_engine)
