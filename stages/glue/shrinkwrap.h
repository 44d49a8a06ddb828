/* stages/glue/shrinkwrap.h: the stage glue shared by shrinkwrap_genus0_basic,
 * attract_surface_mesh and select_genus0_reference — their common parameters, and the
 * `iterations` record that carries the seed's iter_stats from one stage to the next.
 *
 * The iterations record (MAT v5 fields, in this order; n = number of iterates):
 *   chamfer       1×n double   chamfer distance of each iterate to the reference (voxels)
 *   euler_number  1×n int64    Euler number of each iterate
 *   lr            1×n double   the step size the iterate was reached with (0 for a start mesh)
 *   round         1×n int64    0: shrinkwrap_genus0_basic; r ≥ 1: punch-out round r
 *   nv, nf        1×n int64    vertex and face count of each stored mesh (0: not kept)
 *   V             (Σnv)×3 double, the iterates' vertices one after the other
 *   F             (Σnf)×3 int32, their faces, 0-based within each iterate
 *   skipped       logical      1 when the shrinkwrap was skipped (input already Euler 2);
 *                              then the one entry is the input, chamfer 0
 * plus, from the latest call, alpha_lo, alpha_hi, alpha_used, n_wraps, genus0_reached.
 * The seed's three lists are (chamfer, euler_number, the meshes); punch-out rounds append
 * their 11 entries to the history they are given, the concatenation the seed intends.
 */
#ifndef UF_STAGES_GLUE_SHRINKWRAP_H
#define UF_STAGES_GLUE_SHRINKWRAP_H

#include <stdint.h>

#include "engine/stage.h"
#include "stages/core/mesh/mesh.h"
#include "stages/core/io/record.h"
#include "stages/core/shrinkwrap/shrinkwrap.h"

/* Reads the parameters shrinkwrap_genus0_basic (attract = 0) or attract_surface_mesh
 * (attract = 1) declare into *o, with the stage's progress/cancel hooks.  UF_EINVAL for a
 * combination the kernel does not support, with the parameter named. */
int uf_shrinkwrap_params(uf_stage_ctx *sc, int attract, geo_shrinkwrap_opts *o, uf_error *err);

/* A view into an iterations record (borrowed from the record; valid while it lives). */
typedef struct uf_sw_iters {
    size_t n;
    const double *chamfer, *lr;
    const int64_t *euler, *round, *nv, *nf;
    const double *V;  /* column-major (Σnv)×3 */
    const int32_t *F; /* column-major (Σnf)×3 */
    size_t sum_nv, sum_nf;
    int skipped;
} uf_sw_iters;

/* Checks the fields' classes and sizes; UF_EINVAL naming the first bad field. */
int uf_sw_iters_view(const geo_record *r, uf_sw_iters *it, uf_error *err);
/* Copies iterate k into *out (freed first); UF_EINVAL when it was not kept. */
int uf_sw_iters_mesh(const uf_sw_iters *it, size_t k, geo_mesh *out, uf_error *err);

/* The record of result r (meshes as kept by the kernel) appended to `history` (may be
 * NULL) under round number `round`.  Caller frees *out. */
int uf_sw_record_from_result(const geo_shrinkwrap_result *r, int round, const uf_sw_iters *history,
                             geo_record **out, uf_error *err);
/* The one-entry record of a skipped shrinkwrap: the input mesh, chamfer 0. */
int uf_sw_record_skipped(const geo_mesh *in, long long euler, geo_record **out, uf_error *err);

/* Reports the result's metrics (alpha search, chamfers, timings) and warnings. */
void uf_shrinkwrap_metrics(uf_stage_ctx *sc, const geo_shrinkwrap_result *r, int attract);

#endif
