/* stages/core/mat_io.h: records as MATLAB v5 MAT files through matio.
 *
 * The 116-byte header text is fixed ("MATLAB 5.0 MAT-file, written by unwrapflow"), so
 * the same record gives the same bytes; scipy.io.loadmat and MATLAB read the files.
 */
#ifndef UF_CORE_MAT_IO_H
#define UF_CORE_MAT_IO_H

#include "stages/core/record.h"

geo_record *geo_record_read_mat(const char *path, uf_error *err);
int geo_record_write_mat(const char *path, const geo_record *r, uf_error *err);
/* A record as JSON text (for publish .json): scalars as numbers/booleans, arrays nested
 * row-major, strings as strings, structs as objects; keys in field order. */
int geo_record_write_json(const char *path, const geo_record *r, uf_error *err);

#endif
