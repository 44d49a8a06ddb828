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
    stages/core/upsample.c
  DEPS uf_engine)
