/* engine/workflow.h: a workflow file, loaded: vars substituted, extends merged, overrides
 * applied, every stage's params validated against its schema with defaults filled, and
 * the dependency graph built and checked (no cycles, every reference resolves).
 *
 * This is the model the planner and executor work on; it owns all its memory and is freed
 * with uf_workflow_free (strings and arrays live in one arena: never free, realloc or
 * replace them one by one; the params objects are ordinary cJSON trees).  Everything
 * here is already valid: a workflow that loads without error can be planned without
 * re-checking the user's input.
 */
#ifndef UF_ENGINE_WORKFLOW_H
#define UF_ENGINE_WORKFLOW_H

#include <stddef.h>

#include "base/error.h"
#include "engine/registry.h"
#include "engine/resources.h"

struct cJSON;

/* One edge: input port `port` of this stage reads output `from_port` of stage `from_stage`. */
typedef struct uf_wf_input {
    char *port;
    char *from_stage;  /* stage id */
    char *from_port;
    int from_index;    /* index of from_stage in uf_workflow.stages */
    uf_loc loc;        /* where the reference is written */
    uf_loc port_loc;   /* where the port (the key) is written */
    uf_loc from_port_loc; /* where from_port is written (inside the reference when the
                             reference is on one line as typed; else == loc) */
} uf_wf_input;

/* One publish entry: output `port` is copied to `path` (relative to the results folder,
 * already checked not to leave it).  Unnamed outputs are not listed here; the publisher
 * sends them to <stage id>/<port>.<canonical ext>. */
typedef struct uf_wf_publish {
    char *port;
    char *path;
    uf_loc loc;
} uf_wf_publish;

typedef struct uf_wf_stage {
    char *id;                  /* the key under `stages:` */
    char *run;                 /* stage name */
    const uf_stage *def;       /* borrowed from the registry */
    uf_loc loc;                /* where the stage's key is (with extends: in the first file,
                                  from the base up, that defines the stage) */
    struct cJSON *params;      /* object: validated, defaults filled; input-file params hold
                                  absolute paths; keys in schema order; every schema property
                                  is present (null when neither given nor defaulted) */
    char **file_params;        /* names of params with "format": "input-file" (n_file_params) */
    size_t n_file_params;
    uf_wf_input *inputs;       size_t n_inputs;
    uf_wf_publish *publish;    size_t n_publish;
    double timeout;            /* seconds; 0 = none */
    uf_resources resources;    /* its `resources:` as written (engine/resources.h) */
} uf_wf_stage;

typedef struct uf_wf_file {
    char *path;                /* absolute */
    unsigned char sha256[32];  /* of the file's bytes as read */
    char *shown;               /* the path messages show (and uf_loc.file points to): as the
                                  user gave it, or an `extends:` joined onto the folder of
                                  the extending file's shown path */
} uf_wf_file;

struct uf_arena;
struct uf_strmap;

typedef struct uf_workflow {
    char *path;                /* absolute path of the workflow file given by the user */
    char *dir;                 /* its folder; relative paths resolve against it */
    char *name;
    char *description;         /* "" when absent */
    char *results_dir;         /* absolute (from `results:` or --results) */
    uf_wf_file *files;         size_t n_files;   /* the file and every file it extends */
    struct cJSON *vars;        /* resolved vars, object */
    struct cJSON *metadata;    /* the `metadata:` block, checked (engine/wf_metadata.h); an
                                  empty object when the file has none */
    char **overrides;          size_t n_overrides; /* "--set a.b=c" / "--var k=v" as given */
    uf_wf_stage *stages;       size_t n_stages;  /* in file order */
    uf_resources resources;    /* the top-level `resources:`, every stage's default */
    size_t *order;             /* n_stages indices: a topological order, stable by file order */
    /* private to engine/workflow.c: the memory every string and array above lives in,
       and the id → index map behind uf_workflow_find */
    struct uf_arena *arena_;
    struct uf_strmap *index_;
} uf_workflow;

typedef struct uf_load_opts {
    const char *const *sets;   /* "STAGE.PARAM=VALUE" strings (n_sets) */
    size_t n_sets;
    const char *const *vars;   /* "NAME=VALUE" strings (n_vars) */
    size_t n_vars;
    const char *results_dir;   /* overrides `results:` when non-NULL (relative to cwd) */
    const char *parse_memo;    /* folder where parsed files are remembered by content, so an
                                  unchanged file is not parsed again (yaml_memo.h); NULL: off */
} uf_load_opts;

/* Loads and validates a workflow; NULL with err filled on any problem in the file, the
 * files it extends, or the overrides.  `opts` may be NULL.  Caller frees with
 * uf_workflow_free.  The format, its rules and every error message: docs/workflow-format.md.
 * Errors carry the location of the offending key or value (uf_loc.file = the shown path of
 * its file); errors in an override have no location and the context "in override '...'".
 * Cost: linear in the size of the files (one read and one hash of each, each schema
 * compiled once); input-file params are stat()ed. */
uf_workflow *uf_workflow_load(const char *path, const uf_load_opts *opts,
                              const uf_registry *reg, uf_error *err);
void uf_workflow_free(uf_workflow *wf);

/* Index of the stage with id `id`, or -1. */
long uf_workflow_find(const uf_workflow *wf, const char *id);

#endif
