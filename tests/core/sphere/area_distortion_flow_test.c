/* tests/core/sphere/area_distortion_flow_test.c: the area and uniform distortion relaxations
 * (stages/core/sphere/area_distortion_flow.h, uniform_distortion_flow.h): the first-rise rule
 * against a brute-force scan, curve[0] against an independent distortion formula, the
 * ellipsoid's monotone descent to ~1 with no inverted faces, online stop = full run, the
 * NaN guard, and agreement with u-Unwrap3D's own Step 3 on blobby_vox (curve, pick,
 * vertices). */
#include "stages/core/sphere/area_distortion_flow.h"

#include "stages/core/io/mesh_io.h"
#include "stages/core/sphere/tutte_sphere.h"
#include "stages/core/sphere/uniform_distortion_flow.h"
#include "tests/core/sphere_fixtures.h"

static double face_area(const double *V, const int32_t *t) {
    const double *a = V + 3 * t[0], *b = V + 3 * t[1], *c = V + 3 * t[2];
    double e[3] = {b[0] - a[0], b[1] - a[1], b[2] - a[2]}, g[3] = {c[0] - a[0], c[1] - a[1], c[2] - a[2]};
    double x = e[1] * g[2] - e[2] * g[1], y = e[2] * g[0] - e[0] * g[2], z = e[0] * g[1] - e[1] * g[0];
    return 0.5 * sqrt(x * x + y * y + z * z);
}

/* mean over faces of (A_ref,f/ΣA_ref)/(A_f/ΣA), written independently */
static double mean_distortion(const double *Vref, const double *V, const int32_t *F, int nf) {
    double sr = 0, s = 0, m = 0;
    for (int f = 0; f < nf; f++) sr += face_area(Vref, F + 3 * f), s += face_area(V, F + 3 * f);
    for (int f = 0; f < nf; f++) m += (face_area(Vref, F + 3 * f) / sr) / (face_area(V, F + 3 * f) / s);
    return m / nf;
}

static void first_rise_is_the_first_strict_increase(void) {
    const double a[] = {3, 2, 2, 1, 1.5, 0.5}, b[] = {3, 2, 1}, c[] = {1, NAN, 2, 3}, d[] = {1, 1, 1};
    CHECK_INT(geo_first_rise(a, 6), 3);
    CHECK_INT(geo_first_rise(b, 3), -1);
    CHECK_INT(geo_first_rise(c, 4), 2); /* NaN differences never qualify */
    CHECK_INT(geo_first_rise(d, 3), -1);
    CHECK_INT(geo_first_rise(a, 1), -1);
}

/* the conformal sphere of an ellipsoid as the start, the ellipsoid as S_ref */
static void start_sphere(const double *V, int nv, const int32_t *F, int nf, double **S) {
    geo_tutte_opts o = geo_tutte_opts_default();
    o.min_iter = 5;
    geo_tutte_result r;
    uf_error err = {0};
    CHECK_OK(geo_tutte_sphere(V, nv, F, nf, &o, &r, &err), &err);
    *S = r.U, r.U = NULL;
    geo_tutte_result_free(&r);
}

static void ellipsoid_relaxes_monotonically_to_an_equiareal_minimum(void) {
    double *V, *S; int32_t *F; int nv, nf;
    sf_ellipsoid(3, 2, 1, 1, &V, &nv, &F, &nf);
    start_sphere(V, nv, F, nf, &S);
    geo_adf_opts o = geo_adf_opts_default();
    o.max_iter = 200, o.stepsize = 1;
    geo_adf_result r;
    uf_error err = {0};
    CHECK_OK(geo_area_distortion_flow(S, V, nv, F, nf, &o, &r, &err), &err);
    CHECK(r.pick > 0);
    CHECK_INT(r.stop, GEO_ADF_STOP_RISE);
    CHECK_INT(r.n_curve, r.pick + 2);
    CHECK_INT(geo_first_rise(r.curve, r.n_curve), r.pick);
    CHECK_NEAR(r.curve[0], mean_distortion(V, S, F, nf), 1e-12);
    CHECK_NEAR(r.curve[r.pick], mean_distortion(V, r.V_pick, F, nf), 1e-12);
    for (int k = 0; k < r.pick; k++) CHECK(r.curve[k + 1] < r.curve[k]);
    CHECK(fabs(r.curve[r.pick] - 1) < 1e-2);
    CHECK(r.curve[0] - 1 > 5 * fabs(r.curve[r.pick] - 1));
    CHECK_INT(geo_count_inverted_faces(r.V_pick, F, nf, 0), 0);
    double worst = 0;
    for (int i = 0; i < nv; i++) worst = fmax(worst, fabs(sqrt(r.V_pick[3 * i] * r.V_pick[3 * i] + r.V_pick[3 * i + 1] * r.V_pick[3 * i + 1] + r.V_pick[3 * i + 2] * r.V_pick[3 * i + 2]) - 1));
    CHECK(worst < 1e-12);
    printf("  ellipsoid (2,1,1): curve %.5f -> pick %d (%.5f)\n", r.curve[0], r.pick, r.curve[r.pick]);
    /* a full run picks the same iteration and the same vertices, bit for bit */
    geo_adf_result full;
    o.run_to_max_iter = 1, o.max_iter = r.pick + 8;
    CHECK_OK(geo_area_distortion_flow(S, V, nv, F, nf, &o, &full, &err), &err);
    CHECK_INT(full.pick, r.pick);
    CHECK_INT(full.n_updates, o.max_iter);
    CHECK(!memcmp(full.V_pick, r.V_pick, sizeof(double) * 3 * nv));
    for (int k = 0; k < r.n_curve; k++) CHECK(full.curve[k] == r.curve[k]);
    geo_adf_result_free(&full), geo_adf_result_free(&r);
    free(S), free(V), free(F);
}

static void too_few_iterations_pick_the_last_measured_state(void) {
    double *V, *S; int32_t *F; int nv, nf;
    sf_ellipsoid(2, 3, 1.5, 1, &V, &nv, &F, &nf);
    start_sphere(V, nv, F, nf, &S);
    geo_adf_opts o = geo_adf_opts_default();
    o.max_iter = 2, o.stepsize = 1;
    geo_adf_result r;
    uf_error err = {0};
    CHECK_OK(geo_area_distortion_flow(S, V, nv, F, nf, &o, &r, &err), &err);
    CHECK_INT(r.pick, -1);
    CHECK_INT(r.stop, GEO_ADF_STOP_MAX_ITER);
    CHECK_INT(r.n_curve, 2);
    CHECK_NEAR(mean_distortion(V, r.V_pick, F, nf), r.curve[1], 1e-12);
    geo_adf_result_free(&r);
    free(S), free(V), free(F);
}

/* an exactly uniform sphere: the median gradient is 0 (the reference: inf·0 = NaN); ours
 * does not move and never produces NaN */
static void uniform_flow_on_the_icosahedron_stays_put_without_nan(void) {
    double *V; int32_t *F; int nv, nf;
    sf_ellipsoid(0, 1, 1, 1, &V, &nv, &F, &nf);
    geo_adf_opts o = geo_adf_opts_default();
    o.max_iter = 5, o.run_to_max_iter = 1;
    geo_adf_result r;
    uf_error err = {0};
    CHECK_OK(geo_uniform_distortion_flow(V, nv, F, nf, &o, &r, &err), &err);
    CHECK_INT(r.n_curve, 5);
    for (int k = 0; k < r.n_curve; k++) CHECK_NEAR(r.curve[k], 1.0, 1e-12);
    CHECK(sf_max_abs_diff(r.V_last, V, 3 * (size_t)nv) < 1e-12);
    geo_adf_result_free(&r);
    free(V), free(F);
}

static void uniform_flow_equalises_sphere_face_areas(void) {
    double *V, *S; int32_t *F; int nv, nf;
    sf_ellipsoid(3, 2, 1, 1, &V, &nv, &F, &nf);
    start_sphere(V, nv, F, nf, &S);
    geo_adf_opts o = geo_adf_opts_default();
    o.max_iter = 100, o.stepsize = 1;
    geo_adf_result r;
    uf_error err = {0};
    CHECK_OK(geo_uniform_distortion_flow(S, nv, F, nf, &o, &r, &err), &err);
    /* curve[0] = mean of (A/m)/A_f on the start sphere */
    double s = 0, m = 0;
    for (int f = 0; f < nf; f++) s += face_area(S, F + 3 * f);
    for (int f = 0; f < nf; f++) m += (s / nf) / face_area(S, F + 3 * f);
    CHECK_NEAR(r.curve[0], m / nf, 1e-12);
    CHECK(r.pick >= 0 && r.curve[r.pick] < r.curve[0]);
    CHECK_INT(geo_count_inverted_faces(r.V_pick, F, nf, 0), 0);
    printf("  uniform flow on the (2,1,1) sphere: %.5f -> pick %d (%.5f)\n", r.curve[0], r.pick, r.pick >= 0 ? r.curve[r.pick] : NAN);
    geo_adf_result_free(&r);
    free(S), free(V), free(F);
}

/* u-Unwrap3D's Step 3 on blobby_vox: its own conformal sphere as the start, S_ref as the
 * reference, the seed's parameters (500 iterations, delta 0.1, stepsize 1). */
static void agrees_with_the_reference_on_blobby_vox(void) {
    double *V; int32_t *F; int nv, nf, n2;
    if (!sf_load_sref(&V, &nv, &F, &nf)) { uf_test_skip("oracle blobby_vox absent"); return; }
    char p2[1024], p3[1024];
    sf_oracle_path(p2, sizeof p2, "step2_tutte.mat");
    sf_oracle_path(p3, sizeof p3, "step3_area_relax.mat");
    double *S = sf_read_rows(p2, "sphere_vertices", &n2), *E = sf_read_rows(p3, "equiareal_vertices", &n2);
    size_t nc = 0, d[3], nd = 0, np = 0;
    double *curve = ox_read(p3, "area_distortion_iter_curve", &nc, d), *dmin = ox_read(p3, "area_distortion_at_min", &nd, d);
    double *pick = ox_read(p3, "min_area_distort", &np, d);
    geo_adf_opts o = geo_adf_opts_default();
    o.max_iter = 500, o.stepsize = 1, o.delta = 0.1;
    geo_adf_result r;
    uf_error err = {0};
    CHECK_OK(geo_area_distortion_flow(S, V, nv, F, nf, &o, &r, &err), &err);
    CHECK_INT(r.pick, (int)pick[0]);
    double cmax = 0;
    for (int k = 0; k < r.n_curve; k++) cmax = fmax(cmax, fabs(r.curve[k] - curve[k]));
    double vmax = sf_max_abs_diff(r.V_pick, E, 3 * (size_t)nv), dm = sf_max_abs_diff(r.d_pick, dmin, (size_t)nf);
    printf("  blobby_vox relax: pick %d (ref %d), max |curve - ref| = %.3g over %d, max |V - V_ref| = %.3g, "
           "max |d - d_ref| = %.3g\n", r.pick, (int)pick[0], cmax, r.n_curve, vmax, dm);
    CHECK(cmax < 1e-10);
    CHECK(vmax < 1e-9);
    CHECK(dm < 1e-8);
    geo_adf_result_free(&r);
    free(S), free(E), free(curve), free(dmin), free(pick), free(V), free(F);
}

/* every option of the reference changes the run and keeps it sane: robust_L (equal to the
 * cotangent path where the sphere is intrinsically Delaunay, so close), conformalize,
 * smooth_iters, stepsize_N, scale (the sphere's radius) */
static void every_option_runs_and_relaxes(void) {
    double *V, *S; int32_t *F; int nv, nf;
    sf_ellipsoid(3, 2, 1, 1, &V, &nv, &F, &nf);
    start_sphere(V, nv, F, nf, &S);
    geo_adf_opts base = geo_adf_opts_default();
    base.max_iter = 60, base.stepsize = 1;
    geo_adf_result r0, r;
    uf_error err = {0};
    CHECK_OK(geo_area_distortion_flow(S, V, nv, F, nf, &base, &r0, &err), &err);
    for (int q = 0; q < 5; q++) {
        geo_adf_opts o = base;
        double *S2 = S, *Sc = NULL;
        if (q == 0) o.robust_L = 1;
        if (q == 1) o.conformalize = 1;
        if (q == 2) o.smooth_iters = 2;
        if (q == 3) o.stepsize_N = 0.5;
        if (q == 4) {
            o.scale = 3, o.delta = 9 * base.delta; /* m grows with scale², L does not */
            Sc = malloc(sizeof *Sc * 3 * nv);
            for (int k = 0; k < 3 * nv; k++) Sc[k] = 3 * S[k];
            S2 = Sc;
        }
        CHECK_OK(geo_area_distortion_flow(S2, V, nv, F, nf, &o, &r, &err), &err);
        CHECK(r.n_curve >= 2 && r.curve[1] < r.curve[0]);
        CHECK_NEAR(r.curve[0], r0.curve[0], 1e-12);
        double R = 0;
        for (int k = 0; k < 3; k++) R += r.V_pick[k] * r.V_pick[k];
        CHECK_NEAR(sqrt(R), o.scale, 1e-11);
        if (q == 0) CHECK(fabs(r.curve[1] - r0.curve[1]) < 1e-3);
        /* conformalize first differs at v_2 (v_1 uses the start's L, m either way); scale is
         * scale-equivariant only with δ ∝ scale², as in the reference */
        if (q == 4) /* with δ·scale² the run is the unit one scaled: the same curve */
            for (int k = 0; k < r.n_curve && k < r0.n_curve; k++) CHECK_NEAR(r.curve[k], r0.curve[k], 1e-9);
        if (q != 1 && q != 4) CHECK(r.curve[1] != r0.curve[1]);
        if (q == 1) CHECK(r.curve[1] == r0.curve[1] && r.curve[2] != r0.curve[2]);
        printf("  option %d: pick %d (%.5f)\n", q, r.pick, r.pick >= 0 ? r.curve[r.pick] : NAN);
        geo_adf_result_free(&r);
        free(Sc);
    }
    geo_adf_result_free(&r0);
    free(S), free(V), free(F);
}

/* the shared genus-0 meshes, Steps 2 and 3 with the seed's parameters: no inverted face
 * after the Tutte map or at the pick, the pick is the curve's first rise, and the mean
 * distortion there is close to 1 (blobby 0.9993, sphere966 1.0054) */
static void shared_genus0_meshes_map_and_relax_without_inversions(void) {
    const char *names[2] = {"sphere966.off", "blobby.off"};
    const double tol[2] = {1e-2, 1e-3};
    for (int q = 0; q < 2; q++) {
        char p[1024];
        snprintf(p, sizeof p, "%s/data/meshes/%s", uf_test_shared_dir(), names[q]);
        geo_mesh m;
        geo_mesh_init(&m);
        uf_error err = {0};
        if (geo_mesh_read(p, &m, &err)) { uf_test_skip("shared meshes absent"); return; }
        geo_tutte_opts to = geo_tutte_opts_default();
        to.min_iter = 5;
        geo_tutte_result t;
        CHECK_OK(geo_tutte_sphere(m.V, m.nv, m.F, m.nf, &to, &t, &err), &err);
        CHECK_INT(t.n_inverted[t.n_iter - 1], 0);
        geo_adf_opts o = geo_adf_opts_default();
        o.max_iter = 500, o.stepsize = 1;
        geo_adf_result r;
        CHECK_OK(geo_area_distortion_flow(t.U, m.V, m.nv, m.F, m.nf, &o, &r, &err), &err);
        CHECK(r.pick >= 0 && r.pick == geo_first_rise(r.curve, r.n_curve));
        if (r.pick >= 0) CHECK(fabs(r.curve[r.pick] - 1) < tol[q]);
        CHECK_INT(geo_count_inverted_faces(r.V_pick, m.F, m.nf, t.input_inverted), 0);
        geo_adf_result_free(&r);
        geo_tutte_result_free(&t);
        geo_mesh_free(&m);
    }
}

int main(void) {
    UF_RUN(first_rise_is_the_first_strict_increase);
    UF_RUN(ellipsoid_relaxes_monotonically_to_an_equiareal_minimum);
    UF_RUN(too_few_iterations_pick_the_last_measured_state);
    UF_RUN(uniform_flow_on_the_icosahedron_stays_put_without_nan);
    UF_RUN(uniform_flow_equalises_sphere_face_areas);
    UF_RUN(every_option_runs_and_relaxes);
    UF_RUN(shared_genus0_meshes_map_and_relax_without_inversions);
    UF_RUN(agrees_with_the_reference_on_blobby_vox);
    return uf_test_done();
}
