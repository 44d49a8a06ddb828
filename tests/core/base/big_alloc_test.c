/* tests/core/base/big_alloc_test.c: huge-page advised blocks behave as malloc/calloc — sizes
 * either side of the 4 MiB threshold are writable over their whole length, calloc'd ones are
 * zero, big ones are 2 MiB-aligned, and calloc refuses an overflowing count. */
#include "stages/core/base/big_alloc.h"

#include <stdint.h>
#include <stdlib.h>
#include <string.h>

#include "tests/test.h"

static void big_blocks_should_be_usable_like_malloc(void) {
    const size_t sizes[] = {0, 1, 4095, (4u << 20) - 1, 4u << 20, (9u << 20) + 123};
    for (size_t k = 0; k < sizeof sizes / sizeof *sizes; k++) {
        unsigned char *p = geo_big_malloc(sizes[k]), *z = geo_big_calloc(sizes[k], 1);
        CHECK(p && z);
        if (!p || !z) {
            free(p), free(z);
            return;
        }
        if (sizes[k] >= 4u << 20) CHECK((uintptr_t)p % (2u << 20) == 0);
        memset(p, 0xab, sizes[k]);
        size_t nonzero = 0;
        for (size_t e = 0; e < sizes[k]; e++) nonzero += z[e] != 0;
        CHECK(nonzero == 0);
        if (sizes[k]) CHECK(p[0] == 0xab && p[sizes[k] - 1] == 0xab);
        free(p), free(z);
    }
    CHECK(geo_big_calloc(SIZE_MAX / 2, 4) == NULL);
    free(NULL);
}

int main(void) {
    UF_RUN(big_blocks_should_be_usable_like_malloc);
    return uf_test_done();
}
