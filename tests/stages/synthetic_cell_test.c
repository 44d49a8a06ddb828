/* tests/stages/synthetic_cell_test.c: the synthetic_cell stage run through its context.
 *
 * Topology of the surface it writes: closed, consistently wound outward, Euler number 2
 * without handles and 2 - 2g with g tunnels (counted on the written mesh, not from the
 * stage's metric); each bleb visible as its own cap of vertices beyond the body; the binary
 * reads back as 0/1 with the voxel size as spacing; the same params give the same bytes;
 * bad params are clear errors.
 */
#include <cjson/cJSON.h>
#include <stdlib.h>

#include "engine/schema.h"
#include "engine/stagectx.h"
#include "stages/core/io/mesh_io.h"
#include "stages/core/io/tiff_io.h"
#include "stages/stages.h"
#include "tests/test.h"

static const uf_stage kStage = {"synthetic_cell", 1, "a synthetic cell", synthetic_cell_inputs,
                                synthetic_cell_outputs, synthetic_cell_run};

static cJSON *params(const char *overrides) {
    char path[4096];
    snprintf(path, sizeof path, "%s/schemas/synthetic_cell.json", uf_test_source_dir());
    FILE *f = fopen(path, "rb");
    if (!f) return NULL;
    static char text[1 << 16];
    size_t n = fread(text, 1, sizeof text - 1, f);
    fclose(f);
    text[n] = 0;
    uf_error err = {0};
    uf_schema *s = uf_schema_compile("synthetic_cell", text, &err);
    CHECK_OK(s ? 0 : err.code, &err);
    cJSON *p = s ? uf_schema_apply(s, NULL, NULL, uf_test_source_dir(), &err) : NULL;
    CHECK_OK(p ? 0 : err.code, &err);
    uf_schema_free(s);
    cJSON *o = cJSON_Parse(overrides);
    for (cJSON *it = o ? o->child : NULL; p && it; it = it->next)
        cJSON_ReplaceItemInObjectCaseSensitive(p, it->string, cJSON_Duplicate(it, 1));
    cJSON_Delete(o);
    return p;
}

typedef struct result {
    char dir[1024], vol[1100], mesh[1100];
    int rc;
    uf_error err;
} result;

static void run(const char *overrides, result *r) {
    char *dir = uf_test_tmpdir();
    snprintf(r->dir, sizeof r->dir, "%s", dir);
    free(dir);
    snprintf(r->vol, sizeof r->vol, "%s/binary.tif", r->dir);
    snprintf(r->mesh, sizeof r->mesh, "%s/mesh.ply", r->dir);
    cJSON *p = params(overrides);
    if (!p) {
        r->rc = UF_EIO;
        return;
    }
    uf_stage_ctx sc;
    char *outputs[2] = {r->vol, r->mesh};
    uf_error_clear(&r->err);
    r->rc = uf_stage_ctx_init(&sc, &kStage, p, NULL, outputs, NULL, -1, &r->err);
    if (!r->rc) r->rc = synthetic_cell_run(&sc, &r->err);
    uf_stage_ctx_free(&sc);
    cJSON_Delete(p);
}

static void done(result *r) {
    char cmd[1200];
    snprintf(cmd, sizeof cmd, "rm -rf '%s'", r->dir);
    if (system(cmd) != 0) fprintf(stderr, "could not remove %s\n", r->dir);
}

typedef struct dedge { int32_t a, b; } dedge;

static int cmp_dedge(const void *x, const void *y) {
    const dedge *p = x, *q = y;
    if (p->a != q->a) return p->a < q->a ? -1 : 1;
    return (p->b > q->b) - (p->b < q->b);
}

/* 1 when every directed edge occurs once and its reverse once (closed, consistently wound). */
static int closed_and_oriented(const geo_mesh *m) {
    size_t n = 3 * (size_t)m->nf;
    dedge *d = malloc(sizeof(dedge) * (n + 1));
    for (int f = 0; f < m->nf; f++)
        for (int k = 0; k < 3; k++) d[3 * f + k] = (dedge){m->F[3 * f + k], m->F[3 * f + (k + 1) % 3]};
    qsort(d, n, sizeof(dedge), cmp_dedge);
    int ok = 1;
    for (size_t i = 0; i < n && ok; i++) {
        dedge r = {d[i].b, d[i].a};
        ok = !(i && d[i].a == d[i - 1].a && d[i].b == d[i - 1].b) && bsearch(&r, d, n, sizeof(dedge), cmp_dedge);
    }
    free(d);
    return ok;
}

static double signed_volume(const geo_mesh *m) {
    double v = 0;
    for (int f = 0; f < m->nf; f++) {
        const double *a = m->V + 3 * m->F[3 * f], *b = m->V + 3 * m->F[3 * f + 1], *c = m->V + 3 * m->F[3 * f + 2];
        v += (a[0] * (b[1] * c[2] - b[2] * c[1]) - a[1] * (b[0] * c[2] - b[2] * c[0]) + a[2] * (b[0] * c[1] - b[1] * c[0])) / 6;
    }
    return v;
}

static int euler(const geo_mesh *m) { return m->nv - 3 * m->nf / 2 + m->nf; }

static int find(int *par, int i) {
    while (par[i] != i) i = par[i] = par[par[i]];
    return i;
}

/* Connected groups of vertices farther than `rad` from c (joined along mesh edges). */
static int caps_beyond(const geo_mesh *m, const double c[3], double rad) {
    int *par = malloc(sizeof(int) * (size_t)m->nv);
    char *out = calloc((size_t)m->nv, 1);
    for (int v = 0; v < m->nv; v++) {
        par[v] = v;
        const double *p = m->V + 3 * v;
        out[v] = hypot(hypot(p[0] - c[0], p[1] - c[1]), p[2] - c[2]) > rad;
    }
    for (int f = 0; f < m->nf; f++)
        for (int k = 0; k < 3; k++) {
            int a = m->F[3 * f + k], b = m->F[3 * f + (k + 1) % 3];
            if (out[a] && out[b]) par[find(par, a)] = find(par, b);
        }
    int n = 0;
    for (int v = 0; v < m->nv; v++) n += out[v] && find(par, v) == v;
    free(par);
    free(out);
    return n;
}

static void blebbed_ball_should_be_closed_genus_0_with_every_bleb_visible(void) {
    result r;
    run("{\"body_radii\": [20, 20, 20], \"bleb_radii\": [6, 6, 6, 6, 6, 6, 6, 6], \"padding\": 4, \"seed\": 3}", &r);
    CHECK_OK(r.rc, &r.err);
    geo_mesh m;
    geo_mesh_init(&m);
    geo_volume v;
    geo_volume_init(&v);
    uf_error err = {0};
    CHECK_OK(geo_mesh_read_ply(r.mesh, &m, &err), &err);
    CHECK_OK(geo_volume_read_tiff(r.vol, &v, &err), &err);
    CHECK(closed_and_oriented(&m));
    CHECK_INT(euler(&m), 2);
    CHECK(signed_volume(&m) > 0); /* outward */
    CHECK(v.dtype == GEO_U8 && v.dims[0] == v.dims[1] && v.dims[1] == v.dims[2]);
    CHECK_NEAR(v.spacing[0], 0.16, 1e-6);
    size_t inside = 0, n = geo_volume_count(&v);
    const uint8_t *b = v.data;
    int binary = 1;
    for (size_t i = 0; i < n; i++) binary &= b[i] <= 1, inside += b[i];
    CHECK(binary);
    /* the mesh encloses about as many voxels as the binary holds */
    CHECK_NEAR(signed_volume(&m) / (double)inside, 1.0, 0.03);
    double c = ((double)v.dims[0] - 1) / 2, cc[3] = {c, c, c};
    /* every bleb is a cap beyond the body (radius 20): tops at 20 + 1.6·6 */
    CHECK_INT(caps_beyond(&m, cc, 20 + 6), 8);
    geo_mesh_free(&m);
    geo_volume_free(&v);
    done(&r);
}

static void handles_should_give_euler_number_two_minus_two_g(void) {
    for (int g = 1; g <= 3; g++) {
        char o[256];
        snprintf(o, sizeof o, "{\"body_radii\": [18, 26, 24], \"n_blebs\": 6, \"n_handles\": %d, \"padding\": 3, \"seed\": %d}", g, 10 + g);
        result r;
        run(o, &r);
        CHECK_OK(r.rc, &r.err);
        geo_mesh m;
        geo_mesh_init(&m);
        uf_error err = {0};
        CHECK_OK(geo_mesh_read_ply(r.mesh, &m, &err), &err);
        CHECK(closed_and_oriented(&m));
        CHECK_INT(euler(&m), 2 - 2 * g);
        geo_mesh_free(&m);
        done(&r);
    }
}

static void filopodia_should_keep_genus_0_and_reach_out(void) {
    result r;
    run("{\"body_radii\": [16, 16, 16], \"n_blebs\": 4, \"n_filopodia\": 5, \"filopodium_length\": 10, \"padding\": 3, \"seed\": 5}", &r);
    CHECK_OK(r.rc, &r.err);
    geo_mesh m;
    geo_mesh_init(&m);
    uf_error err = {0};
    CHECK_OK(geo_mesh_read_ply(r.mesh, &m, &err), &err);
    CHECK(closed_and_oriented(&m));
    CHECK_INT(euler(&m), 2);
    double far = 0, c = 0;
    for (int i = 0; i < 3 * m.nv; i++) c = fmax(c, m.V[i]);
    c /= 2; /* the volume is centred on its middle; the far extent is about the border */
    for (int v = 0; v < m.nv; v++) {
        const double *p = m.V + 3 * v;
        far = fmax(far, hypot(hypot(p[0] - c, p[1] - c), p[2] - c));
    }
    CHECK(far > 16 + 8); /* a filopodium tip, beyond any bleb of radius <= 9 at 0.6 */
    geo_mesh_free(&m);
    done(&r);
}

static int same_file(const char *a, const char *b) {
    FILE *f = fopen(a, "rb"), *g = fopen(b, "rb");
    int same = f && g, x, y;
    while (same && (x = fgetc(f)) != EOF) same = (y = fgetc(g)) == x;
    if (same) same = fgetc(g) == EOF;
    if (f) fclose(f);
    if (g) fclose(g);
    return same;
}

static void same_params_should_give_the_same_bytes(void) {
    const char *o = "{\"body_radii\": [14, 16, 15], \"n_blebs\": 5, \"n_handles\": 1, \"padding\": 2, \"seed\": 77}";
    result a, b, c;
    run(o, &a);
    run(o, &b);
    run("{\"body_radii\": [14, 16, 15], \"n_blebs\": 5, \"n_handles\": 1, \"padding\": 2, \"seed\": 78}", &c);
    CHECK_OK(a.rc, &a.err);
    CHECK_OK(b.rc, &b.err);
    CHECK(same_file(a.vol, b.vol));
    CHECK(same_file(a.mesh, b.mesh));
    CHECK(!same_file(a.mesh, c.mesh)); /* the seed matters */
    done(&a);
    done(&b);
    done(&c);
}

static void bad_params_should_be_clear_errors(void) {
    result r;
    run("{\"bleb_radius\": [9, 5]}", &r);
    CHECK(r.rc == UF_EINVAL && strstr(r.err.msg, "bleb_radius"));
    done(&r);
    run("{\"n_handles\": 6, \"handle_radius\": 9}", &r);
    CHECK(r.rc == UF_EINVAL && strstr(r.err.msg, "handle"));
    done(&r);
    run("{\"body_radii\": [10, 10, 10], \"bleb_radii\": [9, 9, 9, 9, 9, 9, 9, 9, 9, 9, 9, 9, 9, 9, 9, 9, 9, 9, 9, 9, 9, 9, 9, 9, 9, 9, 9, 9, 9, 9]}", &r);
    CHECK(r.rc == UF_EINVAL && strstr(r.err.msg, "bleb"));
    done(&r);
}

int main(void) {
    UF_RUN(blebbed_ball_should_be_closed_genus_0_with_every_bleb_visible);
    UF_RUN(handles_should_give_euler_number_two_minus_two_g);
    UF_RUN(filopodia_should_keep_genus_0_and_reach_out);
    UF_RUN(same_params_should_give_the_same_bytes);
    UF_RUN(bad_params_should_be_clear_errors);
    return uf_test_done();
}
