/* tests/core/mesh_checks.h: checks on output meshes shared by the stage and kernel tests. */
#ifndef UF_TESTS_CORE_MESH_CHECKS_H
#define UF_TESTS_CORE_MESH_CHECKS_H

#include "stages/core/io/mesh_io.h"
#include "stages/core/mesh/mesh_topology.h"
#include "tests/test.h"

/* Closed (every edge in two faces), consistently wound, with Euler number chi, and outward
 * (volume > 0) when outward is 1, inward when 0. */
static inline void check_closed_mesh(const geo_mesh *m, long long chi, int outward) {
    geo_edge_stats s;
    long long e = 0;
    uf_error err = {0};
    CHECK_OK(geo_edge_stats_compute(m->F, m->nf, &s, &err), &err);
    CHECK(s.watertight && s.winding_consistent);
    CHECK_OK(geo_euler_number(m->F, m->nf, m->nv, &e, &err), &err);
    CHECK_INT(e, chi);
    double vol = geo_signed_volume(m->V, m->F, m->nf);
    CHECK(outward ? vol > 0 : vol < 0);
}

#endif
