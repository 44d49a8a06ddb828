/* stages/core/io/mesh_io.h: mesh file formats — OBJ, OFF, PLY (ascii, binary either endianness).
 *
 * Readers never trust a header: counts are checked against the file size before any
 * allocation, every index is range-checked, coordinates must be finite, faces need at
 * least 3 corners, and every error names the file and line (ascii) or byte offset (binary
 * PLY, in the message; line 0).  Polygons are fan-triangulated as trimesh does (quad
 * (a,b,c,d) → (a,b,c), (c,d,a); k ≥ 5 → (p0,p1,p2), (p0,p2,p3), …).  A file with no faces
 * gives a mesh with nf = 0 (OBJ: and no vertices, as only referenced vertices are kept).
 * Colours read as numbers become uint8 as trimesh's to_rgba does: fractions (all values
 * ≤ 1 + 1e-8) → round(255·c), otherwise integers 0..255; alpha 255 when absent.
 * Numbers are read and written in the "C" numeric locale (the library never sets one).
 *
 * The canonical artifact form is PLY binary little-endian (geo_mesh_write_ply):
 *     ply / format binary_little_endian 1.0 / element vertex N /
 *     property double x, y, z / [property uchar red, green, blue, alpha] /
 *     [property double <scalar name>]… / element face M /
 *     property list uchar int vertex_indices / end_header
 * a fixed header with no comments; the same mesh always gives the same bytes.
 *
 * All readers fill `out` (freed first; caller frees with geo_mesh_free) and leave it empty
 * on failure.  `name` (parse functions) is the file name quoted in errors (borrowed).
 */
#ifndef UF_STAGES_CORE_IO_MESH_IO_H
#define UF_STAGES_CORE_IO_MESH_IO_H

#include <stddef.h>

#include "stages/core/mesh/mesh.h"

/* Reads any supported format, chosen by extension (.obj .off .ply, case-insensitive). */
int geo_mesh_read(const char *path, geo_mesh *out, uf_error *err);
int geo_mesh_read_obj(const char *path, geo_mesh *out, uf_error *err);
int geo_mesh_read_off(const char *path, geo_mesh *out, uf_error *err);
/* PLY: also reads every vertex property other than x y z and colours as a named scalar
 * (when its name is an identifier), so the canonical file round-trips. */
int geo_mesh_read_ply(const char *path, geo_mesh *out, uf_error *err);

/* The same parsers on a buffer buf[0..len) (need not be NUL-terminated; never read past). */
int geo_mesh_parse_obj(const char *buf, size_t len, const char *name, geo_mesh *out, uf_error *err);
int geo_mesh_parse_off(const char *buf, size_t len, const char *name, geo_mesh *out, uf_error *err);
int geo_mesh_parse_ply(const char *buf, size_t len, const char *name, geo_mesh *out, uf_error *err);

/* Canonical PLY binary little-endian, with colours and scalars when the mesh has them.
 * Fails (UF_EINVAL) on a mesh that does not pass geo_mesh_check. */
int geo_mesh_write_ply(const char *path, const geo_mesh *m, uf_error *err);
/* trimesh's export_obj style: "# https://github.com/mikedh/trimesh", then "v x y z" with
 * %.8f, plus " r g b" as %.8f of c/255 when the mesh has colours, then "f a b c" 1-based,
 * then an empty line (the text ends "\n\n").  Scalars are not written. */
int geo_mesh_write_obj(const char *path, const geo_mesh *m, uf_error *err);
/* "OFF" (or "COFF" with "x y z r g b a", colours as integers), %.17g coordinates, faces
 * "3 a b c" 0-based.  Scalars are not written. */
int geo_mesh_write_off(const char *path, const geo_mesh *m, uf_error *err);

#endif
