/* tests/stages/apply_optimized_sphere_rotation_from_weights_test.c: the oracle's rotated
 * sphere from its rotation, the extra-rotation override and the additional angle. */
#include <math.h>
#include <stdio.h>
#include <stdlib.h>

#include "stages/core/mesh/mesh_topology.h"
#include "tests/stages/stage_harness.h"
#include "tests/stages/uv_fixtures.h"
#include "tests/test.h"

static double *rotated(const char *params, const char *const *in, int nv) {
    uf_harness h;
    uf_harness_run(&h, "apply_optimized_sphere_rotation_from_weights", params, in);
    CHECK_OK(h.rc, &h.err);
    double *V = NULL;
    geo_mesh m;
    geo_mesh_init(&m);
    if (!h.rc && !uf_harness_read_mesh(&h, "mesh", &m) && m.nv == nv) {
        V = malloc(sizeof *V * 3 * (size_t)nv);
        memcpy(V, m.V, sizeof *V * 3 * (size_t)nv);
    }
    geo_mesh_free(&m);
    uf_harness_free(&h);
    return V;
}

static void the_oracle_rotated_sphere_should_be_reproduced(void) {
    uv_oracle o;
    if (!uv_oracle_load(&o)) { uf_test_skip("the blobby_vox oracle is absent"); return; }
    /* the oracle's own rotation record */
    char p4[1024], rot[4300];
    sf_oracle_path(p4, sizeof p4, "step4_uv.mat");
    snprintf(rot, sizeof rot, "%s/rotation.mat", o.dir);
    size_t n, d[3];
    double *Ro = ox_read(p4, "rot_matrix", &n, d);
    uf_error err = {0};
    geo_record *r = geo_record_new();
    const size_t d4[2] = {4, 4};
    CHECK_OK(geo_record_add(r, "rot_matrix", GEO_CLASS_DOUBLE, 2, d4, Ro, &err) ||
             geo_record_add_logical(r, "extra_rotate_bool", 1, &err) || geo_record_write_mat(rot, r, &err), &err);
    geo_record_free(r);
    const char *in[] = {"sphere_mesh", o.sphere_ply, "rotation", rot, NULL};
    double *A = rotated("{}", in, o.nv);
    double *B = rotated("{\"additional_rotation_angle_degrees\": -90}", in, o.nv);
    double *C = rotated("{\"extra_rotate_bool\": false}", in, o.nv);
    CHECK(A && B && C);
    double ma = 0, mb = 0, mc = 0;
    for (int i = 0; A && B && C && i < o.nv; i++) {
        const double *p = A + 3 * i, *q = B + 3 * i, *c = C + 3 * i;
        for (int k = 0; k < 3; k++) ma = fmax(ma, fabs(p[k] - o.sphere_rot[3 * i + k]));
        /* −90°: (x, y) → (y, −x); the other quarter turn is the half turn −(x, y) */
        mb = fmax(mb, fabs(q[0] - p[1]) + fabs(q[1] + p[0]) + fabs(q[2] - p[2]));
        mc = fmax(mc, fabs(c[0] + p[0]) + fabs(c[1] + p[1]) + fabs(c[2] - p[2]));
    }
    printf("  rotated sphere max |diff| vs oracle %.3g\n", ma);
    CHECK(ma < 1e-12);
    CHECK(mb < 1e-12);
    CHECK(mc < 1e-12);
    free(A), free(B), free(C), free(Ro);
    uv_oracle_free(&o);
}

/* Issue 15: the reference's matrix is a mirror (det −1), which turns the outward equiareal
 * sphere inside out; the stage keeps the reference's vertices and reverses every face, so the
 * rotated sphere is outward.  A proper rotation (det +1) keeps the faces as they are. */
static void a_mirror_should_reverse_the_faces_and_keep_the_sphere_outward(void) {
    uv_oracle o;
    if (!uv_oracle_load(&o)) {
        uf_test_skip("the blobby_vox oracle is absent");
        return;
    }
    CHECK(geo_signed_volume(o.sphere, o.F, o.nf) > 0); /* the input: outward */
    char p4[1024], rot[4300], id[4300];
    sf_oracle_path(p4, sizeof p4, "step4_uv.mat");
    snprintf(rot, sizeof rot, "%s/rotation.mat", o.dir);
    snprintf(id, sizeof id, "%s/identity.mat", o.dir);
    size_t n, d[3];
    double *Ro = ox_read(p4, "rot_matrix", &n, d);
    const double I4[16] = {1, 0, 0, 0, 0, 1, 0, 0, 0, 0, 1, 0, 0, 0, 0, 1};
    uf_error err = {0};
    const size_t d4[2] = {4, 4};
    for (int k = 0; k < 2; k++) {
        geo_record *r = geo_record_new();
        CHECK_OK(geo_record_add(r, "rot_matrix", GEO_CLASS_DOUBLE, 2, d4, k ? I4 : Ro, &err) ||
                     geo_record_add_logical(r, "extra_rotate_bool", 1, &err) ||
                     geo_record_write_mat(k ? id : rot, r, &err),
                 &err);
        geo_record_free(r);
    }
    for (int k = 0; k < 2; k++) {
        uf_harness h;
        uf_harness_run(&h, "apply_optimized_sphere_rotation_from_weights", "{}",
                       (const char *const[]){"sphere_mesh", o.sphere_ply, "rotation", k ? id : rot, NULL});
        CHECK_OK(h.rc, &h.err);
        geo_mesh m;
        uf_harness_read_mesh(&h, "mesh", &m);
        CHECK(m.nf == o.nf && m.nv == o.nv);
        if (m.nf == o.nf && m.nv == o.nv) {
            CHECK(geo_signed_volume(m.V, m.F, m.nf) > 0);
            int kept = 1, reversed = 1;
            for (int f = 0; f < m.nf; f++) {
                const int32_t *a = m.F + 3 * f, *b = o.F + 3 * f;
                kept &= a[0] == b[0] && a[1] == b[1] && a[2] == b[2];
                reversed &= a[0] == b[2] && a[1] == b[1] && a[2] == b[0];
            }
            CHECK(k ? kept : reversed);
            if (!k) /* the vertices are still the reference's */
                for (int i = 0; i < 3 * o.nv; i++)
                    if (fabs(m.V[i] - o.sphere_rot[i]) > 1e-12) {
                        CHECK(!"vertex moved");
                        break;
                    }
        }
        CHECK(k ? uf_harness_metric(&h, "det_R") > 0 : fabs(uf_harness_metric(&h, "det_R") + 1) < 1e-9);
        CHECK_NEAR(uf_harness_metric(&h, "faces_reversed"), k ? 0 : 1, 0);
        geo_mesh_free(&m);
        uf_harness_free(&h);
    }
    free(Ro);
    uv_oracle_free(&o);
}

int main(void) {
    UF_RUN(the_oracle_rotated_sphere_should_be_reproduced);
    UF_RUN(a_mirror_should_reverse_the_faces_and_keep_the_sphere_outward);
    return uf_test_done();
}
