/* tests/core/remesh/surface_remesh_test.c: the mesh repairs used by marching_cubes_mesh_binary —
 * zero-area triangles flipped away without opening the surface, pinched vertices split per
 * fan, coincident vertices separated — and the unique-edge mean length. */
#include <stdlib.h>
#include <string.h>

#include "stages/core/mesh/mesh_clean.h"
#include "stages/core/mesh/mesh_topology.h"
#include "stages/core/remesh/surface_remesh.h"
#include "tests/test.h"

static void set_mesh(geo_mesh *m, const double *V, int nv, const int32_t *F, int nf) {
    uf_error err = {0};
    geo_mesh_init(m);
    CHECK_OK(geo_mesh_alloc(m, nv, nf, &err), &err);
    memcpy(m->V, V, 3 * (size_t)nv * sizeof *V);
    memcpy(m->F, F, 3 * (size_t)nf * sizeof *F);
}

/* A tetrahedron (0,1,2,3) whose edge 0–1 carries an extra vertex 4 at its midpoint, with a
 * zero-area face (0,4,1)... expressed as a closed mesh: faces (0,4,2),(4,1,2) replace (0,1,2)
 * on one side, and on the other (1,0,3) stays, closed by the sliver (0,1,4). */
static void flip_should_remove_a_sliver_and_keep_the_surface_closed(void) {
    const double V[] = {0, 0, 0, 2, 0, 0, 0, 2, 0, 0, 0, 2, 1, 0, 0};
    const int32_t F[] = {0, 4, 2, 4, 1, 2, 0, 2, 3, 1, 3, 2, 1, 0, 3, 0, 1, 4};
    geo_mesh m;
    set_mesh(&m, V, 5, F, 6);
    uf_error err = {0};
    double vol = geo_signed_volume(m.V, m.F, m.nf);
    int n = 0;
    CHECK_OK(geo_mesh_flip_degenerate_faces(&m, &n, &err), &err);
    CHECK_INT(n, 1);
    geo_edge_stats s;
    CHECK_OK(geo_edge_stats_compute(m.F, m.nf, &s, &err), &err);
    CHECK(s.watertight && s.winding_consistent);
    CHECK_NEAR(geo_signed_volume(m.V, m.F, m.nf), vol, 1e-12);
    /* validate now drops nothing */
    CHECK_OK(geo_mesh_clean(&m, 1, 1, &err), &err);
    CHECK_INT(m.nf, 6);
    long long chi = 0;
    CHECK_OK(geo_euler_number(m.F, m.nf, m.nv, &chi, &err), &err);
    CHECK_INT(chi, 2);
    geo_mesh_free(&m);
}

static void two_tetrahedra_touching_at_a_vertex_should_be_split_apart(void) {
    const double V[] = {0, 0, 0, 1, 0, 0, 0, 1, 0, 0, 0, 1, -1, 0, 0, 0, -1, 0, 0, 0, -1};
    const int32_t F[] = {0, 2, 1, 0, 1, 3, 0, 3, 2, 1, 2, 3, 0, 5, 4, 0, 4, 6, 0, 6, 5, 4, 5, 6};
    geo_mesh m;
    set_mesh(&m, V, 7, F, 8);
    uf_error err = {0};
    int n = 0;
    long long chi = 0;
    CHECK_OK(geo_euler_number(m.F, m.nf, m.nv, &chi, &err), &err);
    CHECK_INT(chi, 3);
    CHECK_OK(geo_mesh_split_nonmanifold_vertices(&m, &n, &err), &err);
    CHECK_INT(n, 1);
    CHECK_INT(m.nv, 8);
    CHECK_OK(geo_euler_number(m.F, m.nf, m.nv, &chi, &err), &err);
    CHECK_INT(chi, 4);
    CHECK(m.V[21] == 0 && m.V[22] == 0 && m.V[23] == 0);
    int ncomp = 0;
    int32_t lab[8];
    CHECK_OK(geo_face_components(m.F, m.nf, lab, &ncomp, &err), &err);
    CHECK_INT(ncomp, 2);
    CHECK_OK(geo_mesh_split_nonmanifold_vertices(&m, &n, &err), &err);
    CHECK_INT(n, 0); /* idempotent */
    geo_mesh_free(&m);
}

static void coincident_vertices_should_move_apart_into_their_fans(void) {
    /* vertex 0 and 4 coincide, each the apex of its own tetrahedron */
    const double V[] = {0, 0, 0, 1, 0, 0, 0, 1, 0, 0, 0, 1, 0, 0, 0, -1, 0, 0, 0, -1, 0, 0, 0, -1};
    const int32_t F[] = {0, 2, 1, 0, 1, 3, 0, 3, 2, 1, 2, 3, 4, 6, 5, 4, 5, 7, 4, 7, 6, 5, 6, 7};
    geo_mesh m;
    set_mesh(&m, V, 8, F, 8);
    uf_error err = {0};
    int n = 0;
    CHECK_OK(geo_mesh_separate_coincident_vertices(&m, 1e-6, &n, &err), &err);
    CHECK_INT(n, 2);
    CHECK(m.V[0] > 0 && m.V[12] < 0); /* towards (1/3, 1/3, 1/3) and its opposite */
    CHECK_NEAR(m.V[0], 1e-6 / 3, 1e-15);
    CHECK_OK(geo_mesh_clean(&m, 1, 1, &err), &err);
    CHECK_INT(m.nv, 8); /* not merged */
    geo_mesh_free(&m);
}

static void avg_edge_length_should_count_each_edge_once(void) {
    const double V[] = {0, 0, 0, 1, 0, 0, 0, 1, 0, 1, 1, 0};
    const int32_t F[] = {0, 1, 2, 2, 1, 3};
    /* edges 01, 12 (shared), 20, 13, 32: (1 + √2 + 1 + 1 + 1)/5 */
    CHECK_NEAR(geo_avg_edge_length(V, F, 2), (4 + sqrt(2)) / 5, 1e-15);
}

int main(void) {
    UF_RUN(flip_should_remove_a_sliver_and_keep_the_surface_closed);
    UF_RUN(two_tetrahedra_touching_at_a_vertex_should_be_split_apart);
    UF_RUN(coincident_vertices_should_move_apart_into_their_fans);
    UF_RUN(avg_edge_length_should_count_each_edge_once);
    return uf_test_done();
}
