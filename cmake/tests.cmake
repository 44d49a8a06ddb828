# cmake/tests.cmake: tests that span areas (tests/e2e).
uf_add_test(oracle_step0_test
  SOURCES tests/e2e/oracle_step0_test.c tests/stages/stage_harness.c LIBS uf_stages uf_engine)
uf_add_test(bleb_cell_workflow_test SOURCES tests/e2e/bleb_cell_workflow_test.c LIBS uf_io uf_engine LABELS slow)
add_dependencies(bleb_cell_workflow_test unwrapflow)
