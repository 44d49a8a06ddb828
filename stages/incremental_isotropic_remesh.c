/* stages/incremental_isotropic_remesh.c: stage — isotropic remeshing of a surface (CGAL).
 *
 * u-Unwrap3D: meshtools.incremental_isotropic_remesh(mesh, target_edge_length=None,
 * n_iters=5): CGAL::Polygon_mesh_processing::isotropic_remeshing of all faces at
 * target_edge_length — null means igl.avg_edge_length, the mean over the distinct
 * undirected edges, which keeps the density and improves the triangles — with
 * number_of_iterations = n_iters and every other parameter at CGAL's default (Botsch &
 * Kobbelt: split > 4/3 L, collapse < 4/5 L, valence flips, one tangential relaxation step,
 * projection onto the input).  Through stages/cgal/cgal_shim.h.
 * Unlike the reference (whose polyhedron builder silently fails), a non-manifold or
 * inconsistently oriented input is an error; unreferenced vertices are dropped instead of
 * read back as trailing (0,0,0) rows, and vertices are numbered in order of first use along
 * the faces without the coordinate merge (docs/COMPATIBILITY.md).
 * Output `mesh` (orientation kept; scalars and colours dropped).  Metrics: n_vertices,
 * n_faces, target_edge_length, euler_number.
 */
#include <stdlib.h>

#include "stages/cgal/cgal_shim.h"
#include "stages/glue/artifact.h"
#include "stages/core/mesh/mesh_topology.h"
#include "stages/core/remesh/surface_remesh.h"
#include "stages/stages.h"

int incremental_isotropic_remesh_run(uf_stage_ctx *sc, uf_error *err) {
    geo_mesh m, out;
    geo_mesh_init(&m);
    geo_mesh_init(&out);
    int rc = uf_read_mesh_input(sc, "mesh", &m, err);
    if (rc) return rc;
    double L = uf_param_is_null(sc, "target_edge_length") ? geo_avg_edge_length(m.V, m.F, m.nf)
                                                          : uf_param_number(sc, "target_edge_length");
    int iters = (int)uf_param_int(sc, "n_iters");
    rc = geo_cgal_isotropic_remesh(m.V, m.nv, m.F, m.nf, L, iters, &out.V, &out.nv, &out.F, &out.nf, err);
    long long chi = 0;
    if (!rc) rc = geo_euler_number(out.F, out.nf, out.nv, &chi, err);
    if (!rc) rc = uf_write_mesh_output(sc, "mesh", &out, err);
    if (!rc) {
        uf_metric_number(sc, "n_vertices", out.nv);
        uf_metric_number(sc, "n_faces", out.nf);
        uf_metric_number(sc, "target_edge_length", L);
        uf_metric_number(sc, "euler_number", (double)chi);
    }
    geo_mesh_free(&m);
    geo_mesh_free(&out);
    return rc;
}
