/* stages/compute_mean_curvature.c: stage — mean curvature of a mesh by quadric fitting
 * (meshtools.compute_mean_curvature(mesh, radius)).
 *
 * Faces are reversed first when the signed volume is negative, so that vertex normals point
 * outward and protrusions get H > 0 (a sphere of radius R gives ≈ +1/R).  Then libigl
 * 2.5.0's principal_curvature with k-rings of `radius` (stages/core/curvature/curvature_measures.h,
 * shared with the cMCF measures): H = ½(κ1 + κ2), 1/(mesh units).  The reference never
 * passes `radius` on, so it always fits 5-rings; here the parameter works, with the seed's
 * value 5 as default (docs/COMPATIBILITY.md).
 *
 * Outputs: `mesh` (the input with vertex scalar `scalar`), `H` (record: H, 1×n).
 * Metrics: H_mean, H_min, H_max (NaN ignored), nan_vertices (k-rings of < 6 vertices).
 */
#include <math.h>
#include <stdlib.h>
#include <string.h>

#include "stages/glue/artifact.h"
#include "stages/core/curvature/curvature_measures.h"
#include "stages/core/mesh/mesh_topology.h"
#include "stages/stages.h"

/* H[nv] of (V, F) with outward faces and k-rings of radius k. */
static int mean_curvature(const geo_mesh *m, int k, double *H, uf_error *err) {
    int32_t *F = malloc(sizeof *F * 3 * (size_t)(m->nf ? m->nf : 1));
    if (!F) return UF_ERR(err, UF_ENOMEM, NULL, "out of memory for %d faces", m->nf);
    memcpy(F, m->F, sizeof *F * 3 * (size_t)m->nf);
    if (geo_signed_volume(m->V, m->F, m->nf) < 0)
        for (int f = 0; f < m->nf; f++) {
            int32_t t = F[3 * f + 1];
            F[3 * f + 1] = F[3 * f + 2], F[3 * f + 2] = t;
        }
    geo_csc adj = {0};
    geo_krings rings = {0};
    int rc = geo_laplacian_pattern(m->nv, F, m->nf, &adj, err);
    if (!rc) rc = geo_krings_build(&adj, k, &rings, err);
    if (!rc) rc = geo_mean_curvature_quadric(m->V, m->nv, F, m->nf, &adj, &rings, H, err);
    geo_krings_free(&rings);
    geo_csc_free(&adj);
    free(F);
    return rc;
}

static void report(uf_stage_ctx *sc, const double *H, int nv) {
    double s = 0, lo = INFINITY, hi = -INFINITY;
    int c = 0;
    for (int i = 0; i < nv; i++)
        if (!isnan(H[i])) s += H[i], c++, lo = fmin(lo, H[i]), hi = fmax(hi, H[i]);
    if (c) {
        uf_metric_number(sc, "H_mean", s / c);
        uf_metric_number(sc, "H_min", lo);
        uf_metric_number(sc, "H_max", hi);
        if (!uf_param_is_null(sc, "voxel_size")) { /* H in 1/voxel over w um per voxel: 1/um */
            const double w = uf_param_number(sc, "voxel_size");
            uf_metric_number(sc, "H_mean_um", s / c / w);
            uf_metric_number(sc, "H_min_um", lo / w);
            uf_metric_number(sc, "H_max_um", hi / w);
            uf_metric_number(sc, "voxel_size_um", w);
        }
    }
    uf_metric_number(sc, "nan_vertices", nv - c);
    if (c < nv) uf_warn(sc, "%d vertices have k-rings of fewer than 6 vertices; their H is NaN", nv - c);
}

int compute_mean_curvature_run(uf_stage_ctx *sc, uf_error *err) {
    const int k = (int)uf_param_int(sc, "radius");
    const char *name = uf_param_string(sc, "scalar");
    geo_mesh m;
    geo_mesh_init(&m);
    int rc = uf_read_mesh_input(sc, "mesh", &m, err);
    if (rc) return rc;
    double *H = malloc(sizeof *H * (size_t)(m.nv ? m.nv : 1));
    if (!H) rc = UF_ERR(err, UF_ENOMEM, NULL, "out of memory for %d curvatures", m.nv);
    if (!rc && m.nf == 0) rc = UF_ERR(err, UF_EINVAL, NULL, "the mesh has no faces");
    if (!rc) rc = mean_curvature(&m, k, H, err);
    if (!rc) rc = geo_mesh_set_scalar(&m, name, H, err);
    if (!rc) rc = uf_write_mesh_output(sc, "mesh", &m, err);
    geo_record *r = rc ? NULL : geo_record_new();
    if (!rc && !r) rc = UF_ERR(err, UF_ENOMEM, NULL, "out of memory for the curvature record");
    if (!rc) rc = geo_record_add_row(r, "H", H, (size_t)m.nv, err);
    if (!rc) rc = uf_write_record_output(sc, "H", r, err);
    if (!rc) report(sc, H, m.nv);
    geo_record_free(r);
    free(H);
    geo_mesh_free(&m);
    return rc;
}
