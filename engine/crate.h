/* engine/crate.h: <results>/ro-crate-metadata.json, the run as an RO-Crate — RO-Crate 1.1
 * conforming to the Provenance Run Crate 0.5 profile (and so to Process Run Crate 0.5,
 * Workflow Run Crate 0.5 and Workflow RO-Crate 1.0) — built from provenance.json and the
 * files of the results folder.  The mapping, entity by entity, is in docs/provenance.md;
 * in short:
 *   - the workflow file is the main entity (File, SoftwareSourceCode, ComputationalWorkflow,
 *     HowTo), with FormalParameters for its vars, its input files and its outputs, a
 *     HowToStep per stage and, in hasPart, a SoftwareApplication per stage function (its
 *     version; part of unwrapflow, whose version, commit and libraries are given);
 *   - a CreateAction per computation: its tool, its input files and parameter values
 *     (PropertyValue), its output files and metrics, start and end, status and error.  Its
 *     id is the stage's cache key, so a stage restored from the cache points to the action
 *     (of an earlier run) that created its outputs, and its ControlAction says it was
 *     reused; a ControlAction per executed step; an OrganizeAction for the engine's run
 *     (machine and command line in its description); a CreateAction for the workflow run;
 *   - every file with sha256 and contentSize; provenance.json (and a report.html made from
 *     this provenance) as the engine's traces.
 * Nothing is invented: the licence, authors and agent come from the workflow's `metadata:`
 * block or are left out.  The text is deterministic: the same provenance and files give the
 * same bytes.
 *
 * Two layouts.  In place (after every run): the workflow files and the input files stay
 * where they are, outside the results folder, named by file:// URIs.  Packed (export-crate):
 * they are copied into the crate as workflow/... and inputs/..., with their original paths
 * as alternateName, and a README.md the caller writes is listed. */
#ifndef UF_ENGINE_CRATE_H
#define UF_ENGINE_CRATE_H

#include <stddef.h>

#include "base/error.h"
#include "engine/hash.h"
#include "engine/registry.h"

struct cJSON;

/* A file hasher: SHA-256 of `path` into *out; 0 or an error (NULL: read and hash it). */
typedef int (*uf_crate_hash_fn)(void *ctx, const char *path, uf_hash *out, uf_error *err);

typedef struct uf_crate_opts {
    const char *results_dir;   /* where the results are now (they may have been moved since
                                  the run: provenance paths are taken relative to its
                                  `workflow.results`) */
    const uf_registry *reg;    /* the stages' summaries and parameter schemas; may be NULL */
    int packed;                /* 0: in place; 1: the export layout */
    const char *readme;        /* packed: the text of README.md, or NULL for none */
    uf_crate_hash_fn hash;     /* NULL: uf_hash_file */
    void *hash_ctx;
    int run_sentinels; /* the run's own values (start, end, run id, provenance.json's
                                  sha256 and size) as the markers of engine/crate_memo.c, so
                                  that a later run with the same provenance otherwise can
                                  splice its own in (engine/crate_memo.c); not for users */
} uf_crate_opts;

/* A file of the crate: its path in the crate and where its bytes are (src), or the bytes
 * themselves (data, n; for README.md). */
typedef struct uf_crate_member {
    char *rel;
    char *src;
    const char *data;
    size_t n;
} uf_crate_member;

typedef struct uf_crate {
    char *json;                /* the ro-crate-metadata.json text, ending in a newline */
    uf_crate_member *members;  /* every file the crate holds, in the order of the graph */
    size_t n_members;
    int has_license;           /* the workflow's metadata gave a licence (Workflow RO-Crate
                                  requires one; export-crate says when it is missing) */
    char **hashed;             /* every file the build hashed (but provenance.json and
                                  report.html), in order, with its hash */
    uf_hash *hashed_h;
    size_t n_hashed, hashed_cap;
} uf_crate;

/* Builds the crate of the provenance document `prov` (provenance.json, parsed).  A file
 * the provenance lists that is missing, or, packed, a workflow or input file whose bytes
 * are no longer those of the run, is an error naming it. */
int uf_crate_build(const struct cJSON *prov, const uf_crate_opts *o, uf_crate *out, uf_error *err);
void uf_crate_free(uf_crate *c);

/* Reads <results_dir>/provenance.json (NULL with err set when missing or not JSON). */
struct cJSON *uf_crate_read_provenance(const char *results_dir, uf_error *err);

struct uf_cache;

/* After a run: builds the in-place crate from <results_dir>/provenance.json and writes
 * <results_dir>/ro-crate-metadata.json (through publish's checks, atomically).  With a cache
 * (may be NULL), a memo under its state/crate/ lets a run whose provenance differs from the
 * previous one's only in the run's own start and end (a no-op rerun) splice the new values
 * into the crate written last instead of building it again (engine/crate_memo.c). */
int uf_crate_write(const char *results_dir, const uf_registry *reg, uf_crate_hash_fn hash, void *hash_ctx,
                   struct uf_cache *memo, uf_error *err);

#endif
