/* stages/glue/distortion_flow.h: the stage glue the two sphere relaxation stages
 * (area_distortion_flow_relax_sphere, uniform_distortion_flow_relax_sphere) share: their
 * common parameters, and their outputs — the picked sphere, the record, the plot and the
 * metrics/warnings.
 *
 * Outputs written (ports of both stages):
 *   mesh    the start sphere (faces, colours, scalars kept) with the vertices of the pick
 *   record  area_distortion_iter_curve (1×n), min_area_distort (1×1 int64, −1 when the
 *           curve never rose), area_distortion_at_min (1×m per-face distortion there),
 *           stop_reason (string), first_nonfinite_iteration (no wall times: the record's
 *           bytes are the same on every run; seconds_per_iteration is a metric)
 *   plot    log(curve) against the iteration with the pick dashed (the seed's figure)
 * Metrics: min_area_distort, distortion_at_min, distortion_first, iterations, found_minimum,
 * stop_reason, lu_solves, seconds_per_iteration.
 */
#ifndef UF_STAGES_GLUE_DISTORTION_FLOW_H
#define UF_STAGES_GLUE_DISTORTION_FLOW_H

#include "engine/stage.h"
#include "stages/core/sphere/area_distortion_flow.h"
#include "stages/core/mesh/mesh.h"

/* Reads the shared parameters into *o (hooks set to the stage's progress/cancel); the
 * schema has already checked every value, so this returns 0. */
int uf_distortion_flow_params(uf_stage_ctx *sc, geo_adf_opts *o, uf_error *err);

/* Writes mesh, record and plot and reports metrics and warnings for result r run from the
 * start sphere `start`. */
int uf_distortion_flow_outputs(uf_stage_ctx *sc, const geo_mesh *start, const geo_adf_result *r,
                               const geo_adf_opts *o, uf_error *err);

#endif
