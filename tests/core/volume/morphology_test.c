/* tests/core/volume/morphology_test.c: ball, dilation, erosion and fill holes vs brute force and scipy. */
#include <stdlib.h>
#include <string.h>

#include "stages/core/volume/morphology.h"
#include "tests/core/pycheck.h"
#include "tests/test.h"

static uint8_t *random_binary(pyc_rng *r, size_t n, double p_one) {
    uint8_t *v = malloc(n);
    for (size_t i = 0; i < n; i++) v[i] = pyc_uniform(r) < p_one ? (uint8_t)(1 + pyc_next(r) % 9) : 0;
    return v;
}

static size_t count(const uint8_t *v, size_t n) {
    size_t c = 0;
    for (size_t i = 0; i < n; i++) c += v[i] != 0;
    return c;
}

/* Brute force of one application: dilation OR over s of in[x − s], erosion AND of in[x + s]. */
static void brute(const uint8_t *in, const size_t d[3], const uint8_t *st, const size_t k[3], int bv, int is_and,
                  uint8_t *out) {
    for (ptrdiff_t i0 = 0; i0 < (ptrdiff_t)d[0]; i0++)
        for (ptrdiff_t i1 = 0; i1 < (ptrdiff_t)d[1]; i1++)
            for (ptrdiff_t i2 = 0; i2 < (ptrdiff_t)d[2]; i2++) {
                int acc = is_and;
                for (ptrdiff_t a = 0; a < (ptrdiff_t)k[0]; a++)
                    for (ptrdiff_t b = 0; b < (ptrdiff_t)k[1]; b++)
                        for (ptrdiff_t c = 0; c < (ptrdiff_t)k[2]; c++) {
                            if (!st[(a * (ptrdiff_t)k[1] + b) * (ptrdiff_t)k[2] + c]) continue;
                            ptrdiff_t s0 = a - (ptrdiff_t)k[0] / 2, s1 = b - (ptrdiff_t)k[1] / 2, s2 = c - (ptrdiff_t)k[2] / 2;
                            if (!is_and) s0 = -s0, s1 = -s1, s2 = -s2;
                            ptrdiff_t j0 = i0 + s0, j1 = i1 + s1, j2 = i2 + s2;
                            int v = (j0 < 0 || j1 < 0 || j2 < 0 || j0 >= (ptrdiff_t)d[0] || j1 >= (ptrdiff_t)d[1] ||
                                     j2 >= (ptrdiff_t)d[2])
                                        ? bv
                                        : in[(j0 * (ptrdiff_t)d[1] + j1) * (ptrdiff_t)d[2] + j2] != 0;
                            acc = is_and ? (acc && v) : (acc || v);
                        }
                out[(i0 * (ptrdiff_t)d[1] + i1) * (ptrdiff_t)d[2] + i2] = (uint8_t)acc;
            }
}

static void ball_should_hold_the_offsets_within_the_radius(void) {
    static const size_t expect[] = {1, 7, 33, 123, 257, 515};
    uf_error err = {0};
    for (int r = 0; r <= 5; r++) {
        size_t k = 2 * (size_t)r + 1;
        uint8_t *b = malloc(k * k * k);
        CHECK_OK(geo_ball(r, b, &err), &err);
        CHECK_INT(count(b, k * k * k), expect[r]);
        for (size_t i = 0; i < k * k * k; i++) CHECK(b[i] == b[k * k * k - 1 - i]); /* point symmetric */
        free(b);
    }
    CHECK_INT(geo_ball(-1, NULL, &err), UF_EINVAL);
}

static void dilation_and_erosion_should_equal_brute_force(void) {
    static const size_t shapes[][3] = {{6, 7, 8}, {1, 9, 5}, {4, 1, 1}, {10, 3, 12}};
    static const size_t sshapes[][3] = {{3, 3, 3}, {1, 3, 5}, {5, 1, 3}};
    pyc_rng r = {77};
    uf_error err = {0};
    for (size_t s = 0; s < 4; s++)
        for (size_t t = 0; t < 3; t++)
            for (int bv = 0; bv <= 1; bv++)
                for (int is_and = 0; is_and <= 1; is_and++)
                    for (int iters = 1; iters <= 2; iters++) {
                        const size_t *d = shapes[s], *k = sshapes[t], n = d[0] * d[1] * d[2];
                        uint8_t *in = random_binary(&r, n, is_and ? 0.8 : 0.15), *st = random_binary(&r, k[0] * k[1] * k[2], 0.6);
                        uint8_t *out = malloc(n), *ref = malloc(n), *tmp = malloc(n);
                        int rc = is_and ? geo_binary_erosion(in, d, st, k, iters, bv, out, &err)
                                        : geo_binary_dilation(in, d, st, k, iters, bv, out, &err);
                        CHECK_OK(rc, &err);
                        brute(in, d, st, k, bv, is_and, ref);
                        if (iters == 2) {
                            memcpy(tmp, ref, n);
                            brute(tmp, d, st, k, bv, is_and, ref);
                        }
                        CHECK(memcmp(out, ref, n) == 0);
                        free(in);
                        free(st);
                        free(out);
                        free(ref);
                        free(tmp);
                    }
}

static void iterations_below_one_should_repeat_until_nothing_changes(void) {
    const size_t d[3] = {1, 1, 9}, k[3] = {1, 1, 3};
    uint8_t in[9] = {0, 0, 0, 0, 1, 0, 0, 0, 0}, st[3] = {1, 1, 1}, out[9];
    uf_error err = {0};
    CHECK_OK(geo_binary_dilation(in, d, st, k, 0, 0, out, &err), &err);
    CHECK_INT(count(out, 9), 9);
    CHECK_OK(geo_binary_erosion(out, d, st, k, -1, 0, in, &err), &err);
    CHECK_INT(count(in, 9), 0);
}

/* A hollow ball shell (radius 4..6) in 15³, optionally pierced by a tunnel along axis 2. */
static void shell(uint8_t *v, int pierce) {
    for (int a = 0; a < 15; a++)
        for (int b = 0; b < 15; b++)
            for (int c = 0; c < 15; c++) {
                int r2 = (a - 7) * (a - 7) + (b - 7) * (b - 7) + (c - 7) * (c - 7);
                v[(a * 15 + b) * 15 + c] = r2 >= 16 && r2 <= 36 && !(pierce && a == 7 && b == 7 && c > 7);
            }
}

static void fill_holes_should_fill_closed_cavities_only(void) {
    const size_t d[3] = {15, 15, 15}, n = 15 * 15 * 15;
    uint8_t v[15 * 15 * 15], out[15 * 15 * 15];
    uf_error err = {0};
    shell(v, 0);
    CHECK_OK(geo_binary_fill_holes(v, d, 6, out, &err), &err);
    for (int a = 0; a < 15; a++)
        for (int b = 0; b < 15; b++)
            for (int c = 0; c < 15; c++) {
                int r2 = (a - 7) * (a - 7) + (b - 7) * (b - 7) + (c - 7) * (c - 7);
                CHECK_INT(out[(a * 15 + b) * 15 + c], r2 <= 36);
            }
    shell(v, 1); /* the tunnel connects the cavity to the outside: nothing to fill */
    CHECK_OK(geo_binary_fill_holes(v, d, 6, out, &err), &err);
    CHECK(memcmp(out, v, n) == 0);
    /* a cavity closed for 6-connectivity but leaking along a diagonal for 26 */
    memset(v, 0, n);
    for (int a = 2; a <= 6; a++)
        for (int b = 2; b <= 6; b++)
            for (int c = 2; c <= 6; c++) v[(a * 15 + b) * 15 + c] = a == 2 || a == 6 || b == 2 || b == 6 || c == 2 || c == 6;
    v[(6 * 15 + 6) * 15 + 6] = 0; /* the corner voxel: its faces touch only shell voxels */
    CHECK_OK(geo_binary_fill_holes(v, d, 6, out, &err), &err);
    CHECK_INT(count(out, n), 5 * 5 * 5 - 1);
    CHECK_OK(geo_binary_fill_holes(v, d, 26, out, &err), &err);
    CHECK_INT(count(out, n), count(v, n)); /* 26: the cavity reaches the outside via the corner */
    CHECK_INT(geo_binary_fill_holes(v, d, 8, out, &err), UF_EINVAL);
}

/* scipy's definition: reached = dilate(reached) within the background, starting from the
 * outside (border value 1), until nothing changes; out = not reached. */
static void brute_fill(const uint8_t *in, const size_t d[3], int conn, uint8_t *out) {
    const size_t n = d[0] * d[1] * d[2];
    const int rank = conn == 6 ? 1 : conn == 18 ? 2 : 3;
    uint8_t *reach = calloc(n, 1);
    for (int changed = 1; changed;) {
        changed = 0;
        for (ptrdiff_t a = 0; a < (ptrdiff_t)d[0]; a++)
            for (ptrdiff_t b = 0; b < (ptrdiff_t)d[1]; b++)
                for (ptrdiff_t c = 0; c < (ptrdiff_t)d[2]; c++) {
                    size_t e = (size_t)((a * (ptrdiff_t)d[1] + b) * (ptrdiff_t)d[2] + c);
                    if (in[e] || reach[e]) continue;
                    for (int k = 0; k < 27 && !reach[e]; k++) {
                        int s0 = k / 9 - 1, s1 = k / 3 % 3 - 1, s2 = k % 3 - 1, m = abs(s0) + abs(s1) + abs(s2);
                        if (m == 0 || m > rank) continue;
                        ptrdiff_t x = a + s0, y = b + s1, z = c + s2;
                        if (x < 0 || y < 0 || z < 0 || x >= (ptrdiff_t)d[0] || y >= (ptrdiff_t)d[1] || z >= (ptrdiff_t)d[2] ||
                            reach[(x * (ptrdiff_t)d[1] + y) * (ptrdiff_t)d[2] + z])
                            reach[e] = 1, changed = 1;
                    }
                }
    }
    for (size_t i = 0; i < n; i++) out[i] = !reach[i];
    free(reach);
}

static void fill_holes_should_equal_the_iterated_masked_dilation_definition(void) {
    static const size_t shapes[][3] = {{9, 10, 11}, {1, 12, 13}, {7, 1, 9}, {6, 6, 1}};
    static const int conns[3] = {6, 18, 26};
    pyc_rng r = {404};
    uf_error err = {0};
    size_t filled = 0;
    for (int s = 0; s < 4; s++)
        for (int c = 0; c < 3; c++)
            for (int t = 0; t < 3; t++) {
                const size_t *d = shapes[s], n = d[0] * d[1] * d[2];
                uint8_t *in = random_binary(&r, n, 0.45 + 0.1 * t), *out = malloc(n), *ref = malloc(n);
                CHECK_OK(geo_binary_fill_holes(in, d, conns[c], out, &err), &err);
                brute_fill(in, d, conns[c], ref);
                CHECK(memcmp(out, ref, n) == 0);
                filled += count(out, n) - count(in, n);
                free(in);
                free(out);
                free(ref);
            }
    CHECK(filled > 0);
}

static void morphology_should_equal_scipy_and_skimage(void) {
    if (!pycheck_available("morphology")) return;
    const size_t d[3] = {21, 18, 25}, n = 21 * 18 * 25;
    pyc_rng r = {31};
    uint8_t *in = random_binary(&r, n, 0.08), *holes = random_binary(&r, n, 0.55), *res = malloc(n), *ref = malloc(n);
    uint8_t st[3 * 3 * 5];
    for (size_t i = 0; i < sizeof st; i++) st[i] = (uint8_t)(pyc_next(&r) % 2);
    char *dir = pycheck_dir();
    CHECK_INT(pycheck_write(dir, "in.u8", in, n), 0);
    CHECK_INT(pycheck_write(dir, "holes.u8", holes, n), 0);
    CHECK_INT(pycheck_write(dir, "st.u8", st, sizeof st), 0);
    char script[2048];
    snprintf(script, sizeof script,
             "v = np.fromfile('in.u8', np.uint8).reshape(%zu, %zu, %zu) > 0\n"
             "h = np.fromfile('holes.u8', np.uint8).reshape(v.shape) > 0\n"
             "st = np.fromfile('st.u8', np.uint8).reshape(3, 3, 5) > 0\n"
             "for r in range(6): morph.ball(r).astype(np.uint8).tofile('ball%%d.u8' %% r)\n"
             "w = lambda a, f: a.astype(np.uint8).tofile(f)\n"
             "w(morph.binary_dilation(v, morph.ball(2)), 'dil.u8')\n"
             "w(morph.binary_erosion(morph.binary_dilation(v, morph.ball(3)), morph.ball(2)), 'ero.u8')\n"
             "w(ndi.binary_erosion(h, st, iterations=2), 'ero_st.u8')\n"
             "w(ndi.binary_dilation(v, st, border_value=1), 'dil_st.u8')\n"
             "w(ndi.binary_fill_holes(h), 'fill.u8')\n"
             "w(ndi.binary_fill_holes(h, ndi.generate_binary_structure(3, 3)), 'fill26.u8')\n",
             d[0], d[1], d[2]);
    CHECK_INT(pycheck_run(dir, script), 0);
    uf_error err = {0};
    for (int rad = 0; rad <= 5; rad++) {
        size_t k = 2 * (size_t)rad + 1;
        uint8_t *b = malloc(k * k * k), *rb = malloc(k * k * k);
        char name[32];
        snprintf(name, sizeof name, "ball%d.u8", rad);
        CHECK_OK(geo_ball(rad, b, &err), &err);
        CHECK_INT(pycheck_read(dir, name, rb, k * k * k), 0);
        CHECK(memcmp(b, rb, k * k * k) == 0);
        free(b);
        free(rb);
    }
    uint8_t b2[125], b3[343], *tmp = malloc(n);
    geo_ball(2, b2, &err);
    geo_ball(3, b3, &err);
    const size_t k2[3] = {5, 5, 5}, k3[3] = {7, 7, 7}, ks[3] = {3, 3, 5};
    CHECK_OK(geo_binary_dilation(in, d, b2, k2, 1, 0, res, &err), &err);
    CHECK_INT(pycheck_read(dir, "dil.u8", ref, n), 0);
    CHECK(memcmp(res, ref, n) == 0);
    CHECK_OK(geo_binary_dilation(in, d, b3, k3, 1, 0, tmp, &err), &err);
    CHECK_OK(geo_binary_erosion(tmp, d, b2, k2, 1, 1, res, &err), &err); /* skimage: border_value 1 */
    CHECK_INT(pycheck_read(dir, "ero.u8", ref, n), 0);
    CHECK(memcmp(res, ref, n) == 0);
    CHECK_OK(geo_binary_erosion(holes, d, st, ks, 2, 0, res, &err), &err);
    CHECK_INT(pycheck_read(dir, "ero_st.u8", ref, n), 0);
    CHECK(memcmp(res, ref, n) == 0);
    CHECK_OK(geo_binary_dilation(in, d, st, ks, 1, 1, res, &err), &err);
    CHECK_INT(pycheck_read(dir, "dil_st.u8", ref, n), 0);
    CHECK(memcmp(res, ref, n) == 0);
    CHECK_OK(geo_binary_fill_holes(holes, d, 6, res, &err), &err);
    CHECK_INT(pycheck_read(dir, "fill.u8", ref, n), 0);
    CHECK(memcmp(res, ref, n) == 0);
    CHECK(count(res, n) > count(holes, n)); /* the random volume does have holes */
    CHECK_OK(geo_binary_fill_holes(holes, d, 26, res, &err), &err);
    CHECK_INT(pycheck_read(dir, "fill26.u8", ref, n), 0);
    CHECK(memcmp(res, ref, n) == 0);
    pycheck_done(dir);
    free(in);
    free(holes);
    free(res);
    free(ref);
    free(tmp);
}

int main(void) {
    UF_RUN(ball_should_hold_the_offsets_within_the_radius);
    UF_RUN(dilation_and_erosion_should_equal_brute_force);
    UF_RUN(iterations_below_one_should_repeat_until_nothing_changes);
    UF_RUN(fill_holes_should_fill_closed_cavities_only);
    UF_RUN(fill_holes_should_equal_the_iterated_masked_dilation_definition);
    UF_RUN(morphology_should_equal_scipy_and_skimage);
    return uf_test_done();
}
