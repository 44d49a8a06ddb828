/* tests/e2e/bad_inputs_test.c: the standing corpus of bad inputs (tests/data/bad, see its
 * README.md), each run through the real CLI (build/unwrapflow): its exit status and every
 * message fragment its header expects, within a time limit (a hang is a failure too). */
#include <dirent.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <sys/stat.h>
#include <sys/wait.h>
#include <time.h>
#include <unistd.h>

#include "tests/test.h"

enum { kMaxFragments = 8, kLimitS = 120 };

typedef struct bad_case {
    char cmd[32];                      /* validate (default), run, status, dag */
    char args[1024];                   /* appended as written (shell words) */
    int code;                          /* expected exit status; -1: no expect line */
    char frag[kMaxFragments][512];
    int n_frag;
} bad_case;

/* src into dst (n bytes), cut when too long. */
static void copy(char *dst, size_t n, const char *src) {
    size_t k = strlen(src);
    if (k >= n) k = n - 1;
    memcpy(dst, src, k);
    dst[k] = '\0';
}

/* Reads the header: the leading '#' lines ("# expect: 2 "a" "b"", "# args: ...", "# cmd: ..."). */
static int read_header(const char *path, bad_case *c, char *why, size_t n) {
    memset(c, 0, sizeof *c);
    snprintf(c->cmd, sizeof c->cmd, "validate");
    c->code = -1;
    FILE *f = fopen(path, "r");
    if (!f) return snprintf(why, n, "cannot open"), -1;
    char line[4096];
    while (fgets(line, sizeof line, f) && line[0] == '#') {
        line[strcspn(line, "\n")] = '\0';
        if (!strncmp(line, "# cmd: ", 7)) copy(c->cmd, sizeof c->cmd, line + 7);
        else if (!strncmp(line, "# args: ", 8)) copy(c->args, sizeof c->args, line + 8);
        else if (!strncmp(line, "# expect: ", 10)) {
            char *p = line + 10, *end;
            c->code = (int)strtol(p, &end, 10);
            for (p = end; (p = strchr(p, '"')) && c->n_frag < kMaxFragments;) {
                char *q = p + 1, *out = c->frag[c->n_frag];
                size_t k = 0;
                for (; *q && *q != '"'; q++) {
                    if (*q == '\\' && q[1]) q++; /* \" and \\ */
                    if (k + 1 < sizeof c->frag[0]) out[k++] = *q;
                }
                out[k] = '\0';
                if (!*q) break;
                c->n_frag++;
                p = q + 1;
            }
        }
    }
    fclose(f);
    if (c->code < 0) return snprintf(why, n, "no '# expect: CODE \"fragment\"' line"), -1;
    if (c->n_frag == 0) return snprintf(why, n, "no message fragment on the expect line"), -1;
    return 0;
}

static int by_name(const void *a, const void *b) { return strcmp(*(char *const *)a, *(char *const *)b); }

int main(void) {
    const char *bin = getenv("UF_BINARY_DIR");
    char cli[4096], dir[4096];
    snprintf(cli, sizeof cli, "%s/unwrapflow", bin ? bin : ".");
    snprintf(dir, sizeof dir, "%s/tests/data/bad", uf_test_source_dir());
    if (access(cli, X_OK) != 0) {
        uf_test_skip("build/unwrapflow is not built");
        return uf_test_done();
    }
    DIR *d = opendir(dir);
    char *names[1024];
    size_t n = 0;
    struct dirent *e;
    while (d && (e = readdir(d)) != NULL && n < 1024) {
        size_t len = strlen(e->d_name);
        if (len > 5 && !strcmp(e->d_name + len - 5, ".yaml")) names[n++] = strdup(e->d_name);
    }
    if (d) closedir(d);
    qsort(names, n, sizeof *names, by_name);
    CHECK(n >= 60);
    char *tmp = uf_test_tmpdir();
    size_t failed = 0;
    for (size_t i = 0; i < n; i++) {
        char path[8300], why[256], cmd[40000], out_path[8300];
        snprintf(path, sizeof path, "%s/%s", dir, names[i]);
        bad_case c;
        if (read_header(path, &c, why, sizeof why) != 0) {
            uf_test_fail_(__FILE__, __LINE__, "%s: %s", names[i], why);
            failed++;
            continue;
        }
        /* runs get a fresh cache and results folder of their own */
        snprintf(out_path, sizeof out_path, "%s/%zu.out", tmp, i);
        char extra[8400] = "";
        if (!strcmp(c.cmd, "run") || !strcmp(c.cmd, "status"))
            snprintf(extra, sizeof extra, "--cache '%s/%zu.cache' --results '%s/%zu.results'", tmp, i, tmp, i);
        snprintf(cmd, sizeof cmd, "cd '%s' && timeout %d '%s' %s '%s' %s %s >'%s' 2>&1", dir, kLimitS, cli, c.cmd, names[i],
                 c.args, extra, out_path);
        struct timespec t0, t1;
        clock_gettime(CLOCK_MONOTONIC, &t0);
        int st = system(cmd);
        clock_gettime(CLOCK_MONOTONIC, &t1);
        int code = WIFEXITED(st) ? WEXITSTATUS(st) : 128 + WTERMSIG(st);
        double dt = (double)(t1.tv_sec - t0.tv_sec) + 1e-9 * (double)(t1.tv_nsec - t0.tv_nsec);
        FILE *f = fopen(out_path, "r");
        static char out[1 << 16];
        size_t k = f ? fread(out, 1, sizeof out - 1, f) : 0;
        out[k] = '\0';
        if (f) fclose(f);
        int ok = code == c.code;
        for (int j = 0; j < c.n_frag; j++) ok &= strstr(out, c.frag[j]) != NULL;
        if (!ok) {
            failed++;
            uf_test_fail_(__FILE__, __LINE__, "%s: exit %d (expected %d)%s in %.1f s; output:\n%.3000s", names[i], code,
                          c.code, code == 124 ? ", timed out" : "", dt, out);
            for (int j = 0; j < c.n_frag; j++)
                if (!strstr(out, c.frag[j])) fprintf(stderr, "  missing: %s\n", c.frag[j]);
        }
    }
    fprintf(stderr, "  %zu bad inputs, %zu as expected\n", n, n - failed);
    char rm[4200];
    snprintf(rm, sizeof rm, "rm -rf '%s'", tmp);
    if (system(rm) != 0) fprintf(stderr, "could not remove %s\n", tmp);
    free(tmp);
    for (size_t i = 0; i < n; i++) free(names[i]);
    return uf_test_done();
}
