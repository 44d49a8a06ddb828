/* stages/module.c: the entry point of libunwrapflow_stages.so (see lazy.h): the registry,
 * the library table and the report kit, as the code linked in has them. */
#include "report/kit.h"
#include "stages/lazy.h"
#include "stages/versions.h"

void uf_module_tables_get(uf_module_tables *t) {
    uf_builtin_registry(&t->reg);
    uf_stage_lib_versions(&t->libs);
    t->kit = uf_report_kit_builtin();
}
