# cmake/engine.cmake: the error base (base/), the workflow engine (engine/), their tests and
# the engine tests' test-only stages.
uf_add_library(uf_base SOURCES base/error.c base/numfmt.c)

uf_add_library(uf_engine
  SOURCES
    engine/batch.c
    engine/batch_plan.c
    engine/batch_table.c
    engine/cache.c
    engine/cache_fsck.c
    engine/cache_gc.c
    engine/cache_tmp.c
    engine/cite.c
    engine/datadir.c
    engine/cli.c
    engine/cli_batch.c
    engine/cli_opts.c
    engine/cli_results.c
    engine/clock.c
    engine/crate.c
    engine/crate_actions.c
    engine/crate_graph.c
    engine/crate_memo.c
    engine/exec.c
    engine/exec_child.c
    engine/exec_results.c
    engine/file_hashes.c
    engine/fs.c
    engine/graph.c
    engine/hash.c
    engine/heap.c
    engine/lexpath.c
    engine/owners.c
    engine/published.c
    engine/schedule.c
    engine/show.c
    engine/plan.c
    engine/planstate.c
    engine/prefetch.c
    engine/progress.c
    engine/provenance.c
    engine/publish.c
    engine/registry.c
    engine/resources.c
    engine/report.c
    engine/report_compare.c
    engine/report_html.c
    engine/run.c
    engine/schema.c
    engine/slurm.c
    engine/slurm_cmd.c
    engine/slurm_job.c
    engine/slurm_loop.c
    engine/spell.c
    engine/stagectx.c
    engine/strmap.c
    engine/vars.c
    engine/versions.c
    engine/wf_metadata.c
    engine/wf_stage.c
    engine/workflow.c
    engine/yaml_doc.c
    engine/yaml_memo.c
  DEPS uf_base PkgConfig::YAML PkgConfig::CJSON PkgConfig::CRYPTO Threads::Threads)
target_compile_definitions(uf_engine PUBLIC UF_VERSION="${PROJECT_VERSION}")
# the git commit for --version and the provenance (as of configure time; "unknown" outside git)
execute_process(COMMAND git -C ${CMAKE_SOURCE_DIR} rev-parse --short=12 HEAD
                OUTPUT_VARIABLE UF_GIT_COMMIT OUTPUT_STRIP_TRAILING_WHITESPACE ERROR_QUIET)
if(NOT UF_GIT_COMMIT)
  set(UF_GIT_COMMIT unknown)
endif()
# the project's home page, when whoever builds it has one to name (a fork's, a lab's mirror):
# the crate's url for unwrapflow and its stages; empty (the default) gives none, as nothing is invented
set(UF_HOME_PAGE "" CACHE STRING "home page of this unwrapflow (an http(s) URL) for provenance and the RO-Crate; empty: none")
if(UF_HOME_PAGE AND NOT UF_HOME_PAGE MATCHES "^https?://[^ \"\\]+$")
  message(FATAL_ERROR "UF_HOME_PAGE must be an http(s) URL without spaces or quotes, got '${UF_HOME_PAGE}'")
endif()
set_source_files_properties(engine/versions.c PROPERTIES COMPILE_DEFINITIONS
                            "UF_GIT_COMMIT=\"${UF_GIT_COMMIT}\";UF_HOME_PAGE=\"${UF_HOME_PAGE}\"")
# a build tree finds the examples in its source tree (an installed one in ../share/unwrapflow)
set_source_files_properties(engine/datadir.c PROPERTIES COMPILE_DEFINITIONS "UF_SOURCE_DIR=\"${CMAKE_SOURCE_DIR}\"")
uf_add_test(hash_test SOURCES tests/engine/hash_test.c LIBS uf_engine)
uf_add_test(fs_test SOURCES tests/engine/fs_test.c LIBS uf_engine)
uf_add_test(spell_test SOURCES tests/engine/spell_test.c LIBS uf_engine)
uf_add_test(schema_test SOURCES tests/engine/schema_test.c tests/engine/workflow_fixture.c LIBS uf_engine)
uf_add_test(graph_test SOURCES tests/engine/graph_test.c tests/engine/workflow_fixture.c LIBS uf_engine)
uf_add_test(workflow_test SOURCES tests/engine/workflow_test.c tests/engine/workflow_fixture.c LIBS uf_engine)
uf_add_test(resources_test SOURCES tests/engine/resources_test.c tests/engine/workflow_fixture.c LIBS uf_engine)
uf_add_test(hostile_load_test SOURCES tests/engine/hostile_load_test.c tests/engine/workflow_fixture.c LIBS uf_engine)
uf_add_test(wf_metadata_test SOURCES tests/engine/wf_metadata_test.c tests/engine/workflow_fixture.c LIBS uf_engine)
uf_add_test(cache_test SOURCES tests/engine/cache_test.c tests/engine/cache_fixture.c LIBS uf_engine)
uf_add_test(cache_gc_test SOURCES tests/engine/cache_gc_test.c tests/engine/cache_fixture.c LIBS uf_engine)
# engine run tests (helper "run"): the test-only registry, a CLI binary on it, and the tests
add_library(uf_test_stages STATIC tests/engine/test_stages.c tests/engine/run_helpers.c)
target_include_directories(uf_test_stages PUBLIC ${CMAKE_SOURCE_DIR})
target_compile_options(uf_test_stages PRIVATE ${UF_WARNINGS})
target_link_libraries(uf_test_stages PUBLIC uf_engine)
add_executable(uf_test_cli tests/engine/uf_test_cli.c)
target_compile_options(uf_test_cli PRIVATE ${UF_WARNINGS})
target_link_libraries(uf_test_cli PRIVATE uf_test_stages)
uf_add_test(run_test SOURCES tests/engine/run_test.c LIBS uf_test_stages)
uf_add_test(cli_test SOURCES tests/engine/cli_test.c LIBS uf_test_stages)
uf_add_test(planstate_test SOURCES tests/engine/planstate_test.c LIBS uf_test_stages)
uf_add_test(heap_test SOURCES tests/engine/heap_test.c LIBS uf_engine)
uf_add_test(prefetch_test SOURCES tests/engine/prefetch_test.c LIBS uf_test_stages)
uf_add_test(provenance_test SOURCES tests/engine/provenance_test.c LIBS uf_test_stages)
uf_add_test(crate_test SOURCES tests/engine/crate_test.c LIBS uf_test_stages)
uf_add_test(published_test SOURCES tests/engine/published_test.c LIBS uf_test_stages)
uf_add_test(report_test SOURCES tests/engine/report_test.c LIBS uf_test_stages)
uf_add_test(yaml_memo_test SOURCES tests/engine/yaml_memo_test.c LIBS uf_test_stages)
add_dependencies(cli_test uf_test_cli)
uf_add_test(hostile_run_test SOURCES tests/engine/hostile_run_test.c LIBS uf_test_stages)
add_dependencies(hostile_run_test uf_test_cli)
add_dependencies(report_test uf_test_cli)
