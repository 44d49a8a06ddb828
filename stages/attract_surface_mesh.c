/* stages/attract_surface_mesh.c: stage — a surface pulled onto a reference surface by the
 * shrinkwrap's active contour (meshtools.attract_surface_mesh): the second half of a
 * punch-out refinement round, after remove_nonshrinkwrap_triangles.
 *
 * The binary and the chamfer reference come from `mesh_ref`; `mesh_in` itself is propagated
 * (no alpha wrap, no initial subdivision; from the second epoch on it is remeshed and
 * subdivided to min_size).  The genus0_* parameters and tightest_genus0_initial are accepted
 * and unused, as in the reference (a warning when set).  make_manifold: a reference that is
 * not watertight is voxelised from a watertight version of it (stages/core/shrinkwrap/shrinkwrap.h).
 * Inputs: mesh_in, mesh_ref, and optionally `history`, the iterations record of the previous
 * round (or of shrinkwrap_genus0_basic): this round's entries are appended to it (round
 * number = the history's last round + 1), the concatenation the seed's loop intends (its
 * own appends whole lists to flat ones and then raises TypeError; docs/COMPATIBILITY.md,
 * "The punch-out loop works").  Outputs: `mesh` (last iterate), `mesh_ref` (the reference as given,
 * or its watertight version under make_manifold: the reference's second return value), `mesh_initial` (mesh_in), `iterations`.
 */
#include <stdlib.h>

#include "stages/glue/artifact.h"
#include "stages/glue/shrinkwrap.h"
#include "stages/stages.h"

int attract_surface_mesh_run(uf_stage_ctx *sc, uf_error *err) {
    geo_mesh in, ref;
    geo_mesh_init(&in), geo_mesh_init(&ref);
    geo_shrinkwrap_opts o;
    geo_shrinkwrap_result r;
    geo_shrinkwrap_result_init(&r);
    geo_record *hist = NULL, *rec = NULL;
    uf_sw_iters h;
    int round = 1;
    int rc = uf_read_mesh_input(sc, "mesh_in", &in, err);
    if (!rc) rc = uf_read_mesh_input(sc, "mesh_ref", &ref, err);
    if (!rc && uf_input_path(sc, "history")) {
        hist = uf_read_record_input(sc, "history", err);
        rc = hist ? uf_sw_iters_view(hist, &h, err) : (err->code ? err->code : UF_EINVAL);
        if (!rc && h.skipped)
            uf_warn(sc, "the history comes from a skipped shrinkwrap (its input was already genus 0)");
        if (!rc && h.n) round = (int)h.round[h.n - 1] + 1;
    }
    if (!rc) rc = uf_shrinkwrap_params(sc, 1, &o, err);
    if (!rc) rc = geo_attract_surface_mesh(&in, &ref, &o, &r, err);
    if (!rc) rc = uf_sw_record_from_result(&r, round, hist ? &h : NULL, &rec, err);
    if (!rc) rc = uf_write_mesh_output(sc, "mesh", &r.last, err);
    if (!rc) rc = uf_write_mesh_output(sc, "mesh_ref", r.made_watertight ? &r.watertight : &ref, err);
    if (!rc) rc = uf_write_mesh_output(sc, "mesh_initial", &in, err);
    if (!rc) rc = uf_write_record_output(sc, "iterations", rec, err);
    if (!rc) {
        uf_metric_number(sc, "round", round);
        uf_shrinkwrap_metrics(sc, &r, 1);
    }
    geo_record_free(rec), geo_record_free(hist);
    geo_shrinkwrap_result_free(&r);
    geo_mesh_free(&in), geo_mesh_free(&ref);
    return rc;
}
