/* stages/uv_map_sphere_surface_parameterization.c: stage — the uv map of S_ref through its
 * (rotated, equiareal) sphere parameterisation (unzip.uv_map_sphere_surface_parameterization).
 *
 * Grid g (M × W, equirectangular with both endpoints, stages/core/sphere/uv_map.h) → closest point
 * on the sphere mesh (triangle + 'cross' barycentrics, trimesh's tie rule,
 * stages/core/spatial/triangle_bvh.h) → S_uv = barycentric combination of the surface's vertices
 * (sphere and surface share vertex indexing).  Width: h_opt given → 2·⌊(⌊h·M⌋+1)/2⌋;
 * otherwise a first pass at 2M and, with optimize_aspect_ratio, h from 'length_ratio'
 * (L_u/L_v with length_ratio_avg_fn) or 'beltrami' (stages/core/sphere/uv_aspect.h), then the
 * second pass at the optimised width; only that pass is returned.
 *
 * Outputs: uv_map (volume M×W×3 float64, the surface coordinates), match (record, the
 * seed's uv_mapping_params fields: uv_map as float32 M×W×3, uv_mesh_match_tri_inds 1×MW
 * int64 and uv_mesh_match_barycenter_weights MW×3, pixel k = i·W + j), and when asked
 * uv_scalars (volume M×W×D float64), image (uint8 of the scalars truncated as numpy's
 * uint8() does, clamped to [0, 255], when D is 1, 3 or 4: the seed's uv_H_color.tif) and
 * uv_labels (volume M×W×D float64 of integer labels).  Metrics: h_opt (when defined),
 * uv_rows, uv_columns.
 *
 * Corner order: the sphere parameterises the surface, so a sphere face that is the surface's
 * face i with its corners in another order (a mirrored sphere written with reversed faces,
 * apply_optimized_sphere_rotation_from_weights) is matched with the surface's corner order:
 * the barycentric weights of `match` refer to the surface's faces, and the map is the same
 * bytes whatever the sphere's winding.  Other sphere faces are used as they are.
 */
#include <math.h>
#include <stdlib.h>
#include <string.h>

#include "stages/glue/artifact.h"
#include "stages/core/spatial/triangle_bvh.h"
#include "stages/core/sphere/uv_aspect.h"
#include "stages/core/sphere/uv_map.h"
#include "stages/stages.h"
#include "stages/glue/uv_channels.h"

typedef struct uv_pass { int M, W; double *S, *bary; int32_t *tri; } uv_pass;

static void pass_free(uv_pass *p) {
    free(p->S), free(p->bary), free(p->tri);
    memset(p, 0, sizeof *p);
}

/* One grid pass at M × W: match and pull back the surface coordinates. */
static int run_pass(const geo_tri_bvh *b, const geo_mesh *sphere, const geo_mesh *surf, int M, int W,
                    uv_pass *p, uf_error *err) {
    pass_free(p);
    size_t n = (size_t)M * (size_t)W;
    double *g = malloc(sizeof *g * 3 * n);
    p->S = malloc(sizeof *p->S * 3 * n), p->bary = malloc(sizeof *p->bary * 3 * n), p->tri = malloc(sizeof *p->tri * n);
    if (!g || !p->S || !p->bary || !p->tri) {
        free(g), pass_free(p);
        return UF_ERR(err, UF_ENOMEM, NULL, "out of memory for a %d x %d uv grid", M, W);
    }
    p->M = M, p->W = W;
    geo_uv_grid(M, W, g);
    geo_uv_match(b, g, n, p->tri, p->bary);
    geo_uv_interpolate(sphere->F, p->tri, p->bary, n, surf->V, 3, p->S);
    free(g);
    return 0;
}

/* The width to use and h_opt (NaN when undefined), after the first pass when needed. */
static int choose_width(uf_stage_ctx *sc, const geo_tri_bvh *b, const geo_mesh *sphere, const geo_mesh *surf,
                        int M, uv_pass *p, double *h, uf_error *err) {
    *h = NAN;
    if (!uf_param_is_null(sc, "h_opt")) {
        *h = uf_param_number(sc, "h_opt");
        int W = geo_uv_width(*h, M);
        if (!(*h > 0) || W < 2)
            return UF_ERR(err, UF_EINVAL, NULL, "h_opt '%g' gives no uv width of at least 2 columns for %d rows", *h, M);
        return W;
    }
    int rc = run_pass(b, sphere, surf, M, 2 * M, p, err);
    if (rc) return rc;
    if (!uf_param_bool(sc, "optimize_aspect_ratio")) return 2 * M;
    if (!strcmp(uf_param_string(sc, "aspect_ratio_method"), "length_ratio")) {
        geo_uv_avg avg = strcmp(uf_param_string(sc, "length_ratio_avg_fn"), "nanmedian") ? GEO_UV_NANMEAN : GEO_UV_NANMEDIAN;
        *h = geo_uv_length_ratio(p->S, M, 2 * M, avg);
    } else {
        int evals = 0;
        if ((rc = geo_uv_beltrami_opt(p->S, M, 2 * M, 0.1, 5.0, h, &evals, err))) return rc;
        uf_metric_number(sc, "beltrami_evaluations", evals);
    }
    int W = geo_uv_width(*h, M);
    if (W < 2) return UF_ERR(err, UF_ENUMERIC, NULL, "the optimised aspect ratio '%g' gives no usable uv width", *h);
    return W;
}

static int write_match(uf_stage_ctx *sc, const uv_pass *p, uf_error *err) {
    size_t n = (size_t)p->M * (size_t)p->W;
    float *uv = malloc(sizeof *uv * 3 * n);
    int64_t *tri = malloc(sizeof *tri * n);
    double *bary = malloc(sizeof *bary * 3 * n);
    geo_record *r = geo_record_new();
    int rc = uv && tri && bary && r ? 0 : UF_ERR(err, UF_ENOMEM, NULL, "out of memory for the match record");
    for (size_t i = 0; !rc && i < (size_t)p->M; i++) /* MAT arrays are column-major */
        for (size_t j = 0; j < (size_t)p->W; j++)
            for (size_t c = 0; c < 3; c++)
                uv[i + (size_t)p->M * (j + (size_t)p->W * c)] = (float)p->S[3 * (i * (size_t)p->W + j) + c];
    for (size_t k = 0; !rc && k < n; k++) {
        tri[k] = p->tri[k];
        for (size_t c = 0; c < 3; c++) bary[k + n * c] = p->bary[3 * k + c];
    }
    const size_t du[3] = {(size_t)p->M, (size_t)p->W, 3}, dt[2] = {1, n}, db[2] = {n, 3};
    if (!rc) rc = geo_record_add(r, "uv_map", GEO_CLASS_SINGLE, 3, du, uv, err);
    if (!rc) rc = geo_record_add(r, "uv_mesh_match_tri_inds", GEO_CLASS_INT64, 2, dt, tri, err);
    if (!rc) rc = geo_record_add(r, "uv_mesh_match_barycenter_weights", GEO_CLASS_DOUBLE, 2, db, bary, err);
    if (!rc) rc = uf_write_record_output(sc, "match", r, err);
    geo_record_free(r);
    free(uv), free(tri), free(bary);
    return rc;
}

/* Writes the row-major M×W×3 map as the uv_map volume. */
static int write_uv_map(uf_stage_ctx *sc, const uv_pass *p, uf_error *err) {
    geo_volume v;
    geo_volume_init(&v);
    int rc = geo_volume_alloc(&v, (size_t)p->M, (size_t)p->W, 3, GEO_F64, err);
    if (!rc) {
        memcpy(v.data, p->S, sizeof *p->S * 3 * (size_t)p->M * (size_t)p->W);
        v.channels_last = 1; /* three pages x, y, z of M×W: ImageJ's channels */
        rc = uf_write_volume_output(sc, "uv_map", &v, err);
    }
    geo_volume_free(&v);
    return rc;
}

static int cmp_double(const void *a, const void *b) {
    double x = *(const double *)a, y = *(const double *)b;
    return (x > y) - (x < y);
}

/* The median length on the surface of one uv pixel step along columns (dc = 1) or rows
 * (dc = 0), in the surface's units; NaN for a grid without such steps. */
static double median_step(const uv_pass *p, int dc) {
    const int M = p->M, W = p->W, nr = dc ? M : M - 1, nc = dc ? W - 1 : W;
    if (nr < 1 || nc < 1) return NAN;
    double *d = malloc(sizeof *d * (size_t)nr * (size_t)nc);
    if (!d) return NAN;
    size_t n = 0;
    for (int r = 0; r < nr; r++)
        for (int c = 0; c < nc; c++) {
            const double *a = p->S + 3 * ((size_t)r * W + c), *b = p->S + 3 * ((size_t)(r + !dc) * W + c + dc);
            d[n++] = sqrt((a[0] - b[0]) * (a[0] - b[0]) + (a[1] - b[1]) * (a[1] - b[1]) + (a[2] - b[2]) * (a[2] - b[2]));
        }
    qsort(d, n, sizeof *d, cmp_double);
    double m = n % 2 ? d[n / 2] : 0.5 * (d[n / 2 - 1] + d[n / 2]);
    free(d);
    return m;
}

/* Sphere face i := surface face i where the two hold the same three vertices (see the top). */
static void surface_corner_order(geo_mesh *sphere, const geo_mesh *surf) {
    if (sphere->nf != surf->nf) return;
    for (int f = 0; f < sphere->nf; f++) {
        int32_t *a = sphere->F + 3 * (size_t)f;
        const int32_t *b = surf->F + 3 * (size_t)f;
        int same = 1;
        for (int k = 0; k < 3; k++) same &= (a[0] == b[k]) + (a[1] == b[k]) + (a[2] == b[k]) == 1;
        if (same && a[0] != a[1] && a[1] != a[2] && a[0] != a[2]) memcpy(a, b, 3 * sizeof *a);
    }
}

int uv_map_sphere_surface_parameterization_run(uf_stage_ctx *sc, uf_error *err) {
    const int M = (int)uf_param_int(sc, "uv_grid_size");
    geo_mesh sphere, surf;
    geo_mesh_init(&sphere), geo_mesh_init(&surf);
    geo_tri_bvh b = {0};
    uv_pass p = {0};
    int rc = uf_read_mesh_input(sc, "sphere_mesh", &sphere, err);
    if (!rc) rc = uf_read_mesh_input(sc, "surface_mesh", &surf, err);
    if (!rc && sphere.nv != surf.nv)
        rc = UF_ERR(err, UF_EINVAL, NULL, "the sphere has %d vertices but the surface %d; they must share vertex indexing",
                    sphere.nv, surf.nv);
    if (!rc) surface_corner_order(&sphere, &surf);
    if (!rc) rc = geo_tri_bvh_build(sphere.V, sphere.nv, sphere.F, sphere.nf, &b, err);
    double h = NAN;
    int W = rc ? rc : choose_width(sc, &b, &sphere, &surf, M, &p, &h, err);
    if (W < 0) rc = W;
    if (!rc && p.W != W) rc = run_pass(&b, &sphere, &surf, M, W, &p, err);
    if (!rc) rc = write_uv_map(sc, &p, err);
    if (!rc) rc = write_match(sc, &p, err);
    if (!rc) rc = uv_map_write_channels(sc, &surf, sphere.F, p.tri, p.bary, M, W, err);
    if (!rc) {
        if (!isnan(h)) uf_metric_number(sc, "h_opt", h);
        uf_metric_number(sc, "uv_rows", M);
        uf_metric_number(sc, "uv_columns", W);
        if (!uf_param_is_null(sc, "voxel_size")) { /* a uv pixel's size on the surface, µm */
            const double w = uf_param_number(sc, "voxel_size");
            uf_metric_number(sc, "uv_pixel_width_um", median_step(&p, 1) * w);
            uf_metric_number(sc, "uv_pixel_height_um", median_step(&p, 0) * w);
        }
    }
    pass_free(&p);
    geo_tri_bvh_free(&b);
    geo_mesh_free(&sphere), geo_mesh_free(&surf);
    return rc;
}
