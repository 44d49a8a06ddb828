# cmake/tests.cmake: the test kit every test links, and the test labels.  Tests are
# registered by the area that owns them: engine tests in cmake/engine.cmake, kernel tests by
# uf_add_area (cmake/core.cmake), stage tests in cmake/stages.cmake, end-to-end tests in
# cmake/e2e.cmake.  A test's name is its file's stem.
add_library(uf_testkit STATIC tests/test.c tests/core/pycheck.c)
target_include_directories(uf_testkit PUBLIC ${CMAKE_SOURCE_DIR})
target_compile_options(uf_testkit PRIVATE ${UF_WARNINGS})
# over a few seconds each
set(UF_SLOW_TESTS run_test cli_test marching_cubes_test shrinkwrap_test marching_cubes_mesh_binary_test
    shrinkwrap_genus0_basic_test attract_surface_mesh_test bleb_cell_workflow_test topography_oracle_test
    report_browser_test)
# left out of the sanitizer run (`make test-asan`): heap_test measures the allocator itself
set(UF_NOSAN_TESTS heap_test)
