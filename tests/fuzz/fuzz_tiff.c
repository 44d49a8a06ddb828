/* tests/fuzz/fuzz_tiff.c: libFuzzer target for the TIFF volume reader (cmake -DUF_FUZZ=ON,
 * clang) — what a user hands a stage as a volume.
 *
 * Any input must give either an error with a message or a volume whose dims are all positive,
 * whose data is there (C components per voxel) and whose spacing is finite; every voxel is read once, so a buffer
 * shorter than its dims is a sanitizer report.  Crashes, leaks, hangs are the findings. */
#include <math.h>
#include <string.h>

#include "stages/core/io/tiff_io.h"
#include "tests/fuzz/fuzz_file.h"

int LLVMFuzzerTestOneInput(const uint8_t *data, size_t size);

int LLVMFuzzerTestOneInput(const uint8_t *data, size_t size) {
    const char *path = uf_fuzz_file(data, size, "fuzz.tif");
    if (!path) return 0;
    geo_volume v;
    geo_volume_init(&v);
    uf_error err;
    uf_error_clear(&err);
    int rc = geo_volume_read_tiff(path, &v, &err);
    if (rc) {
        if (!(rc < 0 && err.code == rc && err.msg[0] && !v.data)) abort();
        return 0;
    }
    if (!v.data || !v.dims[0] || !v.dims[1] || !v.dims[2]) abort();
    for (int k = 0; k < 3; k++)
        if (!isfinite(v.spacing[k])) abort();
    if (geo_volume_count(&v) != v.dims[0] * v.dims[1] * v.dims[2] * geo_volume_components(&v)) abort();
    size_t n = geo_volume_count(&v) * geo_dtype_size(v.dtype); /* C components per voxel too */
    unsigned sum = 0;
    for (size_t i = 0; i < n; i++) sum += ((const unsigned char *)v.data)[i];
    volatile unsigned sink = sum;
    (void)sink;
    geo_volume_free(&v);
    return 0;
}
