/* stages/core/io/ply_header.h: the PLY header as elements and typed properties
 * (internal to uf_io; used by mesh_ply.c).
 *
 *   ply
 *   format ascii|binary_little_endian|binary_big_endian 1.0
 *   comment … / obj_info …
 *   element <name> <count>
 *   property <type> <name>  |  property list <count type> <item type> <name>
 *   end_header
 * Types: char/int8 uchar/uint8 short/int16 ushort/uint16 int/int32 uint/uint32
 * float/float32 double/float64.  The parser checks every element count against the bytes
 * after the header (binary: count × the row's minimum size; ascii: 2 bytes a value), and
 * the vertex and face counts against GEO_MESH_MAX_ELEMS, so nothing downstream allocates
 * for a count the file cannot hold.
 */
#ifndef UF_STAGES_CORE_IO_PLY_HEADER_H
#define UF_STAGES_CORE_IO_PLY_HEADER_H

#include <stddef.h>

#include "base/error.h"

enum { PLY_ASCII = 0, PLY_LE = 1, PLY_BE = 2 };
enum { PLY_I8 = 1, PLY_U8, PLY_I16, PLY_U16, PLY_I32, PLY_U32, PLY_F32, PLY_F64 };

#define PLY_MAX_ELEMS 64
#define PLY_MAX_PROPS 256

typedef struct ply_prop {
    char name[64];
    int type;        /* scalar type, or the item type of a list */
    int count_type;  /* lists only */
    int is_list;
} ply_prop;

typedef struct ply_elem {
    char name[64];
    long long count;
    ply_prop *props; /* owned */
    int nprops;
} ply_elem;

typedef struct ply_header {
    const char *name;  /* file name (borrowed) */
    int format;        /* PLY_ASCII, PLY_LE, PLY_BE */
    ply_elem *elems;   /* owned */
    int nelems;
    size_t body;       /* byte offset of the data after end_header's newline */
    int body_line;     /* line number of the first data line (ascii) */
    int vertex_line, face_line; /* header lines of "element vertex" / "element face" */
} ply_header;

/* Parses the header of buf[0..len) into h (free with ply_header_free, also on failure). */
int ply_header_parse(const char *buf, size_t len, const char *name, ply_header *h, uf_error *err);
void ply_header_free(ply_header *h);
/* Bytes of one value of a type (1, 2, 4 or 8). */
size_t ply_type_size(int type);

#endif
