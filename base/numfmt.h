/* base/numfmt.h: the canonical spelling of a number, shared by every writer of canonical
 * text — cache keys and provenance (engine/), records and TIFF descriptions (kernels).
 *
 * A finite value that is integral with |v| < 2^53 prints as an integer ("-0" is "0"); any
 * other finite value prints with the fewest of 15, 16 or 17 significant digits that strtod
 * reads back to the same double, the exponent written without '+' or leading zeros
 * ("1e-05" becomes "1e-5"), independent of the C locale.  NaN and infinities print as
 * "null". */
#ifndef UF_BASE_NUMFMT_H
#define UF_BASE_NUMFMT_H

#include <stddef.h>

/* Writes `v` as JSON in the canonical number form into out (at least 32 bytes); returns the
 * length, or 0 for NaN/inf (out is then "null"). */
size_t uf_json_number(double v, char *out, size_t n);

#endif
