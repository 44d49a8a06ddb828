/* tests/stages/reference_signatures_test.c: the stages take u-Unwrap3D's whole signatures and the seed's calls
 *
 * Two tables in tests/data, made once from the reference's source and the seed notebook by
 * tests/tools/reference_signatures.py (rerun it when either changes):
 *   reference_signatures.tsv  module, function, argument, kind, default of every module-level
 *                             function of u-Unwrap3D at 496a468
 *   seed_calls.tsv            every keyword argument of every u-Unwrap3D call in the seed
 * Checked here:
 *   - every keyword argument with a default of a function that names a stage is a parameter
 *     of that stage's schema, with the same default (exceptions below, each with its reason);
 *   - every call of the seed to a stage validates against the stage's schema (the engine's
 *     validator, uf_schema_apply), its data arguments going through the stage's ports. */
#include <cjson/cJSON.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "engine/fs.h"
#include "engine/registry.h"
#include "engine/schema.h"
#include "engine/yaml_doc.h"
#include "tests/test.h"

/* A keyword argument of the reference that is not a parameter with the reference's default. */
typedef struct {
    const char *stage, *arg, *why;
} exception_t;

static const exception_t kSignatureExceptions[] = {
    {"transfer_mesh_measurements", "source_mesh_vertex_scalars",
     "a data array: the source mesh's vertex scalars (port 'source', chosen by 'scalars')"},
    {"transfer_mesh_measurements", "source_mesh_vertex_labels",
     "a data array: the source mesh's vertex scalars (port 'source', chosen by 'labels')"},
    {"remove_nonshrinkwrap_triangles", "max_dist_cutoff",
     "default 1.25, the seed's value (reference 1.5): docs/COMPATIBILITY.md"},
    {"build_topography_space_from_Suv", "external_gradient_field",
     "a data array: the optional record input of that name (a (3, S0, S1, S2) field)"},
    {"build_topography_space_from_Suv", "outer_surf_pts", "a data array: the optional mesh input of that name (its vertices)"},
    {"build_topography_space_from_Suv", "inner_source_mask", "a data array: the optional volume input of that name"},
    {NULL, NULL, NULL},
};

/* Issue 21, not built yet: neither checked nor passed from the seed.  Remove each line when
 * the parameter lands. */
static const exception_t kPending[] = {
    {NULL, NULL, NULL},
};

/* Required parameters the seed passes positionally, with a value that validates. */
typedef struct {
    const char *stage, *arg, *source_file, *why;
} positional_t;

static const positional_t kPositional[] = {
    {"read_mesh", "meshfile", "tests/data/sphere966.off", "read_mesh(meshfile, ...): a path"},
    {NULL, NULL, NULL, NULL},
};

/* Python defaults and seed values that are not literals, spelled as our schemas take them. */
typedef struct {
    const char *stage, *arg, *python, *yaml, *why;
} translation_t;

static const translation_t kTranslations[] = {
    {NULL, NULL, "python:np.nanmean", "nanmean", "numpy functions are named by a string"},
    {NULL, NULL, "python:np.nanmedian", "nanmedian", "numpy functions are named by a string"},
    {"get_colors", "colormap", "python:cm.Spectral_r", "Spectral_r", "colormaps are named by a string"},
    {"optimize_sphere_rotation_from_weights", "weights", "python:weights", "weights",
     "the array is the field of that name of the weights record (port 'weights')"},
    {"optimize_sphere_rotation_from_weights", "signed_weights_to_orient", "python:weights_proj",
     "weights_proj", "the array is the field of that name of the weights record (port 'weights')"},
    {"uv_map_sphere_surface_parameterization", "surface_measurements_scalars",
     "python:cMCF_Sref_remesh.visual.vertex_colors[:,:3]*1.", "[rgb]",
     "'rgb' names the surface mesh's vertex colours"},
    {"voxelize_image_mesh_pts", "vol_shape", "python:mesh_S_binary.shape[::-1]", NULL,
     "another volume's shape comes through the input port 'like'"},
    {"transfer_mesh_measurements", "source_mesh_vertex_scalars", "python:surf_H[:,None]", NULL,
     "a data array: the source mesh's vertex scalar (port 'source')"},
    {"map_intensity_interp3", "grid_shape", "python:mesh_S_binary.shape", NULL,
     "the grid is the volume's (port 'I_ref'); the parameter, when given, must equal its shape"},
    {"map_intensity_interp3", "grid_shape", "python:H_binary.shape", NULL,
     "the grid is the volume's (port 'I_ref'); the parameter, when given, must equal its shape"},
    {NULL, NULL, NULL, NULL, NULL},
};

/* Seed calls to reference functions that are not stages. */
static const char *const kNotStages[] = {NULL};

typedef struct {
    char *text;
    char **f[6]; /* columns per row */
    size_t n;
} table_t;

static int table_read(const char *rel, int ncol, table_t *t) {
    char path[4096];
    uf_error err;
    uf_error_clear(&err);
    memset(t, 0, sizeof *t);
    snprintf(path, sizeof path, "%s/tests/data/%s", uf_test_source_dir(), rel);
    t->text = uf_fs_read_all(path, NULL, NULL, &err);
    if (!t->text) {
        uf_test_fail_(__FILE__, __LINE__, "%s: %s", rel, err.msg);
        return -1;
    }
    size_t cap = 1;
    for (const char *p = t->text; *p; p++) cap += *p == '\n';
    for (int c = 0; c < ncol; c++) t->f[c] = calloc(cap, sizeof(char *));
    for (char *line = t->text, *next; line && *line; line = next) {
        next = strchr(line, '\n');
        if (next) *next++ = '\0';
        if (line[0] == '#' || !line[0]) continue;
        char *col = line;
        for (int c = 0; c < ncol; c++) {
            t->f[c][t->n] = col;
            char *tab = col ? strchr(col, '\t') : NULL;
            if (tab) *tab = '\0';
            col = tab ? tab + 1 : (c + 1 < ncol ? (char *)"" : NULL);
        }
        t->n++;
    }
    return 0;
}

static void table_free(table_t *t) {
    for (int c = 0; c < 6; c++) free(t->f[c]);
    free(t->text);
}

static const translation_t *translation(const char *stage, const char *arg, const char *python) {
    for (const translation_t *x = kTranslations; x->python; x++)
        if ((!x->stage || (!strcmp(x->stage, stage) && !strcmp(x->arg, arg))) && !strcmp(x->python, python))
            return x;
    return NULL;
}

static int is_listed(const exception_t *list, const char *stage, const char *arg) {
    for (const exception_t *x = list; x->stage; x++)
        if (!strcmp(x->stage, stage) && !strcmp(x->arg, arg)) return 1;
    return 0;
}

/* The JSON text of a reference default as our schemas spell it, or NULL. */
static cJSON *reference_default(const char *stage, const char *arg, const char *text) {
    if (strncmp(text, "python:", 7) != 0) return cJSON_Parse(text);
    const translation_t *x = translation(stage, arg, text);
    return x && x->yaml ? cJSON_CreateString(x->yaml) : NULL;
}

static int has_port(const uf_stage *s, const char *name) {
    for (const uf_port *p = s->inputs; p->name; p++)
        if (!strcmp(p->name, name)) return 1;
    return 0;
}

static void every_reference_keyword_should_be_a_parameter_with_its_default(void) {
    table_t t;
    if (table_read("reference_signatures.tsv", 5, &t)) return;
    uf_registry reg;
    uf_builtin_registry(&reg);
    size_t checked = 0, stages = 0;
    const char *last = "";
    for (size_t i = 0; i < t.n; i++) {
        const char *fn = t.f[1][i], *arg = t.f[2][i], *kind = t.f[3][i], *def = t.f[4][i];
        const char *schema = uf_registry_schema(&reg, fn);
        if (!schema || strcmp(kind, "default") != 0 || is_listed(kSignatureExceptions, fn, arg) ||
            is_listed(kPending, fn, arg))
            continue;
        if (strcmp(last, fn)) stages++, last = fn;
        cJSON *j = cJSON_Parse(schema);
        cJSON *prop = cJSON_GetObjectItemCaseSensitive(cJSON_GetObjectItemCaseSensitive(j, "properties"), arg);
        cJSON *ours = cJSON_GetObjectItemCaseSensitive(prop, "default");
        cJSON *ref = reference_default(fn, arg, def);
        if (!prop)
            uf_test_fail_(__FILE__, __LINE__, "%s: the reference's keyword '%s' (default %s) is not a parameter",
                          fn, arg, def);
        else if (!ref)
            uf_test_fail_(__FILE__, __LINE__, "%s.%s: no translation of the reference's default '%s'", fn, arg, def);
        else if (!ours || !cJSON_Compare(ours, ref, 1)) {
            char *o = ours ? cJSON_PrintUnformatted(ours) : NULL;
            uf_test_fail_(__FILE__, __LINE__, "%s.%s: default %s, the reference's is %s", fn, arg,
                          o ? o : "(none)", def);
            free(o);
        }
        checked++;
        cJSON_Delete(ref);
        cJSON_Delete(j);
    }
    fprintf(stderr, "  %zu keyword defaults of %zu stages checked\n", checked, stages);
    CHECK(checked > 130);
    table_free(&t);
}

/* Appends "arg: value, " for one seed keyword; 1 when it goes through a port instead. */
static int seed_value(const uf_stage *s, const char *arg, const char *value, char *yaml, size_t cap) {
    const char *v = value;
    if (has_port(s, arg) && !strcmp(value, "null")) return 1; /* an optional data input left out */
    if (!strncmp(value, "python:", 7)) {
        const translation_t *x = translation(s->name, arg, value);
        if (x && !x->yaml) return 1;
        if (!x && has_port(s, arg)) return 1; /* mesh_in=mesh_wrap: the data is the port */
        if (!x) {
            uf_test_fail_(__FILE__, __LINE__, "%s.%s: no translation of the seed's value '%s'", s->name, arg, value);
            return 1;
        }
        v = x->yaml;
    }
    size_t n = strlen(yaml);
    snprintf(yaml + n, cap - n, "%s: %s, ", arg, v);
    return 0;
}

static void every_seed_call_should_validate_against_its_stage(void) {
    table_t t;
    if (table_read("seed_calls.tsv", 4, &t)) return;
    uf_registry reg;
    uf_builtin_registry(&reg);
    int calls = 0, skipped = 0;
    for (size_t i = 0; i < t.n;) {
        size_t j = i;
        while (j < t.n && !strcmp(t.f[0][j], t.f[0][i])) j++;
        const char *fn = t.f[1][i];
        const uf_stage *s = uf_registry_stage(&reg, fn);
        if (!s) {
            int known = 0;
            for (const char *const *k = kNotStages; *k; k++) known |= !strcmp(*k, fn);
            if (!known) uf_test_fail_(__FILE__, __LINE__, "seed call %s: '%s' is not a stage", t.f[0][i], fn);
            skipped++;
            i = j;
            continue;
        }
        char yaml[8192] = "{";
        for (size_t k = i; k < j; k++)
            if (!is_listed(kPending, fn, t.f[2][k])) seed_value(s, t.f[2][k], t.f[3][k], yaml + 1, sizeof yaml - 2);
        for (const positional_t *x = kPositional; x->stage; x++)
            if (!strcmp(x->stage, fn)) {
                size_t len = strlen(yaml);
                snprintf(yaml + len, sizeof yaml - len, "%s: \"%s/%s\", ", x->arg, uf_test_source_dir(),
                         x->source_file);
            }
        strcat(yaml, "}");
        uf_error err;
        uf_error_clear(&err);
        uf_schema *sch = uf_schema_compile(fn, uf_registry_schema(&reg, fn), &err);
        uf_arena *a = uf_arena_new();
        uf_ynode *n = sch ? uf_ydoc_parse(yaml, strlen(yaml), "seed_calls.tsv", NULL, a, &err) : NULL;
        cJSON *p = n ? uf_schema_apply(sch, n, n, "/", &err) : NULL;
        if (!p)
            uf_test_fail_(__FILE__, __LINE__, "seed call %s to %s %s: %s", t.f[0][i], fn, yaml, err.msg);
        cJSON_Delete(p);
        uf_arena_free(a);
        uf_schema_free(sch);
        calls++;
        i = j;
    }
    fprintf(stderr, "  %d seed calls validated, %d to functions that are not stages\n", calls, skipped);
    CHECK(calls >= 20);
    table_free(&t);
}

int main(void) {
    UF_RUN(every_reference_keyword_should_be_a_parameter_with_its_default);
    UF_RUN(every_seed_call_should_validate_against_its_stage);
    return uf_test_done();
}
