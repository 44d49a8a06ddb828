/* tests/stages/topo_fixture.h: a small analytic sphere for the Step 5-7 stage tests — S_uv of a
 * sphere of radius R on the library's uv grid, its digital ball (mesh frame, and the seed's
 * image-frame 0/255 form), and a sphere 2 voxels out as "S", written as canonical artifacts. */
#ifndef UF_TESTS_STAGES_TOPO_FIXTURE_H
#define UF_TESTS_STAGES_TOPO_FIXTURE_H

#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "stages/core/io/mesh_io.h"
#include "stages/core/io/tiff_io.h"
#include "stages/core/mesh/mesh.h"
#include "stages/core/volume/volume.h"
#include "tests/test.h"

enum { TF_M = 33, TF_N = 41, TF_S = 30 };
#define TF_R 10.0
#define TF_C 14.5

typedef struct topo_fixture {
    char dir[4096], uv[4200], binary[4200], image[4200], cell[4200];
} topo_fixture;

static inline int tf_write(topo_fixture *f) {
    char *d = uf_test_tmpdir();
    snprintf(f->dir, sizeof f->dir, "%s", d);
    free(d);
    snprintf(f->uv, sizeof f->uv, "%s/uv.tif", f->dir);
    snprintf(f->binary, sizeof f->binary, "%s/binary.tif", f->dir);
    snprintf(f->image, sizeof f->image, "%s/image.tif", f->dir);
    snprintf(f->cell, sizeof f->cell, "%s/cell.ply", f->dir);
    uf_error err = {0};
    geo_volume v;
    geo_volume_init(&v);
    int rc = geo_volume_alloc(&v, TF_M, TF_N, 3, GEO_F64, &err);
    for (int r = 0; !rc && r < TF_M; r++)
        for (int k = 0; k < TF_N; k++) {
            const double th = -M_PI + M_PI * r / (TF_M - 1), ph = -M_PI + 2 * M_PI * k / (TF_N - 1);
            double *p = (double *)v.data + 3 * (r * TF_N + k);
            p[0] = TF_C + TF_R * sin(th) * cos(ph), p[1] = TF_C + TF_R * sin(th) * sin(ph), p[2] = TF_C + TF_R * cos(th);
        }
    if (!rc) rc = geo_volume_write_tiff(f->uv, &v, &err);
    geo_volume b, img;
    geo_volume_init(&b), geo_volume_init(&img);
    if (!rc) rc = geo_volume_alloc(&b, TF_S, TF_S, TF_S, GEO_U8, &err);
    if (!rc) rc = geo_volume_alloc(&img, TF_S, TF_S, TF_S, GEO_U8, &err);
    for (int i = 0; !rc && i < TF_S; i++)
        for (int j = 0; j < TF_S; j++)
            for (int k = 0; k < TF_S; k++) {
                const int in = (i - TF_C) * (i - TF_C) + (j - TF_C) * (j - TF_C) + (k - TF_C) * (k - TF_C) <= TF_R * TF_R;
                ((uint8_t *)b.data)[(i * TF_S + j) * TF_S + k] = (uint8_t)in;
                ((uint8_t *)img.data)[(k * TF_S + j) * TF_S + i] = in ? 255 : 0; /* image frame (z, y, x) */
            }
    if (!rc) rc = geo_volume_write_tiff(f->binary, &b, &err);
    if (!rc) rc = geo_volume_write_tiff(f->image, &img, &err);
    geo_mesh m;
    geo_mesh_init(&m);
    if (!rc) rc = geo_mesh_alloc(&m, 600, 1, &err);
    for (int i = 0; !rc && i < 600; i++) {
        const double z = 1 - (2.0 * i + 1) / 600, rho = sqrt(1 - z * z), ph = i * 2.399963229728653;
        m.V[3 * i] = TF_C + (TF_R + 2) * rho * cos(ph), m.V[3 * i + 1] = TF_C + (TF_R + 2) * rho * sin(ph);
        m.V[3 * i + 2] = TF_C + (TF_R + 2) * z;
    }
    if (!rc) m.F[0] = 0, m.F[1] = 1, m.F[2] = 2, rc = geo_mesh_write_ply(f->cell, &m, &err);
    CHECK_OK(rc, &err);
    geo_volume_free(&v), geo_volume_free(&b), geo_volume_free(&img), geo_mesh_free(&m);
    return rc;
}

#endif
