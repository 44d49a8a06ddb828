/* engine/crate_internal.h: what the crate builder's files share (engine/crate.c builds the
 * entities, engine/crate_graph.c holds the graph and the file entities). */
#ifndef UF_ENGINE_CRATE_INTERNAL_H
#define UF_ENGINE_CRATE_INTERNAL_H

#include <stddef.h>

#include "engine/crate.h"
#include "engine/strmap.h"

struct cJSON;

/* The @graph: entities in the order they were first made, found by @id. */
typedef struct crate_ctx {
    struct cJSON *graph;       /* the array */
    struct cJSON **ents;       /* n entities; ents[i] is graph item i */
    size_t n, cap;
    uf_strmap ids;             /* @id (the entity's own string) → index */
    const struct cJSON *prov;
    const uf_crate_opts *o;
    const char *prov_results;  /* provenance's workflow.results: the prefix of published paths */
    uf_crate *out;
    size_t members_cap; /* out->members' allocated length (grown geometrically) */
    uf_error *err;
    int rc;                    /* the first error (err holds it) */
    struct cJSON *root;        /* "./" */
    struct cJSON *copies;      /* packed: file:// URI of a file copied in → its id */
    char common_dir[4096];     /* packed: the folder the workflow files are stored relative to */
} crate_ctx;

/* ---- the graph ---- */
/* The entity with this @id, or NULL. */
struct cJSON *cg_find(crate_ctx *c, const char *id);
/* The entity with this @id, made with @type `type` when new (*created = 1 then; created may
 * be NULL).  NULL (c->rc set) when out of memory: the setters below do nothing on NULL, so
 * a build runs on to its end and returns the error. */
struct cJSON *cg_entity(crate_ctx *c, const char *id, const char *type, int *created);
/* Its @id ("" for NULL). */
const char *cg_id(const struct cJSON *e);
/* @type as a list. */
void cg_types(crate_ctx *c, struct cJSON *e, const char *const *types, size_t n);
/* e[key] = string (replacing any earlier value). */
void cg_str(crate_ctx *c, struct cJSON *e, const char *key, const char *v);
/* e[key] = {"@id": id}. */
void cg_ref(crate_ctx *c, struct cJSON *e, const char *key, const char *id);
/* Appends {"@id": id} to the list e[key] unless it is there already (unique: skip the check). */
void cg_refs(crate_ctx *c, struct cJSON *e, const char *key, const char *id, int unique);
/* e[key] = a copy of v. */
void cg_value(crate_ctx *c, struct cJSON *e, const char *key, const struct cJSON *v);
/* Sets c->rc from err's code when it is the first error; returns c->rc. */
int cg_fail(crate_ctx *c, int rc);
int cg_oom(crate_ctx *c);

/* The string member `key` of o, or NULL. */
const char *cg_s(const struct cJSON *o, const char *key);

/* The id of the Person entity of a metadata person {name, orcid, affiliation, email} (made
 * on first use, with an Organization for the affiliation); caller frees; NULL: no memory. */
char *cg_person(crate_ctx *c, const struct cJSON *p);

/* The markers of a run's own values in a crate built with run_sentinels (engine/crate_memo.c
 * replaces them; cJSON writes the control characters as \u0001). */
#define UF_CRATE_MARK_STARTED   "\001uf:started\001"
#define UF_CRATE_MARK_FINISHED  "\001uf:finished\001"
#define UF_CRATE_MARK_PROV_SHA  "\001uf:prov-sha256\001"
#define UF_CRATE_MARK_PROV_SIZE "\001uf:prov-size\001"

/* "#run-<16 hex>"'s hex: the first 16 hex of SHA-256(started|workflow file sha256|host). */
void cg_run_hex(const char *started, const char *wf_sha, const char *host, char out[17]);

/* The actions (engine/crate_actions.c): every stage's CreateAction and ControlAction, the
 * workflow run, the engine's OrganizeAction, the engine's traces. */
void cg_actions(crate_ctx *c, struct cJSON *wfe);

/* ---- text ---- */
/* `path` as a URI path (RFC 3986: unreserved, sub-delims, ':', '@' and '/' kept, the rest
 * %XX); caller frees. */
char *cg_uri_path(const char *path);
/* "file://" + cg_uri_path(abs); caller frees. */
char *cg_file_uri(const char *abs);
/* The IANA media type of a file name's extension, or NULL when it has none we know. */
const char *cg_media_type(const char *name);
/* start (ISO 8601 UTC, "…T12:00:00.123Z") plus `seconds`, into out; 0, or -1 when start is
 * not of that form. */
int cg_time_plus(const char *start, double seconds, char out[40]);

/* ---- files ---- */
/* The entity of a file of the results folder, published as `published` (an absolute path
 * under prov_results): made (sha256, contentSize, encodingFormat, in the root's hasPart and
 * the members) on first use.  NULL (c->rc set) when the file is missing. */
struct cJSON *cg_result_file(crate_ctx *c, const char *published);
/* The entity of a file outside the results folder — an input file or a workflow file —
 * read by the run with SHA-256 `hex`: in place its file:// URI, packed a copy under `dir`
 * ("inputs" or "workflow") named `name`.  NULL with c->rc set on failure. */
struct cJSON *cg_outside_file(crate_ctx *c, const char *abs, const char *hex, const char *dir, const char *name);
/* A file of the results folder the engine wrote (provenance.json, report.html): rel under
 * results_dir; NULL when it does not exist (not an error). */
struct cJSON *cg_trace_file(crate_ctx *c, const char *rel);
/* Adds a member with in-memory bytes (README.md) and its entity. */
struct cJSON *cg_memory_file(crate_ctx *c, const char *rel, const char *data, size_t n);

#endif
