/* engine/batch_table.c: the batch's table — per dataset its status, wall and CPU time, how
 * many stages ran, hit, failed or were skipped, the first failure, and key metrics of the
 * pipeline (the cMCF change point, the Euler number of the reference, the final area
 * distortion, the uv map's shape) where the workflow has those stages — printed, and written
 * as batch.csv and batch.json next to the datasets' results folders. */
#define _GNU_SOURCE /* timegm */
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <time.h>

#include <cjson/cJSON.h>

#include "engine/batch_internal.h"
#include "engine/clock.h"
#include "engine/fs.h"
#include "engine/lexpath.h"

/* The key metrics: (stage type, metric) → column; the first stage of that type wins. */
static const struct { const char *stage, *metric, *column; } kKeyMetrics[] = {
    {"find_all_curvature_cutoff_index", "first", "cmcf_change_point"},
    {"measure_props_trimesh", "euler_number", "euler_number"},
    {"area_distortion_flow_relax_sphere", "distortion_at_min", "area_distortion"},
    {"uv_map_sphere_surface_parameterization", "uv_rows", "uv_rows"},
    {"uv_map_sphere_surface_parameterization", "uv_columns", "uv_columns"},
};
enum { N_KEY = sizeof kKeyMetrics / sizeof kKeyMetrics[0] };

/* "2024-05-01T12:34:56.789Z" → Unix seconds; NAN when it does not read. */
static double iso_seconds(const char *s) {
    struct tm tm = {0};
    int ms = 0;
    if (sscanf(s, "%d-%d-%dT%d:%d:%d.%dZ", &tm.tm_year, &tm.tm_mon, &tm.tm_mday, &tm.tm_hour, &tm.tm_min, &tm.tm_sec,
               &ms) < 6)
        return NAN;
    tm.tm_year -= 1900, tm.tm_mon -= 1;
    return (double)timegm(&tm) + ms / 1000.0;
}

void uf_batch_tally(uf_batch_run *b) {
    for (size_t i = 0; i < b->n; i++) {
        uf_dataset *d = &b->ds[i];
        double t0 = INFINITY, t1 = -INFINITY;
        for (size_t k = 0; k < d->wf->n_stages; k++) {
            const uf_stage_result *r = &b->res[d->first + k];
            if (!r->needed) continue;
            switch (r->outcome) {
            case UF_OUT_RAN: d->n_ran++; break;
            case UF_OUT_CACHED: d->n_cached++; break;
            case UF_OUT_FAILED: d->n_failed++; break;
            default: d->n_skipped++; break;
            }
            if (r->outcome == UF_OUT_FAILED && !d->error[0])
                snprintf(d->error, sizeof d->error, "%s: %s", d->wf->stages[k].id, r->failure);
            if (r->outcome != UF_OUT_RAN && r->outcome != UF_OUT_FAILED) continue;
            d->cpu_s += r->cpu_s;
            double s = iso_seconds(r->start);
            if (isfinite(s)) t0 = fmin(t0, s), t1 = fmax(t1, s + r->wall_s);
        }
        d->wall_s = t1 > t0 ? round((t1 - t0) * 1e3) / 1e3 : 0;
    }
}

/* Dataset d's key metrics as an object {column: value}. */
static cJSON *key_metrics(const uf_batch_run *b, const uf_dataset *d) {
    cJSON *m = cJSON_CreateObject();
    for (size_t q = 0; m && q < N_KEY; q++) {
        for (size_t k = 0; k < d->wf->n_stages; k++) {
            const uf_wf_stage *st = &d->wf->stages[d->wf->order[k]];
            const uf_stage_result *r = &b->res[d->first + d->wf->order[k]];
            if (strcmp(st->def->name, kKeyMetrics[q].stage) != 0 || !r->metrics) continue;
            const cJSON *v = cJSON_GetObjectItemCaseSensitive(r->metrics, kKeyMetrics[q].metric);
            if (v && !cJSON_GetObjectItemCaseSensitive(m, kKeyMetrics[q].column))
                cJSON_AddItemToObject(m, kKeyMetrics[q].column, cJSON_Duplicate(v, 1));
            break;
        }
    }
    return m;
}

static void value_text(const cJSON *v, char *out, size_t n) {
    if (!v) snprintf(out, n, "%s", "");
    else if (cJSON_IsNumber(v)) snprintf(out, n, "%.6g", v->valuedouble);
    else if (cJSON_IsString(v)) snprintf(out, n, "%s", v->valuestring);
    else if (cJSON_IsBool(v)) snprintf(out, n, "%s", cJSON_IsTrue(v) ? "true" : "false");
    else snprintf(out, n, "%s", "");
}

/* A CSV field: quoted when it holds a comma, quote or line break. */
static void csv_field(FILE *f, const char *s, int last) {
    if (strpbrk(s, ",\"\n\r")) {
        fputc('"', f);
        for (; *s; s++) {
            if (*s == '"') fputc('"', f);
            fputc(*s, f);
        }
        fputc('"', f);
    } else {
        fputs(s, f);
    }
    fputc(last ? '\n' : ',', f);
}

/* The folder the datasets' results folders share (the parent of the only one). */
static char *summary_dir(const uf_batch_run *b) {
    if (b->o->summary_dir) {
        char *cwd = uf_path_cwd(), *abs = cwd ? uf_path_absolute(cwd, b->o->summary_dir) : NULL;
        free(cwd);
        return abs;
    }
    char *common = uf_path_dirname(b->ds[0].wf->results_dir);
    for (size_t i = 1; common && i < b->n; i++) {
        const char *r = b->ds[i].wf->results_dir;
        size_t n = strlen(common);
        while (n > 1 && !(strncmp(r, common, n) == 0 && (r[n] == '/' || r[n] == '\0'))) {
            char *up = uf_path_dirname(common);
            free(common);
            common = up;
            if (!common) return NULL;
            n = strlen(common);
        }
    }
    return common;
}

static int write_file(const char *dir, const char *name, const char *text, uf_error *err) {
    char *path = uf_fs_join(dir, name);
    int rc = path ? uf_fs_mkdir_p(dir, 0777, err) : UF_ERR(err, UF_ENOMEM, NULL, "out of memory");
    if (!rc) rc = uf_fs_write_atomic(path, NULL, text, strlen(text), 0644, 0, err);
    free(path);
    return rc;
}

int uf_batch_write_table(uf_batch_run *b, uf_error *err) {
    cJSON **km = calloc(b->n + 1, sizeof *km);
    int used[N_KEY] = {0};
    if (!km) return UF_ERR(err, UF_ENOMEM, NULL, "out of memory");
    for (size_t i = 0; i < b->n; i++) {
        km[i] = key_metrics(b, &b->ds[i]);
        for (size_t q = 0; q < N_KEY; q++) used[q] |= cJSON_GetObjectItemCaseSensitive(km[i], kKeyMetrics[q].column) != NULL;
    }
    /* batch.csv */
    char *csv = NULL;
    size_t csv_n = 0;
    FILE *f = open_memstream(&csv, &csv_n);
    const char *head[] = {"dataset", "status", "wall_s", "cpu_s", "ran", "cached", "failed", "skipped"};
    for (size_t h = 0; f && h < 8; h++) csv_field(f, head[h], 0);
    for (size_t q = 0; f && q < N_KEY; q++)
        if (used[q]) csv_field(f, kKeyMetrics[q].column, 0);
    if (f) csv_field(f, "results", 0), csv_field(f, "error", 1);
    /* batch.json */
    cJSON *doc = cJSON_CreateObject(), *arr = NULL;
    if (doc) {
        cJSON_AddStringToObject(doc, "format", "unwrapflow-batch/1");
        char *cwd = uf_path_cwd(), *base = cwd ? uf_path_absolute(cwd, b->o->workflow) : NULL;
        cJSON_AddStringToObject(doc, "workflow", base ? base : b->o->workflow);
        free(cwd), free(base);
        cJSON_AddStringToObject(doc, "cache", b->cache_dir);
        cJSON_AddStringToObject(doc, "executor", b->o->slurm ? "slurm" : "local");
        cJSON_AddNumberToObject(doc, "jobs", b->jobs);
        cJSON_AddNumberToObject(doc, "wall_s", round((uf_mono_now() - b->t0) * 1e3) / 1e3);
        arr = cJSON_AddArrayToObject(doc, "datasets");
    }
    FILE *out = b->o->out;
    size_t wname = 7;
    for (size_t i = 0; i < b->n; i++) wname = strlen(b->ds[i].name) > wname ? strlen(b->ds[i].name) : wname;
    if (out) {
        fprintf(out, "\n%-*s  %-9s %9s  %-13s", (int)wname, "dataset", "status", "wall_s", "ran/hit/fail");
        for (size_t q = 0; q < N_KEY; q++)
            if (used[q]) fprintf(out, "  %s", kKeyMetrics[q].column);
        fprintf(out, "  error\n");
    }
    size_t nfail = 0;
    for (size_t i = 0; i < b->n; i++) {
        const uf_dataset *d = &b->ds[i];
        nfail += strcmp(d->status, "ok") != 0;
        char num[64], counts[64];
        snprintf(counts, sizeof counts, "%zu/%zu/%zu", d->n_ran, d->n_cached, d->n_failed);
        if (out) fprintf(out, "%-*s  %-9s %9.2f  %-13s", (int)wname, d->name, d->status, d->wall_s, counts);
        if (f) {
            csv_field(f, d->name, 0);
            csv_field(f, d->status, 0);
            snprintf(num, sizeof num, "%.3f", d->wall_s), csv_field(f, num, 0);
            snprintf(num, sizeof num, "%.3f", d->cpu_s), csv_field(f, num, 0);
            size_t c4[4] = {d->n_ran, d->n_cached, d->n_failed, d->n_skipped};
            for (int k = 0; k < 4; k++) snprintf(num, sizeof num, "%zu", c4[k]), csv_field(f, num, 0);
        }
        for (size_t q = 0; q < N_KEY; q++) {
            if (!used[q]) continue;
            value_text(cJSON_GetObjectItemCaseSensitive(km[i], kKeyMetrics[q].column), num, sizeof num);
            if (out) fprintf(out, "  %*s", (int)strlen(kKeyMetrics[q].column), num);
            if (f) csv_field(f, num, 0);
        }
        if (out) fprintf(out, "  %.100s\n", d->error);
        if (f) csv_field(f, d->wf->results_dir, 0), csv_field(f, d->error, 1);
        cJSON *j = cJSON_CreateObject();
        if (!j) continue;
        cJSON_AddStringToObject(j, "name", d->name);
        cJSON_AddStringToObject(j, "workflow", d->wf->path);
        if (d->var_item) cJSON_AddStringToObject(j, "var", d->var_item);
        cJSON_AddStringToObject(j, "results", d->wf->results_dir);
        cJSON_AddStringToObject(j, "status", d->status);
        cJSON_AddStringToObject(j, "error", d->error);
        cJSON_AddNumberToObject(j, "wall_s", d->wall_s);
        cJSON_AddNumberToObject(j, "cpu_s", round(d->cpu_s * 1e3) / 1e3);
        cJSON *st = cJSON_AddObjectToObject(j, "stages");
        cJSON_AddNumberToObject(st, "ran", (double)d->n_ran);
        cJSON_AddNumberToObject(st, "cached", (double)d->n_cached);
        cJSON_AddNumberToObject(st, "failed", (double)d->n_failed);
        cJSON_AddNumberToObject(st, "skipped", (double)d->n_skipped);
        cJSON_AddItemToObject(j, "metrics", km[i]);
        km[i] = NULL;
        cJSON_AddItemToArray(arr, j);
    }
    if (out) {
        fprintf(out, "%zu dataset%s, %zu failed\n", b->n, b->n == 1 ? "" : "s", nfail);
        fflush(out);
    }
    if (f) fclose(f);
    char *dir = summary_dir(b), *json = doc ? cJSON_Print(doc) : NULL;
    int rc = 0;
    if (!dir || !csv || !json) rc = UF_ERR(err, UF_ENOMEM, NULL, "out of memory");
    if (!rc) rc = write_file(dir, "batch.csv", csv, err);
    if (!rc) {
        size_t n = strlen(json);
        char *nl = realloc(json, n + 2);
        if (nl) json = nl, json[n] = '\n', json[n + 1] = '\0';
        rc = write_file(dir, "batch.json", json, err);
    }
    if (!rc && b->o->log) fprintf(b->o->log, "batch table: %s/batch.csv, %s/batch.json\n", dir, dir);
    for (size_t i = 0; i < b->n; i++) cJSON_Delete(km[i]);
    free(km);
    free(csv);
    free(json);
    free(dir);
    cJSON_Delete(doc);
    return rc;
}
