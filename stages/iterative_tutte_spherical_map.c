/* stages/iterative_tutte_spherical_map.c: meshtools.iterative_tutte_spherical_map — the
 * seed's Step 2, the conformal sphere parameterisation of the genus-0 S_ref.
 *
 * The kernel is stages/core/sphere/tutte_sphere.h (radial projection about the area-weighted
 * centroid, then implicit graph-Laplacian steps with the robust lumped mass, reprojected
 * onto the sphere, until no face is inverted after min_iter).  The seed asserts that the
 * last inverted-face count is 0; this stage fails with the count and the parameters to
 * change when it is not.
 *
 * Outputs: `mesh`, the input (faces, colours, scalars kept) with the sphere's vertices
 * (the seed's conformal_sphere_param_Sref_<name>.obj); `record`: n_inverted_faces (1×K
 * int64, one per iteration), n_flips (1×K, intrinsic Delaunay flips of the mass, tufted
 * cover counts); no wall times, so its bytes are the same on every run.  Metrics: iterations, n_inverted_faces_last,
 * input_inverted, seconds_per_iteration.
 */
#include <stdlib.h>
#include <string.h>

#include "stages/glue/artifact.h"
#include "stages/glue/params.h"
#include "stages/core/sphere/tutte_sphere.h"
#include "stages/stages.h"


static int write_record(uf_stage_ctx *sc, const geo_tutte_result *r, uf_error *err) {
    size_t K = (size_t)r->n_iter, dims[2] = {1, K};
    int64_t *c = malloc(sizeof *c * (K ? K : 1));
    double *fl = malloc(sizeof *fl * (K ? K : 1));
    geo_record *rec = geo_record_new();
    int rc = c && fl && rec ? 0 : UF_ERR(err, UF_ENOMEM, NULL, "out of memory for the record");
    for (size_t k = 0; !rc && k < K; k++) c[k] = r->n_inverted[k], fl[k] = (double)r->n_flips[k];
    if (!rc) rc = geo_record_add(rec, "n_inverted_faces", GEO_CLASS_INT64, 2, dims, c, err);
    if (!rc) rc = geo_record_add_row(rec, "n_flips", fl, K, err);
    if (!rc) rc = uf_write_record_output(sc, "record", rec, err);
    free(c), free(fl);
    geo_record_free(rec);
    return rc;
}

int iterative_tutte_spherical_map_run(uf_stage_ctx *sc, uf_error *err) {
    /* ---- inputs ---- */
    geo_tutte_opts o = geo_tutte_opts_default();
    o.deltaL = uf_param_number(sc, "deltaL");
    o.min_iter = uf_param_count(sc, "min_iter", 100000); /* the schema bounds both to 1e5 */
    o.max_iter = uf_param_count(sc, "max_iter", 100000);
    o.mollify_factor = uf_param_number(sc, "mollify_factor");
    o.scale = uf_param_number(sc, "scale");
    o.progress = uf_progress_hook, o.cancelled = uf_cancelled_hook, o.user = sc;
    uf_progress_iterations(sc, o.max_iter, "Tutte"); /* the kernel reports (ii + 1) / max_iter */
    geo_mesh m;
    geo_mesh_init(&m);
    geo_tutte_result r;
    memset(&r, 0, sizeof r);
    int rc = uf_read_mesh_input(sc, "mesh", &m, err);
    /* ---- compute ---- */
    if (!rc) rc = geo_tutte_sphere(m.V, m.nv, m.F, m.nf, &o, &r, err);
    if (!rc && r.n_inverted[r.n_iter - 1] != 0)
        rc = UF_ERR(err, UF_ENUMERIC, NULL,
                    "%d face(s) are still inverted after %d iterations (the seed asserts 0): raise 'max_iter' (now %d) "
                    "or 'deltaL' (now %g) to smooth more, raise 'mollify_factor' (now %g) for near-degenerate "
                    "triangles, and check that the mesh is genus 0", r.n_inverted[r.n_iter - 1], r.n_iter, o.max_iter,
                    o.deltaL, o.mollify_factor);
    /* ---- outputs ---- */
    if (!rc) memcpy(m.V, r.U, sizeof(double) * 3 * (size_t)m.nv);
    if (!rc) rc = uf_write_mesh_output(sc, "mesh", &m, err);
    if (!rc) rc = write_record(sc, &r, err);
    if (!rc) {
        double t = 0;
        for (int k = 0; k < r.n_iter; k++) t += r.iter_seconds[k];
        uf_metric_number(sc, "iterations", r.n_iter);
        uf_metric_number(sc, "n_inverted_faces_last", r.n_inverted[r.n_iter - 1]);
        uf_metric_bool(sc, "input_inverted", r.input_inverted);
        uf_metric_number(sc, "seconds_per_iteration", t / r.n_iter);
    }
    geo_tutte_result_free(&r);
    geo_mesh_free(&m);
    return rc;
}
