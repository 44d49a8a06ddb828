/* stages/glue/topography_space_io.h: the topography space as the record the seed saves
 * (Step5_topography_space/topographic_volume_space.mat), read and written by the Step 5-7
 * stages.
 *
 * Fields, in this order: topographic_map (single, D×M×N×3: the (x,y,z) mesh-frame point of
 * every (d, u, v), the seed's topography_space.astype(np.float32)), uv_map (double, M×N×3, the
 * S_uv it was built from), N_inside, N_outside (int64 scalars), alpha_step (double).  MATLAB
 * dims as numpy's shape (savemat's layout).  In memory the space is C-order doubles, element
 * ((d·M + u)·N + v)·3 + c.
 */
#ifndef UF_STAGES_GLUE_TOPOGRAPHY_SPACE_IO_H
#define UF_STAGES_GLUE_TOPOGRAPHY_SPACE_IO_H

#include <stddef.h>

#include "engine/stage.h"

typedef struct uf_topo_space {
    double *T;          /* D×M×N×3, C order (owned) */
    size_t dims[3];     /* D, M, N */
    int N_in, N_out;
    double alpha_step;
} uf_topo_space;

void uf_topo_space_free(uf_topo_space *s);

/* Writes the record (T rounded to float32 as the seed saves it; S_uv M×N×3 C order). */
int uf_write_topo_space_output(uf_stage_ctx *sc, const char *port, const double *T, const size_t dims[3],
                               const double *S_uv, int N_in, int N_out, double alpha_step, uf_error *err);

/* Reads input `port` (a record with topographic_map, as above; N_inside, N_outside and
 * alpha_step may be missing: then 0, 0, NaN) into *s (caller frees). */
int uf_read_topo_space_input(uf_stage_ctx *sc, const char *port, uf_topo_space *s, uf_error *err);

/* The space's (D, M, N) of input `port` without reading its data. */
int uf_read_topo_space_dims(uf_stage_ctx *sc, const char *port, size_t dims[3], uf_error *err);

#endif
