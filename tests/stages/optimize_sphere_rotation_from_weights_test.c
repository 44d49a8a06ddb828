/* tests/stages/optimize_sphere_rotation_from_weights_test.c: the oracle's rot_matrix (a
 * reflection) and extra_rotate_bool from its equiareal sphere and weights, the record's
 * fields, and the bad-field errors. */
#include <math.h>
#include <stdio.h>
#include <stdlib.h>

#include "tests/stages/stage_harness.h"
#include "tests/stages/uv_fixtures.h"
#include "tests/test.h"

static void the_oracle_rotation_should_be_reproduced(void) {
    uv_oracle o;
    if (!uv_oracle_load(&o)) { uf_test_skip("the blobby_vox oracle is absent"); return; }
    const char *in[] = {"sphere_mesh", o.sphere_ply, "weights", o.weights_mat, NULL};
    uf_harness h;
    uf_harness_run(&h, "optimize_sphere_rotation_from_weights", "{}", in);
    CHECK_OK(h.rc, &h.err);
    char p4[1024];
    sf_oracle_path(p4, sizeof p4, "step4_uv.mat");
    size_t n, d[3];
    double *Ro = ox_read(p4, "rot_matrix", &n, d);
    geo_record *r = h.rc ? NULL : uf_harness_read_record(&h, "rotation");
    const geo_field *fr = r ? geo_record_get(r, "rot_matrix") : NULL, *fe = r ? geo_record_get(r, "extra_rotate_bool") : NULL;
    CHECK(fr && fe && Ro);
    if (fr && fe && Ro) {
        CHECK(r->n == 4 && !strcmp(r->fields[2].name, "equiareal_vertices") && !strcmp(r->fields[3].name, "equiareal_faces"));
        CHECK_INT(fe->cls, GEO_CLASS_LOGICAL);
        CHECK_INT(((const uint8_t *)fe->data)[0], 1);
        const double *R = fr->data; /* both column-major 4×4 */
        /* rows 1 and 2 (mid, small) may flip jointly; row 0 and the last row/column are fixed */
        double s = 0, m = 0;
        for (int c = 0; c < 3; c++) s += R[1 + 4 * c] * Ro[1 + 4 * c];
        s = s < 0 ? -1 : 1;
        for (int k = 0; k < 16; k++) m = fmax(m, fabs((k % 4 == 1 || k % 4 == 2 ? s : 1) * R[k] - Ro[k]));
        printf("  rot_matrix max |diff| %.3g (joint sign of the minor axes %+.0f)\n", m, s);
        CHECK(m < 1e-10);
        CHECK_NEAR(uf_harness_metric(&h, "det"), -1, 1e-11);
        const geo_field *fv = geo_record_get(r, "equiareal_vertices");
        CHECK(fv && fv->dims[0] == (size_t)o.nv && fv->dims[1] == 3 && ((const double *)fv->data)[o.nv] == o.sphere[1]);
    }
    geo_record_free(r);
    free(Ro);
    uf_harness_free(&h);
    uf_harness_run(&h, "optimize_sphere_rotation_from_weights", "{\"weights\": \"w\"}", in);
    CHECK_INT(h.rc, UF_EINVAL);
    CHECK_STR(h.err.msg, "the weights record has no numeric field 'w' (parameter 'weights')");
    uf_harness_free(&h);
    uv_oracle_free(&o);
}

int main(void) {
    UF_RUN(the_oracle_rotation_should_be_reproduced);
    return uf_test_done();
}
