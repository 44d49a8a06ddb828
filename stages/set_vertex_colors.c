/* stages/set_vertex_colors.c: give a mesh vertex colours from a colour record — the seed's
 *     mesh.visual.vertex_colors = np.uint8(255.*colors[..., :3])
 * (and its `sphere = S_ref.copy(); sphere.vertices = ...`, which carries S_ref's colours).
 *
 * Colours are display data: a geometry stage (cMCF, the sphere maps, the topographic flow)
 * takes the uncoloured mesh, so that a change of colour scale (vmin, vmax, the voxel size
 * dividing H) reruns none of them; this stage joins their output to the colours get_colors
 * computed, where the coloured mesh is published (docs/workflow-format.md, "Display data").
 *
 * The record's field `field` is an nv×3 or nv×4 double array (column-major, as get_colors
 * writes it) with every value in [0, 1]; vertex i gets (uint8(255·r), uint8(255·g),
 * uint8(255·b), 255), truncation as numpy's uint8() of a value in [0, 255] (the same rule as
 * get_colors' mesh output, stages/core/plot/colormap.h).  The mesh's vertices, faces and
 * vertex scalars pass through unchanged; colours it had are replaced.
 * Metrics: none.
 */
#include <math.h>
#include <stdlib.h>

#include "stages/glue/artifact.h"
#include "stages/stages.h"

/* The nv×4 uint8 colours of field f (caller frees), or NULL with err set. */
static uint8_t *colors_u8(const geo_field *f, const char *name, int nv, uf_error *err) {
    if (f->cls != GEO_CLASS_DOUBLE || f->rank != 2 || (f->dims[1] != 3 && f->dims[1] != 4)) {
        UF_ERR(err, UF_EINVAL, NULL, "the colour field '%.64s' is not an n x 3 or n x 4 double array", name);
        return NULL;
    }
    if (f->dims[0] != (size_t)nv) {
        UF_ERR(err, UF_EINVAL, NULL, "the colour field '%.64s' has %zu rows for a mesh of %d vertices", name,
               f->dims[0], nv);
        uf_error_hint(err, "take the colours of the mesh these vertices come from (same vertex count and order)");
        return NULL;
    }
    const double *c = f->data;
    const size_t n = (size_t)nv;
    uint8_t *u8 = malloc(4 * (n ? n : 1));
    if (!u8) {
        UF_ERR(err, UF_ENOMEM, NULL, "out of memory for %d colours", nv);
        return NULL;
    }
    for (size_t i = 0; i < n; i++) {
        for (size_t ch = 0; ch < 3; ch++) {
            const double x = c[ch * n + i];
            if (!(x >= 0.0 && x <= 1.0)) {
                free(u8);
                UF_ERR(err, UF_EINVAL, NULL, "colour %zu of vertex %zu in '%.64s' is %g, outside [0, 1]", ch, i, name,
                       x);
                return NULL;
            }
            u8[4 * i + ch] = (uint8_t)(255.0 * x);
        }
        u8[4 * i + 3] = 255;
    }
    return u8;
}

int set_vertex_colors_run(uf_stage_ctx *sc, uf_error *err) {
    const char *name = uf_param_string(sc, "field");
    geo_mesh m;
    geo_mesh_init(&m);
    int rc = uf_read_mesh_input(sc, "mesh", &m, err);
    geo_record *r = rc ? NULL : uf_read_record_input(sc, "colors", err);
    if (!rc && !r) rc = err->code ? err->code : UF_EINVAL;
    const geo_field *f = rc ? NULL : geo_record_get(r, name);
    if (!rc && !f) {
        rc = UF_ERR(err, UF_EINVAL, NULL, "the colour record has no field '%.64s'", name);
        if (r->n) uf_error_hint(err, "its first field is '%.64s'", r->fields[0].name);
    }
    uint8_t *u8 = rc ? NULL : colors_u8(f, name, m.nv, err);
    if (!rc && !u8) rc = err->code;
    if (!rc) {
        free(m.rgba);
        m.rgba = u8;
        rc = uf_write_mesh_output(sc, "mesh", &m, err);
    }
    geo_record_free(r);
    geo_mesh_free(&m);
    return rc;
}
