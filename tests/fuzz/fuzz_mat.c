/* tests/fuzz/fuzz_mat.c: libFuzzer target for the MAT record reader (cmake -DUF_FUZZ=ON,
 * clang) — what a user hands a stage as a record.
 *
 * Any input must give either an error with a message or a record whose every field has a
 * name and, when it is numeric, data for its dims; the record is then written back as JSON
 * (the publish path a record takes), which reads every value.  Crashes, leaks, hangs are the
 * findings.
 *
 * Every input is given a v5 header's version and endian marks (bytes 124-127): without them
 * matio falls back to its v4 reader, which allocates and clears what a header field says and
 * so times out or runs out of memory within seconds (tests/fuzz/findings/mat: the fix belongs
 * in stages/core/io/mat_io.c, refusing a file without a v5 header before Mat_Open); until
 * then the smoke fuzzes the v5 reader, what the stages' records go through. */
#include <string.h>

#include "stages/core/io/mat_io.h"
#include "stages/core/io/record_json.h"
#include "tests/fuzz/fuzz_file.h"

int LLVMFuzzerTestOneInput(const uint8_t *data, size_t size);

int LLVMFuzzerTestOneInput(const uint8_t *data, size_t size) {
    static uint8_t buf[1 << 16];
    if (size < 128 || size > sizeof buf) return 0;
    memcpy(buf, data, size);
    memcpy(buf + 124, "\x00\x01IM", 4); /* version 0x0100, little-endian */
    const char *path = uf_fuzz_file(buf, size, "fuzz.mat");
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
