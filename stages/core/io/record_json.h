/* stages/core/io/record_json.h: a record as JSON text, the form publish writes for .json.
 *
 * Keys in field order, two-space indent; singleton dimensions squeezed as
 * scipy.io.loadmat(squeeze_me=True) (1×1 → number, 1×n → flat list), other arrays nested
 * row-major (outer list over the first dimension); doubles in uf_json_number's canonical
 * form (base/numfmt.h), NaN/inf as null, logical as true/false, strings as strings,
 * structs as objects.  Deterministic and locale-independent (the details in record_json.c).
 */
#ifndef UF_STAGES_CORE_IO_RECORD_JSON_H
#define UF_STAGES_CORE_IO_RECORD_JSON_H

#include "stages/core/io/record.h"

/* Writes r to path; UF_EIO (UF_ENOSPC for a full disk) when the file cannot be written,
 * and then no partial file is left. */
int geo_record_write_json(const char *path, const geo_record *r, uf_error *err);

#endif
