# cmake/e2e.cmake: tests that span areas (tests/e2e) and the executable's lazy registry.
uf_add_test(oracle_step0_test SOURCES tests/e2e/oracle_step0_test.c LIBS uf_stage_harness)
uf_add_test(bleb_cell_workflow_test SOURCES tests/e2e/bleb_cell_workflow_test.c tests/e2e/published_list.c
            LIBS uf_io uf_engine)
add_dependencies(bleb_cell_workflow_test unwrapflow)
# the executable's registry with the stages' code on demand (stages/lazy.c) against the linked one
uf_add_test(lazy_test SOURCES tests/stages/lazy_test.c stages/lazy.c ${CMAKE_BINARY_DIR}/gen/registry_lazy.c
            LIBS uf_test_stages uf_stages uf_engine ${CMAKE_DL_LIBS})
add_dependencies(lazy_test unwrapflow_stages uf_registry_lazy)
# the layout rules: kernels include no engine header (tests/tools/check_layout.cmake)
add_test(NAME layout_test COMMAND ${CMAKE_COMMAND} -DSRC=${CMAKE_SOURCE_DIR} -P ${CMAKE_SOURCE_DIR}/tests/tools/check_layout.cmake)
# the standing corpus of bad inputs (tests/data/bad/README.md), through the real CLI
uf_add_test(bad_inputs_test SOURCES tests/e2e/bad_inputs_test.c LIBS uf_base)
add_dependencies(bad_inputs_test unwrapflow)
# the report, the crate and export-crate of a real run, the report in headless chromium
# (tests/e2e/report_browser_test.c; its screenshots stay in the build folder)
uf_add_test(report_browser_test SOURCES tests/e2e/report_browser_test.c LIBS uf_engine)
add_dependencies(report_browser_test unwrapflow)
# voxel_size as a number or [z, y, x]: the seed's params, Step 0's files; Example 2 = the seed after Step 0
uf_add_test(voxel_size_forms_test SOURCES tests/e2e/voxel_size_forms_test.c LIBS uf_stage_harness uf_engine)
add_dependencies(voxel_size_forms_test unwrapflow)
