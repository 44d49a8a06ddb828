/* stages/select_genus0_reference.c: the seed's glue after the shrinkwrap — pick the genus-0
 * reference S_ref among the shrinkwrap iterates and remesh it isotropically (what the seed's
 * Step 1b does after the shrinkwrap and the punch-out rounds).
 *
 * The seed takes all_meshes_iter[argmin(chamfer)] (first minimum) over the basic shrinkwrap
 * and every punch-out round, without checking its topology, then
 * incremental_isotropic_remesh(final_mesh).  Here the pick is the iterate with the smallest
 * chamfer distance among those that are closed, consistently oriented and have Euler number
 * 2; when the seed's own pick is not, the stage warns and says which iterate it took instead,
 * and when none is genus 0 it fails saying what to change (docs/COMPATIBILITY.md).  The
 * remesh is CGAL isotropic remeshing at target_edge_length (null: the mean edge length) with
 * n_iters iterations; `remesh: false` keeps the iterate as it is.  When the shrinkwrap was
 * skipped (its input was already genus 0) the input passes through unchanged and unremeshed,
 * as the seed's `if` does.
 * Output `mesh` (final_shrinkwrap_<name>_cMCF_Sref.obj).  Metrics: picked_iterate,
 * picked_round, chamfer, seed_iterate, fallback, euler_number, n_vertices, skipped.
 */
#include <stdlib.h>

#include "stages/cgal/cgal_shim.h"
#include "stages/glue/artifact.h"
#include "stages/core/mesh/mesh_topology.h"
#include "stages/glue/shrinkwrap.h"
#include "stages/core/remesh/surface_remesh.h"
#include "stages/stages.h"

/* 1 when iterate k is a closed, consistently oriented genus-0 surface. */
static int is_genus0(const uf_sw_iters *it, size_t k, uf_error *err) {
    if (it->euler[k] != 2 || it->nv[k] == 0) return 0;
    geo_mesh m;
    geo_mesh_init(&m);
    geo_edge_stats s;
    int ok = uf_sw_iters_mesh(it, k, &m, err) == 0 && geo_edge_stats_compute(m.F, m.nf, &s, err) == 0 &&
             s.watertight && s.winding_consistent;
    geo_mesh_free(&m);
    return ok;
}

static int pick(uf_stage_ctx *sc, const uf_sw_iters *it, size_t *out, uf_error *err) {
    size_t seed = 0;
    for (size_t k = 1; k < it->n; k++)
        if (it->chamfer[k] < it->chamfer[seed]) seed = k;
    if (is_genus0(it, seed, err)) {
        *out = seed;
        uf_metric_bool(sc, "fallback", 0);
        uf_metric_number(sc, "seed_iterate", (double)seed);
        return 0;
    }
    size_t best = it->n;
    for (size_t k = 0; k < it->n; k++)
        if ((best == it->n || it->chamfer[k] < it->chamfer[best]) && is_genus0(it, k, err)) best = k;
    if (best == it->n)
        return UF_ERR(err, UF_EINVAL, NULL,
                      "none of the %zu shrinkwrap iterates is a closed genus-0 surface (the best, iterate %zu, has Euler "
                      "number %lld): the alpha wrap did not reach genus 0; raise genus0_alpha_frac or "
                      "voxelize_dilate_ksize of shrinkwrap_genus0_basic",
                      it->n, seed, (long long)it->euler[seed]);
    uf_warn(sc, "the seed's pick, iterate %zu (chamfer %.6g), has Euler number %lld; taking iterate %zu (chamfer %.6g), "
                "the closest genus-0 one", seed, it->chamfer[seed], (long long)it->euler[seed], best, it->chamfer[best]);
    uf_metric_bool(sc, "fallback", 1);
    uf_metric_number(sc, "seed_iterate", (double)seed);
    *out = best;
    return 0;
}

int select_genus0_reference_run(uf_stage_ctx *sc, uf_error *err) {
    geo_record *rec = uf_read_record_input(sc, "iterations", err);
    if (!rec) return err->code ? err->code : UF_EINVAL;
    uf_sw_iters it;
    size_t k = 0;
    geo_mesh m, out;
    geo_mesh_init(&m), geo_mesh_init(&out);
    int rc = uf_sw_iters_view(rec, &it, err);
    if (!rc && it.n == 0) rc = UF_ERR(err, UF_EINVAL, NULL, "the iterations record is empty");
    if (!rc && it.skipped) {
        uf_metric_bool(sc, "skipped", 1);
        rc = uf_sw_iters_mesh(&it, 0, &m, err);
        if (!rc) rc = uf_write_mesh_output(sc, "mesh", &m, err);
        if (!rc) uf_metric_number(sc, "n_vertices", m.nv);
        geo_mesh_free(&m);
        geo_record_free(rec);
        return rc;
    }
    if (!rc) rc = pick(sc, &it, &k, err);
    if (!rc) rc = uf_sw_iters_mesh(&it, k, &m, err);
    const geo_mesh *res = &m;
    if (!rc && uf_param_bool(sc, "remesh")) {
        double L = uf_param_is_null(sc, "target_edge_length") ? geo_avg_edge_length(m.V, m.F, m.nf)
                                                              : uf_param_number(sc, "target_edge_length");
        rc = geo_cgal_isotropic_remesh(m.V, m.nv, m.F, m.nf, L, (int)uf_param_int(sc, "n_iters"), &out.V, &out.nv,
                                       &out.F, &out.nf, err);
        res = &out;
        if (!rc) uf_metric_number(sc, "target_edge_length", L);
    }
    long long chi = 0;
    if (!rc) rc = geo_euler_number(res->F, res->nf, res->nv, &chi, err);
    if (!rc && chi != 2)
        rc = UF_ERR(err, UF_ENUMERIC, NULL, "the isotropic remesh of iterate %zu changed its Euler number to %lld; "
                                            "use remesh: false or a smaller target_edge_length", k, chi);
    if (!rc) rc = uf_write_mesh_output(sc, "mesh", res, err);
    if (!rc) {
        uf_metric_bool(sc, "skipped", 0);
        uf_metric_number(sc, "picked_iterate", (double)k);
        uf_metric_number(sc, "picked_round", (double)it.round[k]);
        uf_metric_number(sc, "chamfer", it.chamfer[k]);
        uf_metric_number(sc, "euler_number", (double)chi);
        uf_metric_number(sc, "n_vertices", res->nv);
    }
    geo_mesh_free(&m), geo_mesh_free(&out);
    geo_record_free(rec);
    return rc;
}
