/* engine/report_kit.h: what the report and export-crate need from outside the engine —
 * figures drawn from a run's result files, and a zip writer — as a table of functions the
 * program hands in (the engine knows no geometry and links neither cairo nor libzip).
 *
 * The unwrapflow executable's kit lives in the stages' module (report/, reached through
 * stages/lazy.h, loaded only when a report or a zip is made); a test may hand in its own,
 * or none (NULL): the report then has no drawn figures, and export-crate --zip says that
 * this program cannot write zip files. */
#ifndef UF_ENGINE_REPORT_KIT_H
#define UF_ENGINE_REPORT_KIT_H

#include <stddef.h>

#include "base/error.h"

struct cJSON;

/* One figure of a report: an SVG or PNG image, or (data NULL) a note saying why a figure
 * the run calls for could not be drawn. */
typedef struct uf_figure {
    char *id;        /* stable across runs ("stage-graph", "cmcf-curvature:cmcf_reference"): two
                        reports are compared figure by figure */
    char *group;     /* where the report shows it: "graph", "run" or "quality" */
    char *title;
    char *caption;   /* plain text: what is shown, from which file */
    char *mime;      /* "image/svg+xml" or "image/png"; NULL with data */
    unsigned char *data;
    size_t n;
    int width, height; /* its size in CSS pixels */
} uf_figure;

typedef struct uf_figures {
    uf_figure *v;
    size_t n;
} uf_figures;

/* Frees every figure (malloc'd strings and data) and the array; accepts an empty list. */
void uf_figures_free(uf_figures *f);

/* One file of a zip archive: its name in the archive, and its bytes from the file `src`
 * or, when src is NULL, the n bytes at data. */
typedef struct uf_zip_entry {
    const char *name;
    const char *src;
    const void *data;
    size_t n;
} uf_zip_entry;

typedef struct uf_report_kit {
    /* The figures of the run described by `prov` (its provenance.json, parsed), drawn from
     * the files of results_dir; 0 with *out filled (maybe empty), or an error. */
    int (*figures)(const struct cJSON *prov, const char *results_dir, uf_figures *out, uf_error *err);
    /* Writes the zip archive `path` (replacing it atomically) holding the n entries in
     * that order, each stamped with the time `mtime` (seconds since 1970, so the same
     * entries give the same bytes); 0 or an error naming the file. */
    int (*zip)(const char *path, const uf_zip_entry *entries, size_t n, long long mtime, uf_error *err);
} uf_report_kit;

#endif
