/* tests/fuzz/fuzz_file.h: for readers that take a path (TIFF through libtiff, MAT through
 * matio): the input written to a file in one private folder per process (header-only so each
 * target is one file). */
#ifndef UF_TESTS_FUZZ_FUZZ_FILE_H
#define UF_TESTS_FUZZ_FUZZ_FILE_H

#include <stddef.h>
#include <stdint.h>
#include <stdio.h>
#include <stdlib.h>
#include <unistd.h>

/* The path of a file holding data (the same path on every call of a process); NULL when it
 * cannot be written. */
static inline const char *uf_fuzz_file(const uint8_t *data, size_t size, const char *name) {
    static char dir[64], path[128];
    if (!dir[0]) {
        snprintf(dir, sizeof dir, "/tmp/uf_fuzz_file.XXXXXX");
        if (!mkdtemp(dir)) abort();
    }
    snprintf(path, sizeof path, "%s/%s", dir, name);
    FILE *f = fopen(path, "wb");
    if (!f) return NULL;
    size_t w = fwrite(data, 1, size, f);
    if (fclose(f) != 0 || w != size) return NULL;
    return path;
}

#endif
