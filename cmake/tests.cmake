# cmake/tests.cmake: tests that span areas (tests/e2e).
uf_add_test(oracle_step0_test
  SOURCES tests/e2e/oracle_step0_test.c tests/stages/stage_harness.c LIBS uf_stages uf_engine)
uf_add_test(bleb_cell_workflow_test SOURCES tests/e2e/bleb_cell_workflow_test.c LIBS uf_io uf_engine LABELS slow)
add_dependencies(bleb_cell_workflow_test unwrapflow)
# the executable's registry with the stages' code on demand (stages/lazy.c) against the linked one
uf_add_test(lazy_test SOURCES tests/stages/lazy_test.c stages/lazy.c ${CMAKE_BINARY_DIR}/gen/registry_lazy.c
            LIBS uf_test_stages uf_stages uf_engine ${CMAKE_DL_LIBS})
add_dependencies(lazy_test unwrapflow_stages)
