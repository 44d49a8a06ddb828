/* tests/stages/sphere_stage_fixture.h: running one Step 2/3 stage in-process for its test,
 * with its schema's defaults filled (schemas/<name>.json) and the given parameters, inputs
 * as PLY files in a temporary folder and outputs read back.  Header-only. */
#ifndef UF_TESTS_STAGES_SPHERE_STAGE_FIXTURE_H
#define UF_TESTS_STAGES_SPHERE_STAGE_FIXTURE_H

#include <cjson/cJSON.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <unistd.h>

#include "engine/stagectx.h"
#include "stages/core/io/mat_io.h"
#include "stages/core/io/mesh_io.h"
#include "tests/test.h"

typedef struct ss_run {
    int rc;
    uf_error err;
    char *dir;
    char out[4][4096];   /* output paths by port index */
    cJSON *metrics, *warnings;
} ss_run;

static inline char *ss_slurp(const char *p, long *n) {
    FILE *f = fopen(p, "rb");
    if (!f) return NULL;
    fseek(f, 0, SEEK_END);
    *n = ftell(f);
    fseek(f, 0, SEEK_SET);
    char *s = malloc((size_t)*n + 1);
    if (fread(s, 1, (size_t)*n, f) != (size_t)*n) *n = -1;
    s[*n > 0 ? *n : 0] = 0;
    fclose(f);
    return s;
}

/* params = the schema's defaults overridden by the members of `json` */
static inline cJSON *ss_params(const char *stage, const char *json) {
    char p[4096];
    long n = 0;
    snprintf(p, sizeof p, "%s/schemas/%s.json", uf_test_source_dir(), stage);
    char *s = ss_slurp(p, &n);
    cJSON *schema = s ? cJSON_Parse(s) : NULL, *out = cJSON_Parse(json);
    free(s);
    CHECK(schema != NULL && out != NULL);
    const cJSON *props = cJSON_GetObjectItemCaseSensitive(schema, "properties"), *it;
    cJSON_ArrayForEach(it, props) {
        const cJSON *d = cJSON_GetObjectItemCaseSensitive(it, "default");
        if (d && !cJSON_GetObjectItemCaseSensitive(out, it->string)) cJSON_AddItemToObject(out, it->string, cJSON_Duplicate(d, 1));
    }
    cJSON_Delete(schema);
    return out;
}

/* Writes the meshes (NULL-terminated), runs `def` with them as its inputs in order. */
static inline ss_run ss_go(const uf_stage *def, const char *json, const geo_mesh *const *meshes) {
    ss_run R;
    memset(&R, 0, sizeof R);
    R.dir = uf_test_tmpdir();
    char in[4][4096];
    const char *ins[5] = {0};
    uf_error err;
    uf_error_clear(&err);
    for (int k = 0; meshes[k]; k++) {
        snprintf(in[k], sizeof in[k], "%s/in%d.ply", R.dir, k);
        CHECK_OK(geo_mesh_write_ply(in[k], meshes[k], &err), &err);
        ins[k] = in[k];
    }
    char *outs[4] = {0};
    for (int k = 0; def->outputs[k].name; k++) {
        const char *t = def->outputs[k].type;
        snprintf(R.out[k], sizeof R.out[k], "%s/out%d.%s", R.dir, k,
                 !strcmp(t, "mesh") ? "ply" : !strcmp(t, "record") ? "mat" : "svg");
        outs[k] = R.out[k];
    }
    cJSON *params = ss_params(def->name, json);
    uf_stage_ctx sc;
    CHECK_OK(uf_stage_ctx_init(&sc, def, params, ins, outs, NULL, -1, &err), &err);
    uf_error_clear(&R.err);
    R.rc = def->run(&sc, &R.err);
    R.metrics = cJSON_Duplicate(sc.metrics, 1);
    R.warnings = sc.warnings ? cJSON_Duplicate(sc.warnings, 1) : NULL;
    uf_stage_ctx_free(&sc);
    cJSON_Delete(params);
    return R;
}

static inline double ss_metric(const ss_run *R, const char *name) {
    const cJSON *m = cJSON_GetObjectItemCaseSensitive(R->metrics, name);
    return cJSON_IsNumber(m) ? m->valuedouble : cJSON_IsBool(m) ? cJSON_IsTrue(m) : NAN;
}

static inline int ss_warned(const ss_run *R, const char *needle) {
    char *s = R->warnings ? cJSON_PrintUnformatted(R->warnings) : NULL;
    int hit = s && strstr(s, needle);
    free(s);
    return hit;
}

static inline void ss_free(ss_run *R) {
    for (int k = 0; k < 4; k++) if (R->out[k][0]) remove(R->out[k]);
    for (int k = 0; k < 4; k++) {
        char p[4200];
        snprintf(p, sizeof p, "%s/in%d.ply", R->dir, k);
        remove(p);
    }
    rmdir(R->dir);
    free(R->dir);
    cJSON_Delete(R->metrics), cJSON_Delete(R->warnings);
}

/* a geo_mesh over copies of V, F */
static inline geo_mesh ss_mesh(const double *V, int nv, const int32_t *F, int nf) {
    geo_mesh m;
    geo_mesh_init(&m);
    uf_error err;
    CHECK_OK(geo_mesh_alloc(&m, nv, nf, &err), &err);
    memcpy(m.V, V, sizeof(double) * 3 * (size_t)nv);
    memcpy(m.F, F, sizeof(int32_t) * 3 * (size_t)nf);
    return m;
}

#endif
