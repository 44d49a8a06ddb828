/* tests/fuzz/fuzz_mat.c: libFuzzer target for the MAT record reader (cmake -DUF_FUZZ=ON,
 * clang) — what a user hands a stage as a record.
 *
 * Any input must give either an error with a message or a record whose every field has a
 * name and, when it is numeric, data for its dims; the record is then written back as JSON
 * (the publish path a record takes), which reads every value.  Crashes, leaks, hangs are the
 * findings.
 *
 * The input is taken as it is: the reader checks the header and every element's sizes
 * before matio sees the file (stages/core/io/mat_check.h).  The files matio itself choked on
 * (its v4 fallback, an 8 GiB Mat_GetDir, a v5 timeout) are seeds in tests/fuzz/corpus/mat. */
#include <string.h>

#include "stages/core/io/mat_io.h"
#include "stages/core/io/record_json.h"
#include "tests/fuzz/fuzz_file.h"

int LLVMFuzzerTestOneInput(const uint8_t *data, size_t size);

int LLVMFuzzerTestOneInput(const uint8_t *data, size_t size) {
    const char *path = uf_fuzz_file(data, size, "fuzz.mat");
    if (!path) return 0;
    uf_error err;
    uf_error_clear(&err);
    geo_record *r = geo_record_read_mat(path, &err);
    if (!r) {
        if (!(err.code < 0 && err.msg[0])) abort();
        return 0;
    }
    for (size_t i = 0; i < r->n; i++)
        if (!r->fields[i].name || !r->fields[i].name[0]) abort();
    char out[160];
    snprintf(out, sizeof out, "%s.json", path);
    uf_error_clear(&err);
    (void)geo_record_write_json(out, r, &err);
    unlink(out);
    geo_record_free(r);
    return 0;
}
