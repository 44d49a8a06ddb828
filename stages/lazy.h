/* stages/lazy.h: the registry of the unwrapflow executable, whose stage code is loaded on
 * demand.
 *
 * The stages link CHOLMOD, CGAL, libtiff, matio (with HDF5), cairo and libpng: 79 shared
 * libraries whose loading and relocation took 30-40 ms of every start, more than a whole
 * no-op rerun of a 20-stage workflow needs.  So the stages' code lives in a module,
 * libunwrapflow_stages.so next to the executable (built from the same objects as
 * uf_stages), and the executable holds only what planning needs: the stage table's names,
 * versions, ports and summaries, the formats' extensions and the schemas, all generated at
 * build time from the module's own registry (stages/registry_gen.c), so they cannot
 * disagree.  The module is loaded (dlopen) the first time code is needed: a stage is about
 * to run (the engine calls uf_registry.load before it forks, so children inherit it), a
 * published file must be converted, or library versions must be asked.
 *
 * Library versions are asked of the libraries, as the provenance promises, but remembered in
 * the cache's state folder together with the identity (device, inode, size, mtime) of every
 * file the process had loaded when they were asked, the loader's cache and the loader's
 * environment; a run whose files are all unchanged reuses the answers without loading
 * anything, and any change (an upgraded libtiff, a rebuilt module) asks again.
 */
#ifndef UF_STAGES_LAZY_H
#define UF_STAGES_LAZY_H

#include <stddef.h>

#include "engine/registry.h"
#include "engine/report_kit.h"
#include "engine/versions.h"

/* The executable's registry and library table (static const tables, generated). */
void uf_lazy_registry(uf_registry *out);
void uf_lazy_lib_versions(uf_lib_versions *out);
/* The report kit, whose entries load the module when first called (a report or an
 * export-crate; a run without --report never does). */
const uf_report_kit *uf_lazy_report_kit(void);

/* ---- for the generated tables (build/gen/registry_lazy.c) ---- */
extern const uf_stage uf_lazy_stages[];
extern const size_t uf_lazy_n_stages;
extern const uf_format uf_lazy_formats[];
extern const size_t uf_lazy_n_formats;
extern const uf_lib_version uf_lazy_libs[];
extern const size_t uf_lazy_n_libs;
/* Stage i's run, format i's convert and library i's version, through the module. */
int uf_lazy_run(size_t i, uf_stage_ctx *sc, uf_error *err);
int uf_lazy_convert(size_t i, const char *src, const char *dst, const char *ext, uf_error *err);
int uf_lazy_describe(size_t i, const char *path, char *out, size_t n, uf_error *err);
void uf_lazy_lib_version(size_t i, char *buf, size_t n);

/* ---- the module's side (stages/module.c) ---- */
typedef struct uf_module_tables {
    uf_registry reg;
    uf_lib_versions libs;
    const uf_report_kit *kit;  /* the report's figures and the zip writer (report/kit.h) */
} uf_module_tables;
/* Exported by the module under this name: fills t with its registry and library table. */
void uf_module_tables_get(uf_module_tables *t);

#endif
