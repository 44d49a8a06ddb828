/* stages/core/io/mat_check.h: a MAT file's structure checked before matio reads it.
 *
 * matio trusts the sizes a file declares: a file without a v5 header sends it to its v4
 * reader, which allocates what a header field says; a tag whose size runs past its
 * container makes it allocate gigabytes or loop for minutes (tests/fuzz/corpus/mat holds the
 * files that did).  This walks the v5 element tree (MATLAB's "MAT-File Format", v5/v7):
 *     header: 116 bytes text, 8 subsystem offset, version 0x0100, endian mark 'IM' / 'MI';
 *     element: tag (type u32, nbytes u32) + data padded to 8 bytes, or a "small" tag
 *              (nbytes << 16 | type, ≤ 4 data bytes inside the tag);
 *     miMATRIX (14): flags (miUINT32 ×2: class, complex 0x800, logical 0x200), dims
 *              (miINT32 × rank), name (miINT8), then by class: the real part (numeric),
 *              the characters (char), or field-name length, field names and one miMATRIX
 *              per field (struct);
 *     miCOMPRESSED (15): zlib data holding one miMATRIX element (inflated here, bounded).
 * Every size is checked against the bytes that hold it, every count against the data that
 * must follow, and what the reader refuses anyway (complex, sparse, cell, object, struct
 * arrays) is refused here, naming the variable.  A v7.3 file (version 0x0200, HDF5) is left
 * to matio and HDF5.
 */
#ifndef UF_STAGES_CORE_IO_MAT_CHECK_H
#define UF_STAGES_CORE_IO_MAT_CHECK_H

#include "base/error.h"

/* 0 when path is a v5 MAT file whose every element is well formed (or a v7.3 file);
 * UF_EINVAL naming the file, the byte offset and what is wrong; UF_EIO when it cannot be
 * read. */
int geo_mat_check(const char *path, uf_error *err);

#endif
