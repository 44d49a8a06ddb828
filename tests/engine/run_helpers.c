/* tests/engine/run_helpers.c: see run_helpers.h. */
#include "tests/engine/run_helpers.h"

#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "engine/fs.h"
#include "tests/engine/test_stages.h"

void th_write(const char *path, const char *text) {
    FILE *f = fopen(path, "wb");
    if (!f) { perror(path); exit(3); }
    fputs(text, f);
    fclose(f);
}

char *th_read(const char *path) {
    uf_error err = {0};
    return uf_fs_read_all(path, NULL, NULL, &err);
}

int th_count(const char *counter, const char *tag) {
    char *t = th_read(counter);
    if (!t) return 0;
    int n = 0;
    for (char *line = strtok(t, "\n"); line; line = strtok(NULL, "\n")) n += strcmp(line, tag) == 0;
    free(t);
    return n;
}

void th_fill(char *out, size_t n, const char *fmt, const char *dir) { snprintf(out, n, fmt, dir); }

int th_remove_dir(char *dir) {
    char cmd[4200];
    snprintf(cmd, sizeof cmd, "rm -rf '%s'", dir);
    int rc = system(cmd) == 0 ? 0 : -1;
    if (rc) fprintf(stderr, "could not remove %s\n", dir);
    free(dir);
    return rc;
}

void th_path(char *out, size_t n, const char *dir, const char *name) {
    snprintf(out, n, "%s/%s", dir, name);
}

void th_run_wf(const char *wf, int version, uf_run_opts *o, th_run *r) {
    uf_registry reg;
    uf_test_registry(&reg, version);
    size_t nl = 0, no = 0;
    memset(r, 0, sizeof *r);
    FILE *log = open_memstream(&r->log, &nl), *out = open_memstream(&r->out, &no);
    o->workflow = wf;
    o->log = log;
    o->out = out;
    o->log_tty = 0;
    uf_error err;
    uf_error_clear(&err);
    r->rc = uf_run(o, &reg, &err);
    uf_error_format(&err, r->err, sizeof r->err);
    fclose(log);
    fclose(out);
}

void th_run_free(th_run *r) {
    free(r->log);
    free(r->out);
    r->log = r->out = NULL;
}
