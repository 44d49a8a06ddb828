/* engine/main.c: the unwrapflow executable — the CLI on the built-in registry, with the
 * stages' library versions for --version and the provenance. */
#include "engine/cli.h"
#include "stages/versions.h"

int main(int argc, char **argv) {
    uf_registry reg;
    uf_lib_versions libs;
    uf_builtin_registry(&reg);
    uf_stage_lib_versions(&libs);
    return uf_main_with_versions(argc, argv, &reg, &libs);
}
