/* stages/module.c: the entry point of libunwrapflow_stages.so (see lazy.h): the registry and
 * the library table, as the code linked in has them. */
#include "stages/lazy.h"
#include "stages/versions.h"

void uf_module_tables_get(uf_module_tables *t) {
    uf_builtin_registry(&t->reg);
    uf_stage_lib_versions(&t->libs);
}
