/* tests/core/topography/topography_oracle_test.c: build_topography_space_from_Suv on blobby_vox
 * with the seed's arguments against u-Unwrap3D's own run (shared/reference/oracle/blobby_vox,
 * step5_topography.mat): N_in, N_out, alpha_step, the shape, the Poisson problem, the space.
 *
 * The reference's LU leaves ~1e-14 of round-off on the background of its Poisson solution,
 * which the field's normalisation turns into unit vectors of no direction; our solution is 0
 * there.  With the reference's own down-sampled solution fed in, the space equals the stored
 * one to its float32 rounding; with ours, the inward slices differ by ≤ 0.02 voxel
 * (docs/COMPATIBILITY.md). */
#include <stdlib.h>
#include <string.h>

#include "stages/core/topography/topography_space.h"
#include "tests/core/topography/topo_oracle.h"
#include "tests/test.h"

typedef struct oracle {
    double *S, *V, *T, *u;
    uint8_t *B;
    size_t dims[3], dS[4], dV[4], dT[4], du[4];
    double alpha, hausdorff, u_max;
    int N_in, N_out, domain;
} oracle;

static int load(oracle *x) {
    char p4[1024], p1[1024], p0[1024], p5[1024];
    if (!to_path(p4, sizeof p4, "blobby_vox", "step4_uv.mat") || !to_path(p1, sizeof p1, "blobby_vox", "step1_Sref_binary.mat") ||
        !to_path(p0, sizeof p0, "blobby_vox", "step0_input_mesh.mat") || !to_path(p5, sizeof p5, "blobby_vox", "step5_topography.mat"))
        return 0;
    int rank;
    size_t d[4];
    x->S = to_read(p4, "S_uv", &rank, x->dS);
    x->V = to_read(p0, "vertices", &rank, x->dV);
    x->T = to_read(p5, "topography_space", &rank, x->dT);
    x->u = to_read(p5, "poisson_u_ds", &rank, x->du);
    double *packed = to_read(p1, "binary", &rank, d), *shape = to_read(p1, "shape", &rank, d);
    double *a = to_read(p5, "alpha_step", &rank, d), *ni = to_read(p5, "N_in", &rank, d), *no = to_read(p5, "N_out", &rank, d);
    double *dom = to_read(p5, "poisson_domain_ds_packed", &rank, d);
    int ok = x->S && x->V && x->T && x->u && packed && shape && a && ni && no && dom;
    if (ok) {
        for (int k = 0; k < 3; k++) x->dims[k] = (size_t)shape[k];
        x->B = to_unpack(packed, x->dims[0] * x->dims[1] * x->dims[2]);
        x->alpha = a[0], x->N_in = (int)ni[0], x->N_out = (int)no[0];
        size_t nq = x->du[0] * x->du[1] * x->du[2];
        uint8_t *D = to_unpack(dom, nq);
        x->domain = 0;
        for (size_t e = 0; e < nq; e++) x->domain += D[e];
        free(D);
    }
    free(packed), free(shape), free(a), free(ni), free(no), free(dom);
    CHECK(ok);
    return ok;
}

static void unload(oracle *x) {
    free(x->S), free(x->V), free(x->T), free(x->u), free(x->B);
}

static void seed_options(geo_topo_space_opts *o) {
    *o = geo_topo_space_opts_default();
    o->pad_size = 50, o->outer_pad_dist = 10, o->outer_smooth_win_factor = 16, o->inner_n_dists = 25;
    o->inner_harmonic_ds = 4;
}

/* Largest |T − T_ref| over the inner slices, slice N_in and the outer slices. */
static void differences(const geo_topo_space_result *r, const double *T, double w[3]) {
    const size_t slice = 3 * (size_t)r->M * r->N;
    w[0] = w[1] = w[2] = 0;
    for (int k = 0; k < r->D; k++) {
        double m = 0;
        for (size_t e = 0; e < slice; e++) m = fmax(m, fabs(r->T[k * slice + e] - T[k * slice + e]));
        int which = k < r->N_in ? 0 : k == r->N_in ? 1 : 2;
        w[which] = fmax(w[which], m);
    }
}

static void blobby_should_match_the_reference_run(void) {
    oracle x = {0};
    if (!load(&x)) {
        unload(&x);
        return;
    }
    geo_topo_space_opts o;
    seed_options(&o);
    geo_topo_space_inputs in = {x.S, (int)x.dS[0], (int)x.dS[1], x.B, {x.dims[0], x.dims[1], x.dims[2]}, NULL,
                                x.V, x.dV[0], NULL, NULL};
    geo_topo_space_result r = {0};
    uf_error err = {0};
    CHECK_OK(geo_topo_build_space(&in, &o, &r, &err), &err);
    CHECK_INT(r.N_in, x.N_in);   /* 25 */
    CHECK_INT(r.N_out, x.N_out); /* 32 = ceil(H/α) + floor(10/α) = 10 + 22 */
    CHECK_NEAR(r.alpha_step, x.alpha, 1e-15);
    CHECK_NEAR(r.hausdorff, 4.1705419827775785, 1e-12);
    CHECK(r.D == (int)x.dT[0] && r.M == (int)x.dT[1] && r.N == (int)x.dT[2]);
    /* the Poisson problem: same domain, same solution up to the reference's round-off */
    CHECK(r.poisson_dims[0] == x.du[0] && r.poisson_dims[1] == x.du[1] && r.poisson_dims[2] == x.du[2]);
    CHECK_INT(r.poisson.domain, x.domain);
    double du = 0;
    for (size_t e = 0; r.poisson_u && e < x.du[0] * x.du[1] * x.du[2]; e++) du = fmax(du, fabs(r.poisson_u[e] - x.u[e]));
    CHECK(du < 1e-12);
    double w[3];
    if (r.T && r.D == (int)x.dT[0]) {
        differences(&r, x.T, w);
        fprintf(stderr, "blobby, own Poisson: max |T − T_ref| inner %.3g, S_ref %.3g, outer %.3g voxel; Poisson %.2g\n",
                w[0], w[1], w[2], du);
        CHECK(w[1] < 1e-5 && w[2] < 1e-5); /* float32 rounding of coordinates ≤ 150 is 3.8e-6 */
        CHECK(w[0] < 0.03);
        fprintf(stderr, "blobby: %.2f s wall (outer field %.2f, outer %.2f, Poisson %.2f, inner field %.2f; on the "
                        "second thread: inner L %.2f, factor %.2f; inner steps %.2f)\n",
                r.t_total, r.t_outer_field, r.t_outer, r.t_poisson, r.t_inner_field, r.t_inner_laplacian, r.t_inner_factor,
                r.t_inner_steps);
    }
    geo_topo_space_result_free(&r);
    /* the reference's own Poisson solution: the stored space to float32 rounding */
    in.poisson_u = x.u;
    CHECK_OK(geo_topo_build_space(&in, &o, &r, &err), &err);
    if (r.T && r.D == (int)x.dT[0]) {
        differences(&r, x.T, w);
        fprintf(stderr, "blobby, reference Poisson: max |T − T_ref| inner %.3g, S_ref %.3g, outer %.3g voxel\n", w[0],
                w[1], w[2]);
        CHECK(w[0] < 1e-5 && w[1] < 1e-5 && w[2] < 1e-5);
    }
    geo_topo_space_result_free(&r);
    unload(&x);
}

int main(void) {
    UF_RUN(blobby_should_match_the_reference_run);
    return uf_test_done();
}
