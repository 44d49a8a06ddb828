/* engine/resources.c: the `resources:` mapping of a stage or workflow (see resources.h). */
#include "engine/resources.h"

#include <ctype.h>
#include <math.h>
#include <stdlib.h>
#include <string.h>

#include <cjson/cJSON.h>

#include "engine/wf_stage.h"
#include "engine/yaml_doc.h"

static const char *const kKeys[] = {"mem", "cpus_per_task", "time", "partition", "sbatch"};
enum { N_KEYS = sizeof kKeys / sizeof kKeys[0] };

double uf_resources_parse_mem(const char *text) {
    if (!text) return -1;
    char *end;
    double v = strtod(text, &end);
    if (end == text || !isfinite(v) || v <= 0) return -1;
    while (*end == ' ') end++;
    double mult = 1;
    switch (toupper((unsigned char)*end)) {
    case '\0': return v;
    case 'K': mult = 1.0 / 1024; break;
    case 'M': mult = 1; break;
    case 'G': mult = 1024; break;
    case 'T': mult = 1024 * 1024; break;
    default: return -1;
    }
    end++;
    if (toupper((unsigned char)*end) == 'B') end++;
    return *end ? -1 : v * mult;
}

/* A Slurm time: digits, ':' and one '-' (MM, MM:SS, HH:MM:SS, D-HH, D-HH:MM, D-HH:MM:SS). */
static int slurm_time_ok(const char *s) {
    int colons = 0, dash = 0, digits = 0;
    for (; *s; s++) {
        if (isdigit((unsigned char)*s)) { digits++; continue; }
        if (*s == ':' && colons < 2 && digits) { colons++; digits = 0; continue; }
        if (*s == '-' && !dash && !colons && digits) { dash = 1; digits = 0; continue; }
        return 0;
    }
    return digits > 0;
}

static int plain_word(const char *s) {
    if (!*s) return 0;
    for (; *s; s++)
        if (!(isalnum((unsigned char)*s) || *s == '_' || *s == '-' || *s == ',' || *s == '.')) return 0;
    return 1;
}

static int scalar(const uf_ynode *n, const char *key, const char *where, uf_error *err) {
    if (n->kind == UF_YSCALAR && uf_ynode_type(n) != UF_SNULL) return 0;
    return uf_ynode_fail(err, n, "expected a value for '%s' in the resources of %s, got %s", key, where,
                         uf_ynode_describe(n));
}

int uf_resources_build(const uf_ynode *n, const char *where, uf_arena *a, uf_resources *r, uf_error *err) {
    memset(r, 0, sizeof *r);
    if (!n || (n->kind == UF_YSCALAR && uf_ynode_type(n) == UF_SNULL)) return 0;
    if (n->kind != UF_YMAP)
        return uf_ynode_fail(err, n, "expected a mapping for 'resources' of %s, got %s", where, uf_ynode_describe(n));
    for (size_t i = 0; i < n->n; i++) {
        const uf_ynode *k = n->pairs[i].key, *v = n->pairs[i].value;
        size_t j = 0;
        while (j < N_KEYS && strcmp(kKeys[j], k->text) != 0) j++;
        if (j == N_KEYS) {
            uf_ynode_fail(err, k, "unknown key '%s' in the resources of %s", k->text, where);
            return uf_hint_closest(err, k->text, kKeys, N_KEYS, 1);
        }
        if (j == 4) { /* sbatch: a list of arguments (or one string) */
            size_t m = v->kind == UF_YSEQ ? v->n : 1;
            r->sbatch = uf_arena_alloc(a, (m + 1) * sizeof *r->sbatch);
            if (!r->sbatch) return UF_ERR(err, UF_ENOMEM, NULL, "out of memory");
            for (size_t q = 0; q < m; q++) {
                const uf_ynode *it = v->kind == UF_YSEQ ? v->items[q] : v;
                int rc = scalar(it, "sbatch", where, err);
                if (rc) return rc;
                if (it->text[0] != '-') {
                    uf_ynode_fail(err, it, "sbatch argument '%s' of %s does not start with '-'", it->text, where);
                    uf_error_hint(err, "write options as sbatch takes them, e.g. sbatch: [\"--qos=long\", \"--constraint=avx2\"]");
                    return UF_EINVAL;
                }
                r->sbatch[q] = uf_arena_strdup(a, it->text);
            }
            r->n_sbatch = m;
            r->given |= UF_RES_SBATCH;
            continue;
        }
        int rc = scalar(v, k->text, where, err);
        if (rc) return rc;
        if (j == 0) {
            double mb = uf_resources_parse_mem(v->text);
            if (mb <= 0) {
                uf_ynode_fail(err, v, "cannot read memory '%s' in the resources of %s", v->text, where);
                uf_error_hint(err, "write a size such as 512M, 4G or 1.5G (a plain number is megabytes)");
                return UF_EINVAL;
            }
            r->mem_mb = mb;
            r->given |= UF_RES_MEM;
        } else if (j == 1) {
            char *end;
            long c = strtol(v->text, &end, 10);
            if (*end || c < 1 || c > 4096)
                return uf_ynode_fail(err, v, "'cpus_per_task' of %s must be a whole number from 1 to 4096, got '%s'",
                                     where, v->text);
            r->cpus_per_task = (int)c;
            r->given |= UF_RES_CPUS;
        } else if (j == 2) {
            if (!slurm_time_ok(v->text)) {
                uf_ynode_fail(err, v, "cannot read time '%s' in the resources of %s", v->text, where);
                uf_error_hint(err, "Slurm's formats: minutes, MM:SS, HH:MM:SS, D-HH, D-HH:MM or D-HH:MM:SS, e.g. \"01:30:00\"");
                return UF_EINVAL;
            }
            r->time = uf_arena_strdup(a, v->text);
            r->given |= UF_RES_TIME;
        } else {
            if (!plain_word(v->text))
                return uf_ynode_fail(err, v, "partition '%s' of %s is not a partition name (letters, digits, '_', '-', ',')",
                                     v->text, where);
            r->partition = uf_arena_strdup(a, v->text);
            r->given |= UF_RES_PART;
        }
    }
    return 0;
}

double uf_resources_schema_mem(const char *schema_json) {
    cJSON *s = schema_json ? cJSON_Parse(schema_json) : NULL;
    const cJSON *res = cJSON_GetObjectItemCaseSensitive(s, "resources");
    const cJSON *mem = cJSON_GetObjectItemCaseSensitive(res, "mem");
    double mb = cJSON_IsString(mem) ? uf_resources_parse_mem(mem->valuestring) : cJSON_IsNumber(mem) ? mem->valuedouble : 0;
    cJSON_Delete(s);
    return mb > 0 ? mb : 0;
}

void uf_resources_merge(const uf_resources *stage, const uf_resources *workflow, double schema_mem_mb,
                        uf_resources *out) {
    static const uf_resources kNone = {0};
    const uf_resources *s = stage ? stage : &kNone, *w = workflow ? workflow : &kNone;
    memset(out, 0, sizeof *out);
    out->mem_mb = s->given & UF_RES_MEM ? s->mem_mb : w->given & UF_RES_MEM ? w->mem_mb : schema_mem_mb;
    out->cpus_per_task = s->given & UF_RES_CPUS ? s->cpus_per_task : w->cpus_per_task;
    out->time = s->given & UF_RES_TIME ? s->time : w->time;
    out->partition = s->given & UF_RES_PART ? s->partition : w->partition;
    const uf_resources *sb = s->given & UF_RES_SBATCH ? s : w;
    out->sbatch = sb->sbatch;
    out->n_sbatch = sb->n_sbatch;
    out->given = s->given | w->given | (schema_mem_mb > 0 ? UF_RES_MEM : 0);
}
