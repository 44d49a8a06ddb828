/* tests/stages/shrinkwrap_fixtures.h: inputs for the shrinkwrap stage tests — a genus-0
 * sphere and the genus-1 knot (tests/data/knot.off) scaled into voxel units, as PLY files
 * (the stages' outputs are read back with the stage harness's readers).  Static functions,
 * included by each shrinkwrap stage test. */
#ifndef UF_TESTS_STAGES_SHRINKWRAP_FIXTURES_H
#define UF_TESTS_STAGES_SHRINKWRAP_FIXTURES_H

#include <stdio.h>
#include <stdlib.h>

#include "stages/core/io/mat_io.h"
#include "stages/core/io/mesh_io.h"
#include "stages/core/mesh/mesh_topology.h"
#include "tests/core/icosphere.h"
#include "tests/core/mesh_checks.h"
#include "tests/stages/stage_harness.h"
#include "tests/test.h"

/* Writes an icosphere (levels, radius R, centre c) as PLY to path. */
static inline void sw_write_sphere(const char *path, int levels, double R, const double c[3]) {
    geo_mesh m;
    geo_mesh_init(&m);
    make_icosphere(levels, R, c, &m.V, &m.nv, &m.F, &m.nf);
    uf_error err = {0};
    CHECK_OK(geo_mesh_write_ply(path, &m, &err), &err);
    geo_mesh_free(&m);
}

/* The knot (genus 1, unit size) scaled by s and moved by t, as PLY to path. */
static inline void sw_write_knot(const char *path, double s, double t) {
    char off[4096];
    snprintf(off, sizeof off, "%s/tests/data/knot.off", uf_test_source_dir());
    geo_mesh m;
    geo_mesh_init(&m);
    uf_error err = {0};
    CHECK_OK(geo_mesh_read(off, &m, &err), &err);
    for (int i = 0; i < 3 * m.nv; i++) m.V[i] = s * m.V[i] + t;
    CHECK_OK(geo_mesh_write_ply(path, &m, &err), &err);
    geo_mesh_free(&m);
}

#endif
