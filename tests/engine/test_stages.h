/* tests/engine/test_stages.h: a registry of test-only stages for the engine tests.
 *
 * Every stage appends one line "<tag>\n" to the file named by its `counter` param each time
 * it runs, so a test counts executions by counting lines.  Artifacts are of type "text"
 * (canonical .txt; published as .txt, or converted to upper case as .up).
 *     t_count  [in: text, optional] -> out: text   out = in + "tag=<tag> value=<value> delta=<delta>\n"
 *     t_const  in: text             -> out: text   out = "constant\n" whatever in is (early cutoff)
 *     t_read   file: input-file     -> out: text   out = the file's bytes
 *     t_fail                        -> out         returns an error "deliberate failure of '<tag>'"
 *     t_segv                        -> out         raise(SIGSEGV)
 *     t_signal signal               -> out         raise(signal): SIGABRT (abort), SIGKILL (OOM kill)
 *     t_sleep  seconds              -> out: text   sleeps, checking uf_cancelled
 *     t_pair   a, b: text           -> out: text   out = a + b
 * `version` selects the table: 1, or 2 where t_count has version 2 (for "stage version 1 → 2").
 */
#ifndef UF_TESTS_ENGINE_TEST_STAGES_H
#define UF_TESTS_ENGINE_TEST_STAGES_H

#include "engine/registry.h"

void uf_test_registry(uf_registry *out, int version);

#endif
