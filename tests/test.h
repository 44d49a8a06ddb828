/* tests/test.h: the in-house test assertions (no framework).
 *
 * A test file defines `static void name(void)` functions and a main:
 *     int main(void) { UF_RUN(cache_should_miss_when_param_changes); ...; return uf_test_done(); }
 * Each failed check prints file:line and the values, and counts; uf_test_done prints the
 * closing line "N passed, N failed" and returns non-zero if any check failed. */
#ifndef UF_TESTS_TEST_H
#define UF_TESTS_TEST_H

#include <math.h>
#include <stdio.h>
#include <string.h>

#include "base/error.h"

void uf_test_fail_(const char *file, int line, const char *fmt, ...) __attribute__((format(printf, 3, 4)));
void uf_test_run_(const char *name, void (*fn)(void));
void uf_test_skip(const char *why);
int uf_test_done(void);
/* Source and shared folders (from the environment CTest sets; "." and "../shared" otherwise). */
const char *uf_test_source_dir(void);
const char *uf_test_shared_dir(void);
/* A fresh empty temporary directory for this test (caller frees with free()). */
char *uf_test_tmpdir(void);
/* The whole file, NUL-terminated (caller frees with free()), its size without the NUL in *n
 * (may be NULL); NULL when it cannot be read.  For tests that do not link the engine; the
 * others use uf_fs_read_all (engine/fs.h). */
char *uf_test_read_file(const char *path, size_t *n);

#define UF_RUN(fn) uf_test_run_(#fn, fn)
#define CHECK(c) do { if (!(c)) uf_test_fail_(__FILE__, __LINE__, "check failed: %s", #c); } while (0)
#define CHECK_INT(a, b) do { long long a_ = (long long)(a), b_ = (long long)(b); if (a_ != b_) \
    uf_test_fail_(__FILE__, __LINE__, "%s == %s: %lld != %lld", #a, #b, a_, b_); } while (0)
#define CHECK_NEAR(a, b, tol) do { double a_ = (a), b_ = (b); if (!(fabs(a_ - b_) <= (tol))) \
    uf_test_fail_(__FILE__, __LINE__, "%s ≈ %s: %.17g vs %.17g (tol %g)", #a, #b, a_, b_, (double)(tol)); } while (0)
#define CHECK_STR(a, b) do { const char *a_ = (a), *b_ = (b); if (!a_ || !b_ || strcmp(a_, b_)) \
    uf_test_fail_(__FILE__, __LINE__, "%s == %s:\n  got      '%s'\n  expected '%s'", #a, #b, a_ ? a_ : "(null)", b_ ? b_ : "(null)"); } while (0)
#define CHECK_OK(rc, err) do { int rc_ = (rc); if (rc_ != 0) \
    uf_test_fail_(__FILE__, __LINE__, "%s failed (%d): %s", #rc, rc_, (err)->msg); } while (0)

#endif
