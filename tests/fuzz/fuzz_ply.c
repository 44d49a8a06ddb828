/* tests/fuzz/fuzz_ply.c: libFuzzer target for the PLY reader (cmake -DUF_FUZZ=ON, clang).
 *
 * Any input must give either an error or a mesh that passes geo_mesh_check; a mesh is then
 * pushed through the topology code (split, fill_holes, clean, properties) so that readers
 * and what reads their output are fuzzed together.  Crashes, leaks, hangs and sanitizer
 * reports are the findings. */
#include "tests/fuzz/fuzz_mesh.h"

int LLVMFuzzerTestOneInput(const uint8_t *data, size_t size);

int LLVMFuzzerTestOneInput(const uint8_t *data, size_t size) {
    return uf_fuzz_mesh(data, size, "fuzz.ply", geo_mesh_parse_ply);
}
