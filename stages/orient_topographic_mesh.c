/* stages/orient_topographic_mesh.c: stage — the seed's orientation fix of the topographic mesh.
 *
 * The seed: if np.sign(topographic_mesh.volume) < 0: topographic_mesh.faces = faces[:, ::-1].
 * trimesh's volume is the first-coordinate surface integral Σ (c_x/6)(x0+x1+x2), which for the
 * open sheet is ± the volume under it (stages/core/topography/topo_surface.h); marching cubes
 * gives the sheet pointing into the cell (−d), so the fix turns it to +d.
 * Metrics: signed_volume (before), faces_reversed.
 */
#include "stages/core/topography/topo_surface.h"
#include "stages/glue/artifact.h"
#include "stages/stages.h"

int orient_topographic_mesh_run(uf_stage_ctx *sc, uf_error *err) {
    geo_mesh m;
    geo_mesh_init(&m);
    int rc = uf_read_mesh_input(sc, "mesh", &m, err);
    if (!rc) {
        const double vol = geo_topo_first_coordinate_volume(m.V, m.F, m.nf);
        const int flipped = geo_topo_orient_sheet(m.V, m.F, m.nf);
        rc = uf_write_mesh_output(sc, "mesh", &m, err);
        uf_metric_number(sc, "signed_volume", vol);
        uf_metric_bool(sc, "faces_reversed", flipped);
    }
    geo_mesh_free(&m);
    return rc;
}
