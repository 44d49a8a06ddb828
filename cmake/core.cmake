# cmake/core.cmake: the kernels, one library per folder of stages/core (uf_add_area in
# cmake/functions.cmake: every .c of the folder, every test of tests/core/<area>), bottom up.
# A kernel library links uf_base, the areas below it and third-party libraries; never the
# engine.  stages/core/base is uf_corebase (uf_base is the top-level base/): the small
# helpers several areas share (vectors, union-find, face measures, percentiles, fminbound,
# the 3x3 eigenproblem by LAPACK, the clocks).
uf_add_area(base LIBRARY uf_corebase DEPS uf_base ${LAPACK_LIBRARY})
uf_add_area(mesh DEPS uf_corebase TEST_LIBS uf_io)
uf_add_area(volume DEPS uf_base uf_corebase TEST_LIBS uf_isosurface uf_io)
uf_add_area(io DEPS uf_mesh uf_volume PkgConfig::TIFF PkgConfig::MATIO PkgConfig::ZLIB
            TEST_LIBS uf_glue)  # the io tests also check the publish converters (stages/glue)
uf_add_area(spatial DEPS uf_corebase)
uf_add_area(sparse DEPS uf_corebase ${UF_SUITESPARSE})
uf_add_area(plot DEPS uf_base PkgConfig::CAIRO)
uf_add_area(remesh DEPS uf_cgal uf_mesh TEST_LIBS uf_io)
uf_add_area(isosurface DEPS uf_mesh uf_volume TEST_LIBS uf_io)
uf_add_area(curvature DEPS uf_sparse uf_mesh TEST_LIBS uf_io PkgConfig::MATIO)
uf_add_area(sphere DEPS uf_sparse uf_spatial uf_mesh uf_corebase TEST_LIBS uf_curvature uf_io PkgConfig::MATIO)
uf_add_area(shrinkwrap DEPS uf_curvature uf_remesh uf_isosurface uf_spatial uf_volume uf_sparse uf_mesh uf_cgal
            TEST_LIBS uf_io)
uf_add_area(topography DEPS uf_curvature uf_volume uf_sparse uf_spatial uf_mesh uf_corebase TEST_LIBS uf_isosurface uf_io PkgConfig::MATIO)

# the CGAL shim's test (tests/cgal)
uf_add_test(cgal_shim_test SOURCES tests/cgal/cgal_shim_test.c LIBS uf_cgal uf_mesh)
