/* stages/glue/artifact.h: reading and writing artifacts in their canonical bytes, and
 * converting them to the formats publish writes.  The bridge between a stage (which works
 * on geo_mesh / geo_volume / geo_record) and the engine (which moves files by hash).
 *
 * Canonical bytes are deterministic: the same value gives the same file, whatever the
 * machine, locale or time.  mesh → PLY binary little-endian; volume → TIFF (pages along
 * the first index; C > 1 components per voxel as ImageJ channels); record → MAT v5 with a fixed header text.
 */
#ifndef UF_STAGES_GLUE_ARTIFACT_H
#define UF_STAGES_GLUE_ARTIFACT_H

#include "engine/registry.h"
#include "engine/stage.h"
#include "stages/core/mesh/mesh.h"
#include "stages/core/io/record.h"
#include "stages/core/volume/volume.h"

/* Stage-side helpers: read input `port` / write output `port` of the running stage.
 * On read, out is filled (caller frees); a missing optional input is UF_EINVAL.
 * uf_read_volume_input reads one value per voxel: a volume of C > 1 components (the
 * topography space) is UF_EINVAL naming the port; uf_read_volume_input_any takes any C. */
int uf_read_mesh_input(uf_stage_ctx *sc, const char *port, geo_mesh *out, uf_error *err);
int uf_write_mesh_output(uf_stage_ctx *sc, const char *port, const geo_mesh *m, uf_error *err);
int uf_read_volume_input(uf_stage_ctx *sc, const char *port, geo_volume *out, uf_error *err);
int uf_read_volume_input_any(uf_stage_ctx *sc, const char *port, geo_volume *out, uf_error *err);
int uf_write_volume_output(uf_stage_ctx *sc, const char *port, const geo_volume *v, uf_error *err);
geo_record *uf_read_record_input(uf_stage_ctx *sc, const char *port, uf_error *err);
int uf_write_record_output(uf_stage_ctx *sc, const char *port, const geo_record *r, uf_error *err);

/* Publish converters (uf_format.convert) from the canonical file `src` to `dst` in the
 * format of extension `ext`: mesh → obj/off (stages/glue/artifact_mesh.c); volume → tif
 * written per publish options; record → json (stages/glue/artifact_record.c). */
int uf_convert_mesh(const char *src, const char *dst, const char *ext, uf_error *err);
int uf_convert_volume(const char *src, const char *dst, const char *ext, uf_error *err);
int uf_convert_record(const char *src, const char *dst, const char *ext, uf_error *err);
/* plot → png (a re-render of the SVG's drawing, stages/core/plot/curve_plot.h). */
int uf_convert_plot(const char *src, const char *dst, const char *ext, uf_error *err);
/* A volume's dtype and shape from its TIFF's tags, without the pixels, for `unwrapflow show`:
 * "uint8 30x30x30", "float32 41x257x513x3" (C > 1 values per voxel), "float64 257x513x3
 * channels" (a channels-last image); ", calibrated" when it knows its voxel size. */
int uf_describe_volume(const char *path, char *out, size_t n, uf_error *err);

/* image → png (stages/glue/artifact_image.c; .tif/.tiff are copies).  An image is a uint8
 * geo_volume of dims (rows, columns, channels), channels 1, 3 or 4, stored as an 8-bit TIFF
 * with interleaved samples (what skimage.io.imsave writes for an (H, W, C) uint8 array).
 * uf_write_image_output writes output `port` of the running stage; geo_image_write_tiff /
 * geo_image_read_tiff are the canonical file itself (read: out freed first, caller frees). */
int uf_convert_image(const char *src, const char *dst, const char *ext, uf_error *err);
int uf_write_image_output(uf_stage_ctx *sc, const char *port, const geo_volume *img, uf_error *err);
int geo_image_write_tiff(const char *path, const geo_volume *img, uf_error *err);
int geo_image_read_tiff(const char *path, geo_volume *out, uf_error *err);

/* The formats table for the registry: mesh, volume, record, image, plot (n in *n). */
const uf_format *uf_artifact_formats(size_t *n);

#endif
