/* tests/core/pycheck.h: scipy / skimage cross-checks for the volume kernel tests.
 *
 * A test writes its random inputs as raw little-endian arrays into a temporary folder, runs a
 * short Python snippet with Debian's /usr/bin/python3 (numpy, scipy, skimage) there, and reads
 * the snippet's raw output back.  When that interpreter or a module is missing the check is
 * skipped with a message.  Also a small deterministic random generator (splitmix64).
 */
#ifndef UF_TESTS_CORE_PYCHECK_H
#define UF_TESTS_CORE_PYCHECK_H

#include <stddef.h>
#include <stdint.h>

/* 1 when /usr/bin/python3 imports numpy, scipy and skimage; otherwise prints "skip: …" and
 * returns 0.  `what` names the check in the skip message. */
int pycheck_available(const char *what);

/* A fresh temporary folder (caller frees with pycheck_done, which also removes it). */
char *pycheck_dir(void);
void pycheck_done(char *dir);

/* Writes / reads `bytes` bytes as dir/name; 0 on success. */
int pycheck_write(const char *dir, const char *name, const void *data, size_t bytes);
int pycheck_read(const char *dir, const char *name, void *data, size_t bytes);

/* Writes `script` to dir/check.py and runs it with dir as the working folder; returns the
 * exit status (0 on success).  The script starts after "import numpy as np, scipy.ndimage as
 * ndi, skimage.morphology as morph, scipy.interpolate as interp". */
int pycheck_run(const char *dir, const char *script);

/* splitmix64: deterministic across platforms. */
typedef struct pyc_rng { uint64_t s; } pyc_rng;
uint64_t pyc_next(pyc_rng *r);
double pyc_uniform(pyc_rng *r); /* [0, 1) with 53 random bits */

#endif
