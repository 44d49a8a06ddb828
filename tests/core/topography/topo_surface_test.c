/* tests/core/topography/topo_surface_test.c: Step 6 around the topographic surface — the plane
 * of the spec (§8: marching cubes of a half-space, its first-coordinate volume before and after
 * the fix), and on blobby_vox the topographic binary, the (d,u,v) → xyz map and the per-vertex
 * mean curvature of the raw sheet against u-Unwrap3D's stored run. */
#ifdef _OPENMP
#include <omp.h>
#endif
#include <stdlib.h>
#include <string.h>

#include "stages/core/isosurface/marching_cubes.h"
#include "stages/core/topography/interp.h"
#include "stages/core/topography/topo_surface.h"
#include "stages/core/volume/binary_curvature.h"
#include "stages/core/volume/gaussian.h"
#include "tests/core/topography/topo_oracle.h"
#include "tests/test.h"

/* marching_cubes_mesh_binary's first steps: skimage Gaussian σ 1 ('nearest'), /max, Lewiner at
 * 0.5, degenerate faces removed. */
static int sheet_of(const uint8_t *b, const size_t d[3], double **V, int *nv, int32_t **F, int *nf) {
    const size_t n = d[0] * d[1] * d[2];
    double *raw = calloc(n, sizeof *raw), *img = malloc(sizeof *img * n), mx = 0;
    for (size_t e = 0; e < n; e++) raw[e] = b[e] != 0;
    uf_error err = {0};
    const double sigma[3] = {1, 1, 1};
    int rc = geo_gaussian_filter(raw, d, sigma, GEO_BOUNDARY_NEAREST, 0, 4, img, &err);
    free(raw);
    for (size_t e = 0; e < n; e++) mx = fmax(mx, img[e]);
    for (size_t e = 0; e < n; e++) img[e] /= mx;
    geo_mc_opts o = geo_mc_opts_default();
    o.skimage_compat = 1;
    if (!rc) rc = geo_marching_cubes(img, GEO_F64, d, &o, V, nv, F, nf, &err);
    if (!rc) rc = geo_mc_remove_degenerate(*V, nv, *F, nf, &err);
    free(img);
    return rc;
}

/* The topographic binary over several look-up chunks (and a ragged last one): each voxel as one
 * map_intensity_interp3 look-up of the reversed point (/255 > 0.5), with 1 and 3 threads. */
static void the_topographic_binary_should_not_depend_on_the_thread_count(void) {
    const size_t cd[3] = {23, 19, 17}, dims[3] = {7, 131, 157}, n = dims[0] * dims[1] * dims[2], nc = 23 * 19 * 17;
    uint8_t *cell = malloc(nc), *c255 = malloc(nc), *a = malloc(n), *b = malloc(n), *want = malloc(n);
    double *T = malloc(sizeof *T * 3 * n);
    for (size_t e = 0; e < nc; e++) cell[e] = (e * 2654435761u >> 7) % 3 == 0, c255[e] = cell[e] ? 255 : 0;
    unsigned long long x = 88172645463325252ull;
    for (size_t e = 0; e < 3 * n; e++) {
        x ^= x << 13, x ^= x >> 7, x ^= x << 17;
        T[e] = -1.0 + 25.0 * (double)(x >> 11) / 9007199254740992.0; /* some outside the cell's grid */
    }
    size_t ones = 0;
    for (size_t k = 0; k < n; k++) {
        const double q[3] = {T[3 * k + 2], T[3 * k + 1], T[3 * k]};
        double v;
        uf_error e1 = {0};
        CHECK_OK(geo_topo_map_intensity(c255, GEO_U8, cd, q, 1, GEO_TOPO_LINEAR, 0, 0.0, &v, &e1), &e1);
        want[k] = v / 255.0 > 0.5, ones += want[k];
    }
    CHECK(ones > n / 10 && ones < n - n / 10);
    uf_error err = {0};
#ifdef _OPENMP
    const int before = omp_get_max_threads();
    omp_set_num_threads(1);
#endif
    CHECK_OK(geo_topo_binary_from_cell(T, dims, cell, cd, a, &err), &err);
#ifdef _OPENMP
    omp_set_num_threads(3);
#endif
    CHECK_OK(geo_topo_binary_from_cell(T, dims, cell, cd, b, &err), &err);
#ifdef _OPENMP
    omp_set_num_threads(before);
#endif
    CHECK(!memcmp(a, want, n) && !memcmp(b, want, n));
    free(cell), free(c255), free(a), free(b), free(want), free(T);
}

static void the_plane_should_be_turned_to_point_out_of_the_cell(void) {
    const size_t d[3] = {30, 40, 50};
    uint8_t *b = malloc(30 * 40 * 50);
    for (size_t e = 0; e < 30 * 40 * 50; e++) b[e] = e / (40 * 50) < 12;
    double *V;
    int32_t *F;
    int nv, nf;
    CHECK_INT(sheet_of(b, d, &V, &nv, &F, &nf), 0);
    CHECK_INT(nv, 2000);
    CHECK_INT(nf, 3822);
    int off = 0;
    for (int i = 0; i < nv; i++) off += fabs(V[3 * i] - 11.5) > 1e-6;
    CHECK_INT(off, 0);
    CHECK_NEAR(geo_topo_first_coordinate_volume(V, F, nf), -21976.5, 1e-6);
    CHECK_INT(geo_topo_orient_sheet(V, F, nf), 1);
    CHECK_NEAR(geo_topo_first_coordinate_volume(V, F, nf), 21976.5, 1e-6);
    CHECK_INT(geo_topo_orient_sheet(V, F, nf), 0);
    free(b), free(V), free(F);
}

static void blobby_should_give_the_reference_binary_and_curvature(void) {
    char p0[1024], p5[1024], p6[1024];
    if (!to_path(p0, sizeof p0, "blobby_vox", "step0_mesh_S_binary.mat") ||
        !to_path(p5, sizeof p5, "blobby_vox", "step5_topography.mat") || !to_path(p6, sizeof p6, "blobby_vox", "step6_topography.mat"))
        return;
    int rank;
    size_t d[4], dT[4], dv[4], dx[4], dh[4], db[4];
    double *packed = to_read(p0, "binary", &rank, d), *shape = to_read(p0, "shape", &rank, d);
    double *T = to_read(p5, "topography_space", &rank, dT), *ref_b = to_read(p6, "topographic_binary", &rank, db);
    double *V = to_read(p6, "mesh_vertices_duv", &rank, dv), *xyz = to_read(p6, "mesh_vertices_xyz", &rank, dx);
    double *H = to_read(p6, "H_per_vertex", &rank, dh);
    CHECK(packed && shape && T && ref_b && V && xyz && H);
    if (!packed || !shape || !T || !ref_b || !V || !xyz || !H) return;
    const size_t cd[3] = {(size_t)shape[0], (size_t)shape[1], (size_t)shape[2]}, nc = cd[0] * cd[1] * cd[2];
    uint8_t *cell = to_unpack(packed, nc);
    /* the binary, from the stored (float32) space: the reference used its float64 space */
    const size_t sd[3] = {dT[0], dT[1], dT[2]}, n = sd[0] * sd[1] * sd[2];
    uint8_t *bin = malloc(n);
    uf_error err = {0};
    CHECK_OK(geo_topo_binary_from_cell(T, sd, cell, cd, bin, &err), &err);
    long ours = 0, theirs = 0, differ = 0;
    for (size_t e = 0; e < n; e++) ours += bin[e], theirs += ref_b[e] != 0, differ += bin[e] != (ref_b[e] != 0);
    fprintf(stderr, "blobby topographic binary: %ld true voxels (reference %ld), %ld differ\n", ours, theirs, differ);
    CHECK_INT(theirs, 1661541);
    CHECK(differ <= 10); /* float32 coordinates could move a 0.5 crossing (blobby: none does) */
    /* (d,u,v) → xyz of the raw sheet */
    const int nv = (int)dv[0];
    double *X = malloc(sizeof *X * 3 * nv), worst = 0;
    CHECK_OK(geo_topo_uv_depth_to_xyz(T, sd, V, (size_t)nv, X, &err), &err);
    for (int k = 0; k < 3 * nv; k++) worst = fmax(worst, fabs(X[k] - xyz[k]));
    CHECK(worst < 1e-5);
    /* mean_curvature_binary(mesh_S_binary.transpose(2,1,0), smooth=3, mask=False) sampled there */
    const size_t md[3] = {cd[2], cd[1], cd[0]};
    uint8_t *mb = malloc(nc);
    for (size_t z = 0; z < cd[0]; z++)
        for (size_t y = 0; y < cd[1]; y++)
            for (size_t x = 0; x < cd[2]; x++) mb[(x * md[1] + y) * md[2] + z] = cell[(z * cd[1] + y) * cd[2] + x];
    double *Hv = malloc(sizeof *Hv * nc), *h = malloc(sizeof *h * nv);
    const geo_binary_curvature_opts bo = {3, 0, 0, 1e-12};
    CHECK_OK(geo_mean_curvature_binary(mb, md, &bo, Hv, NULL, NULL, &err), &err);
    CHECK_OK(geo_topo_map_intensity(Hv, GEO_F64, md, xyz, (size_t)nv, GEO_TOPO_LINEAR, 0, 0.0, h, &err), &err);
    double wh = 0;
    for (int k = 0; k < nv; k++) wh = fmax(wh, fabs(h[k] - H[k]));
    fprintf(stderr, "blobby sheet: max |xyz − ref| %.3g voxel, max |H − ref| %.3g per voxel\n", worst, wh);
    CHECK(wh < 1e-12);
    free(packed), free(shape), free(T), free(ref_b), free(V), free(xyz), free(H), free(cell), free(bin), free(X), free(mb),
        free(Hv), free(h);
}

int main(void) {
    UF_RUN(the_topographic_binary_should_not_depend_on_the_thread_count);
    UF_RUN(the_plane_should_be_turned_to_point_out_of_the_cell);
    UF_RUN(blobby_should_give_the_reference_binary_and_curvature);
    return uf_test_done();
}
