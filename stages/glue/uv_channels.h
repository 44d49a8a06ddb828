/* stages/glue/uv_channels.h: the measurement channels of the uv_map_sphere_surface_
 * parameterization stage — surface_measurements_scalars and _labels pulled back through the
 * grid's match and written as the stage's uv_scalars, image and uv_labels outputs.
 *
 * Scalars: the named vertex scalars of the surface, in order, one channel each; the name
 * 'rgb' stands for the three channels of the vertex colours (as floats 0..255, the seed's
 * vertex_colors[:, :3]*1.).  Labels: vertex scalars whose values are integers, mapped by the
 * mode over the matched face (stages/core/sphere/uv_map.h).  Nothing is written for a null or empty
 * list.  The image is uint8(x) of the scalars, truncated towards zero as numpy does, clamped
 * to [0, 255] and NaN → 0, written only for 1, 3 or 4 channels.
 */
#ifndef UF_STAGES_GLUE_UV_CHANNELS_H
#define UF_STAGES_GLUE_UV_CHANNELS_H

#include <stdint.h>

#include "engine/stage.h"
#include "stages/core/mesh/mesh.h"

/* tri[M·W], bary[M·W×3] from the match on the sphere's faces F. */
int uv_map_write_channels(uf_stage_ctx *sc, const geo_mesh *surf, const int32_t *F, const int32_t *tri,
                          const double *bary, int M, int W, uf_error *err);

#endif
