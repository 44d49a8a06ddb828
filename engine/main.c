/* engine/main.c: the unwrapflow executable — the CLI on the built-in registry, whose stage
 * code is loaded on demand from libunwrapflow_stages.so (stages/lazy.h), with the stages'
 * library versions for --version and the provenance, and the report kit (figures, zip). */
#include "engine/cli.h"
#include "stages/lazy.h"

int main(int argc, char **argv) {
    uf_registry reg;
    uf_lib_versions libs;
    uf_lazy_registry(&reg);
    uf_lazy_lib_versions(&libs);
    return uf_main_with_kit(argc, argv, &reg, &libs, uf_lazy_report_kit());
}
