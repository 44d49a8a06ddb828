/* stages/measure_props_trimesh.c: meshtools.measure_props_trimesh — is the surface a
 * closed, orientable volume, and of which genus.
 *
 * As the reference: with `clean`, the mesh is rebuilt as Trimesh(process=True,
 * validate=True) (mesh_clean.h); then the properties of mesh_topology.h are measured.
 * `main_component` is documented by u-Unwrap3D as "measure the largest component" but
 * ignored there (it always splits); here true measures the component with the most
 * vertices (after trimesh's split, holes of 3 and 4 edges refilled) and false the whole
 * mesh as it is (docs/COMPATIBILITY.md).
 *
 * Output `props`: a record with, in this order, convex, volume, watertight, orientability
 * (logical), euler_number (int64) and genus (double); the same six as metrics, and the
 * measured mesh's area (Σ ½|e1 × e2|, voxel²) and enclosed volume (|Σ v0·(v1 × v2)|/6,
 * voxel³); with voxel_size w (µm per working voxel) also area_um2 = w²·area and volume_um3 =
 * w³·volume (not in the record, which keeps the reference's six fields).
 */
#include <math.h>

#include "stages/glue/artifact.h"
#include "stages/core/mesh/mesh_clean.h"
#include "stages/core/mesh/mesh_repair.h"
#include "stages/core/mesh/mesh_topology.h"
#include "stages/stages.h"

static geo_record *props_record(const geo_mesh_props *p, uf_error *err) {
    geo_record *r = geo_record_new();
    if (!r) {
        UF_ERR(err, UF_ENOMEM, NULL, "out of memory for the props record");
        return NULL;
    }
    int rc = geo_record_add_logical(r, "convex", p->convex, err);
    if (!rc) rc = geo_record_add_logical(r, "volume", p->volume, err);
    if (!rc) rc = geo_record_add_logical(r, "watertight", p->watertight, err);
    if (!rc) rc = geo_record_add_logical(r, "orientability", p->orientability, err);
    if (!rc) rc = geo_record_add_int64(r, "euler_number", p->euler_number, err);
    if (!rc) rc = geo_record_add_double(r, "genus", p->genus, err);
    if (rc) {
        geo_record_free(r);
        return NULL;
    }
    return r;
}

int measure_props_trimesh_run(uf_stage_ctx *sc, uf_error *err) {
    /* ---- inputs ---- */
    int main_component = uf_param_bool(sc, "main_component"), clean = uf_param_bool(sc, "clean");
    geo_mesh m, main;
    geo_mesh_init(&m);
    geo_mesh_init(&main);
    int rc = uf_read_mesh_input(sc, "mesh", &m, err);
    /* ---- compute ---- */
    if (!rc && clean) rc = geo_mesh_clean(&m, 1, 1, err);
    if (!rc && m.nf == 0) rc = UF_ERR(err, UF_EINVAL, NULL, "the mesh has no faces to measure");
    if (!rc && main_component) rc = geo_mesh_largest_component(&m, &main, NULL, err);
    geo_mesh_props p;
    if (!rc) rc = geo_mesh_props_measure(main_component ? &main : &m, &p, err);
    /* ---- outputs ---- */
    geo_record *r = rc ? NULL : props_record(&p, err);
    if (!rc && !r) rc = err->code ? err->code : UF_ENOMEM;
    if (!rc) rc = uf_write_record_output(sc, "props", r, err);
    if (!rc) {
        uf_metric_bool(sc, "convex", p.convex);
        uf_metric_bool(sc, "volume", p.volume);
        uf_metric_bool(sc, "watertight", p.watertight);
        uf_metric_bool(sc, "orientability", p.orientability);
        uf_metric_number(sc, "euler_number", (double)p.euler_number);
        uf_metric_number(sc, "genus", p.genus);
        const geo_mesh *q = main_component ? &main : &m;
        double area = 0;
        for (int f = 0; f < q->nf; f++) {
            const double *a = q->V + 3 * q->F[3 * f], *b = q->V + 3 * q->F[3 * f + 1], *c = q->V + 3 * q->F[3 * f + 2];
            double u[3] = {b[0] - a[0], b[1] - a[1], b[2] - a[2]}, v[3] = {c[0] - a[0], c[1] - a[1], c[2] - a[2]};
            double x = u[1] * v[2] - u[2] * v[1], y = u[2] * v[0] - u[0] * v[2], z = u[0] * v[1] - u[1] * v[0];
            area += 0.5 * sqrt(x * x + y * y + z * z);
        }
        double vol = fabs(geo_signed_volume(q->V, q->F, q->nf));
        uf_metric_number(sc, "area", area);
        uf_metric_number(sc, "enclosed_volume", vol);
        if (!uf_param_is_null(sc, "voxel_size")) {
            double w = uf_param_number(sc, "voxel_size");
            uf_metric_number(sc, "area_um2", area * w * w);
            uf_metric_number(sc, "volume_um3", vol * w * w * w);
        }
    }
    geo_record_free(r);
    geo_mesh_free(&m);
    geo_mesh_free(&main);
    return rc;
}
