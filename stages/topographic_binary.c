/* stages/topographic_binary.c: stage — the seed's Step 6 glue: the cell binary in topography space.
 *
 * The seed:
 *     topographic_binary = image_fn.map_intensity_interp3(topography_space.reshape(-1,3)[..., ::-1],
 *                              grid_shape=mesh_S_binary.shape, I_ref=(mesh_S_binary>0)*255.)/255. > 0.5
 * and a figure of the mid cross-sections [D//2,:,:], [:,M//2,:], [:,:,N//2] (plt.imshow, gray).
 * Kernel: stages/core/topography/topo_surface.h.  The figure here is the three sections side by
 * side at one pixel per voxel with 8-pixel white gaps (matplotlib's axes and title are left out).
 * Outputs: binary (0/1, for marching cubes), binary_image (0/255, the seed's
 * topography_binary.tif), image.  Metrics: n_true, fraction_true, columns_one_crossing (the
 * (u, v) columns that change from inside to outside exactly once along d), D, M, N.
 */
#include <stdlib.h>
#include <string.h>

#include "stages/core/topography/topo_surface.h"
#include "stages/glue/artifact.h"
#include "stages/glue/binary_curvature_io.h"
#include "stages/glue/topography_space_io.h"
#include "stages/stages.h"

enum { GAP = 8 };

/* The three mid sections of b (D×M×N) side by side into img (rows × cols × 3). */
static int sections(const uint8_t *b, const size_t d[3], geo_volume *img, uf_error *err) {
    const size_t D = d[0], M = d[1], N = d[2];
    const size_t h[3] = {M, D, D}, w[3] = {N, N, M}, H = M > D ? M : D, W = N + N + M + 2 * GAP;
    int rc = geo_volume_alloc(img, H, W, 3, GEO_U8, err);
    if (rc) return rc;
    uint8_t *px = img->data;
    memset(px, 255, H * W * 3);
    size_t x0 = 0;
    for (int p = 0; p < 3; p++) {
        const size_t y0 = (H - h[p]) / 2;
        for (size_t r = 0; r < h[p]; r++)
            for (size_t c = 0; c < w[p]; c++) {
                size_t e;
                if (p == 0) e = ((D / 2) * M + r) * N + c;
                else if (p == 1) e = (r * M + M / 2) * N + c;
                else e = (r * M + c) * N + N / 2;
                uint8_t *q = px + ((y0 + r) * W + x0 + c) * 3;
                q[0] = q[1] = q[2] = b[e] ? 255 : 0;
            }
        x0 += w[p] + GAP;
    }
    return 0;
}

int topographic_binary_run(uf_stage_ctx *sc, uf_error *err) {
    /* ---- inputs ---- */
    uf_topo_space s = {0};
    uint8_t *cell = NULL;
    size_t cd[3];
    geo_volume bin, b255, img;
    geo_volume_init(&bin), geo_volume_init(&b255), geo_volume_init(&img);
    int rc;
    if ((rc = uf_read_topo_space_input(sc, "space", &s, err)) || (rc = uf_read_mask_input(sc, "binary", &cell, cd, err)))
        goto out;
    if (!uf_param_bool(sc, "image_frame")) { /* a mesh-frame binary: transpose it to the seed's frame */
        uint8_t *t = malloc(cd[0] * cd[1] * cd[2]);
        if (!t) {
            rc = UF_ERR(err, UF_ENOMEM, NULL, "out of memory for the cell binary");
            goto out;
        }
        for (size_t i = 0; i < cd[0]; i++)
            for (size_t j = 0; j < cd[1]; j++)
                for (size_t k = 0; k < cd[2]; k++) t[(k * cd[1] + j) * cd[0] + i] = cell[(i * cd[1] + j) * cd[2] + k];
        free(cell), cell = t;
        const size_t c0 = cd[0];
        cd[0] = cd[2], cd[2] = c0;
    }

    /* ---- compute ---- */
    if ((rc = geo_volume_alloc(&bin, s.dims[0], s.dims[1], s.dims[2], GEO_U8, err))) goto out;
    if ((rc = geo_topo_binary_from_cell(s.T, s.dims, cell, cd, bin.data, err))) goto out;

    /* ---- outputs ---- */
    if ((rc = uf_write_volume_output(sc, "binary", &bin, err)) || (rc = geo_volume_to_u8_255(&bin, &b255, err)) ||
        (rc = uf_write_volume_output(sc, "binary_image", &b255, err)) || (rc = sections(bin.data, s.dims, &img, err)) ||
        (rc = uf_write_image_output(sc, "image", &img, err)))
        goto out;
    const uint8_t *b = bin.data;
    const size_t D = s.dims[0], MN = s.dims[1] * s.dims[2];
    long n_true = 0, one = 0;
    for (size_t e = 0; e < D * MN; e++) n_true += b[e];
    for (size_t col = 0; col < MN; col++) {
        int changes = 0;
        for (size_t d = 1; d < D; d++) changes += b[d * MN + col] != b[(d - 1) * MN + col];
        one += changes == 1;
    }
    uf_metric_number(sc, "n_true", (double)n_true);
    uf_metric_number(sc, "fraction_true", (double)n_true / (double)(D * MN));
    uf_metric_number(sc, "columns_one_crossing", (double)one);
    uf_metric_number(sc, "D", (double)s.dims[0]);
    uf_metric_number(sc, "M", (double)s.dims[1]);
    uf_metric_number(sc, "N", (double)s.dims[2]);
out:
    uf_topo_space_free(&s);
    free(cell);
    geo_volume_free(&bin), geo_volume_free(&b255), geo_volume_free(&img);
    return rc;
}
