# cmake/bench.cmake: benchmarks under bench/ (figures, not pass/fail; not in ctest).
# They are built with everything else so that they keep compiling (-DUF_BENCH=OFF skips
# them). `bench_build` builds them all; `bench` runs them, one after another only when built
# with -j 1 (a Makefile generator runs independent targets in parallel, and two benchmarks
# sharing the two cores give wrong figures): bench/run.sh does both steps.
#   uf_add_bench(NAME SOURCES src... [LIBS lib...] [ARGS arg...])
option(UF_BENCH "build the benchmarks under bench/" ON)
if(UF_BENCH)
  add_custom_target(bench)
  add_custom_target(bench_build)
endif()

function(uf_add_bench name)
  if(NOT UF_BENCH)
    return()
  endif()
  cmake_parse_arguments(B "" "" "SOURCES;LIBS;ARGS" ${ARGN})
  add_executable(${name} ${B_SOURCES})
  target_include_directories(${name} PRIVATE ${CMAKE_SOURCE_DIR})
  target_compile_options(${name} PRIVATE ${UF_WARNINGS})
  target_link_libraries(${name} PRIVATE ${B_LIBS} ${MATH_LIBRARY})
  add_custom_target(run_${name} COMMAND ${name} ${B_ARGS} DEPENDS ${name} USES_TERMINAL
                    COMMENT "benchmark ${name}")
  add_dependencies(bench run_${name})
  add_dependencies(bench_build ${name})
endfunction()

# ---- benchmarks, sorted ----
uf_add_bench(active_contour_bench SOURCES bench/active_contour_bench.c LIBS uf_shrinkwrap uf_io
             ARGS ${CMAKE_SOURCE_DIR}/data/bleb_cell.obj 8.2)
uf_add_bench(cgal_bench SOURCES bench/cgal_bench.c
             LIBS uf_stage_harness uf_testkit ARGS 2)
uf_add_bench(cmcf_bench SOURCES bench/cmcf_bench.c LIBS uf_curvature uf_io
             ARGS ${CMAKE_SOURCE_DIR}/../shared --cell ${CMAKE_SOURCE_DIR}/data/bleb_cell.obj)
uf_add_bench(hash_bench SOURCES bench/hash_bench.c LIBS uf_engine)
uf_add_bench(marching_cubes_bench SOURCES bench/marching_cubes_bench.c LIBS uf_isosurface ARGS 200 256)
uf_add_bench(shrinkwrap_bench SOURCES bench/shrinkwrap_bench.c LIBS uf_shrinkwrap uf_io
             ARGS ${CMAKE_SOURCE_DIR}/data/bleb_cell.obj)
uf_add_bench(sphere_bench SOURCES bench/sphere_bench.c LIBS uf_sphere uf_curvature uf_io
             ARGS ${CMAKE_SOURCE_DIR}/../shared --cell ${CMAKE_SOURCE_DIR}/data/bleb_cell.obj)
uf_add_bench(uv_bench SOURCES bench/uv_bench.c LIBS uf_sphere uf_io PkgConfig::MATIO ARGS ${CMAKE_SOURCE_DIR}/../shared)
uf_add_bench(vs_reference_bench SOURCES bench/vs_reference_bench.c LIBS uf_sphere uf_curvature uf_io
             ARGS cmcf ${CMAKE_SOURCE_DIR}/data/bleb_cell_genus0.obj)
uf_add_bench(volume_bench SOURCES bench/volume_bench.c LIBS uf_volume ARGS 200 256)
# the engine around the stages (helper "run"): no-op reruns, overhead per executed stage
if(UF_BENCH)
  uf_add_bench(engine_bench SOURCES bench/engine_bench.c ARGS $<TARGET_FILE:uf_test_cli> 15)
  add_dependencies(engine_bench uf_test_cli)
endif()
uf_add_bench(topography_bench SOURCES bench/topography_bench.c LIBS uf_topography uf_io PkgConfig::MATIO
             ARGS ${CMAKE_SOURCE_DIR}/../shared)
