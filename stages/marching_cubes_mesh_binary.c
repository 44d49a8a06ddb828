/* stages/marching_cubes_mesh_binary.c: stage — the surface of a binary volume: presmooth,
 * marching cubes, trimesh clean-up, component filter, remesh, minimum size by subdivision.
 *
 * u-Unwrap3D: meshtools.marching_cubes_mesh_binary(vol, presmooth, contourlevel, remesh,
 * remesh_method, remesh_samples, predecimate, min_mesh_size, keep_largest_only,
 * min_comp_size, split_mesh, upsamplemethod, pad_width):
 *   1. presmooth σ (null: none): skimage gaussian = scipy gaussian_filter, mode 'nearest',
 *      truncate 4, then divided by its maximum (an all-zero volume has no surface: error);
 *   2. pad_width zero layers; marching cubes (Lewiner, stages/core/isosurface/marching_cubes.h) at
 *      contourlevel, skimage's allow_degenerate=False; vertices shifted back by the padding;
 *   3. Trimesh(validate=True): duplicate/degenerate faces, winding, and closed bodies flipped
 *      outward (mesh_clean.h) — but first zero-area triangles (0/1 volumes without presmooth
 *      have collinear edge midpoints) are removed by flipping their long edge, which keeps
 *      the surface closed where dropping them opens holes, and distinct vertices at equal
 *      positions (two sheets touching at a cube-face centre) are moved 1e-6 of the way to
 *      their neighbours' mean so that the coordinate merge keeps them apart (neither in the
 *      reference); then a vertex where several fans of faces meet (two voxel
 *      blobs touching at a corner) is split into one vertex per fan (not in the reference);
 *   4. split_mesh: keep_largest_only → the component with most vertices, else the components
 *      of ≥ min_comp_size faces;
 *   5. remesh: 'CGAL' isotropic remeshing at L = mean edge / remesh_samples (5 iterations;
 *      remesh_samples divides the edge length), or 'pyacvd' two ACVD rounds to
 *      remesh_samples × the vertex count each (a vertex fraction, applied twice);
 *      predecimate first collapses edges to 90 % of the faces;
 *   6. min_mesh_size (null: off): while the largest component has fewer vertices, it is
 *      subdivided once by upsamplemethod ('inplane', 'loop', 'barycenter').
 * Deliberate difference (docs/COMPATIBILITY.md): with close_at_border (default true) a
 * volume whose smoothed values exceed the level on the array border gets one more zero
 * layer, so the surface is closed there too (the reference leaves it open and unoriented).
 * Anisotropic voxels (not in the reference): a calibrated volume whose spacing is not w µm on
 * every axis (w = working_voxel_size, else its finest axis) is first brought to the
 * isotropic working grid of w µm by shape-based interpolation (resample_iso.h: the signed
 * distance interpolated, not the 0/1 values, which would leave terraces between slices);
 * presmooth and every later stage's voxel parameters are then in working voxels, and the
 * mesh is in working voxel coordinates (voxel 0 at the same place).  An isotropic volume at
 * w, or an uncalibrated one, is meshed as it is.
 * Output `mesh` (working voxel coordinates, outward faces for closed bodies).  Metrics:
 * n_vertices, n_faces, euler_number, watertight, upsample_rounds, mc_vertices, split_vertices,
 * signed_volume (trimesh's mesh.volume, the first-coordinate integral of
 * stages/core/topography/topo_surface.h).  An open sheet (watertight false) keeps the
 * reference's orientation, which trimesh does not fix: marching cubes turns its faces towards
 * the 1 voxels, so the topographic sheet of Step 6 has signed_volume < 0 here, and
 * orient_topographic_mesh reverses it next, as the seed does (docs/workflow-format.md,
 * "Orientation").
 */
#include <math.h>
#include <stdlib.h>
#include <string.h>

#include "stages/glue/artifact.h"
#include "stages/core/volume/gaussian.h"
#include "stages/core/volume/resample_iso.h"
#include "stages/core/isosurface/marching_cubes.h"
#include "stages/core/mesh/mesh_clean.h"
#include "stages/core/mesh/mesh_repair.h"
#include "stages/core/mesh/mesh_topology.h"
#include "stages/core/remesh/surface_remesh.h"
#include "stages/core/topography/topo_surface.h"
#include "stages/stages.h"

static int to_double(const geo_volume *v, double **out, uf_error *err) {
    size_t n = geo_volume_count(v);
    double *f = malloc((n ? n : 1) * sizeof *f);
    if (!f) return UF_ERR(err, UF_ENOMEM, NULL, "out of memory for a %zu-voxel volume", n);
    for (size_t i = 0; i < n; i++) switch (v->dtype) {
        case GEO_U8: f[i] = ((const uint8_t *)v->data)[i]; break;
        case GEO_U16: f[i] = ((const uint16_t *)v->data)[i]; break;
        case GEO_F32: f[i] = ((const float *)v->data)[i]; break;
        case GEO_F64: f[i] = ((const double *)v->data)[i]; break;
        }
    *out = f;
    return 0;
}

/* sigma per axis (voxels of the volume's own grid). */
static int presmooth(double **f, const size_t d[3], const double s3[3], uf_error *err) {
    size_t n = d[0] * d[1] * d[2];
    double *g = malloc(n * sizeof *g), mx = -INFINITY;
    if (!g) return UF_ERR(err, UF_ENOMEM, NULL, "out of memory for the smoothed volume");
    int rc = geo_gaussian_filter(*f, d, s3, GEO_BOUNDARY_NEAREST, 0, 4.0, g, err);
    if (rc) { free(g); return rc; }
    for (size_t i = 0; i < n; i++) mx = fmax(mx, g[i]);
    if (!(mx > 0)) { free(g); return UF_ERR(err, UF_EINVAL, NULL, "the volume is empty: no surface after the presmooth"); }
    for (size_t i = 0; i < n; i++) g[i] /= mx;
    free(*f);
    *f = g;
    return 0;
}

static int border_above(const double *f, const size_t d[3], double level) {
    for (size_t i = 0; i < d[0]; i++)
        for (size_t j = 0; j < d[1]; j++) {
            int face = i == 0 || j == 0 || i + 1 == d[0] || j + 1 == d[1];
            const double *row = f + (i * d[1] + j) * d[2];
            if (row[0] > level || row[d[2] - 1] > level) return 1;
            for (size_t k = 1; face && k + 1 < d[2]; k++)
                if (row[k] > level) return 1;
        }
    return 0;
}

static int pad_volume(double **f, size_t d[3], size_t p, uf_error *err) {
    size_t e[3] = {d[0] + 2 * p, d[1] + 2 * p, d[2] + 2 * p};
    double *g = calloc(e[0] * e[1] * e[2], sizeof *g);
    if (!g) return UF_ERR(err, UF_ENOMEM, NULL, "out of memory for the padded volume");
    for (size_t i = 0; i < d[0]; i++)
        for (size_t j = 0; j < d[1]; j++)
            memcpy(g + ((i + p) * e[1] + j + p) * e[2] + p, *f + (i * d[1] + j) * d[2], d[2] * sizeof *g);
    free(*f);
    *f = g;
    memcpy(d, e, sizeof e);
    return 0;
}

static int extract(uf_stage_ctx *sc, double **f, size_t d[3], geo_mesh *m, uf_error *err) {
    double level = uf_param_number(sc, "contourlevel");
    size_t pad = (size_t)uf_param_int(sc, "pad_width");
    if (uf_param_bool(sc, "close_at_border") && border_above(*f, d, level)) pad++;
    int rc = pad ? pad_volume(f, d, pad, err) : 0;
    if (rc) return rc;
    double lo = INFINITY, hi = -INFINITY;
    for (size_t i = 0, n = d[0] * d[1] * d[2]; i < n; i++) lo = fmin(lo, (*f)[i]), hi = fmax(hi, (*f)[i]);
    if (!(level >= lo && level <= hi))
        return UF_ERR(err, UF_EINVAL, NULL, "contourlevel '%g' must be within the volume's range [%g, %g]", level, lo, hi);
    geo_mc_opts o = geo_mc_opts_default();
    o.level = level;
    if ((rc = geo_marching_cubes(*f, GEO_F64, d, &o, &m->V, &m->nv, &m->F, &m->nf, err)) ||
        (rc = geo_mc_remove_degenerate(m->V, &m->nv, m->F, &m->nf, err)))
        return rc;
    for (int i = 0; i < 3 * m->nv; i++) m->V[i] -= (double)pad;
    if (m->nf == 0) return UF_ERR(err, UF_EINVAL, NULL, "no surface at contourlevel '%g'", level);
    uf_metric_number(sc, "mc_vertices", m->nv);
    int split = 0, flips = 0, moved = 0;
    if ((rc = geo_mesh_flip_degenerate_faces(m, &flips, err)) ||
        (rc = geo_mesh_separate_coincident_vertices(m, 1e-6, &moved, err)) || (rc = geo_mesh_clean(m, 1, 1, err)) ||
        (rc = geo_mesh_split_nonmanifold_vertices(m, &split, err)))
        return rc;
    uf_metric_number(sc, "split_vertices", split);
    uf_metric_number(sc, "flipped_degenerate", flips);
    uf_metric_number(sc, "separated_vertices", moved);
    return 0;
}

static int components(uf_stage_ctx *sc, geo_mesh *m, uf_error *err) {
    if (!uf_param_bool(sc, "split_mesh")) return 0;
    if (!uf_param_bool(sc, "keep_largest_only"))
        return geo_mesh_keep_components(m, (int)uf_param_int(sc, "min_comp_size"), 0, err);
    geo_mesh big;
    geo_mesh_init(&big);
    int rc = geo_mesh_largest_component(m, &big, NULL, err);
    if (!rc) {
        geo_mesh_free(m);
        *m = big;
    }
    return rc;
}

static int remesh(uf_stage_ctx *sc, geo_mesh *m, uf_error *err) {
    if (!uf_param_bool(sc, "remesh")) return 0;
    const char *method = uf_param_string(sc, "remesh_method");
    double samples = uf_param_number(sc, "remesh_samples");
    int pre = uf_param_bool(sc, "predecimate");
    if (method && !strcmp(method, "CGAL")) return geo_mesh_remesh_cgal(m, samples, pre, err);
    if (method && !strcmp(method, "pyacvd")) return geo_mesh_remesh_pyacvd(m, samples, pre, 100, err);
    return UF_ERR(err, UF_EINVAL, NULL, "unknown remesh_method '%s' (expected 'CGAL' or 'pyacvd')", method ? method : "null");
}

/* The isotropic working grid: scale[k] = spacing[k] / w turns the volume's voxel index k
 * into working voxels of w µm, w = working_voxel_size or the finest axis.  1 on every axis
 * for an uncalibrated or isotropic volume at its own spacing (nothing is scaled then). */
static int working_grid(uf_stage_ctx *sc, const geo_volume *v, double scale[3], uf_error *err) {
    scale[0] = scale[1] = scale[2] = 1.0;
    const int given = !uf_param_is_null(sc, "working_voxel_size");
    if (!v->calibrated) {
        if (given)
            return UF_ERR(err, UF_EINVAL, NULL, "working_voxel_size needs a volume that carries its voxel size; "
                          "this one does not (set voxel_size where it is made)");
        return 0;
    }
    const double *s = v->spacing, w = given ? uf_param_number(sc, "working_voxel_size") : fmin(s[0], fmin(s[1], s[2]));
    for (int k = 0; k < 3; k++) scale[k] = s[k] / w;
    uf_metric_number(sc, "working_voxel_size", w);
    uf_metric_number(sc, "voxel_size_x", s[0]);
    uf_metric_number(sc, "voxel_size_y", s[1]);
    uf_metric_number(sc, "voxel_size_z", s[2]);
    return 0;
}

/* The volume (> 0 inside) on the working grid of w µm by shape-based interpolation
 * (stages/core/volume/resample_iso.h); d becomes the working grid's dims. */
static int to_working_grid(const geo_volume *v, double w, size_t d[3], double **f, uf_error *err) {
    const size_t n = geo_volume_count(v);
    uint8_t *mask = malloc(n ? n : 1);
    if (!mask) return UF_ERR(err, UF_ENOMEM, NULL, "out of memory for a %zu-voxel mask", n);
    for (size_t i = 0; i < n; i++) switch (v->dtype) {
        case GEO_U8: mask[i] = ((const uint8_t *)v->data)[i] > 0; break;
        case GEO_U16: mask[i] = ((const uint16_t *)v->data)[i] > 0; break;
        case GEO_F32: mask[i] = ((const float *)v->data)[i] > 0; break;
        case GEO_F64: mask[i] = ((const double *)v->data)[i] > 0; break;
        }
    int rc = geo_resample_binary_iso(mask, v->dims, v->spacing, w, d, f, err);
    free(mask);
    return rc;
}

int marching_cubes_mesh_binary_run(uf_stage_ctx *sc, uf_error *err) {
    geo_upsample_method up;
    int rc = geo_upsample_method_parse(uf_param_string(sc, "upsamplemethod"), &up, err);
    if (rc) return rc;
    geo_volume v;
    geo_volume_init(&v);
    double *f = NULL;
    size_t d[3];
    geo_mesh m;
    geo_mesh_init(&m);
    if ((rc = uf_read_volume_input(sc, "binary", &v, err))) return rc;
    memcpy(d, v.dims, sizeof d);
    double scale[3];
    rc = working_grid(sc, &v, scale, err);
    if (!rc && (scale[0] != 1.0 || scale[1] != 1.0 || scale[2] != 1.0))
        rc = to_working_grid(&v, v.spacing[0] / scale[0], d, &f, err);
    else if (!rc)
        rc = to_double(&v, &f, err);
    geo_volume_free(&v);
    if (!rc && !uf_param_is_null(sc, "presmooth")) {
        const double sg = uf_param_number(sc, "presmooth");
        rc = presmooth(&f, d, (const double[3]){sg, sg, sg}, err);
    }
    if (!rc) rc = extract(sc, &f, d, &m, err);
    free(f);
    if (!rc) rc = components(sc, &m, err);
    if (!rc) rc = remesh(sc, &m, err);
    int rounds = 0;
    if (!rc && !uf_param_is_null(sc, "min_mesh_size"))
        rc = geo_mesh_upsample_to_size(&m, (int)uf_param_int(sc, "min_mesh_size"), up, &rounds, err);
    geo_edge_stats es;
    long long chi = 0;
    if (!rc) rc = geo_edge_stats_compute(m.F, m.nf, &es, err);
    if (!rc) rc = geo_euler_number(m.F, m.nf, m.nv, &chi, err);
    if (!rc) rc = uf_write_mesh_output(sc, "mesh", &m, err);
    if (!rc) {
        uf_metric_number(sc, "n_vertices", m.nv);
        uf_metric_number(sc, "n_faces", m.nf);
        uf_metric_number(sc, "euler_number", (double)chi);
        uf_metric_bool(sc, "watertight", es.watertight);
        uf_metric_number(sc, "upsample_rounds", rounds);
        uf_metric_number(sc, "signed_volume", geo_topo_first_coordinate_volume(m.V, m.F, m.nf));
    }
    geo_mesh_free(&m);
    return rc;
}
