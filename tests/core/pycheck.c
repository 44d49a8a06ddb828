/* tests/core/pycheck.c: raw-array hand-off to /usr/bin/python3 for the cross-checks. */
#include "tests/core/pycheck.h"

#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <sys/wait.h>
#include <unistd.h>

#include "tests/test.h"

#define PYTHON "/usr/bin/python3"

int pycheck_available(const char *what) {
    if (access(PYTHON, X_OK) != 0) {
        char msg[256];
        snprintf(msg, sizeof msg, "%s: %s not found, no scipy cross-check", what, PYTHON);
        uf_test_skip(msg);
        return 0;
    }
    /* find_spec looks the packages up without importing them (importing costs ~1 s) */
    int rc = system(PYTHON " -c 'import importlib.util as u, sys; "
                    "sys.exit(0 if all(u.find_spec(m) for m in (\"numpy\", \"scipy\", \"skimage\")) else 1)' 2>/dev/null");
    if (rc != 0) {
        char msg[256];
        snprintf(msg, sizeof msg, "%s: %s lacks numpy/scipy/skimage, no cross-check", what, PYTHON);
        uf_test_skip(msg);
        return 0;
    }
    return 1;
}

char *pycheck_dir(void) { return uf_test_tmpdir(); }

void pycheck_done(char *dir) {
    if (!dir) return;
    char cmd[4200];
    snprintf(cmd, sizeof cmd, "rm -rf '%s'", dir);
    if (system(cmd) != 0) fprintf(stderr, "could not remove %s\n", dir);
    free(dir);
}

static FILE *open_in(const char *dir, const char *name, const char *mode) {
    char path[4200];
    snprintf(path, sizeof path, "%s/%s", dir, name);
    return fopen(path, mode);
}

int pycheck_write(const char *dir, const char *name, const void *data, size_t bytes) {
    FILE *f = open_in(dir, name, "wb");
    if (!f) return -1;
    size_t w = fwrite(data, 1, bytes, f);
    return (fclose(f) == 0 && w == bytes) ? 0 : -1;
}

int pycheck_read(const char *dir, const char *name, void *data, size_t bytes) {
    FILE *f = open_in(dir, name, "rb");
    if (!f) return -1;
    size_t r = fread(data, 1, bytes, f);
    int extra = fgetc(f) != EOF;
    fclose(f);
    return (r == bytes && !extra) ? 0 : -1;
}

int pycheck_run(const char *dir, const char *script) {
    static const char head[] = "import numpy as np, scipy.ndimage as ndi, skimage.morphology as morph, "
                               "scipy.interpolate as interp\n";
    FILE *f = open_in(dir, "check.py", "w");
    if (!f) return -1;
    fputs(head, f);
    fputs(script, f);
    if (fclose(f) != 0) return -1;
    char cmd[4300];
    snprintf(cmd, sizeof cmd, "cd '%s' && " PYTHON " check.py", dir);
    int rc = system(cmd);
    return rc == -1 ? -1 : (WIFEXITED(rc) ? WEXITSTATUS(rc) : -1);
}

uint64_t pyc_next(pyc_rng *r) {
    uint64_t z = (r->s += 0x9E3779B97F4A7C15ull);
    z = (z ^ (z >> 30)) * 0xBF58476D1CE4E5B9ull;
    z = (z ^ (z >> 27)) * 0x94D049BB133111EBull;
    return z ^ (z >> 31);
}

double pyc_uniform(pyc_rng *r) { return (double)(pyc_next(r) >> 11) * 0x1.0p-53; }
