/* tests/stages/uv_fixtures.h: shared fixtures of the Step 2-4 stage tests — meshes given as
 * arrays written as PLY inputs, and the blobby_vox oracle (S_ref, the equiareal sphere
 * before and after rotation, H_S, H_Sref, weights) as PLY and MAT inputs in a temporary
 * folder.  Header-only (static functions). */
#ifndef UF_TESTS_STAGES_UV_FIXTURES_H
#define UF_TESTS_STAGES_UV_FIXTURES_H

#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "engine/fs.h"
#include "stages/core/plot/colormap.h"
#include "stages/core/io/mat_io.h"
#include "stages/core/io/mesh_io.h"
#include "tests/core/sphere_fixtures.h"
#include "tests/test.h"

typedef struct uv_oracle {
    int nv, nf;
    double *Sref, *sphere, *sphere_rot, *H_S, *H_Sref, *weights;
    int32_t *F;
    char dir[4096];
    char sref_ply[4200], sphere_ply[4200], sphere_rot_ply[4200], weights_mat[4200];
} uv_oracle;

/* Removes a temporary folder and everything in it. */
static inline void uv_remove_dir(const char *dir) {
    uf_error err = {0};
    if (uf_fs_remove_tree(dir, &err)) fprintf(stderr, "%s\n", err.msg);
}

static inline void uv_oracle_free(uv_oracle *o) {
    if (o->dir[0]) uv_remove_dir(o->dir);
    free(o->Sref), free(o->sphere), free(o->sphere_rot), free(o->H_S), free(o->H_Sref), free(o->weights), free(o->F);
    memset(o, 0, sizeof *o);
}

static inline int uv_write_mesh(const char *path, const double *V, int nv, const int32_t *F, int nf,
                                const uint8_t *rgba, const char *const *names, const double *const *scalars) {
    geo_mesh m;
    geo_mesh_init(&m);
    uf_error err = {0};
    int rc = geo_mesh_alloc(&m, nv, nf, &err);
    if (!rc) {
        memcpy(m.V, V, sizeof *V * 3 * (size_t)nv);
        memcpy(m.F, F, sizeof *F * 3 * (size_t)nf);
        if (rgba) {
            m.rgba = malloc(4 * (size_t)nv);
            memcpy(m.rgba, rgba, 4 * (size_t)nv);
        }
        for (int k = 0; !rc && names && names[k]; k++) rc = geo_mesh_set_scalar(&m, names[k], scalars[k], &err);
        if (!rc) rc = geo_mesh_write_ply(path, &m, &err);
    }
    geo_mesh_free(&m);
    return rc;
}

/* Writes V, F as the PLY file <dir>/<name> (failing the test when it cannot); returns its
 * path, kept in `path` (n bytes). */
static inline const char *uv_ply(char *path, size_t n, const char *dir, const char *name, const double *V, int nv,
                                 const int32_t *F, int nf) {
    snprintf(path, n, "%s/%s", dir, name);
    CHECK_INT(uv_write_mesh(path, V, nv, F, nf, NULL, NULL, NULL), 0);
    return path;
}

static inline double *uv_read_row(const char *path, const char *name, int n) {
    size_t cnt, d[3];
    double *x = ox_read(path, name, &cnt, d);
    if (x && cnt != (size_t)n) { free(x); x = NULL; }
    return x;
}

/* Loads the oracle and writes: S_ref with the seed's curvature colours (get_colors of
 * H_S/0.160, Spectral_r, [-1, 1]) and scalars H (= H_S) and H_mean (= H_Sref); the
 * equiareal sphere before and after rotation; the weights record.  0 when absent. */
static inline int uv_oracle_load(uv_oracle *o) {
    memset(o, 0, sizeof *o);
    char p1[1024], p3[1024], p4[1024];
    sf_oracle_path(p1, sizeof p1, "step1_cMCF.mat");
    sf_oracle_path(p3, sizeof p3, "step3_area_relax.mat");
    sf_oracle_path(p4, sizeof p4, "step4_uv.mat");
    o->Sref = sf_read_rows(p1, "cMCF_vertices", &o->nv);
    o->F = o->Sref ? sf_read_faces(p1, &o->nf) : NULL;
    int n2 = 0, n3 = 0;
    o->sphere = sf_read_rows(p3, "equiareal_vertices", &n2);
    o->sphere_rot = sf_read_rows(p4, "equiareal_rot_vertices", &n3);
    if (!o->F || !o->sphere || !o->sphere_rot || n2 != o->nv || n3 != o->nv) { uv_oracle_free(o); return 0; }
    o->H_S = uv_read_row(p4, "H_S", o->nv);
    o->H_Sref = uv_read_row(p4, "H_Sref", o->nv);
    o->weights = uv_read_row(p4, "weights", o->nv);
    if (!o->H_S || !o->H_Sref || !o->weights) { uv_oracle_free(o); return 0; }
    char *d = uf_test_tmpdir();
    snprintf(o->dir, sizeof o->dir, "%s", d);
    free(d);
    snprintf(o->sref_ply, sizeof o->sref_ply, "%s/sref.ply", o->dir);
    snprintf(o->sphere_ply, sizeof o->sphere_ply, "%s/sphere.ply", o->dir);
    snprintf(o->sphere_rot_ply, sizeof o->sphere_rot_ply, "%s/sphere_rot.ply", o->dir);
    snprintf(o->weights_mat, sizeof o->weights_mat, "%s/weights.mat", o->dir);
    geo_colormap cm;
    uf_error err = {0};
    double *v = malloc(sizeof *v * (size_t)o->nv), *rgba = malloc(sizeof *rgba * 4 * (size_t)o->nv);
    uint8_t *u8 = malloc(4 * (size_t)o->nv);
    for (int i = 0; i < o->nv; i++) v[i] = o->H_S[i] / 0.160;
    geo_colors_opts co = {1, 1, -1, 1, 0, 0};
    int rc = geo_colormap_get("Spectral_r", &cm, &err) || geo_get_colors(&cm, v, (size_t)o->nv, &co, rgba, NULL, &err);
    if (!rc) geo_colors_to_u8(rgba, (size_t)o->nv, u8);
    const char *names[] = {"H", "H_mean", NULL};
    const double *vals[] = {o->H_S, o->H_Sref};
    if (!rc) rc = uv_write_mesh(o->sref_ply, o->Sref, o->nv, o->F, o->nf, u8, names, vals);
    if (!rc) rc = uv_write_mesh(o->sphere_ply, o->sphere, o->nv, o->F, o->nf, NULL, NULL, NULL);
    if (!rc) rc = uv_write_mesh(o->sphere_rot_ply, o->sphere_rot, o->nv, o->F, o->nf, NULL, NULL, NULL);
    geo_record *r = geo_record_new();
    if (!rc) rc = geo_record_add_row(r, "weights", o->weights, (size_t)o->nv, &err) ||
                  geo_record_add_row(r, "weights_proj", o->weights, (size_t)o->nv, &err) ||
                  geo_record_write_mat(o->weights_mat, r, &err);
    geo_record_free(r);
    free(v), free(rgba), free(u8);
    if (rc) { uv_oracle_free(o); return 0; }
    return 1;
}

#endif
