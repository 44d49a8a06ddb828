/* stages/glue/binary_curvature_io.h: adapters shared by the two binary-curvature stages
 * (compute_mean_curvature_from_binary, mean_curvature_binary): the input volume as a 0/1
 * mask, and the optional volume outputs (H image, normals, signed distance). */
#ifndef UF_STAGES_GLUE_BINARY_CURVATURE_IO_H
#define UF_STAGES_GLUE_BINARY_CURVATURE_IO_H

#include "engine/stage.h"
#include "stages/core/volume/volume.h"

/* Reads input `port` as a mask: *mask (malloc'ed, caller frees) = (voxel > 0), dims filled.
 * Any dtype; NaN counts as 0 (numpy's NaN > 0 is False). */
int uf_read_mask_input(uf_stage_ctx *sc, const char *port, uint8_t **mask, size_t dims[3], uf_error *err);

/* The voxel size in µm per axis of input `port` when it carries one (read from its TIFF
 * tags, not its pixels): returns 1; 0 when uncalibrated or unreadable. */
int uf_input_spacing(uf_stage_ctx *sc, const char *port, double spacing[3]);

/* Writes a double volume (n0×n1×n2, borrowed) to output `port` as float64, calibrated with
 * spacing (µm per axis) when it is not NULL, else uncalibrated. */
int uf_write_f64_volume_output(uf_stage_ctx *sc, const char *port, const double *data, const size_t dims[3],
                               const double *spacing, uf_error *err);

/* Writes the normal field (3 components of N = n0·n1·n2, component c at normals + c·N) to
 * output `port` as a record with one field `normals` of shape (3, n0, n1, n2), as the
 * reference's array saved with scipy.io.savemat. */
int uf_write_normals_output(uf_stage_ctx *sc, const char *port, const double *normals, const size_t dims[3],
                            uf_error *err);

#endif
