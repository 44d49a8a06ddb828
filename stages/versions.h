/* stages/versions.h: the stages' libraries (SuiteSparse/CHOLMOD, CGAL, libtiff, matio, cairo)
 * as a uf_lib_versions table for the engine (engine/versions.h). */
#ifndef UF_STAGES_VERSIONS_H
#define UF_STAGES_VERSIONS_H

#include "engine/versions.h"

/* Fills out with the static const table; each entry asks its library at call time. */
void uf_stage_lib_versions(uf_lib_versions *out);

#endif
