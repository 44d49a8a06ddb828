/* stages/glue/params.h: reading stage parameters into the plain types the kernels take.
 *
 * The schema has already checked every value against its type and range (engine/schema.h)
 * when a stage runs; what is left is the conversion.  A count is an integer parameter the
 * kernel takes as an int: uf_param_count clamps it to [0, max] so that a value the schema
 * does not bound above cannot overflow the int.  Where the schema's own range lies inside
 * [0, max] the clamp never acts.
 */
#ifndef UF_STAGES_GLUE_PARAMS_H
#define UF_STAGES_GLUE_PARAMS_H

#include "engine/stage.h"

/* The integer parameter `name` clamped to [0, max] (max ≥ 0). */
int uf_param_count(const uf_stage_ctx *sc, const char *name, int max);

/* A parameter the reference accepts and never reads (or reads only for display): accepted,
 * unused; warns in one line when the workflow sets it to other than `default_json`, the
 * schema's default. */
void uf_param_unused(uf_stage_ctx *sc, const char *name, const char *default_json);

/* A voxel size parameter: one number (isotropic) or [z, y, x] µm, or null.  Returns 1 and
 * fills zyx when given (a number repeated three times), 0 when null.  The schema checked
 * the values positive. */
int uf_param_voxel_size(const uf_stage_ctx *sc, const char *name, double zyx[3]);

#endif
