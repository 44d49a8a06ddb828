/* stages/uv_depth_pts3D_to_xyz_pts3D.c: stage — topographic (d, u, v) points to (x, y, z).
 *
 * u-Unwrap3D: topo_tools.uv_depth_pts3D_to_xyz_pts3D(uv_pts3D, uv_depth_params): each
 * coordinate clipped to [0, D−1], [0, M−1], [0, N−1], then the three channels of the space
 * interpolated trilinearly (stages/core/topography/interp.h).  The space is the float32 volume
 * of (x, y, z) triples the seed saves as topographic_map (the seed's Step 6 uses its float64
 * array in memory: the points differ by the rounding of the stored coordinates, ≤ 4e-6 voxel on
 * blobby_vox).
 * Outputs: the mesh with vertex scalars x, y, z (so that later stages can sample volumes there
 * and colour the topographic mesh), the mesh moved to (x, y, z), and the points as a record.
 */
#include <stdlib.h>
#include <string.h>

#include "stages/core/topography/interp.h"
#include "stages/glue/artifact.h"
#include "stages/glue/topography_space_io.h"
#include "stages/stages.h"

int uv_depth_pts3D_to_xyz_pts3D_run(uf_stage_ctx *sc, uf_error *err) {
    /* ---- inputs ---- */
    geo_mesh m, moved;
    geo_mesh_init(&m), geo_mesh_init(&moved);
    uf_topo_space s = {0};
    double *xyz = NULL, *col = NULL;
    int rc;
    if ((rc = uf_read_mesh_input(sc, "uv_pts3D", &m, err)) || (rc = uf_read_topo_space_input(sc, "uv_depth_params", &s, err)))
        goto out;

    /* ---- compute ---- */
    const size_t n = (size_t)m.nv;
    xyz = malloc(sizeof *xyz * 3 * (n ? n : 1)), col = malloc(sizeof *col * (n ? n : 1));
    if (!xyz || !col) {
        rc = UF_ERR(err, UF_ENOMEM, NULL, "out of memory for %zu points", n);
        goto out;
    }
    if ((rc = geo_topo_uv_depth_to_xyz(s.T, s.dims, m.V, n, xyz, err))) goto out;

    /* ---- outputs ---- */
    static const char *const names[3] = {"x", "y", "z"};
    for (int c = 0; c < 3 && !rc; c++) {
        for (size_t i = 0; i < n; i++) col[i] = xyz[3 * i + c];
        rc = geo_mesh_set_scalar(&m, names[c], col, err);
    }
    if (!rc) rc = uf_write_mesh_output(sc, "mesh", &m, err);
    if (!rc) rc = geo_mesh_copy(&moved, &m, err);
    if (!rc) {
        memcpy(moved.V, xyz, sizeof *xyz * 3 * n);
        rc = uf_write_mesh_output(sc, "xyz_mesh", &moved, err);
    }
    geo_record *r = rc ? NULL : geo_record_new();
    if (!rc && !r) rc = UF_ERR(err, UF_ENOMEM, NULL, "out of memory for the points record");
    if (!rc) { /* n×3, column-major */
        double *cm = malloc(sizeof *cm * 3 * (n ? n : 1));
        if (!cm) rc = UF_ERR(err, UF_ENOMEM, NULL, "out of memory for the points record");
        for (size_t i = 0; !rc && i < n; i++)
            for (int c = 0; c < 3; c++) cm[i + n * c] = xyz[3 * i + c];
        const size_t dims[2] = {n, 3};
        if (!rc) rc = geo_record_add(r, "xyz_pts3D", GEO_CLASS_DOUBLE, 2, dims, cm, err);
        free(cm);
    }
    if (!rc) rc = uf_write_record_output(sc, "xyz", r, err);
    geo_record_free(r);
out:
    geo_mesh_free(&m), geo_mesh_free(&moved);
    uf_topo_space_free(&s);
    free(xyz), free(col);
    return rc;
}
