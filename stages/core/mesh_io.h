/* stages/core/mesh_io.h: mesh file formats — OBJ, OFF, PLY (ascii, binary either endianness).
 *
 * Readers never trust a header: counts are checked against the file size before any
 * allocation, every index is range-checked, coordinates must be finite, and every error
 * names the file and line (or byte offset for binary PLY).
 * The canonical artifact form is PLY binary little-endian (geo_mesh_write_ply): vertices
 * as double x y z, optional uchar red green blue alpha, optional double scalars, faces
 * as "list uchar int vertex_indices"; a fixed header with no comments.
 */
#ifndef UF_CORE_MESH_IO_H
#define UF_CORE_MESH_IO_H

#include "stages/core/mesh.h"

/* Reads any supported format, chosen by extension (.obj .off .ply, case-insensitive). */
int geo_mesh_read(const char *path, geo_mesh *out, uf_error *err);
int geo_mesh_read_ply(const char *path, geo_mesh *out, uf_error *err);
/* Canonical PLY binary little-endian, with colours and scalars when the mesh has them. */
int geo_mesh_write_ply(const char *path, const geo_mesh *m, uf_error *err);
/* trimesh's export_obj style: header line, "v x y z r g b" (%.8f, colours as 0..255 ints
 * when present), "f a b c" 1-based; see docs/COMPATIBILITY.md. */
int geo_mesh_write_obj(const char *path, const geo_mesh *m, uf_error *err);
int geo_mesh_write_off(const char *path, const geo_mesh *m, uf_error *err);

#endif
