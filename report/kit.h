/* report/kit.h: unwrapflow's report kit (engine/report_kit.h) — the figures of a run drawn
 * with cairo from its result files (report/figures.c, report/charts.c, report/graph.c)
 * and a zip writer on libzip (report/zip.c).  It is linked into the stages' module
 * (libunwrapflow_stages.so), whose code the executable loads only when it is needed
 * (stages/lazy.h): a report or an export, not a run. */
#ifndef UF_REPORT_KIT_H
#define UF_REPORT_KIT_H

#include "engine/report_kit.h"

const uf_report_kit *uf_report_kit_builtin(void);

/* The two entries of the kit. */
int uf_report_figures(const struct cJSON *prov, const char *results_dir, uf_figures *out, uf_error *err);
int uf_report_zip(const char *path, const uf_zip_entry *entries, size_t n, long long mtime, uf_error *err);

#endif
