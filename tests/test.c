/* tests/test.c: counters and runner for tests/test.h. Test-only code: globals allowed. */
#include "tests/test.h"

#include <stdarg.h>
#include <stdlib.h>
#include <unistd.h>

static int g_checks_failed, g_tests_passed, g_tests_failed, g_current_failed;

void uf_test_fail_(const char *file, int line, const char *fmt, ...) {
    va_list ap;
    fprintf(stderr, "%s:%d: ", file, line);
    va_start(ap, fmt);
    vfprintf(stderr, fmt, ap);
    va_end(ap);
    fputc('\n', stderr);
    g_checks_failed++;
    g_current_failed = 1;
}

void uf_test_run_(const char *name, void (*fn)(void)) {
    g_current_failed = 0;
    fn();
    if (g_current_failed) { g_tests_failed++; fprintf(stderr, "FAIL %s\n", name); }
    else { g_tests_passed++; fprintf(stderr, "ok   %s\n", name); }
}

void uf_test_skip(const char *why) { fprintf(stderr, "skip: %s\n", why); }

/* A failed check outside any UF_RUN (a test whose main checks directly) fails the test too. */
int uf_test_done(void) {
    printf("%d passed, %d failed\n", g_tests_passed, g_tests_failed);
    if (g_checks_failed && !g_tests_failed) printf("%d check(s) failed outside a test\n", g_checks_failed);
    return g_tests_failed || g_checks_failed ? 1 : 0;
}

const char *uf_test_source_dir(void) {
    const char *s = getenv("UF_SOURCE_DIR");
    return s ? s : ".";
}

const char *uf_test_shared_dir(void) {
    const char *s = getenv("UF_SHARED_DIR");
    return s ? s : "../shared";
}

char *uf_test_tmpdir(void) {
    const char *base = getenv("TMPDIR");
    char tmpl[4096];
    snprintf(tmpl, sizeof tmpl, "%s/uftest.XXXXXX", base ? base : "/tmp");
    if (!mkdtemp(tmpl)) return NULL;
    char *r = malloc(strlen(tmpl) + 1);
    if (r) strcpy(r, tmpl);
    return r;
}

char *uf_test_read_file(const char *path, size_t *n) {
    FILE *f = fopen(path, "rb");
    size_t len = 0, cap = 4096, k;
    char *b = f ? malloc(cap) : NULL;
    while (b && (k = fread(b + len, 1, cap - len - 1, f)) > 0)
        if ((len += k) + 1 == cap) {
            char *bigger = realloc(b, cap *= 2);
            if (!bigger) free(b);
            b = bigger;
        }
    if (b && ferror(f)) {
        free(b);
        b = NULL;
    }
    if (f) fclose(f);
    if (b) b[len] = '\0';
    if (n) *n = b ? len : 0;
    return b;
}
