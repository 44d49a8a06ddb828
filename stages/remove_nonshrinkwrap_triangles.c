/* stages/remove_nonshrinkwrap_triangles.c: stage — punch out the parts of a shrinkwrap that
 * did not converge onto the reference surface, and patch the holes.
 *
 * u-Unwrap3D: meshtools.remove_nonshrinkwrap_triangles(mesh_in, mesh_ref, q_thresh,
 * max_dist_cutoff, sigma_dist_cutoff, sigma_area_cutoff, nearest_k, dilate_voxels,
 * erode_voxels, minsize, maxsize), the detector of the seed's punch-out refinement.
 * Vertices of mesh_in are flagged when their triangles are poor (quality
 * 2·r_in/R_circ < q_thresh), far from the nearest mesh_ref vertex (kd-tree,
 * stages/core/spatial/kdtree.h) or large, unless the 11-ring quadric-fit mean curvature is
 * > 0.01 (convex protrusions such as filopodia tips); the flags are filtered by face
 * components and grown into solid voxel regions (stages/core/shrinkwrap/punchout.h).  Faces
 * with a flagged majority go, the largest component stays, and its holes are fan-stitched
 * (stages/core/mesh/hole_patch.h), then cleaned as trimesh does.  Coordinates must be in
 * voxels (the voxel step uses unit voxels at integer positions).
 * Differences (docs/COMPATIBILITY.md): maxsize works as documented (voxel regions over
 * maxsize voxels stay on the surface; the reference iterates booleans as label ids); the
 * hole walk splits at pinched vertices and is capped instead of possibly looping forever;
 * nearest_k > 1 averages the distances to the k nearest mesh_ref vertices, as the reference.
 * Output `mesh`.  Metrics: n_flagged, faces_removed, holes_patched, euler_number,
 * watertight, dist_threshold, n_vertices, n_faces.
 */
#include <stdlib.h>

#include "stages/glue/artifact.h"
#include "stages/core/spatial/kdtree.h"
#include "stages/core/mesh/mesh_topology.h"
#include "stages/core/shrinkwrap/punchout.h"
#include "stages/stages.h"

static geo_punchout_opts read_params(uf_stage_ctx *sc) {
    geo_punchout_opts p = geo_punchout_opts_default();
    p.q_thresh = uf_param_number(sc, "q_thresh");
    p.max_dist_cutoff = uf_param_number(sc, "max_dist_cutoff");
    p.sigma_dist_cutoff = uf_param_number(sc, "sigma_dist_cutoff");
    p.sigma_area_cutoff = uf_param_number(sc, "sigma_area_cutoff");
    p.dilate_voxels = (int)uf_param_int(sc, "dilate_voxels");
    p.erode_voxels = (int)uf_param_int(sc, "erode_voxels");
    p.minsize = (int)uf_param_int(sc, "minsize");
    p.maxsize = uf_param_is_null(sc, "maxsize") ? -1 : uf_param_int(sc, "maxsize");
    return p;
}

/* d[i] = the mean distance from wrap vertex i to its k nearest reference vertices */
static int nearest_distances(const geo_mesh *w, const geo_mesh *ref, int k, double *d, uf_error *err) {
    if (k > ref->nv)
        return UF_ERR(err, UF_EINVAL, NULL, "nearest_k (%d) is larger than mesh_ref's %d vertices; lower nearest_k",
                      k, ref->nv);
    geo_kdtree *t = geo_kdtree_new(ref->V, (size_t)ref->nv, err);
    if (!t) return err->code ? err->code : UF_ERR(err, UF_ENOMEM, NULL, "out of memory for the kd-tree");
    int rc = 0;
    if (k == 1) geo_kdtree_nearest(t, w->V, (size_t)w->nv, NULL, d);
    else rc = geo_kdtree_knn_mean(t, w->V, (size_t)w->nv, k, d, err);
    geo_kdtree_free(t);
    return rc;
}

int remove_nonshrinkwrap_triangles_run(uf_stage_ctx *sc, uf_error *err) {
    geo_mesh w, ref, out;
    geo_mesh_init(&w), geo_mesh_init(&ref), geo_mesh_init(&out);
    double *d = NULL;
    uint8_t *flag = NULL;
    int rc = uf_read_mesh_input(sc, "mesh_in", &w, err);
    if (!rc) rc = uf_read_mesh_input(sc, "mesh_ref", &ref, err);
    if (!rc && (w.nv == 0 || w.nf == 0))
        rc = UF_ERR(err, UF_EINVAL, NULL, "mesh_in is empty (%d vertices, %d faces)", w.nv, w.nf);
    if (!rc && ref.nv == 0) rc = UF_ERR(err, UF_EINVAL, NULL, "mesh_ref has no vertices");
    if (rc) goto done;
    d = malloc(sizeof *d * (size_t)w.nv);
    flag = malloc((size_t)w.nv);
    if (!d || !flag) {
        rc = UF_ERR(err, UF_ENOMEM, NULL, "out of memory for %d vertices", w.nv);
        goto done;
    }
    geo_punchout_opts p = read_params(sc);
    geo_punchout_stats st;
    geo_repair_stats rs;
    if ((rc = nearest_distances(&w, &ref, (int)uf_param_int(sc, "nearest_k"), d, err)) || (rc = geo_punchout_detect(&w, d, &p, flag, &st, err)) ||
        (rc = geo_punchout_repair(&w, flag, &out, &rs, err)))
        goto done;
    long long chi = 0;
    geo_edge_stats es;
    if ((rc = geo_euler_number(out.F, out.nf, out.nv, &chi, err)) ||
        (rc = geo_edge_stats_compute(out.F, out.nf, &es, err)) || (rc = uf_write_mesh_output(sc, "mesh", &out, err)))
        goto done;
    if (!es.watertight)
        uf_warn(sc, "the patched mesh is not watertight (trimesh's clean-up dropped degenerate fan triangles)");
    uf_metric_number(sc, "n_flagged", st.n_flagged);
    uf_metric_number(sc, "faces_removed", rs.faces_removed);
    uf_metric_number(sc, "holes_patched", rs.holes_patched);
    uf_metric_number(sc, "euler_number", (double)chi);
    uf_metric_bool(sc, "watertight", es.watertight);
    uf_metric_number(sc, "dist_threshold", st.dist_threshold);
    uf_metric_number(sc, "n_vertices", out.nv);
    uf_metric_number(sc, "n_faces", out.nf);
done:
    free(d), free(flag);
    geo_mesh_free(&w), geo_mesh_free(&ref), geo_mesh_free(&out);
    return rc;
}
