/* tests/engine/run_helpers.h: small helpers shared by the engine's run and CLI tests:
 * files in temp folders, counting a test stage's runs, running uf_run in-process with
 * its stderr/stdout captured. */
#ifndef UF_TESTS_ENGINE_RUN_HELPERS_H
#define UF_TESTS_ENGINE_RUN_HELPERS_H

#include <stddef.h>

#include "engine/run.h"

/* Writes text to path (creating it); aborts the test binary on failure. */
void th_write(const char *path, const char *text);
/* The file's bytes, NUL-terminated (caller frees), or NULL. */
char *th_read(const char *path);
/* How many lines of the counter file equal `tag`. */
int th_count(const char *counter, const char *tag);
/* The text fmt with dir in place of every %1$s (a workflow naming its folder), into out. */
void th_fill(char *out, size_t n, const char *fmt, const char *dir);
/* Removes the folder dir with everything in it (a test's temporary folder) and frees dir;
 * 0, or -1 (said on stderr) when it could not. */
int th_remove_dir(char *dir);
/* "dir/name" in a static-free way: into out. */
void th_path(char *out, size_t n, const char *dir, const char *name);

typedef struct th_run {
    int rc;              /* uf_run's return */
    char *log, *out;     /* captured; caller frees with th_run_free */
    char err[4096];      /* uf_error_format of the error */
} th_run;

/* Runs `wf` with the test registry (t_count at `version`) and the extra options in o
 * (workflow, out, log filled here). */
void th_run_wf(const char *wf, int version, uf_run_opts *o, th_run *r);
void th_run_free(th_run *r);

#endif
