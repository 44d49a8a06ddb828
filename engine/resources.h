/* engine/resources.h: what a stage needs from the machine that runs it — memory for the
 * local scheduler, and the Slurm options of its job.
 *
 *     resources:                 # a stage's (or, at the top, every stage's default)
 *       mem: 4G                  # memory need: 512M, 4G, 1.5G, 2048 (MB); local -j scheduling
 *                                #   never starts stages whose needs add up past the budget,
 *                                #   and a Slurm job asks for it (--mem)
 *       cpus_per_task: 2         # --cpus-per-task
 *       time: "01:30:00"         # --time (Slurm's formats: MM, HH:MM:SS, D-HH:MM)
 *       partition: bigmem        # --partition
 *       sbatch: ["--qos=long"]   # extra sbatch arguments, as written
 * A schema can declare a stage type's default memory need at its top level,
 * "resources": {"mem": "2G"}.  Precedence: the stage's `resources:`, then the workflow's,
 * then the schema's.  None of it enters a cache key.
 */
#ifndef UF_ENGINE_RESOURCES_H
#define UF_ENGINE_RESOURCES_H

#include <stddef.h>

#include "base/error.h"

struct uf_ynode;
struct uf_arena;
struct cJSON;

typedef struct uf_resources {
    double mem_mb;          /* 0: not given */
    int cpus_per_task;      /* 0: not given */
    const char *time;       /* NULL: not given (arena strings) */
    const char *partition;
    const char **sbatch;    /* n_sbatch extra arguments */
    size_t n_sbatch;
    int given;              /* bit per field: UF_RES_MEM ... */
} uf_resources;

enum { UF_RES_MEM = 1, UF_RES_CPUS = 2, UF_RES_TIME = 4, UF_RES_PART = 8, UF_RES_SBATCH = 16 };

/* Reads a `resources:` mapping (NULL or null: nothing given) into *r, strings copied into
 * the arena; `where` names the owner in messages ("stage 'cmcf'", "the workflow"). */
int uf_resources_build(const struct uf_ynode *n, const char *where, struct uf_arena *a, uf_resources *r,
                       uf_error *err);

/* "4G", "512M", "1.5g", "2048" (MB), "100K", "1T" → MB; -1 when it does not read. */
double uf_resources_parse_mem(const char *text);

/* The memory default a schema declares ("resources": {"mem": ...}); 0 when none. */
double uf_resources_schema_mem(const char *schema_json);

/* The effective resources of a stage: stage over workflow over the schema's memory. */
void uf_resources_merge(const uf_resources *stage, const uf_resources *workflow, double schema_mem_mb,
                        uf_resources *out);

#endif
