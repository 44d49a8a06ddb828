/* stages/core/io/mat_io.h: records as MATLAB v5 MAT files through matio.
 *
 * The 116-byte header text is fixed ("MATLAB 5.0 MAT-file, written by unwrapflow"), so
 * the same record gives the same bytes; scipy.io.loadmat and MATLAB read the files.
 */
#ifndef UF_STAGES_CORE_IO_MAT_IO_H
#define UF_STAGES_CORE_IO_MAT_IO_H

#include "stages/core/io/record.h"

/* Reads every variable of a MAT file (v5, its structure checked first by geo_mat_check, or
 * v7.3/HDF5; not v4) into a new record
 * (caller frees with geo_record_free): numeric classes, logical, char (returned as UTF-8)
 * and 1×1 structs; complex, sparse, cell and struct-array variables are UF_EINVAL naming
 * the variable; an unreadable file UF_EIO.  NULL on failure. */
geo_record *geo_record_read_mat(const char *path, uf_error *err);
/* Writes r uncompressed in field order; the same record gives the same bytes.  ASCII
 * strings as miUTF8 (as scipy), others as UTF-16 (MATLAB's char).  A partial file is
 * removed on failure. */
int geo_record_write_mat(const char *path, const geo_record *r, uf_error *err);

#endif
