/* tests/core/curvature/cmcf_test.c: the cMCF kernel — agreement with u-Unwrap3D's own outputs on the
 * oracle meshes (positions 1e-6 relative, every measure, the change point exactly) for the
 * direct and the CG path; a sphere stays a centred sphere whose radius follows the
 * reference's numbers; area never increases; zero iterations return the input; the
 * documented failures; the same bytes with one thread and with two (measures overlapping
 * the solves). */
#include "stages/core/curvature/cmcf.h"

#include <stdlib.h>
#include <string.h>
#ifdef _OPENMP
#include <omp.h>
#endif

#include "stages/core/curvature/find_peaks.h"
#include "tests/core/cmcf_fixtures.h"
#include "tests/core/cmcf_oracle.h"
#include "tests/test.h"

static double slice_radius(const geo_cmcf_result *r, int k, double c[3], double *sd) {
    int n = r->nv;
    const double *X = r->Usteps + (size_t)3 * n * k;
    c[0] = c[1] = c[2] = 0;
    for (int i = 0; i < n; i++)
        for (int d = 0; d < 3; d++) c[d] += X[d * n + i] / n;
    double m = 0, m2 = 0;
    for (int i = 0; i < n; i++) {
        double q = 0;
        for (int d = 0; d < 3; d++) q += (X[d * n + i] - c[d]) * (X[d * n + i] - c[d]);
        m += sqrt(q) / n, m2 += q / n;
    }
    *sd = sqrt(fmax(m2 - m * m, 0)) / m;
    return m;
}

static void sphere_stays_a_centred_sphere_with_the_reference_radii(void) {
    double c0[3] = {50, 60, 70};
    fx_mesh m = fx_icosphere(4, 30, c0);
    geo_cmcf_opts o = geo_cmcf_opts_default();
    o.max_iter = 10;
    geo_cmcf_result r;
    uf_error err;
    uf_error_clear(&err);
    CHECK_OK(geo_cmcf(m.V, m.nv, m.F, m.nf, &o, &r, &err), &err);
    CHECK_INT(r.n_iter, 10);
    CHECK_NEAR(r.V0_max, 100.0, 0);
    /* reference §6: mean radii 30, 29.93348, 29.85852, 29.78375, 29.70917, …, 29.26559 */
    const double ref[] = {30, 29.93348, 29.85852, 29.78375, 29.70917};
    double prev = INFINITY;
    for (int k = 0; k <= 10; k++) {
        double c[3], sd, rad = slice_radius(&r, k, c, &sd);
        if (k < 5) CHECK_NEAR(rad, ref[k], 1e-5);
        if (k == 10) CHECK_NEAR(rad, 29.26559, 1e-5);
        CHECK(rad < prev);
        prev = rad;
        CHECK(sd < 5e-5);
        for (int d = 0; d < 3; d++) CHECK_NEAR(c[d], c0[d], 1e-9);
    }
    for (int d = 0; d < 3; d++) CHECK_NEAR(r.canonical_c_all[d], c0[d] / 100.0, 1e-12);
    CHECK_NEAR(r.canonical_area_all[0], 1.12461783, 1e-8);
    CHECK_NEAR(r.canonical_area_all[1], 0.99499824, 1e-8); /* reference §6 */
    CHECK_NEAR(r.canonical_area_all[2], 0.99499827, 1e-8);
    for (int k = 1; k < 10; k++) {
        CHECK(r.canonical_area_all[k] < 1.0); /* the unit-area mesh shrinks every step */
        CHECK_NEAR(r.canonical_area_all[k], 0.994998, 1e-6);
        for (int d = 0; d < 3; d++) CHECK_NEAR(r.canonical_c_all[3 * k + d], 0.0, 1e-13);
        CHECK(r.flow_d_all[k] < 1e-20);
    }
    for (int k = 0; k < 10; k++) {
        CHECK_NEAR(r.gauss_curvature_iter[k], 4 * M_PI / 2562, 1e-10);
        CHECK_NEAR(r.mean_curvature_iter[k], sqrt(4 * M_PI), 0.15);
    }
    CHECK_NEAR(r.flow_d_all[0], 0.5518, 1e-4);
    geo_cmcf_result_free(&r);
    fx_free(&m);
}

static void zero_iterations_return_the_input(void) {
    double c0[3] = {50, 60, 70};
    fx_mesh m = fx_icosphere(2, 30, c0);
    geo_cmcf_opts o = geo_cmcf_opts_default();
    o.max_iter = 0;
    geo_cmcf_result r;
    uf_error err;
    uf_error_clear(&err);
    CHECK_OK(geo_cmcf(m.V, m.nv, m.F, m.nf, &o, &r, &err), &err);
    CHECK_INT(r.n_iter, 0);
    for (int i = 0; i < m.nv; i++)
        for (int d = 0; d < 3; d++) CHECK_NEAR(r.Usteps[d * m.nv + i], m.V[3 * i + d], 2e-14 * 100);
    geo_cmcf_result_free(&r);
    fx_free(&m);
}

static void plain_mcf_and_unrescaled_output_follow_the_reference_formulas(void) {
    double c0[3] = {50, 60, 70};
    fx_mesh m = fx_icosphere(3, 30, c0);
    geo_cmcf_opts o = geo_cmcf_opts_default();
    o.max_iter = 4;
    geo_cmcf_result a, b, c;
    uf_error err;
    uf_error_clear(&err);
    CHECK_OK(geo_cmcf(m.V, m.nv, m.F, m.nf, &o, &a, &err), &err);
    o.rescale_output = 0;
    CHECK_OK(geo_cmcf(m.V, m.nv, m.F, m.nf, &o, &b, &err), &err);
    o.rescale_output = 1, o.conformalize = 0;
    CHECK_OK(geo_cmcf(m.V, m.nv, m.F, m.nf, &o, &c, &err), &err);
    size_t n3 = 3 * (size_t)m.nv;
    /* slice 1 is the same either way (X₁ = V0_max·W₁); later unrescaled slices use only
     * the first step's area and centroid, so they are larger than the rescaled ones */
    for (size_t k = 0; k < 2 * n3; k++) CHECK_NEAR(b.Usteps[k], a.Usteps[k], 1e-11);
    double ca[3], cb[3], sda, sdb;
    CHECK(slice_radius(&b, 4, cb, &sdb) > slice_radius(&a, 4, ca, &sda));
    /* a sphere's cotangent weights barely change as it shrinks: MCF ≈ cMCF */
    for (size_t k = 0; k < 5 * n3; k++) CHECK_NEAR(c.Usteps[k], a.Usteps[k], 1e-5 * 100);
    geo_cmcf_result_free(&a), geo_cmcf_result_free(&b), geo_cmcf_result_free(&c);
    fx_free(&m);
}

static void degenerate_faces_fail_with_a_hint_and_run_with_robust_L(void) {
    double c0[3] = {50, 60, 70};
    fx_mesh m = fx_icosphere(2, 30, c0);
    /* collapse one vertex onto a neighbour: two faces get zero area */
    int v = m.F[0], w = m.F[1];
    for (int d = 0; d < 3; d++) m.V[3 * v + d] = m.V[3 * w + d];
    geo_cmcf_opts o = geo_cmcf_opts_default();
    o.max_iter = 3;
    geo_cmcf_result r;
    uf_error err;
    uf_error_clear(&err);
    CHECK(geo_cmcf(m.V, m.nv, m.F, m.nf, &o, &r, &err) == UF_EINVAL);
    CHECK(strstr(err.msg, "robust_L") != NULL);
    o.robust_L = 1;
    uf_error_clear(&err);
    CHECK_OK(geo_cmcf(m.V, m.nv, m.F, m.nf, &o, &r, &err), &err);
    CHECK_INT(r.n_iter, 3);
    for (size_t k = 0; k < 3 * (size_t)m.nv * 4; k++) CHECK(isfinite(r.Usteps[k]));
    geo_cmcf_result_free(&r);
    o.conformalize = 0; /* plain MCF on the robust Laplacian, rebuilt each step */
    CHECK_OK(geo_cmcf(m.V, m.nv, m.F, m.nf, &o, &r, &err), &err);
    CHECK_INT(r.n_iter, 3);
    geo_cmcf_result_free(&r);
    fx_free(&m);
}

static void check_oracle(const char *name, geo_cmcf_solver solver) {
    char path[1024];
    snprintf(path, sizeof path, "%s/reference/oracle/%s/step1_cMCF.mat", uf_test_shared_dir(), name);
    size_t n = 0, nf = 0, d[3], df[3];
    double *U = ox_read(path, "Usteps", &n, d), *Ff = ox_read(path, "faces", &nf, df);
    if (!U || !Ff) {
        uf_test_skip(path);
        free(U), free(Ff);
        return;
    }
    int nv = (int)d[0], m = (int)df[0], K = (int)d[2];
    double *V = malloc(sizeof(double) * 3 * (size_t)nv);
    int32_t *F = malloc(sizeof(int32_t) * 3 * (size_t)m);
    for (int i = 0; i < nv; i++)
        for (int k = 0; k < 3; k++) V[3 * i + k] = U[i + (size_t)nv * k];
    for (int i = 0; i < m; i++)
        for (int k = 0; k < 3; k++) F[3 * i + k] = (int32_t)Ff[i + (size_t)m * k];
    geo_cmcf_opts o = geo_cmcf_opts_default();
    o.solver = solver;
    geo_cmcf_result r;
    uf_error err;
    uf_error_clear(&err);
    CHECK_OK(geo_cmcf(V, nv, F, m, &o, &r, &err), &err);
    CHECK_INT(r.n_iter + 1, K);
    for (int k = 0; k < K && k <= r.n_iter; k++) {
        double num = 0, den = 0;
        for (size_t i = 0; i < 3 * (size_t)nv; i++) {
            size_t q = 3 * (size_t)nv * k + i;
            num = fmax(num, fabs(r.Usteps[q] - U[q])), den = fmax(den, fabs(U[q]));
        }
        CHECK(num <= 1e-6 * den);
    }
    const char *names[] = {"gauss_curvature_iter", "mean_curvature_iter", "max_curvature_iter",
                           "canonical_area_all", "flow_d_all", "V0_max"};
    double *mine[] = {r.gauss_curvature_iter, r.mean_curvature_iter, r.max_curvature_iter,
                      r.canonical_area_all, r.flow_d_all, &r.V0_max};
    for (int q = 0; q < 6; q++) {
        size_t nn = 0, dd[3];
        double *ref = ox_read(path, names[q], &nn, dd);
        CHECK(ref != NULL && (int)nn == (q == 5 ? 1 : r.n_iter));
        for (int k = 0; ref && k < (int)nn && k < r.n_iter; k++) CHECK_NEAR(mine[q][k], ref[k], 1e-8 * fabs(ref[k]));
        free(ref);
    }
    size_t nc = 0, dc[3], ni = 0, di[3];
    double *cc = ox_read(path, "canonical_c_all", &nc, dc), *inds = ox_read(path, "inds", &ni, di);
    for (int k = 0; cc && k < r.n_iter && k < (int)dc[0]; k++)
        for (int j = 0; j < 3; j++) CHECK_NEAR(r.canonical_c_all[3 * k + j], cc[k + dc[0] * j], 1e-10);
    int p[64], np = -1;
    CHECK_OK(geo_curvature_cutoff_indices(r.gauss_curvature_iter, r.n_iter, GEO_AVG_NANMEAN, 1, 15, 1e-7, 5,
                                          p, &np, NULL, &err), &err);
    CHECK_INT(np, (int)ni);
    for (int k = 0; inds && k < np && k < (int)ni; k++) CHECK_INT(p[k], (int)inds[k]);
    free(cc), free(inds), free(U), free(Ff), free(V), free(F);
    geo_cmcf_result_free(&r);
}

static void flow_agrees_with_the_reference_on_the_oracle_meshes(void) {
    check_oracle("blobby_vox", GEO_CMCF_CHOLMOD);
    check_oracle("knot_vox", GEO_CMCF_CHOLMOD);
}

static void factor_preconditioned_cg_agrees_with_the_reference_too(void) {
    check_oracle("blobby_vox", GEO_CMCF_PCG);
    check_oracle("knot_vox", GEO_CMCF_PCG);
}

#ifdef _OPENMP
/* every output array, byte for byte */
static int same_result(const geo_cmcf_result *a, const geo_cmcf_result *b) {
    size_t K = (size_t)a->n_iter, n = 3 * (size_t)a->nv * (K + 1);
    return a->n_iter == b->n_iter && a->V0_max == b->V0_max && !memcmp(a->Usteps, b->Usteps, n * sizeof(double)) &&
           !memcmp(a->gauss_curvature_iter, b->gauss_curvature_iter, K * sizeof(double)) &&
           !memcmp(a->mean_curvature_iter, b->mean_curvature_iter, K * sizeof(double)) &&
           !memcmp(a->max_curvature_iter, b->max_curvature_iter, K * sizeof(double)) &&
           !memcmp(a->canonical_c_all, b->canonical_c_all, 3 * K * sizeof(double)) &&
           !memcmp(a->canonical_area_all, b->canonical_area_all, K * sizeof(double)) &&
           !memcmp(a->flow_d_all, b->flow_d_all, K * sizeof(double));
}
#endif

static void one_and_two_threads_give_the_same_bytes(void) {
#ifndef _OPENMP
    uf_test_skip("built without OpenMP");
#else
    double c[3] = {50, 60, 70};
    fx_mesh m = fx_icosphere(4, 30, c); /* 2562 vertices, made lumpy so that every measure varies */
    for (int i = 0; i < m.nv; i++)
        for (int d = 0; d < 3; d++) m.V[3 * i + d] += 3.0 * sin(0.7 * m.V[3 * i + (d + 1) % 3]);
    geo_cmcf_opts o = geo_cmcf_opts_default();
    o.max_iter = 12;
    geo_cmcf_result r1, r2;
    uf_error err;
    uf_error_clear(&err);
    int saved = omp_get_max_threads();
    for (int s = 0; s < 2; s++) {
        o.solver = s ? GEO_CMCF_PCG : GEO_CMCF_CHOLMOD;
        omp_set_num_threads(1);
        CHECK_OK(geo_cmcf(m.V, m.nv, m.F, m.nf, &o, &r1, &err), &err);
        omp_set_num_threads(2);
        CHECK_OK(geo_cmcf(m.V, m.nv, m.F, m.nf, &o, &r2, &err), &err);
        CHECK_INT(r1.n_iter, 12);
        CHECK(same_result(&r1, &r2));
        CHECK(isfinite(r1.mean_curvature_iter[11]) && r1.mean_curvature_iter[11] != r1.mean_curvature_iter[0]);
        geo_cmcf_result_free(&r1), geo_cmcf_result_free(&r2);
    }
    omp_set_num_threads(saved);
    fx_free(&m);
#endif
}

int main(void) {
    UF_RUN(sphere_stays_a_centred_sphere_with_the_reference_radii);
    UF_RUN(zero_iterations_return_the_input);
    UF_RUN(plain_mcf_and_unrescaled_output_follow_the_reference_formulas);
    UF_RUN(degenerate_faces_fail_with_a_hint_and_run_with_robust_L);
    UF_RUN(flow_agrees_with_the_reference_on_the_oracle_meshes);
    UF_RUN(factor_preconditioned_cg_agrees_with_the_reference_too);
    UF_RUN(one_and_two_threads_give_the_same_bytes);
    return uf_test_done();
}
