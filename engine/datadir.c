/* engine/datadir.c: the examples' folder (see datadir.h). */
#include "engine/datadir.h"

#include <limits.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <unistd.h>

#ifndef UF_SOURCE_DIR
#define UF_SOURCE_DIR ""
#endif

static int has_workflows(const char *dir) {
    char p[PATH_MAX];
    return snprintf(p, sizeof p, "%s/workflows/bleb_cell.yaml", dir) < (int)sizeof p && access(p, R_OK) == 0;
}

int uf_data_dir(char *out, size_t n) {
    char exe[PATH_MAX], real[PATH_MAX];
    ssize_t k = readlink("/proc/self/exe", exe, sizeof exe - 1);
    if (k > 0) {
        exe[k] = '\0';
        char *slash = strrchr(exe, '/');
        if (slash) *slash = '\0';
        char cand[PATH_MAX + 32];
        snprintf(cand, sizeof cand, "%s/../share/unwrapflow", exe);
        if (has_workflows(cand) && realpath(cand, real) && (size_t)snprintf(out, n, "%s", real) < n) return 0;
    }
    if (UF_SOURCE_DIR[0] && has_workflows(UF_SOURCE_DIR) && (size_t)snprintf(out, n, "%s", UF_SOURCE_DIR) < n) return 0;
    return -1;
}
