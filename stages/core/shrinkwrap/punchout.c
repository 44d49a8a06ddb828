/* stages/core/shrinkwrap/punchout.c: the per-vertex rules of the punch-out detector (curvature
 * protection, triangle quality, distance to the reference, large triangles), the
 * majority-vote face component filter, and the repair (removal, largest component, loop
 * clean-up, fan stitching, clean-up).  The voxel step is in punchout_voxels.c.
 *
 * Maths in punchout.h.  Statistics are accumulated in vertex order by one thread, so
 * the result is deterministic; only the curvature runs in parallel (and is deterministic
 * by construction, principal_curvature.h).
 */
#include "stages/core/shrinkwrap/punchout.h"

#include <math.h>
#include <stdlib.h>
#include <string.h>

#include "stages/core/base/clock.h"
#include "stages/core/base/face_measures.h"
#include "stages/core/mesh/hole_patch.h"
#include "stages/core/mesh/mesh_clean.h"
#include "stages/core/mesh/mesh_repair.h"
#include "stages/core/mesh/mesh_topology.h"
#include "stages/core/curvature/principal_curvature.h"

geo_punchout_opts geo_punchout_opts_default(void) {
    return (geo_punchout_opts){.q_thresh = 0.1, .max_dist_cutoff = 1.25, .sigma_dist_cutoff = 2,
                                 .sigma_area_cutoff = 2, .dilate_voxels = 3, .erode_voxels = 1,
                                 .close_voxels = 1, .minsize = 10, .maxsize = -1, .curvature_radius = 11,
                                 .protect_curvature = 0.01};
}

/* out[i] = mean of val over the faces at i (count[i] faces; NaN when none) */
static void average_onto_vertices(const int32_t *F, int nf, int nv, const double *val, int *count, double *out) {
    memset(count, 0, sizeof *count * (size_t)nv);
    for (int i = 0; i < nv; i++) out[i] = 0;
    for (long k = 0; k < 3L * nf; k++) out[F[k]] += val[k / 3], count[F[k]]++;
    for (int i = 0; i < nv; i++) out[i] = count[i] ? out[i] / count[i] : NAN;
}

/* NaN-ignoring mean and population standard deviation (two passes) */
static void nan_mean_std(const double *x, int n, double *mean, double *std) {
    double s = 0, ss = 0;
    int c = 0;
    for (int i = 0; i < n; i++)
        if (!isnan(x[i])) s += x[i], c++;
    *mean = c ? s / c : NAN;
    for (int i = 0; i < n; i++)
        if (!isnan(x[i])) ss += (x[i] - *mean) * (x[i] - *mean);
    *std = c ? sqrt(ss / c) : NAN;
}

/* Step 1: prot[i] = H_i > protect_curvature with outward faces. */
static int protected_vertices(const geo_mesh *m, const geo_punchout_opts *p, uint8_t *prot, uf_error *err) {
    size_t n3 = 3 * (size_t)m->nf;
    int32_t *F = malloc((n3 + 1) * sizeof *F);
    double *k1 = malloc(((size_t)m->nv + 1) * sizeof *k1), *k2 = malloc(((size_t)m->nv + 1) * sizeof *k2);
    int rc = (!F || !k1 || !k2) ? UF_ERR(err, UF_ENOMEM, NULL, "out of memory for the curvature") : 0;
    if (!rc) {
        memcpy(F, m->F, n3 * sizeof *F);
        if (geo_signed_volume(m->V, m->F, m->nf) < 0)
            for (size_t f = 0; f < n3; f += 3) {
                int32_t t = F[f + 1];
                F[f + 1] = F[f + 2], F[f + 2] = t;
            }
        rc = geo_principal_curvature(m->V, m->nv, F, m->nf, p->curvature_radius, k1, k2, err);
    }
    for (int i = 0; !rc && i < m->nv; i++) prot[i] = 0.5 * (k1[i] + k2[i]) > p->protect_curvature;
    free(F), free(k1), free(k2);
    return rc;
}

/* Step 6: faces with a flagged majority, their components, > minsize faces kept. */
static int component_filter(const geo_mesh *m, int minsize, uint8_t *flag, uf_error *err) {
    int32_t *sel = malloc(((size_t)m->nf + 1) * sizeof *sel), *Fs = malloc((3 * (size_t)m->nf + 1) * sizeof *Fs);
    int32_t *lab = malloc(((size_t)m->nf + 1) * sizeof *lab);
    int *size = NULL, n = 0, nc = 0, rc = 0;
    if (!sel || !Fs || !lab) rc = UF_ERR(err, UF_ENOMEM, NULL, "out of memory for %d faces", m->nf);
    for (int f = 0; !rc && f < m->nf; f++) {
        const int32_t *t = m->F + 3 * (size_t)f;
        if (flag[t[0]] + flag[t[1]] + flag[t[2]] >= 2) memcpy(Fs + 3 * (size_t)n, t, 3 * sizeof *t), sel[n++] = f;
    }
    if (!rc && n) rc = geo_face_components(Fs, n, lab, &nc, err);
    if (!rc && !(size = calloc((size_t)nc + 1, sizeof *size))) rc = UF_ERR(err, UF_ENOMEM, NULL, "out of memory");
    if (!rc) {
        for (int k = 0; k < n; k++) size[lab[k]]++;
        memset(flag, 0, (size_t)m->nv);
        for (int k = 0; k < n; k++)
            if (size[lab[k]] > minsize)
                for (int j = 0; j < 3; j++) flag[Fs[3 * (size_t)k + j]] = 1;
    }
    free(sel), free(Fs), free(lab), free(size);
    return rc;
}

static int check_opts(const geo_punchout_opts *p, uf_error *err) {
    if (!(p->q_thresh >= 0) || !isfinite(p->q_thresh))
        return UF_ERR(err, UF_EINVAL, NULL, "'q_thresh' must be finite and >= 0, got '%g'", p->q_thresh);
    if (!isfinite(p->max_dist_cutoff) || !isfinite(p->sigma_dist_cutoff) || !isfinite(p->sigma_area_cutoff) ||
        !isfinite(p->protect_curvature))
        return UF_ERR(err, UF_EINVAL, NULL, "the distance, area and curvature thresholds must be finite");
    if (p->dilate_voxels < 0 || p->erode_voxels < 0 || p->close_voxels < 0 || p->minsize < 0)
        return UF_ERR(err, UF_EINVAL, NULL,
                      "'dilate_voxels', 'erode_voxels' and 'minsize' must be >= 0, got '%d', '%d', '%d'", p->dilate_voxels, p->erode_voxels, p->minsize);
    if (p->dilate_voxels > 1000 || p->curvature_radius < 1)
        return UF_ERR(err, UF_EINVAL, NULL,
                      "'dilate_voxels' must be <= 1000 and the curvature radius >= 1, got '%d', '%d'", p->dilate_voxels, p->curvature_radius);
    return 0;
}

int geo_punchout_detect(const geo_mesh *m, const double *dist, const geo_punchout_opts *p, uint8_t *flag,
                        geo_punchout_stats *st, uf_error *err) {
    geo_punchout_stats dummy;
    if (!st) st = &dummy;
    memset(st, 0, sizeof *st);
    if (m->nv == 0 || m->nf == 0)
        return UF_ERR(err, UF_EINVAL, NULL, "the mesh is empty (%d vertices, %d faces)", m->nv, m->nf);
    int rc = check_opts(p, err);
    if (rc) return rc;
    int nv = m->nv, nf = m->nf;
    uint8_t *prot = malloc((size_t)nv + 1);
    double *qf = malloc(((size_t)nf + 1) * sizeof *qf), *qv = malloc(((size_t)nv + 1) * sizeof *qv);
    double *Av = malloc(((size_t)nv + 1) * sizeof *Av);
    int *cnt = malloc(((size_t)nv + 1) * sizeof *cnt);
    if (!prot || !qf || !qv || !Av || !cnt) rc = UF_ERR(err, UF_ENOMEM, NULL, "out of memory for %d vertices", nv);
    double t0 = geo_wall_seconds();
    if (!rc) rc = protected_vertices(m, p, prot, err);
    st->curvature_seconds = geo_wall_seconds() - t0;
    if (!rc) {
        geo_triangle_quality(m->V, m->F, nf, qf);
        average_onto_vertices(m->F, nf, nv, qf, cnt, qv);
        geo_doublearea(m->V, m->F, nf, qf); /* qf now holds the doubled areas */
        average_onto_vertices(m->F, nf, nv, qf, cnt, Av);
        double dm, ds, am, as;
        nan_mean_std(dist, nv, &dm, &ds);
        nan_mean_std(Av, nv, &am, &as);
        double thr = fmax(p->max_dist_cutoff, dm + p->sigma_dist_cutoff * ds);
        double athr = am + p->sigma_area_cutoff * as;
        st->dist_threshold = thr;
        for (int i = 0; i < nv; i++) {
            int bad = qv[i] < p->q_thresh || dist[i] >= thr || Av[i] > athr;
            flag[i] = bad && !prot[i];
            st->n_rule_flagged += flag[i];
            st->n_protected += prot[i];
        }
        rc = component_filter(m, p->minsize, flag, err);
    }
    if (!rc)
        for (int i = 0; i < nv; i++) st->n_component_flagged += flag[i];
    if (!rc) rc = geo_punchout_voxels(m->V, nv, p, flag, err);
    if (!rc)
        for (int i = 0; i < nv; i++) st->n_flagged += flag[i];
    free(prot), free(qf), free(qv), free(Av), free(cnt);
    return rc;
}

int geo_punchout_repair(const geo_mesh *m, const uint8_t *flag, geo_mesh *out, geo_repair_stats *st, uf_error *err) {
    geo_repair_stats dummy;
    if (!st) st = &dummy;
    memset(st, 0, sizeof *st);
    geo_mesh_free(out);
    int32_t *keep = malloc(((size_t)m->nf + 1) * sizeof *keep);
    if (!keep) return UF_ERR(err, UF_ENOMEM, NULL, "out of memory for %d faces", m->nf);
    int n = 0;
    for (int f = 0; f < m->nf; f++) {
        const int32_t *t = m->F + 3 * (size_t)f;
        if (flag[t[0]] + flag[t[1]] + flag[t[2]] < 2) keep[n++] = f;
    }
    st->faces_removed = m->nf - n;
    geo_mesh cut;
    geo_mesh_init(&cut);
    int rc = n ? geo_mesh_submesh(m, keep, n, &cut, err)
               : UF_ERR(err, UF_EINVAL, NULL, "every face of the mesh was flagged for removal (%d faces)", m->nf);
    free(keep);
    if (!rc) rc = geo_mesh_largest_component(&cut, out, &st->n_components, err);
    geo_mesh_free(&cut);
    if (!rc) rc = geo_clean_mesh_loops(out, 3, &st->loop_faces_removed, err);
    if (!rc && out->nf == 0)
        rc = UF_ERR(err, UF_EINVAL, NULL, "no face is left after removing the short boundary loops");
    long long nb = rc ? 0 : geo_boundary_edge_count(out->F, out->nf);
    if (!rc && nb < 0) rc = UF_ERR(err, UF_ENOMEM, NULL, "out of memory for the boundary edges");
    if (!rc) rc = geo_patch_holes_fanstitch(out, (int)(nb / 3 + 16), &st->holes_patched, err);
    if (!rc) rc = geo_mesh_clean(out, 1, 1, err);
    if (rc) geo_mesh_free(out);
    return rc;
}
