/* stages/core/mesh/mesh.h: a triangle mesh as plain arrays.
 *
 *   V       nv×3 double, row-major, vertex positions in mesh axis order (x0, x1, x2)
 *   F       nf×3 int32, row-major, 0-based vertex indices; a face's normal follows the
 *           right-hand rule on (v1−v0)×(v2−v0); outward for a positive signed volume
 *   rgba    nv×4 uint8 vertex colours, or NULL
 *   scalars n_scalars named per-vertex double arrays of length nv (e.g. "H")
 *
 * A geo_mesh owns all its arrays.  Init with geo_mesh_init (all zero), free with
 * geo_mesh_free (accepts NULL; leaves the struct re-initialised).
 */
#ifndef UF_STAGES_CORE_MESH_MESH_H
#define UF_STAGES_CORE_MESH_MESH_H

#include <stddef.h>
#include <stdint.h>

#include "base/error.h"

/* Largest vertex or face count a mesh may have (indices are int32). */
#define GEO_MESH_MAX_ELEMS 0x3fffffff

typedef struct geo_mesh {
    double *V;
    int32_t *F;
    int nv, nf;
    uint8_t *rgba;          /* nv×4 or NULL */
    int n_scalars;
    char **scalar_names;    /* n_scalars owned strings */
    double **scalars;       /* n_scalars owned arrays of nv */
} geo_mesh;

void geo_mesh_init(geo_mesh *m);
void geo_mesh_free(geo_mesh *m);
/* Allocates V (nv×3) and F (nf×3), zeroed, after freeing what m held; checks sizes. */
int geo_mesh_alloc(geo_mesh *m, int nv, int nf, uf_error *err);
/* Deep copy of src into dst (dst is freed first). */
int geo_mesh_copy(geo_mesh *dst, const geo_mesh *src, uf_error *err);
/* Adds (or replaces) a named per-vertex scalar array, copying `values` (nv).  The name must
 * be an identifier (a letter or '_', then letters, digits, '_'; ≤ 64 bytes) so that it can
 * be a PLY property name; UF_EINVAL otherwise. */
int geo_mesh_set_scalar(geo_mesh *m, const char *name, const double *values, uf_error *err);
/* Returns the named scalar array or NULL (borrowed). */
const double *geo_mesh_scalar(const geo_mesh *m, const char *name);
/* Checks the invariants: finite coordinates, indices in range, counts within limits. */
int geo_mesh_check(const geo_mesh *m, uf_error *err);

#endif
