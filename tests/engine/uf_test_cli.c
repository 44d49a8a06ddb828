/* tests/engine/uf_test_cli.c: the unwrapflow CLI on the test-only registry, for the
 * process-level engine tests (kill -9, concurrent runs, exit statuses).  UF_TEST_VERSION=2
 * selects the table where t_count has version 2. */
#include <stdlib.h>
#include <string.h>

#include "engine/cli.h"
#include "tests/engine/test_stages.h"

int main(int argc, char **argv) {
    const char *v = getenv("UF_TEST_VERSION");
    uf_registry reg;
    uf_test_registry(&reg, v && strcmp(v, "2") == 0 ? 2 : 1);
    return uf_main(argc, argv, &reg);
}
