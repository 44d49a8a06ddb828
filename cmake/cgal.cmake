# cmake/cgal.cmake: the CGAL shim (uf_cgal, the only C++ in the project), the geometry
# kernels around it (uf_geom: ACVD, upsampling, closest-point transfer), their tests.
# The shim is compiled -O2 without -g and without NDEBUG (CGAL's preconditions throw, and the
# shim turns the exceptions into errors); CXX is enabled here only.
enable_language(CXX)
find_package(CGAL REQUIRED)
set(CMAKE_CXX_STANDARD 17)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
foreach(cfg DEBUG RELEASE RELWITHDEBINFO MINSIZEREL)
  set(CMAKE_CXX_FLAGS_${cfg} "-O2")
endforeach()

add_library(uf_cgal STATIC stages/cgal/cgal_shim.cpp)
target_include_directories(uf_cgal PUBLIC ${CMAKE_SOURCE_DIR})
target_compile_options(uf_cgal PRIVATE -O2 -Wall -Wno-deprecated-declarations)
target_link_libraries(uf_cgal PRIVATE CGAL::CGAL PUBLIC uf_engine stdc++ ${MATH_LIBRARY})

uf_add_test(core_cgal_shim_test SOURCES tests/core/cgal_shim_test.c LIBS uf_cgal uf_mesh uf_engine)

uf_add_library(uf_geom
  SOURCES
    stages/core/acvd.c
    stages/core/closest_point.c
    stages/core/surface_remesh.c
    stages/core/upsample.c
  DEPS uf_cgal uf_mesh uf_engine)
uf_add_test(core_upsample_test SOURCES tests/core/upsample_test.c LIBS uf_geom uf_mesh uf_engine)
uf_add_test(core_surface_remesh_test SOURCES tests/core/surface_remesh_test.c LIBS uf_geom uf_mesh uf_engine)
uf_add_test(core_acvd_test SOURCES tests/core/acvd_test.c tests/core/pycheck.c LIBS uf_geom uf_mesh uf_engine)

# ---- the stages' tests (the stage files are in cmake/stages.cmake) ----
uf_add_test(marching_cubes_mesh_binary_test
  SOURCES tests/stages/marching_cubes_mesh_binary_test.c tests/stages/stage_harness.c LIBS uf_stages uf_engine
  LABELS slow)
uf_add_test(incremental_isotropic_remesh_test
  SOURCES tests/stages/incremental_isotropic_remesh_test.c tests/stages/stage_harness.c LIBS uf_stages uf_engine)
uf_add_test(transfer_mesh_measurements_test
  SOURCES tests/stages/transfer_mesh_measurements_test.c tests/stages/stage_harness.c LIBS uf_stages uf_engine)
