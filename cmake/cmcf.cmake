# cmake/cmcf.cmake: Laplacians (cotangent, robust), the CHOLMOD wrapper, curvature measures,
# peak finding and the cMCF kernel (stages/core/), and the convergence plot (cairo).
pkg_check_modules(CAIRO REQUIRED IMPORTED_TARGET cairo cairo-svg cairo-png)
uf_add_library(uf_cmcf
  SOURCES
    stages/core/cmcf.c
    stages/core/curvature_measures.c
    stages/core/curve_plot.c
    stages/core/find_peaks.c
    stages/core/laplacian.c
    stages/core/robust_laplacian.c
    stages/core/sparse.c
  DEPS uf_engine ${CHOLMOD_LIBRARY} ${UMFPACK_LIBRARY} ${SUITESPARSECONFIG_LIBRARY} PkgConfig::CAIRO)
# The per-vertex curvature measures run in parallel when OpenMP is there (each vertex by one
# thread: bit-identical results for any thread count); no FMA contraction, so results do not
# depend on the CPU the build runs on.
target_compile_options(uf_cmcf PRIVATE -ffp-contract=off)
set_source_files_properties(stages/core/curvature_measures.c stages/core/cmcf.c PROPERTIES COMPILE_OPTIONS -O3)
find_package(OpenMP COMPONENTS C)
if(OpenMP_C_FOUND)
  target_link_libraries(uf_cmcf PUBLIC OpenMP::OpenMP_C)
endif()

# ---- kernel tests ----
uf_add_test(laplacian_test SOURCES tests/core/laplacian_test.c LIBS uf_cmcf uf_engine)
uf_add_test(robust_laplacian_test SOURCES tests/core/robust_laplacian_test.c LIBS uf_cmcf uf_engine)
uf_add_test(find_peaks_test SOURCES tests/core/find_peaks_test.c LIBS uf_cmcf uf_engine PkgConfig::MATIO)
uf_add_test(sparse_test SOURCES tests/core/sparse_test.c LIBS uf_cmcf uf_engine)
uf_add_test(curve_plot_test SOURCES tests/core/curve_plot_test.c LIBS uf_cmcf uf_engine)
uf_add_test(curvature_measures_test SOURCES tests/core/curvature_measures_test.c LIBS uf_cmcf uf_engine)
uf_add_test(cmcf_test SOURCES tests/core/cmcf_test.c LIBS uf_cmcf uf_engine PkgConfig::MATIO)

# ---- stage tests (the stage files are in cmake/stages.cmake) ----
uf_add_test(conformalized_mean_curvature_flow_test
  SOURCES tests/stages/conformalized_mean_curvature_flow_test.c
  LIBS uf_stages uf_cmcf uf_io uf_mesh uf_engine PkgConfig::MATIO)
uf_add_test(find_all_curvature_cutoff_index_test
  SOURCES tests/stages/find_all_curvature_cutoff_index_test.c
  LIBS uf_stages uf_cmcf uf_io uf_mesh uf_engine PkgConfig::MATIO)
uf_add_test(select_cmcf_reference_test
  SOURCES tests/stages/select_cmcf_reference_test.c
  LIBS uf_stages uf_cmcf uf_io uf_mesh uf_engine)
