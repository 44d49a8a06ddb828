/* tests/fuzz/fuzz_mesh.h: the body shared by the mesh reader fuzz targets (header-only so
 * each target is one file).
 *
 * parse → geo_mesh_check (must hold for every mesh a reader returns) → for meshes small
 * enough to keep an iteration fast: Euler number, properties, largest component with
 * fill_holes, and the trimesh clean-up.  Only UF_ENOMEM may come out of the topology code
 * on a valid mesh; anything else aborts, so the fuzzer reports it. */
#ifndef UF_TESTS_FUZZ_FUZZ_MESH_H
#define UF_TESTS_FUZZ_FUZZ_MESH_H

#include <stddef.h>
#include <stdint.h>
#include <stdlib.h>

#include "stages/core/io/mesh_io.h"
#include "stages/core/mesh/mesh_clean.h"
#include "stages/core/mesh/mesh_repair.h"
#include "stages/core/mesh/mesh_topology.h"

typedef int (*uf_fuzz_parse_fn)(const char *buf, size_t len, const char *name, geo_mesh *out, uf_error *err);

static inline void uf_fuzz_expect(int ok) {
    if (!ok) abort();
}

static inline int uf_fuzz_mesh(const uint8_t *data, size_t size, const char *name, uf_fuzz_parse_fn parse) {
    geo_mesh m, big;
    geo_mesh_init(&m);
    geo_mesh_init(&big);
    uf_error err;
    uf_error_clear(&err);
    int rc = parse((const char *)data, size, name, &m, &err);
    if (rc) {
        uf_fuzz_expect(rc < 0 && err.code == rc && err.msg[0] && m.nv == 0 && m.nf == 0 && !m.V);
        return 0;
    }
    uf_fuzz_expect(geo_mesh_check(&m, &err) == 0);
    if (m.nf > 0 && m.nf <= 4096) {
        long long chi;
        geo_mesh_props p;
        uf_fuzz_expect(geo_euler_number(m.F, m.nf, m.nv, &chi, &err) == 0);
        uf_fuzz_expect(geo_mesh_props_measure(&m, &p, &err) == 0);
        uf_fuzz_expect(p.euler_number == chi);
        uf_fuzz_expect(geo_mesh_largest_component(&m, &big, NULL, &err) == 0);
        uf_fuzz_expect(geo_mesh_check(&big, &err) == 0);
        uf_fuzz_expect(geo_mesh_clean(&m, 1, 1, &err) == 0);
        uf_fuzz_expect(geo_mesh_check(&m, &err) == 0);
    }
    geo_mesh_free(&m);
    geo_mesh_free(&big);
    return 0;
}

#endif
