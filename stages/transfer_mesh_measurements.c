/* stages/transfer_mesh_measurements.c: stage — vertex data of a source surface carried onto
 * the vertices of a target mesh through closest points.
 *
 * u-Unwrap3D: meshtools.transfer_mesh_measurements(source_mesh, target_mesh_vertices,
 * source_mesh_vertex_scalars, source_mesh_vertex_labels) → (match_params, target_scalars,
 * target_labels).  Every target vertex p is matched to its closest point q on the source
 * surface (unsigned Euclidean, over all triangles: a CGAL AABB tree,
 * stages/cgal/cgal_shim.h), with the face tri_id it lies on and the 'cross' barycentrics of q
 * in that face (spatial/barycentric.h); a scalar is Σ λ_k s(corner k), a label the mode of the
 * three corner labels (ties: the smallest).  Where q is equidistant from several faces
 * (a shared edge or vertex) the face may differ from trimesh's, not the scalar (the
 * interpolant is continuous).
 * Params: `scalars` — the source vertex scalars to interpolate (null: every scalar not
 * listed in `labels`), `labels` — those to transfer by nearest corner majority.
 * Outputs: `mesh` the target with the transferred scalars under the same names;
 * `match_params` (record: tri_id 1×n int64, barycentric n×3, distance 1×n);
 * `target_scalars` and `target_labels` (records: one 1×n row per name; written only when
 * there is something to transfer, where the reference returns []).
 * Metrics: mean_distance, max_distance.
 */
#include <cjson/cJSON.h>
#include <math.h>
#include <stdlib.h>
#include <string.h>

#include "stages/cgal/cgal_shim.h"
#include "stages/glue/artifact.h"
#include "stages/core/spatial/barycentric.h"
#include "stages/stages.h"

static int listed(const cJSON *a, const char *name) {
    const cJSON *e;
    cJSON_ArrayForEach(e, a) if (cJSON_IsString(e) && !strcmp(e->valuestring, name)) return 1;
    return 0;
}

/* Transfers the named scalars (interpolated or by mode) into tgt and the record r. */
static int transfer(const geo_mesh *src, geo_mesh *tgt, const cJSON *names, int as_label, const int32_t *tri,
                    const double *lam, geo_record *r, uf_error *err) {
    double *out = malloc(((size_t)tgt->nv + 1) * sizeof *out);
    if (!out) return UF_ERR(err, UF_ENOMEM, NULL, "out of memory for %d values", tgt->nv);
    int rc = 0;
    const cJSON *e;
    cJSON_ArrayForEach(e, names) {
        const double *s = geo_mesh_scalar(src, e->valuestring);
        if (!s) { rc = UF_ERR(err, UF_EINVAL, NULL, "the source mesh has no vertex scalar '%s'", e->valuestring); break; }
        if (as_label) geo_mode_corners(src->F, tri, tgt->nv, s, 1, out);
        else geo_interpolate_corners(src->F, tri, lam, tgt->nv, s, 1, out);
        if ((rc = geo_mesh_set_scalar(tgt, e->valuestring, out, err)) ||
            (rc = geo_record_add_row(r, e->valuestring, out, (size_t)tgt->nv, err)))
            break;
    }
    free(out);
    return rc;
}

static int match(const geo_mesh *src, const geo_mesh *tgt, int32_t *tri, double *lam, double *dist, uf_error *err) {
    geo_cgal_aabb *t = geo_cgal_aabb_new(src->V, src->nv, src->F, src->nf, err);
    if (!t) return err->code;
    double *q = malloc(3 * ((size_t)tgt->nv + 1) * sizeof *q);
    int rc = q ? geo_cgal_aabb_closest(t, tgt->V, tgt->nv, q, tri, dist, err)
               : UF_ERR(err, UF_ENOMEM, NULL, "out of memory for %d closest points", tgt->nv);
    geo_cgal_aabb_free(t);
    for (int i = 0; !rc && i < tgt->nv; i++) {
        const int32_t *f = src->F + 3 * (size_t)tri[i];
        geo_barycentric_cross(src->V + 3 * f[0], src->V + 3 * f[1], src->V + 3 * f[2], q + 3 * i, lam + 3 * i);
        dist[i] = sqrt(dist[i]);
    }
    free(q);
    return rc;
}

static int write_match(uf_stage_ctx *sc, int n, const int32_t *tri, const double *lam, const double *dist, uf_error *err) {
    geo_record *r = geo_record_new();
    int64_t *id = malloc(((size_t)n + 1) * sizeof *id);
    double *bc = malloc(3 * ((size_t)n + 1) * sizeof *bc); /* column-major n×3 */
    int rc = 0;
    if (!r || !id || !bc) rc = UF_ERR(err, UF_ENOMEM, NULL, "out of memory for the match record");
    for (int i = 0; !rc && i < n; i++) {
        id[i] = tri[i];
        for (int k = 0; k < 3; k++) bc[(size_t)k * n + i] = lam[3 * i + k];
    }
    size_t d1[2] = {1, (size_t)n}, d3[2] = {(size_t)n, 3};
    if (!rc) rc = geo_record_add(r, "tri_id", GEO_CLASS_INT64, 2, d1, id, err);
    if (!rc) rc = geo_record_add(r, "barycentric", GEO_CLASS_DOUBLE, 2, d3, bc, err);
    if (!rc) rc = geo_record_add_row(r, "distance", dist, (size_t)n, err);
    if (!rc) rc = uf_write_record_output(sc, "match_params", r, err);
    geo_record_free(r);
    free(id);
    free(bc);
    return rc;
}

int transfer_mesh_measurements_run(uf_stage_ctx *sc, uf_error *err) {
    geo_mesh src, tgt;
    geo_mesh_init(&src);
    geo_mesh_init(&tgt);
    int32_t *tri = NULL;
    double *lam = NULL, *dist = NULL;
    geo_record *rs = geo_record_new(), *rl = geo_record_new();
    const cJSON *labels = uf_param_json(sc, "labels"), *scal = uf_param_json(sc, "scalars");
    cJSON *all = NULL;
    int rc = (!rs || !rl) ? UF_ERR(err, UF_ENOMEM, NULL, "out of memory") : 0;
    if (!rc) rc = uf_read_mesh_input(sc, "source", &src, err);
    if (!rc) rc = uf_read_mesh_input(sc, "target", &tgt, err);
    if (rc) goto done;
    if (!cJSON_IsArray(scal)) { /* null: every scalar not listed as a label */
        if (!(all = cJSON_CreateArray())) { rc = UF_ERR(err, UF_ENOMEM, NULL, "out of memory"); goto done; }
        for (int i = 0; i < src.n_scalars; i++)
            if (!listed(labels, src.scalar_names[i])) cJSON_AddItemToArray(all, cJSON_CreateString(src.scalar_names[i]));
        scal = all;
    }
    /* the target's own scalars are replaced by the transferred ones only */
    tri = malloc(((size_t)tgt.nv + 1) * sizeof *tri);
    lam = malloc(3 * ((size_t)tgt.nv + 1) * sizeof *lam);
    dist = malloc(((size_t)tgt.nv + 1) * sizeof *dist);
    if (!tri || !lam || !dist) { rc = UF_ERR(err, UF_ENOMEM, NULL, "out of memory for %d matches", tgt.nv); goto done; }
    if ((rc = match(&src, &tgt, tri, lam, dist, err)) || (rc = transfer(&src, &tgt, scal, 0, tri, lam, rs, err)) ||
        (rc = transfer(&src, &tgt, labels, 1, tri, lam, rl, err)) || (rc = uf_write_mesh_output(sc, "mesh", &tgt, err)) ||
        (rc = write_match(sc, tgt.nv, tri, lam, dist, err)))
        goto done;
    if (rs->n && (rc = uf_write_record_output(sc, "target_scalars", rs, err))) goto done;
    if (rl->n && (rc = uf_write_record_output(sc, "target_labels", rl, err))) goto done;
    double mean = 0, mx = 0;
    for (int i = 0; i < tgt.nv; i++) mean += dist[i] / tgt.nv, mx = fmax(mx, dist[i]);
    uf_metric_number(sc, "mean_distance", mean);
    uf_metric_number(sc, "max_distance", mx);
done:
    cJSON_Delete(all);
    geo_record_free(rs);
    geo_record_free(rl);
    free(tri);
    free(lam);
    free(dist);
    geo_mesh_free(&src);
    geo_mesh_free(&tgt);
    return rc;
}
