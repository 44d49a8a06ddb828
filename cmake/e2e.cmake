# cmake/e2e.cmake: tests that span areas (tests/e2e) and the executable's lazy registry.
uf_add_test(oracle_step0_test SOURCES tests/e2e/oracle_step0_test.c LIBS uf_stage_harness)
uf_add_test(bleb_cell_workflow_test SOURCES tests/e2e/bleb_cell_workflow_test.c tests/e2e/published_list.c
            LIBS uf_io uf_engine)
add_dependencies(bleb_cell_workflow_test unwrapflow)
# the executable's registry with the stages' code on demand (stages/lazy.c) against the linked one
uf_add_test(lazy_test SOURCES tests/stages/lazy_test.c stages/lazy.c ${CMAKE_BINARY_DIR}/gen/registry_lazy.c
            LIBS uf_test_stages uf_stages uf_engine ${CMAKE_DL_LIBS})
add_dependencies(lazy_test unwrapflow_stages uf_registry_lazy unwrapflow)
# the layout rules: kernels include no engine header (tests/tools/check_layout.cmake)
add_test(NAME layout_test COMMAND ${CMAKE_COMMAND} -DSRC=${CMAKE_SOURCE_DIR} -P ${CMAKE_SOURCE_DIR}/tests/tools/check_layout.cmake)
# the standing corpus of bad inputs (tests/data/bad/README.md), through the real CLI
uf_add_test(bad_inputs_test SOURCES tests/e2e/bad_inputs_test.c LIBS uf_base)
add_dependencies(bad_inputs_test unwrapflow)
# the report, the crate and export-crate of a real run, the report in headless chromium
# (tests/e2e/report_browser_test.c; its screenshots stay in the build folder)
uf_add_test(report_browser_test SOURCES tests/e2e/report_browser_test.c LIBS uf_engine)
add_dependencies(report_browser_test unwrapflow)
# cmake --install into a temporary prefix: the program, its module and share/unwrapflow
add_test(NAME install_test COMMAND sh ${CMAKE_SOURCE_DIR}/tests/e2e/install_test.sh ${CMAKE_BINARY_DIR})
# the published .ply in Debian's MeshLab (skipped without meshlabserver and xvfb-run)
add_test(NAME meshlab_test COMMAND sh ${CMAKE_SOURCE_DIR}/tests/e2e/meshlab_test.sh ${CMAKE_BINARY_DIR} ${CMAKE_SOURCE_DIR})
set_tests_properties(meshlab_test PROPERTIES SKIP_RETURN_CODE 77)
# `unwrapflow batch` over four synthetic cells, one broken (tests/e2e/batch_local_test.sh), and
# the Slurm executor on a real single-node Slurm that the test starts itself
# (tests/slurm/slurm_test.sh; skipped, exit 77, where Slurm is not installed or cannot start)
add_test(NAME batch_local_test COMMAND bash ${CMAKE_SOURCE_DIR}/tests/e2e/batch_local_test.sh
         $<TARGET_FILE:unwrapflow> ${CMAKE_SOURCE_DIR})
add_test(NAME slurm_test COMMAND bash ${CMAKE_SOURCE_DIR}/tests/slurm/slurm_test.sh
         $<TARGET_FILE:unwrapflow> ${CMAKE_SOURCE_DIR})
set_tests_properties(batch_local_test slurm_test PROPERTIES LABELS "e2e;slow" TIMEOUT 300
                     ENVIRONMENT "LSAN_OPTIONS=suppressions=${CMAKE_SOURCE_DIR}/tests/lsan.supp:print_suppressions=0")
set_tests_properties(slurm_test PROPERTIES SKIP_RETURN_CODE 77 RUN_SERIAL TRUE)
