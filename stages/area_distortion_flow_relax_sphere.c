/* stages/area_distortion_flow_relax_sphere.c: meshtools.area_distortion_flow_relax_sphere
 * and the seed's min_area_distort pick — Step 3, the equiareal sphere parameterisation.
 *
 * The kernel is stages/core/sphere/area_distortion_flow.h: the sphere's per-face area distortion
 * relative to S_ref is relaxed by advection and implicit cotangent smoothing; the run
 * stops at the first rise of the mean distortion (the seed's pick; the same iteration and
 * vertices as the seed's 500-iteration run), or at max_iter, or where the reference would
 * start carrying NaN.  Outputs and metrics: stages/glue/distortion_flow.h (the
 * seed's equiareal_sphere_param_Sref_<name>.obj and area-distortion figure).
 */
#include <string.h>

#include "stages/glue/artifact.h"
#include "stages/glue/distortion_flow.h"
#include "stages/stages.h"

int area_distortion_flow_relax_sphere_run(uf_stage_ctx *sc, uf_error *err) {
    /* ---- inputs ---- */
    geo_adf_opts o;
    geo_mesh s, ref;
    geo_mesh_init(&s), geo_mesh_init(&ref);
    geo_adf_result r;
    memset(&r, 0, sizeof r);
    int rc = uf_distortion_flow_params(sc, &o, err);
    if (!rc) rc = uf_read_mesh_input(sc, "mesh", &s, err);
    if (!rc) rc = uf_read_mesh_input(sc, "mesh_orig", &ref, err);
    if (!rc && (ref.nv != s.nv || ref.nf != s.nf || memcmp(ref.F, s.F, sizeof(int32_t) * 3 * (size_t)s.nf)))
        rc = UF_ERR(err, UF_EINVAL, NULL, "'mesh' (%d vertices, %d faces) and 'mesh_orig' (%d, %d) must have the same "
                    "faces and vertex order", s.nv, s.nf, ref.nv, ref.nf);
    /* ---- compute ---- */
    if (!rc) rc = geo_area_distortion_flow(s.V, ref.V, s.nv, s.F, s.nf, &o, &r, err);
    /* ---- outputs ---- */
    if (!rc) rc = uf_distortion_flow_outputs(sc, &s, &r, &o, err);
    geo_adf_result_free(&r);
    geo_mesh_free(&s), geo_mesh_free(&ref);
    return rc;
}
