/* engine/main.c: the unwrapflow executable — the CLI on the built-in registry. */
#include "engine/cli.h"

int main(int argc, char **argv) {
    uf_registry reg;
    uf_builtin_registry(&reg);
    return uf_main(argc, argv, &reg);
}
