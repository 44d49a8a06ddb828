/* stages/shrinkwrap_genus0_basic.c: stage — a genus-0 surface shrink-wrapped onto a surface
 * with handles (meshtools.shrinkwrap_genus0_basic).
 *
 * The seed first checks the Euler number of cMCF_mesh_S and only shrinkwraps when it is not
 * 2; with skip_if_genus0 (default on) this stage does that check itself: a genus-0 input
 * passes through — only `iterations` is written (skipped = 1, the input as its one entry),
 * and the three mesh outputs are absent, as the seed exports nothing in that branch.
 * Otherwise (stages/core/shrinkwrap/shrinkwrap.h): voxelize, pad, the alpha-wrap genus-0 start mesh
 * (bisection on alpha), the attraction field, subdivision to min_size, the active-contour
 * epochs with remeshing in between, chamfer distances and the lr schedule.
 * Outputs: `mesh` (the last iterate: shrinkwrap_<name>_cMCF-Sref.obj and
 * shrinkwrap_final-iter_<name>_cMCF-Sref.obj in the seed), `watertight_in` (the input:
 * input_Sref_to_shrinkwrapping_<name>.obj), `genus0` (the alpha wrap before subdivision:
 * initial_genus0_shrinkwrap_Sref_<name>.obj), `iterations` (the seed's iter_stats, see
 * stages/glue/shrinkwrap.h).  With make_manifold, an input that is not watertight is
 * voxelised through a watertight version of it (`watertight_in` is then that version).  Unlike
 * the reference, a failed genus-0 search is a warning, not silence (docs/COMPATIBILITY.md).
 */
#include <stdlib.h>

#include "stages/glue/artifact.h"
#include "stages/core/mesh/mesh_topology.h"
#include "stages/glue/shrinkwrap.h"
#include "stages/stages.h"

int shrinkwrap_genus0_basic_run(uf_stage_ctx *sc, uf_error *err) {
    geo_mesh in;
    geo_mesh_init(&in);
    int rc = uf_read_mesh_input(sc, "mesh", &in, err);
    if (rc) return rc;
    geo_shrinkwrap_opts o; /* first: its checks and its warnings of unused parameters hold for a skip too */
    long long chi = 0;
    rc = uf_shrinkwrap_params(sc, 0, &o, err);
    if (!rc) rc = geo_euler_number(in.F, in.nf, in.nv, &chi, err);
    geo_record *rec = NULL;
    if (!rc) uf_metric_number(sc, "euler_number_in", (double)chi);
    if (!rc && chi == 2 && uf_param_bool(sc, "skip_if_genus0")) {
        uf_metric_bool(sc, "skipped", 1);
        rc = uf_sw_record_skipped(&in, chi, &rec, err);
        if (!rc) rc = uf_write_record_output(sc, "iterations", rec, err);
        geo_record_free(rec);
        geo_mesh_free(&in);
        return rc;
    }
    geo_shrinkwrap_result r;
    geo_shrinkwrap_result_init(&r);
    if (!rc) rc = geo_shrinkwrap_genus0_basic(&in, &o, &r, err);
    if (!rc) rc = uf_sw_record_from_result(&r, 0, NULL, &rec, err);
    if (!rc) rc = uf_write_mesh_output(sc, "mesh", &r.last, err);
    /* the input as given, or its watertight version under make_manifold */
    if (!rc) rc = uf_write_mesh_output(sc, "watertight_in", r.made_watertight ? &r.watertight : &in, err);
    if (!rc) rc = uf_write_mesh_output(sc, "genus0", &r.genus0, err);
    if (!rc) rc = uf_write_record_output(sc, "iterations", rec, err);
    if (!rc) {
        uf_metric_bool(sc, "skipped", 0);
        uf_shrinkwrap_metrics(sc, &r, 0);
    }
    geo_record_free(rec);
    geo_shrinkwrap_result_free(&r);
    geo_mesh_free(&in);
    return rc;
}
