/* stages/optimize_sphere_rotation_from_weights.c: stage — the weighted principal-axes
 * "rotation" of the equiareal sphere (meshtools.optimize_sphere_rotation_from_weights).
 *
 * The kernel (stages/core/sphere/sphere_rotation.h) reproduces the reference step by step,
 * including that the matrix is a reflection (det −1: rows large, mid, small axis of the
 * weighted covariance after the properness fix) — a proper rotation would mirror every uv
 * image against the published ones — and LAPACK dsyevd for the eigenvectors, as numpy.
 *
 * Output `rotation`: a record with rot_matrix (4×4, zero translation), extra_rotate_bool
 * (logical), and the sphere it was optimised on as equiareal_vertices (n×3) and
 * equiareal_faces (m×3 int64), so that savemat can assemble the seed's
 * Step4_uv_map/uv_mapping_params.mat from records.  Metrics: extra_rotate_bool, det.
 */
#include <math.h>
#include <stdlib.h>

#include "stages/glue/artifact.h"
#include "stages/core/sphere/sphere_rotation.h"
#include "stages/stages.h"

/* The numeric field `name` of r as n doubles (caller frees), or NULL with err set. */
static double *field_values(const geo_record *r, const char *name, const char *param, int n, uf_error *err) {
    const geo_field *f = geo_record_get(r, name);
    size_t cnt = 0;
    if (!f || f->cls == GEO_CLASS_CHAR || f->cls == GEO_CLASS_STRUCT) {
        UF_ERR(err, UF_EINVAL, NULL, "the weights record has no numeric field '%.64s' (parameter '%s')", name, param);
        return NULL;
    }
    if (geo_field_count(f, &cnt, err)) return NULL;
    if (cnt != (size_t)n) {
        UF_ERR(err, UF_EINVAL, NULL, "field '%.64s' has %zu values but the sphere has %d vertices", name, cnt, n);
        return NULL;
    }
    double *x = malloc(sizeof *x * (cnt ? cnt : 1));
    if (!x) {
        UF_ERR(err, UF_ENOMEM, NULL, "out of memory for %zu weights", cnt);
        return NULL;
    }
    const unsigned char *d = f->data;
    for (size_t i = 0; i < cnt; i++) switch (f->cls) {
        case GEO_CLASS_DOUBLE: x[i] = ((const double *)d)[i]; break;
        case GEO_CLASS_SINGLE: x[i] = ((const float *)d)[i]; break;
        case GEO_CLASS_INT8: x[i] = ((const int8_t *)d)[i]; break;
        case GEO_CLASS_UINT8: case GEO_CLASS_LOGICAL: x[i] = d[i]; break;
        case GEO_CLASS_INT16: x[i] = ((const int16_t *)d)[i]; break;
        case GEO_CLASS_UINT16: x[i] = ((const uint16_t *)d)[i]; break;
        case GEO_CLASS_INT32: x[i] = ((const int32_t *)d)[i]; break;
        case GEO_CLASS_UINT32: x[i] = ((const uint32_t *)d)[i]; break;
        case GEO_CLASS_INT64: x[i] = (double)((const int64_t *)d)[i]; break;
        case GEO_CLASS_UINT64: x[i] = (double)((const uint64_t *)d)[i]; break;
        default: x[i] = NAN;
        }
    return x;
}

static int write_rotation(uf_stage_ctx *sc, const double R[9], int extra, const geo_mesh *m, uf_error *err) {
    double R4[16] = {0}; /* column-major 4×4 */
    for (int r = 0; r < 3; r++)
        for (int c = 0; c < 3; c++) R4[c * 4 + r] = R[r * 3 + c];
    R4[15] = 1;
    double *V = malloc(sizeof *V * 3 * (size_t)(m->nv ? m->nv : 1));
    int64_t *F = malloc(sizeof *F * 3 * (size_t)(m->nf ? m->nf : 1));
    geo_record *rec = geo_record_new();
    int rc = V && F && rec ? 0 : UF_ERR(err, UF_ENOMEM, NULL, "out of memory for the rotation record");
    for (int i = 0; !rc && i < m->nv; i++)
        for (int d = 0; d < 3; d++) V[(size_t)d * m->nv + i] = m->V[3 * (size_t)i + d];
    for (int f = 0; !rc && f < m->nf; f++)
        for (int d = 0; d < 3; d++) F[(size_t)d * m->nf + f] = m->F[3 * (size_t)f + d];
    const size_t d4[2] = {4, 4}, dv[2] = {(size_t)m->nv, 3}, df[2] = {(size_t)m->nf, 3};
    if (!rc) rc = geo_record_add(rec, "rot_matrix", GEO_CLASS_DOUBLE, 2, d4, R4, err);
    if (!rc) rc = geo_record_add_logical(rec, "extra_rotate_bool", extra, err);
    if (!rc) rc = geo_record_add(rec, "equiareal_vertices", GEO_CLASS_DOUBLE, 2, dv, V, err);
    if (!rc) rc = geo_record_add(rec, "equiareal_faces", GEO_CLASS_INT64, 2, df, F, err);
    if (!rc) rc = uf_write_record_output(sc, "rotation", rec, err);
    geo_record_free(rec);
    free(V), free(F);
    return rc;
}

int optimize_sphere_rotation_from_weights_run(uf_stage_ctx *sc, uf_error *err) {
    geo_mesh m;
    geo_mesh_init(&m);
    int rc = uf_read_mesh_input(sc, "sphere_mesh", &m, err);
    if (rc) return rc;
    geo_record *wr = uf_read_record_input(sc, "weights", err);
    double *w = wr ? field_values(wr, uf_param_string(sc, "weights"), "weights", m.nv, err) : NULL;
    double *s = w ? field_values(wr, uf_param_string(sc, "signed_weights_to_orient"), "signed_weights_to_orient", m.nv, err) : NULL;
    double R[9];
    int extra = 0;
    if (!s) rc = err->code;
    if (!rc) rc = geo_sphere_rotation_optimize(m.V, m.nv, m.F, m.nf, w, s, R, &extra, err);
    if (!rc) rc = write_rotation(sc, R, extra, &m, err);
    if (!rc) {
        uf_metric_bool(sc, "extra_rotate_bool", extra);
        uf_metric_number(sc, "det", R[0] * (R[4] * R[8] - R[5] * R[7]) - R[1] * (R[3] * R[8] - R[5] * R[6]) +
                                        R[2] * (R[3] * R[7] - R[4] * R[6]));
    }
    free(w), free(s);
    geo_record_free(wr);
    geo_mesh_free(&m);
    return rc;
}
