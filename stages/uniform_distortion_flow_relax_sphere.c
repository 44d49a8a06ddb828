/* stages/uniform_distortion_flow_relax_sphere.c: meshtools.uniform_distortion_flow_relax_sphere
 * (u-Unwrap3D, 2025) — relax a sphere towards uniform triangle areas, the alternative to
 * the area-distortion flow that needs no reference surface.
 *
 * The kernel is stages/core/sphere/uniform_distortion_flow.h (the area flow's iteration with the
 * mean face area as every face's target); stop rule, pick, outputs and metrics as
 * area_distortion_flow_relax_sphere (stages/glue/distortion_flow.h).
 */
#include <string.h>

#include "stages/glue/artifact.h"
#include "stages/glue/distortion_flow.h"
#include "stages/core/sphere/uniform_distortion_flow.h"
#include "stages/stages.h"

int uniform_distortion_flow_relax_sphere_run(uf_stage_ctx *sc, uf_error *err) {
    geo_adf_opts o;
    geo_mesh s;
    geo_mesh_init(&s);
    geo_adf_result r;
    memset(&r, 0, sizeof r);
    int rc = uf_distortion_flow_params(sc, &o, err);
    if (!rc) rc = uf_read_mesh_input(sc, "mesh", &s, err);
    if (!rc) rc = geo_uniform_distortion_flow(s.V, s.nv, s.F, s.nf, &o, &r, err);
    if (!rc) rc = uf_distortion_flow_outputs(sc, &s, &r, &o, err);
    geo_adf_result_free(&r);
    geo_mesh_free(&s);
    return rc;
}
