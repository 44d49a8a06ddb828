/* stages/read_mesh.c: meshtools.read_mesh — a surface mesh read exactly as written.
 *
 * u-Unwrap3D reads with trimesh.load_mesh(process=False, validate=False) so that the
 * vertices and faces are the file's own, and optionally keeps the face-connected
 * component with the most vertices (trimesh split, which refills 3- and 4-edge holes).
 * Here: geo_mesh_read (OBJ: only referenced vertices, in file order; OFF/PLY: all), then
 * the trimesh clean-up when `process` or `validate` asks for it (mesh_clean.h), then the
 * largest component.  Faces keep their original order (trimesh permutes them; see
 * docs/COMPATIBILITY.md).
 *
 * Metrics: n_vertices, n_faces (of the output), n_components (face components of the
 * mesh as read and cleaned).
 */
#include "stages/glue/artifact.h"
#include "stages/core/io/mesh_io.h"
#include "stages/core/mesh/mesh_clean.h"
#include "stages/core/mesh/mesh_repair.h"
#include "stages/core/mesh/mesh_topology.h"
#include "stages/stages.h"

#include <stdlib.h>

static int count_components(const geo_mesh *m, int *n, uf_error *err) {
    int32_t *label = malloc((size_t)(m->nf ? m->nf : 1) * sizeof *label);
    if (!label) return UF_ERR(err, UF_ENOMEM, NULL, "out of memory for %d faces", m->nf);
    int rc = geo_face_components(m->F, m->nf, label, n, err);
    free(label);
    return rc;
}

int read_mesh_run(uf_stage_ctx *sc, uf_error *err) {
    /* ---- inputs ---- */
    const char *path = uf_param_string(sc, "meshfile");
    int keep_largest = uf_param_bool(sc, "keep_largest_only");
    int process = uf_param_bool(sc, "process"), validate = uf_param_bool(sc, "validate");
    geo_mesh m, largest;
    geo_mesh_init(&m);
    geo_mesh_init(&largest);
    int rc = geo_mesh_read(path, &m, err), n_components = 0;
    if (!rc && m.nf == 0) {
        uf_loc loc = {path, 0, 0};
        rc = UF_ERR(err, UF_EINVAL, &loc, "'%s' has no faces", path);
    }
    /* ---- compute ---- */
    if (!rc) rc = geo_mesh_clean(&m, process, validate, err);
    if (!rc && m.nf == 0) rc = UF_ERR(err, UF_EINVAL, NULL, "no faces are left after process/validate");
    if (!rc && keep_largest) rc = geo_mesh_largest_component(&m, &largest, &n_components, err);
    else if (!rc) rc = count_components(&m, &n_components, err);
    /* ---- outputs ---- */
    const geo_mesh *out = keep_largest ? &largest : &m;
    if (!rc) rc = uf_write_mesh_output(sc, "mesh", out, err);
    if (!rc) {
        uf_metric_number(sc, "n_vertices", out->nv);
        uf_metric_number(sc, "n_faces", out->nf);
        uf_metric_number(sc, "n_components", n_components);
    }
    geo_mesh_free(&m);
    geo_mesh_free(&largest);
    return rc;
}
