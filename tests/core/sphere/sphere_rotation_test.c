/* tests/core/sphere/sphere_rotation_test.c: the weighted principal-axes rotation — where a single
 * bump lands, the reflection (det −1), both eigenvector sign outcomes, the extra angle, the
 * no-weight error, numpy-eigh agreement and the blobby_vox oracle. */
#include "stages/core/sphere/sphere_rotation.h"

#include <math.h>
#include <stdio.h>
#include <stdlib.h>

#include "stages/core/base/eig3.h"
#include "stages/core/io/mat_io.h"
#include "tests/core/pycheck.h"
#include "tests/core/sphere_fixtures.h"
#include "tests/test.h"

static double det3(const double m[9]) {
    return m[0] * (m[4] * m[8] - m[5] * m[7]) - m[1] * (m[3] * m[8] - m[5] * m[6]) + m[2] * (m[3] * m[7] - m[4] * m[6]);
}

/* A level-4 unit icosphere with weight 1 on the cap within `ang` radians of unit d. */
static void bump_sphere(const double d[3], double ang, double **V, int *nv, int32_t **F, int *nf, double **w) {
    const double o[3] = {0, 0, 0};
    make_icosphere(4, 1.0, o, V, nv, F, nf);
    *w = malloc(sizeof **w * (size_t)*nv);
    for (int i = 0; i < *nv; i++) {
        const double *p = *V + 3 * i;
        (*w)[i] = p[0] * d[0] + p[1] * d[1] + p[2] * d[2] > cos(ang) ? 1.0 : 0.0;
    }
}

static void map_point(const double R[9], int extra, double deg, const double p[3], double out[3]) {
    geo_sphere_rotation_apply(p, 1, R, extra, deg, out);
}

static void a_single_bump_should_land_on_the_equator_at_three_quarters_of_the_width(void) {
    const double dirs[3][3] = {{0.3, -0.5, 0.81}, {-0.9, 0.1, -0.2}, {0.05, 0.99, 0.1}};
    for (int k = 0; k < 3; k++) {
        double d[3], n = 0;
        for (int c = 0; c < 3; c++) n += dirs[k][c] * dirs[k][c];
        for (int c = 0; c < 3; c++) d[c] = dirs[k][c] / sqrt(n);
        double *V, *w;
        int32_t *F;
        int nv, nf, extra = -1;
        bump_sphere(d, 0.35, &V, &nv, &F, &nf, &w);
        double R[9];
        uf_error err = {0};
        CHECK_OK(geo_sphere_rotation_optimize(V, nv, F, nf, w, w, R, &extra, &err), &err);
        double p[3];
        map_point(R, extra, 0, d, p);
        CHECK_NEAR(p[0], 0, 0.02);
        CHECK_NEAR(p[1], -1, 1e-3);
        CHECK_NEAR(p[2], 0, 0.02);
        /* in grid terms: column α/(2π)·(W−1) with α = atan2(y, x) in [0, 2π), row at the equator */
        double alpha = atan2(p[1], p[0]);
        if (alpha < 0) alpha += 2 * M_PI;
        CHECK_NEAR(alpha / (2 * M_PI) * 511, 0.75 * 511, 2.0);
        CHECK_NEAR((1 - acos(p[2]) / M_PI) * 255, 127.5, 2.0);
        CHECK_NEAR(det3(R), -1, 1e-11); /* the fix divides by |c0×c1| + 1e-12 */
        double RRt[9] = {0};
        for (int a = 0; a < 3; a++)
            for (int b = 0; b < 3; b++)
                for (int c = 0; c < 3; c++) RRt[a * 3 + b] += R[a * 3 + c] * R[b * 3 + c];
        for (int a = 0; a < 9; a++) CHECK_NEAR(RRt[a], a % 4 == 0, 1e-11);
        free(V), free(F), free(w);
    }
}

/* Every sign pattern of the eigenvector columns: det −1, the bump still at (0,−1,0), and any
 * two outcomes differ by the identity or a half turn about the uv equator's feature axis. */
static void every_eigenvector_sign_outcome_should_give_a_reflection_with_the_bump_in_place(void) {
    const double d[3] = {0.48, -0.6, 0.64};
    double *V, *w;
    int32_t *F;
    int nv, nf;
    bump_sphere(d, 0.35, &V, &nv, &F, &nf, &w);
    /* an orthonormal frame with d as the large axis */
    double a[3] = {0.8, 0.6, 0}, b[3];
    double ad = a[0] * d[0] + a[1] * d[1] + a[2] * d[2];
    for (int c = 0; c < 3; c++) a[c] -= ad * d[c];
    double an = sqrt(a[0] * a[0] + a[1] * a[1] + a[2] * a[2]);
    for (int c = 0; c < 3; c++) a[c] /= an;
    b[0] = d[1] * a[2] - d[2] * a[1], b[1] = d[2] * a[0] - d[0] * a[2], b[2] = d[0] * a[1] - d[1] * a[0];
    double T0[9];
    int have0 = 0, half_turns = 0, identical = 0;
    for (int s = 0; s < 8; s++) {
        double sg[3] = {s & 1 ? -1 : 1, s & 2 ? -1 : 1, s & 4 ? -1 : 1}, E[9];
        for (int r = 0; r < 3; r++) E[r * 3] = sg[0] * b[r], E[r * 3 + 1] = sg[1] * a[r], E[r * 3 + 2] = sg[2] * d[r];
        double R[9], T[9];
        int extra;
        geo_sphere_rotation_from_axes(E, V, nv, w, R, &extra);
        CHECK_NEAR(det3(R), -1, 1e-11); /* the fix divides by |c0×c1| + 1e-12 */
        double p[3];
        map_point(R, extra, 0, d, p);
        CHECK_NEAR(p[1], -1, 1e-11);
        for (int c = 0; c < 3; c++) {
            const double e[3] = {c == 0, c == 1, c == 2};
            double col[3];
            map_point(R, extra, 0, e, col);
            for (int r = 0; r < 3; r++) T[r * 3 + c] = col[r];
        }
        if (!have0) { memcpy(T0, T, sizeof T0); have0 = 1; continue; }
        /* D = T T0ᵀ must be I or diag(−1, 1, −1) */
        double D[9] = {0};
        for (int r = 0; r < 3; r++)
            for (int c = 0; c < 3; c++)
                for (int k = 0; k < 3; k++) D[r * 3 + c] += T[r * 3 + k] * T0[c * 3 + k];
        int is_id = 1, is_half = 1;
        for (int k = 0; k < 9; k++) {
            double id = k % 4 == 0, hf = k == 4 ? 1 : k % 4 == 0 ? -1 : 0;
            is_id &= fabs(D[k] - id) < 1e-9, is_half &= fabs(D[k] - hf) < 1e-9;
        }
        CHECK(is_id || is_half);
        identical += is_id, half_turns += is_half;
    }
    CHECK(half_turns > 0 && identical > 0); /* both outcomes occur over the 8 patterns */
    free(V), free(F), free(w);
}

static void an_improper_frame_should_be_fixed_by_its_diagonal_signs(void) {
    double E[9] = {-1, 0, 0, 0, -1, 0, 0, 0, -1}; /* det −1, both diagonal entries negative */
    geo_fix_improper_rotation(E);
    for (int k = 0; k < 9; k++) CHECK_NEAR(E[k], k % 4 == 0, 1e-11);
    double P[9] = {0, 1, 0, 1, 0, 0, 0, 0, 1}; /* det −1; E[0,0]=0 ≥ 0 kept, col 2 rebuilt */
    geo_fix_improper_rotation(P);
    CHECK_NEAR(det3(P), 1, 1e-11);
    CHECK_NEAR(P[8], -1, 1e-11);
    double Q[9] = {0, -1, 0, 1, 0, 0, 0, 0, 1}; /* det +1: unchanged */
    double Q0[9];
    memcpy(Q0, Q, sizeof Q);
    geo_fix_improper_rotation(Q);
    CHECK(sf_max_abs_diff(Q, Q0, 9) == 0);
}

static void an_additional_angle_should_only_turn_about_z(void) {
    const double d[3] = {0, 0.6, 0.8};
    double *V, *w, R[9];
    int32_t *F;
    int nv, nf, extra;
    uf_error err = {0};
    bump_sphere(d, 0.4, &V, &nv, &F, &nf, &w);
    CHECK_OK(geo_sphere_rotation_optimize(V, nv, F, nf, w, w, R, &extra, &err), &err);
    double *A = malloc(sizeof *A * 3 * (size_t)nv), *B = malloc(sizeof *B * 3 * (size_t)nv);
    geo_sphere_rotation_apply(V, nv, R, extra, 0, A);
    geo_sphere_rotation_apply(V, nv, R, extra, 30, B);
    double c = cos(M_PI / 6), s = sin(M_PI / 6), m = 0;
    for (int i = 0; i < nv; i++) {
        const double *p = A + 3 * i, *q = B + 3 * i;
        m = fmax(m, fabs(q[0] - (c * p[0] - s * p[1])) + fabs(q[1] - (s * p[0] + c * p[1])) + fabs(q[2] - p[2]));
    }
    CHECK(m < 1e-12);
    free(A), free(B), free(V), free(F), free(w);
}

static void no_weight_anywhere_should_be_an_error(void) {
    const double d[3] = {1, 0, 0};
    double *V, *w, R[9];
    int32_t *F;
    int nv, nf, extra;
    bump_sphere(d, 0.4, &V, &nv, &F, &nf, &w);
    for (int i = 0; i < nv; i++) w[i] = 0;
    uf_error err = {0};
    CHECK_INT(geo_sphere_rotation_optimize(V, nv, F, nf, w, w, R, &extra, &err), UF_ENUMERIC);
    CHECK(strstr(err.msg, "no vertex carries weight") != NULL);
    free(V), free(F), free(w);
}

static void the_eigen_decomposition_should_match_numpy_eigh(void) {
    if (!pycheck_available("numpy eigh")) return;
    pyc_rng rng = {7};
    double C[10][9];
    for (int t = 0; t < 10; t++) {
        double A[9];
        for (int k = 0; k < 9; k++) A[k] = pyc_uniform(&rng) - 0.5;
        for (int r = 0; r < 3; r++)
            for (int c = 0; c < 3; c++) {
                double s = 0;
                for (int k = 0; k < 3; k++) s += A[r * 3 + k] * A[c * 3 + k];
                C[t][r * 3 + c] = s;
            }
    }
    char *dir = pycheck_dir();
    pycheck_write(dir, "C.bin", C, sizeof C);
    int rc = pycheck_run(dir, "C = np.fromfile('C.bin').reshape(10, 3, 3)\n"
                              "out = [np.linalg.eigh(c)[1] for c in C]\n"
                              "np.array(out).tofile('E.bin')\n");
    double Epy[10][9];
    CHECK_INT(rc, 0);
    if (!rc && !pycheck_read(dir, "E.bin", Epy, sizeof Epy)) {
        int same_sign = 0;
        for (int t = 0; t < 10; t++) {
            double lam[3], E[9];
            uf_error err = {0};
            CHECK_OK(geo_symmetric_eig3(C[t], lam, E, &err), &err);
            int ok = 1;
            for (int c = 0; c < 3; c++) {
                double dot = 0;
                for (int r = 0; r < 3; r++) dot += E[r * 3 + c] * Epy[t][r * 3 + c];
                CHECK_NEAR(fabs(dot), 1, 1e-10); /* the same axes */
                ok &= dot > 0;
            }
            same_sign += ok;
        }
        printf("  dsyevd and numpy eigh give the same signs on %d of 10 matrices\n", same_sign);
    }
    pycheck_done(dir);
}

/* blobby_vox: rot_matrix up to the (mid, small) joint sign, extra_rotate_bool, the rotated
 * sphere up to the matching half turn. */
static void the_oracle_rotation_should_be_reproduced(void) {
    char p3[1024], p4[1024];
    sf_oracle_path(p3, sizeof p3, "step3_area_relax.mat");
    sf_oracle_path(p4, sizeof p4, "step4_uv.mat");
    int nv, nf, nrot;
    double *V = sf_read_rows(p3, "equiareal_vertices", &nv);
    int32_t *F = V ? sf_read_faces(p3, &nf) : NULL;
    double *Vrot = sf_read_rows(p4, "equiareal_rot_vertices", &nrot);
    size_t n, d[3];
    double *w = ox_read(p4, "weights", &n, d), *Ro = ox_read(p4, "rot_matrix", &n, d);
    uf_error err = {0};
    geo_record *r4 = geo_record_read_mat(p4, &err);
    if (!V || !F || !Vrot || !w || !Ro || !r4) {
        uf_test_skip("the blobby_vox oracle is absent");
    } else {
        double R[9];
        int extra;
        CHECK_OK(geo_sphere_rotation_optimize(V, nv, F, nf, w, w, R, &extra, &err), &err);
        const geo_field *fe = geo_record_get(r4, "extra_rotate_bool");
        CHECK_INT(extra, fe ? ((const uint8_t *)fe->data)[0] : -1);
        double sgn = 0, m0 = 0, m12 = 0;
        for (int c = 0; c < 3; c++) sgn += R[3 + c] * Ro[1 + 4 * c]; /* Ro is column-major 4×4 */
        sgn = sgn < 0 ? -1 : 1;
        for (int c = 0; c < 3; c++) {
            m0 = fmax(m0, fabs(R[c] - Ro[4 * c]));
            m12 = fmax(m12, fmax(fabs(sgn * R[3 + c] - Ro[1 + 4 * c]), fabs(sgn * R[6 + c] - Ro[2 + 4 * c])));
        }
        printf("  rot_matrix vs oracle: large axis %.2e, (mid, small) %.2e (joint sign %+.0f)\n", m0, m12, sgn);
        CHECK(m0 < 1e-8 && m12 < 1e-8);
        double *A = malloc(sizeof *A * 3 * (size_t)nv), md = 0;
        geo_sphere_rotation_apply(V, nv, R, extra, 0, A);
        for (int i = 0; i < nv; i++) /* a joint sign flip is the half turn diag(−1, 1, −1) */
            for (int c = 0; c < 3; c++) md = fmax(md, fabs((c == 1 ? 1 : sgn) * A[3 * i + c] - Vrot[3 * i + c]));
        printf("  rotated sphere vs oracle: max |diff| %.2e\n", md);
        CHECK(md < 1e-8);
        free(A);
    }
    geo_record_free(r4);
    free(V), free(F), free(Vrot), free(w), free(Ro);
}

int main(void) {
    UF_RUN(a_single_bump_should_land_on_the_equator_at_three_quarters_of_the_width);
    UF_RUN(every_eigenvector_sign_outcome_should_give_a_reflection_with_the_bump_in_place);
    UF_RUN(an_improper_frame_should_be_fixed_by_its_diagonal_signs);
    UF_RUN(an_additional_angle_should_only_turn_about_z);
    UF_RUN(no_weight_anywhere_should_be_an_error);
    UF_RUN(the_eigen_decomposition_should_match_numpy_eigh);
    UF_RUN(the_oracle_rotation_should_be_reproduced);
    return uf_test_done();
}
