/* stages/apply_optimized_sphere_rotation_from_weights.c: stage — rotate the sphere by the
 * optimised matrix and the quarter turn about z (meshtools.apply_optimized_sphere_rotation_
 * from_weights): p'' = Rz(θ)·R·p, θ = π/2 + α with extra_rotate_bool, else −π/2 + α, α the
 * additional angle in radians (stages/core/sphere/sphere_rotation.h).  The largest weighted axis's
 * positive end lands on −y'', the uv equator at column 0.75·(W−1); a positive angle moves
 * features right by α/360 of the width.
 *
 * Inputs: the sphere and the `rotation` record of optimize_sphere_rotation_from_weights
 * (rot_matrix, extra_rotate_bool).  Output: the rotated sphere (colours and scalars kept).
 * extra_rotate_bool may be overridden by the parameter of that name.
 *
 * Orientation (not in the reference, docs/COMPATIBILITY.md): R is a rotation composed with a
 * mirror (det R = −1, kept so that the uv image has the reference's handedness), and a mirror
 * turns an outward sphere inside out.  The vertices are the reference's; when det R < 0 every
 * face is written reversed, (v0, v1, v2) → (v2, v1, v0) (the seed's faces[:, ::-1]), so the
 * rotated sphere stays outward.  uv_map_sphere_surface_parameterization matches in the
 * surface's corner order, so the uv map does not change.  Metrics: det_R, faces_reversed.
 */
#include <stdlib.h>

#include "stages/glue/artifact.h"
#include "stages/core/sphere/sphere_rotation.h"
#include "stages/stages.h"

static int read_rotation(const geo_record *r, double R[9], int *extra, uf_error *err) {
    const geo_field *m = geo_record_get(r, "rot_matrix"), *e = geo_record_get(r, "extra_rotate_bool");
    if (!m || m->cls != GEO_CLASS_DOUBLE || m->rank != 2 || m->dims[0] != 4 || m->dims[1] != 4)
        return UF_ERR(err, UF_EINVAL, NULL, "the rotation record has no 4x4 double field 'rot_matrix'");
    const double *x = m->data; /* column-major */
    for (int a = 0; a < 3; a++)
        for (int b = 0; b < 3; b++) R[a * 3 + b] = x[b * 4 + a];
    *extra = -1;
    if (e && (e->cls == GEO_CLASS_LOGICAL || e->cls == GEO_CLASS_UINT8)) *extra = ((const unsigned char *)e->data)[0] != 0;
    else if (e && e->cls == GEO_CLASS_DOUBLE) *extra = ((const double *)e->data)[0] != 0;
    return 0;
}

int apply_optimized_sphere_rotation_from_weights_run(uf_stage_ctx *sc, uf_error *err) {
    geo_mesh m;
    geo_mesh_init(&m);
    int rc = uf_read_mesh_input(sc, "sphere_mesh", &m, err);
    if (rc) return rc;
    geo_record *r = uf_read_record_input(sc, "rotation", err);
    double R[9];
    int extra = -1;
    rc = r ? read_rotation(r, R, &extra, err) : err->code;
    if (!rc && !uf_param_is_null(sc, "extra_rotate_bool")) extra = uf_param_bool(sc, "extra_rotate_bool");
    if (!rc && extra < 0)
        rc = UF_ERR(err, UF_EINVAL, NULL, "the rotation record has no 'extra_rotate_bool'; set the parameter");
    if (!rc) {
        geo_sphere_rotation_apply(m.V, m.nv, R, extra, uf_param_number(sc, "additional_rotation_angle_degrees"), m.V);
        /* Rz is proper: the map is improper exactly when R is */
        const double det = R[0] * (R[4] * R[8] - R[5] * R[7]) - R[1] * (R[3] * R[8] - R[5] * R[6]) +
                           R[2] * (R[3] * R[7] - R[4] * R[6]);
        if (det < 0)
            for (int f = 0; f < m.nf; f++) {
                const int32_t t = m.F[3 * f];
                m.F[3 * f] = m.F[3 * f + 2], m.F[3 * f + 2] = t;
            }
        rc = uf_write_mesh_output(sc, "mesh", &m, err);
        uf_metric_number(sc, "det_R", det);
        uf_metric_bool(sc, "faces_reversed", det < 0);
    }
    geo_record_free(r);
    geo_mesh_free(&m);
    return rc;
}
