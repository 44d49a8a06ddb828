/* stages/core/sphere/uniform_distortion_flow.h: u-Unwrap3D's uniform-distortion relaxation of a
 * sphere (meshtools.uniform_distortion_flow_relax_sphere, added in 2025 as the newer
 * alternative to area_distortion_flow_relax_sphere).
 *
 * The iteration of area_distortion_flow.h with the target "every face has the mean face
 * area": the reference fraction is the mean over faces of dblA_f/A of the input sphere,
 * which is exactly 2/m, so d_f = (A/m)/A_f.  No S_ref is needed; it approximates an
 * equiareal map when S_ref's triangles have near-uniform areas (an isotropic remesh).
 * Same options, outputs, stop rule and pick as geo_area_distortion_flow.
 */
#ifndef UF_STAGES_CORE_SPHERE_UNIFORM_DISTORTION_FLOW_H
#define UF_STAGES_CORE_SPHERE_UNIFORM_DISTORTION_FLOW_H

#include "stages/core/sphere/area_distortion_flow.h"

int geo_uniform_distortion_flow(const double *Vsphere, int nv, const int32_t *F, int nf,
                                const geo_adf_opts *o, geo_adf_result *out, uf_error *err);

#endif
