/* stages/glue/topography_space_io.h: the topography space as a volume artifact, read and
 * written by the Step 5-7 stages.
 *
 * The artifact is a float32 volume of dims (D, M, N) with 3 components per voxel: the (x, y, z)
 * mesh-frame point of every (d, u, v), the seed's topography_space.astype(np.float32) — numpy's
 * (D, M, N, 3) array (stages/core/volume/volume.h; its TIFF is an ImageJ hyperstack of D
 * slices of 3 channels).  N_inside, N_outside and alpha_step travel beside it as a record
 * (build_topography_space_from_Suv's `record`); the seed's topographic_volume_space.mat is a
 * savemat of the two and S_uv (workflows/bleb_cell.yaml).  In memory the space is C-order
 * doubles, element ((d·M + u)·N + v)·3 + c.
 */
#ifndef UF_STAGES_GLUE_TOPOGRAPHY_SPACE_IO_H
#define UF_STAGES_GLUE_TOPOGRAPHY_SPACE_IO_H

#include <stddef.h>

#include "engine/stage.h"

typedef struct uf_topo_space {
    double *T;      /* D×M×N×3, C order (owned) */
    size_t dims[3]; /* D, M, N */
} uf_topo_space;

void uf_topo_space_free(uf_topo_space *s);

/* Writes output `port`: T (D×M×N×3 C-order doubles, dims = D, M, N) rounded to float32, as
 * the seed saves it. */
int uf_write_topo_space_output(uf_stage_ctx *sc, const char *port, const double *T, const size_t dims[3],
                               uf_error *err);

/* Writes output `port`, the record N_inside, N_outside (int64 scalars), alpha_step (double):
 * the seed's names and classes in its topographic_volume_space.mat. */
int uf_write_topo_params_output(uf_stage_ctx *sc, const char *port, int N_in, int N_out, double alpha_step,
                                uf_error *err);

/* Reads input `port` (a volume of 3 float32 or float64 components per voxel) into *s (caller
 * frees); anything else is UF_EINVAL naming the port. */
int uf_read_topo_space_input(uf_stage_ctx *sc, const char *port, uf_topo_space *s, uf_error *err);

/* The space's (D, M, N) of input `port` without reading its data (checked as above). */
int uf_read_topo_space_dims(uf_stage_ctx *sc, const char *port, size_t dims[3], uf_error *err);

#endif
