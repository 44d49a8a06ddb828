/* tests/stages/synthetic_cell_test.c: the synthetic_cell stage on the stage harness.
 *
 * Topology of the surface it writes: closed, consistently wound outward, Euler number 2
 * without handles and 2 - 2g with g tunnels (counted on the written mesh, not from the
 * stage's metric); each bleb visible as its own cap of vertices beyond the body; the binary
 * reads back as 0/1 with the voxel size as spacing; the same params give the same bytes;
 * bad params are clear errors.
 */
#include <stdlib.h>

#include "tests/stages/stage_harness.h"
#include "tests/test.h"

static void run(uf_harness *h, const char *params) { uf_harness_run(h, "synthetic_cell", params, NULL); }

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
    uf_harness h;
    run(&h, "{\"body_radii\": [20, 20, 20], \"bleb_radii\": [6, 6, 6, 6, 6, 6, 6, 6], \"padding\": 4, \"seed\": 3}");
    CHECK_OK(h.rc, &h.err);
    geo_mesh m;
    geo_volume v;
    uf_harness_read_mesh(&h, "mesh", &m);
    uf_harness_read_volume(&h, "binary", &v);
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
    uf_harness_free(&h);
}

static void handles_should_give_euler_number_two_minus_two_g(void) {
    for (int g = 1; g <= 3; g++) {
        char o[256];
        snprintf(o, sizeof o, "{\"body_radii\": [18, 26, 24], \"n_blebs\": 6, \"n_handles\": %d, \"padding\": 3, \"seed\": %d}", g, 10 + g);
        uf_harness h;
        run(&h, o);
        CHECK_OK(h.rc, &h.err);
        geo_mesh m;
        uf_harness_read_mesh(&h, "mesh", &m);
        CHECK(closed_and_oriented(&m));
        CHECK_INT(euler(&m), 2 - 2 * g);
        geo_mesh_free(&m);
        uf_harness_free(&h);
    }
}

static void filopodia_should_keep_genus_0_and_reach_out(void) {
    uf_harness h;
    run(&h, "{\"body_radii\": [16, 16, 16], \"n_blebs\": 4, \"n_filopodia\": 5, \"filopodium_length\": 10, \"padding\": 3, \"seed\": 5}");
    CHECK_OK(h.rc, &h.err);
    geo_mesh m;
    uf_harness_read_mesh(&h, "mesh", &m);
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
    uf_harness_free(&h);
}

static void same_params_should_give_the_same_bytes(void) {
    const char *o = "{\"body_radii\": [14, 16, 15], \"n_blebs\": 5, \"n_handles\": 1, \"padding\": 2, \"seed\": 77}";
    uf_harness a, b, c;
    run(&a, o);
    run(&b, o);
    run(&c, "{\"body_radii\": [14, 16, 15], \"n_blebs\": 5, \"n_handles\": 1, \"padding\": 2, \"seed\": 78}");
    CHECK_OK(a.rc, &a.err);
    CHECK_OK(b.rc, &b.err);
    CHECK_OK(c.rc, &c.err);
    CHECK(uf_harness_same_bytes(&a, &b, "binary"));
    CHECK(uf_harness_same_bytes(&a, &b, "mesh"));
    CHECK(!uf_harness_same_bytes(&a, &c, "mesh")); /* the seed matters */
    uf_harness_free(&a);
    uf_harness_free(&b);
    uf_harness_free(&c);
}

static void bad_params_should_be_clear_errors(void) {
    uf_harness h;
    run(&h, "{\"bleb_radius\": [9, 5]}");
    CHECK(h.rc == UF_EINVAL && strstr(h.err.msg, "bleb_radius"));
    uf_harness_free(&h);
    run(&h, "{\"n_handles\": 6, \"handle_radius\": 9}");
    CHECK(h.rc == UF_EINVAL && strstr(h.err.msg, "handle"));
    uf_harness_free(&h);
    run(&h, "{\"body_radii\": [10, 10, 10], \"bleb_radii\": [9, 9, 9, 9, 9, 9, 9, 9, 9, 9, 9, 9, 9, 9, 9, 9, 9, 9, 9, 9, 9, 9, 9, 9, 9, 9, 9, 9, 9, 9]}");
    CHECK(h.rc == UF_EINVAL && strstr(h.err.msg, "bleb"));
    uf_harness_free(&h);
}

int main(void) {
    UF_RUN(blebbed_ball_should_be_closed_genus_0_with_every_bleb_visible);
    UF_RUN(handles_should_give_euler_number_two_minus_two_g);
    UF_RUN(filopodia_should_keep_genus_0_and_reach_out);
    UF_RUN(same_params_should_give_the_same_bytes);
    UF_RUN(bad_params_should_be_clear_errors);
    return uf_test_done();
}
