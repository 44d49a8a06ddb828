/* stages/synthetic_cell.c: a synthetic blebbing cell as a 0/1 volume and its surface mesh.
 *
 * Test and example data (no u-Unwrap3D counterpart).  The cell is the region f < 0 of
 *     f = body ∪ₖ blebs ∪ filopodia − tunnels
 * sampled at the voxel centres (i0,i1,i2) of a volume in mesh axis order, where
 *   body      (|q| − 1)·min(r), q = (p − c)/r componentwise: an ellipsoid with semi-axes r
 *             (a sphere when they are equal), c the volume centre;
 *   blebs     |p − b| − ρ, joined with the polynomial smooth minimum of width k = smoothness
 *             smin(a, b) = min(a, b) − h²k/4, h = max(k − |a − b|, 0)/k (a plain min at k = 0);
 *             a bleb of radius ρ sits on the body surface point s along a random direction,
 *             b = s + protrusion·ρ·n̂(s);
 *   filopodia capsules |p − seg(s, s + L·n̂)| − r_f from random surface points (plain min);
 *   tunnels   n_handles straight holes of radius r_h along axis 0 through the body, at
 *             distance 0.45·min(r1, r2) from the centre (on the axis for one): f = max(f, r_h − d)
 *             with d the distance to the hole's axis.  Each adds one handle: the surface has
 *             Euler number 2 − 2·n_handles.
 * Directions come from splitmix64(seed); a bleb is redrawn (up to 1000 times) while it comes
 * within ρ + ρ' + k + 1 of another bleb's centre or near a tunnel, a filopodium while it
 * passes near a tunnel, a bleb or another filopodium: features that touched each other
 * besides the body would close loops (extra handles), so the genus stays what was asked for
 * and every bleb stays visible.
 * Outputs: `binary` (uint8 0/1, dims (n0,n1,n2) in mesh axis order, spacing voxel_size) and
 * `mesh`: the marching cubes surface (stages/core/isosurface/marching_cubes.h) of the binary at level
 * 0.5, coordinates in voxels (x0,x1,x2) = (i0,i1,i2), faces wound OUTWARD (positive volume,
 * the reverse of skimage's winding).  It is computed as the surface of the background 1 - b:
 * on a 0/1 volume every ambiguous face is a saddle tie, which Lewiner's tests resolve by
 * joining the positive corners, so two cell voxels touching along an edge only would be
 * joined, and the staircase of a curved wall (around a tunnel, say) would grow spurious
 * handles; joining the background instead keeps the cell 6-connected and the Euler number
 * of the voxel shape (skimage.measure.marching_cubes(1 - b, 0.5) gives the same surface).
 * With stack_voxel_size [z, y, x] µm, `stack` is the same cell sampled on that (anisotropic)
 * grid as a segmented microscope stack: uint8 0/255, pages along z (mesh axis 2), rows y,
 * columns x, calibrated (the input of workflows/segmentation_cell.yaml).
 * The same params give the same bytes.
 * Metrics: n_vertices, n_faces, euler_number, n_voxels_inside.
 */
#include <math.h>
#include <stdlib.h>
#include <string.h>

#include "stages/glue/artifact.h"
#include "stages/core/isosurface/marching_cubes.h"
#include "stages/stages.h"

typedef struct cell {
    double r[3], c[3], k, protrusion;
    int nb, nf, nh;
    double *bleb;      /* nb×4: centre, radius */
    double *filo;      /* nf×7: base, tip, radius */
    double hole[6][2]; /* tunnel axes (offsets along axes 1, 2) */
    double rh;
    size_t dims[3];
} cell;

static uint64_t splitmix64(uint64_t *s) {
    uint64_t z = (*s += 0x9E3779B97F4A7C15ull);
    z = (z ^ (z >> 30)) * 0xBF58476D1CE4E5B9ull;
    z = (z ^ (z >> 27)) * 0x94D049BB133111EBull;
    return z ^ (z >> 31);
}

static double uniform(uint64_t *s) { return (double)(splitmix64(s) >> 11) * 0x1.0p-53; }

/* A uniform direction u, the body surface point s along it and the unit normal n there. */
static void surface_point(const cell *C, uint64_t *rng, double s[3], double n[3]) {
    double z = 2 * uniform(rng) - 1, phi = 2 * M_PI * uniform(rng), w = sqrt(1 - z * z);
    double u[3] = {z, w * cos(phi), w * sin(phi)}, q = 0, nn = 0;
    for (int i = 0; i < 3; i++) q += (u[i] / C->r[i]) * (u[i] / C->r[i]);
    for (int i = 0; i < 3; i++) {
        s[i] = u[i] / sqrt(q);
        n[i] = s[i] / (C->r[i] * C->r[i]);
        nn += n[i] * n[i];
    }
    for (int i = 0; i < 3; i++) s[i] += C->c[i], n[i] /= sqrt(nn);
}

/* Distance from p to the tunnel axis h (a line along axis 0). */
static double hole_dist(const cell *C, int h, const double p[3]) {
    return hypot(p[1] - C->c[1] - C->hole[h][0], p[2] - C->c[2] - C->hole[h][1]);
}

static double seg_dist(const double p[3], const double a[3], const double b[3]) {
    double ab[3], ap[3], t = 0, l2 = 0, d2 = 0;
    for (int i = 0; i < 3; i++) ab[i] = b[i] - a[i], ap[i] = p[i] - a[i], t += ab[i] * ap[i], l2 += ab[i] * ab[i];
    t = l2 > 0 ? fmin(fmax(t / l2, 0), 1) : 0;
    for (int i = 0; i < 3; i++) d2 += (ap[i] - t * ab[i]) * (ap[i] - t * ab[i]);
    return sqrt(d2);
}

static double field(const cell *C, const double p[3]) {
    double q = 0, m = fmin(C->r[0], fmin(C->r[1], C->r[2]));
    for (int i = 0; i < 3; i++) q += ((p[i] - C->c[i]) / C->r[i]) * ((p[i] - C->c[i]) / C->r[i]);
    double f = (sqrt(q) - 1) * m;
    for (int b = 0; b < C->nb; b++) {
        const double *B = C->bleb + 4 * b;
        double g = sqrt((p[0] - B[0]) * (p[0] - B[0]) + (p[1] - B[1]) * (p[1] - B[1]) + (p[2] - B[2]) * (p[2] - B[2])) - B[3];
        double h = C->k > 0 ? fmax(C->k - fabs(f - g), 0) / C->k : 0;
        f = fmin(f, g) - h * h * C->k / 4;
    }
    for (int i = 0; i < C->nf; i++) f = fmin(f, seg_dist(p, C->filo + 7 * i, C->filo + 7 * i + 3) - C->filo[7 * i + 6]);
    for (int h = 0; h < C->nh; h++) f = fmax(f, C->rh - hole_dist(C, h, p));
    return f;
}

static int near_tunnel(const cell *C, const double p[3], double margin) {
    for (int h = 0; h < C->nh; h++)
        if (hole_dist(C, h, p) < C->rh + margin) return 1;
    return 0;
}

/* Places blebs and filopodia (radii[] has C->nb entries). */
static int place(cell *C, const double *radii, uint64_t *rng, double flen, double frad, uf_error *err) {
    double s[3], n[3];
    for (int b = 0; b < C->nb; b++) {
        double *B = C->bleb + 4 * b;
        int tries = 0, ok = 0;
        while (!ok && tries++ < 1000) {
            surface_point(C, rng, s, n);
            for (int i = 0; i < 3; i++) B[i] = s[i] + C->protrusion * radii[b] * n[i];
            B[3] = radii[b];
            ok = !near_tunnel(C, B, radii[b] + 2);
            for (int o = 0; ok && o < b; o++) {
                const double *O = C->bleb + 4 * o;
                ok = hypot(hypot(B[0] - O[0], B[1] - O[1]), B[2] - O[2]) >= B[3] + O[3] + C->k + 1;
            }
        }
        if (!ok) return UF_ERR(err, UF_EINVAL, NULL, "could not place bleb %d of %d apart from the others: fewer or smaller 'bleb_radius'", b + 1, C->nb);
    }
    for (int f = 0; f < C->nf; f++) {
        double *F = C->filo + 7 * f;
        int tries = 0, ok = 0;
        while (!ok && tries++ < 1000) {
            surface_point(C, rng, s, n);
            for (int i = 0; i < 3; i++) F[i] = s[i] - n[i], F[3 + i] = s[i] + flen * n[i];
            F[6] = frad;
            ok = 1;
            for (int t = 0; ok && t <= 8; t++) {
                double p[3];
                for (int i = 0; i < 3; i++) p[i] = F[i] + (F[3 + i] - F[i]) * t / 8;
                ok = !near_tunnel(C, p, frad + 2);
                /* apart from the blebs and the other filopodia: touching them would close a loop */
                for (int b = 0; ok && b < C->nb; b++) {
                    const double *B = C->bleb + 4 * b;
                    ok = hypot(hypot(p[0] - B[0], p[1] - B[1]), p[2] - B[2]) >= B[3] + frad + C->k + 1;
                }
                for (int o = 0; ok && o < f; o++) ok = seg_dist(p, C->filo + 7 * o, C->filo + 7 * o + 3) >= 2 * frad + 2;
            }
        }
        if (!ok) return UF_ERR(err, UF_EINVAL, NULL, "could not place filopodium %d away from the tunnels", f + 1);
    }
    return 0;
}

static int build(uf_stage_ctx *sc, cell *C, uint64_t *rng, double *flen, double *frad, uf_error *err) {
    double rmin_b = 0, rmax_b = 0;
    for (int i = 0; i < 3; i++) C->r[i] = uf_param_array_number(sc, "body_radii", i);
    C->k = uf_param_number(sc, "smoothness");
    C->protrusion = uf_param_number(sc, "bleb_protrusion");
    size_t nlist = uf_param_array_len(sc, "bleb_radii");
    C->nb = nlist ? (int)nlist : (int)uf_param_int(sc, "n_blebs");
    C->nf = (int)uf_param_int(sc, "n_filopodia");
    C->nh = (int)uf_param_int(sc, "n_handles");
    *flen = uf_param_number(sc, "filopodium_length");
    *frad = uf_param_number(sc, "filopodium_radius");
    double lo = uf_param_array_number(sc, "bleb_radius", 0), hi = uf_param_array_number(sc, "bleb_radius", 1);
    if (!nlist && lo > hi) return UF_ERR(err, UF_EINVAL, NULL, "'bleb_radius' must be [min, max], got [%g, %g]", lo, hi);
    double across = fmin(C->r[1], C->r[2]);
    C->rh = uf_param_is_null(sc, "handle_radius") ? 0.16 * across : uf_param_number(sc, "handle_radius");
    double rho = C->nh > 1 ? 0.45 * across : 0;
    if (C->nh && rho + C->rh > 0.8 * across)
        return UF_ERR(err, UF_EINVAL, NULL, "'handle_radius' %g is too large for tunnels in a body of radius %g", C->rh, across);
    if (C->nh > 1 && 2 * rho * sin(M_PI / C->nh) < 2 * C->rh + 2)
        return UF_ERR(err, UF_EINVAL, NULL, "%d tunnels of radius %g do not fit side by side: fewer 'n_handles' or a smaller 'handle_radius'", C->nh, C->rh);
    double phase = 2 * M_PI * uniform(rng);
    for (int h = 0; h < C->nh; h++) {
        double a = phase + 2 * M_PI * h / C->nh;
        C->hole[h][0] = rho * cos(a) * C->r[1] / across;
        C->hole[h][1] = rho * sin(a) * C->r[2] / across;
    }
    C->bleb = calloc((size_t)(C->nb + 1) * 4, sizeof(double));
    C->filo = calloc((size_t)(C->nf + 1) * 7, sizeof(double));
    double *radii = calloc((size_t)C->nb + 1, sizeof(double));
    if (!C->bleb || !C->filo || !radii) {
        free(radii);
        return UF_ERR(err, UF_ENOMEM, NULL, "out of memory for the cell's features");
    }
    for (int b = 0; b < C->nb; b++) {
        radii[b] = nlist ? uf_param_array_number(sc, "bleb_radii", (size_t)b) : lo + (hi - lo) * uniform(rng);
        rmax_b = fmax(rmax_b, radii[b]);
        rmin_b = b ? fmin(rmin_b, radii[b]) : radii[b];
    }
    double ext = fmax(C->nb ? rmax_b * (1 + C->protrusion) + C->k : 0, C->nf ? *flen + *frad + 1 : 0);
    long long pad = uf_param_int(sc, "padding");
    for (int i = 0; i < 3; i++) {
        C->dims[i] = 2 * (size_t)ceil(C->r[i] + ext) + 2 * (size_t)pad + 1;
        C->c[i] = (double)(C->dims[i] - 1) / 2;
    }
    int rc = place(C, radii, rng, *flen, *frad, err);
    free(radii);
    return rc;
}

static int write_mesh(uf_stage_ctx *sc, const geo_volume *v, uf_error *err) {
    /* the surface of the background 1 - b: its faces are wound towards higher values there,
     * i.e. outward of the cell, and Lewiner's saddle ties join background corners, so the
     * cell counts as 6-connected (see the banner) */
    size_t n = geo_volume_count(v);
    uint8_t *bg = malloc(n);
    if (!bg) return UF_ERR(err, UF_ENOMEM, NULL, "out of memory for a %zu-voxel volume", n);
    for (size_t i = 0; i < n; i++) bg[i] = (uint8_t)(1 - ((const uint8_t *)v->data)[i]);
    geo_mc_opts o = geo_mc_opts_default();
    double *V;
    int32_t *F;
    int nv, nf;
    int rc = geo_marching_cubes(bg, GEO_U8, v->dims, &o, &V, &nv, &F, &nf, err);
    free(bg);
    if (rc) return rc;
    geo_mesh m;
    geo_mesh_init(&m);
    m.V = V, m.F = F, m.nv = nv, m.nf = nf;
    rc = uf_write_mesh_output(sc, "mesh", &m, err);
    if (!rc) {
        /* Euler number of the closed surface: V - E + F with E = 3F/2 */
        uf_metric_number(sc, "n_vertices", nv);
        uf_metric_number(sc, "n_faces", nf);
        uf_metric_number(sc, "euler_number", nv - nf / 2);
    }
    geo_mesh_free(&m);
    return rc;
}

/* The cell as a microscope's segmented stack: sampled at stack_voxel_size [z, y, x] µm
 * (voxel (k, j, i) at (i·sx, j·sy, k·sz) µm, the same origin as the binary's voxel 0), uint8
 * 0/255, pages along z = mesh axis 2, rows y, columns x, calibrated. */
static int write_stack(uf_stage_ctx *sc, const cell *C, uf_error *err) {
    const double vs = uf_param_number(sc, "voxel_size");
    double s[3]; /* µm per stack voxel along mesh axes x, y, z */
    for (int a = 0; a < 3; a++) s[a] = uf_param_array_number(sc, "stack_voxel_size", (size_t)(2 - a));
    size_t n[3];
    for (int a = 0; a < 3; a++) n[a] = (size_t)floor((double)(C->dims[a] - 1) * vs / s[a]) + 1;
    geo_volume st;
    geo_volume_init(&st);
    int rc = geo_volume_alloc(&st, n[2], n[1], n[0], GEO_U8, err);
    for (size_t k = 0; !rc && k < n[2]; k++) {
        uint8_t *page = (uint8_t *)st.data + k * n[1] * n[0];
        for (size_t j = 0; j < n[1]; j++)
            for (size_t i = 0; i < n[0]; i++) {
                double p[3] = {(double)i * s[0] / vs, (double)j * s[1] / vs, (double)k * s[2] / vs};
                page[j * n[0] + i] = field(C, p) < 0 ? 255 : 0;
            }
        if (uf_cancelled(sc)) rc = UF_ERR(err, UF_ECANCEL, NULL, "cancelled");
    }
    if (!rc) {
        geo_volume_set_spacing(&st, (const double[3]){s[2], s[1], s[0]});
        rc = uf_write_volume_output(sc, "stack", &st, err);
    }
    geo_volume_free(&st);
    return rc;
}

int synthetic_cell_run(uf_stage_ctx *sc, uf_error *err) {
    cell C;
    memset(&C, 0, sizeof C);
    uint64_t rng = (uint64_t)uf_param_int(sc, "seed");
    double flen, frad;
    geo_volume v;
    geo_volume_init(&v);
    int rc = build(sc, &C, &rng, &flen, &frad, err);
    if (!rc) rc = geo_volume_alloc(&v, C.dims[0], C.dims[1], C.dims[2], GEO_U8, err);
    size_t inside = 0;
    for (size_t i = 0; !rc && i < C.dims[0]; i++) {
        uint8_t *slice = (uint8_t *)v.data + i * C.dims[1] * C.dims[2];
        for (size_t j = 0; j < C.dims[1]; j++)
            for (size_t k = 0; k < C.dims[2]; k++) {
                double p[3] = {(double)i, (double)j, (double)k};
                inside += slice[j * C.dims[2] + k] = field(&C, p) < 0;
            }
        uf_progress(sc, (double)(i + 1) / (double)C.dims[0]);
        if (uf_cancelled(sc)) rc = UF_ERR(err, UF_ECANCEL, NULL, "cancelled");
    }
    if (!rc) {
        double vs = uf_param_number(sc, "voxel_size");
        geo_volume_set_spacing(&v, (const double[3]){vs, vs, vs});
        rc = uf_write_volume_output(sc, "binary", &v, err);
    }
    if (!rc) rc = write_mesh(sc, &v, err);
    if (!rc && uf_param_array_len(sc, "stack_voxel_size") == 3) rc = write_stack(sc, &C, err);
    if (!rc) uf_metric_number(sc, "n_voxels_inside", (double)inside);
    geo_volume_free(&v);
    free(C.bleb);
    free(C.filo);
    return rc;
}
