/* stages/measure_parameterization_distortion.c: the quality of a parameterisation —
 * meshtools.quasi_conformal_error, area_distortion_measure, MIPS_cost and angle_distortion
 * for a surface and its map with the same faces (e.g. S_ref and the conformal or
 * equiareal sphere), per face and summarised into the provenance metrics.
 *
 * The kernel is stages/core/sphere/param_distortion.h.  Output `record`: per face (1×m)
 * quasi_conformal_error, area_distortion, MIPS, area_MIPS, MIPS_plus, sigma1, sigma2, and
 * angle_distortion (m×3, degrees); the summaries mean_quasi_conformal_error (weighted by
 * the surface's areas), mean_area_distortion (unweighted, the notebooks' "mean equiareal
 * error"), mean_MIPS, mean_area_MIPS, mean_MIPS_plus, mean_abs_angle_distortion,
 * max_abs_angle_distortion — also reported as metrics.
 */
#include <stdlib.h>
#include <string.h>

#include "stages/glue/artifact.h"
#include "stages/core/sphere/param_distortion.h"
#include "stages/stages.h"

static int add_fields(geo_record *rec, const geo_param_distortion *d, uf_error *err) {
    const char *names[7] = {"quasi_conformal_error", "area_distortion", "MIPS", "area_MIPS", "MIPS_plus", "sigma1", "sigma2"};
    const double *rows[7] = {d->stretch, d->area_distortion, d->mips, d->area_mips, d->mips_plus, d->sigma1, d->sigma2};
    int rc = 0;
    for (int q = 0; q < 7 && !rc; q++) rc = geo_record_add_row(rec, names[q], rows[q], (size_t)d->nf, err);
    size_t m = (size_t)d->nf, dims[2] = {m, 3};
    double *a = rc ? NULL : malloc(sizeof *a * 3 * m);
    if (!rc && !a) rc = UF_ERR(err, UF_ENOMEM, NULL, "out of memory for %zu faces", m);
    for (size_t f = 0; !rc && f < m; f++)
        for (int k = 0; k < 3; k++) a[k * m + f] = d->angle_distortion[3 * f + k];
    if (!rc) rc = geo_record_add(rec, "angle_distortion", GEO_CLASS_DOUBLE, 2, dims, a, err);
    free(a);
    return rc;
}

int measure_parameterization_distortion_run(uf_stage_ctx *sc, uf_error *err) {
    double theta = uf_param_number(sc, "area_mips_theta");
    int norm = uf_param_bool(sc, "norm_pts");
    geo_mesh a, b;
    geo_mesh_init(&a), geo_mesh_init(&b);
    geo_param_distortion d;
    memset(&d, 0, sizeof d);
    geo_record *rec = geo_record_new();
    int rc = rec ? uf_read_mesh_input(sc, "mesh", &a, err) : UF_ERR(err, UF_ENOMEM, NULL, "out of memory");
    if (!rc) rc = uf_read_mesh_input(sc, "param", &b, err);
    if (!rc && (a.nv != b.nv || a.nf != b.nf || memcmp(a.F, b.F, sizeof(int32_t) * 3 * (size_t)a.nf)))
        rc = UF_ERR(err, UF_EINVAL, NULL, "'mesh' (%d vertices, %d faces) and 'param' (%d, %d) must have the same "
                    "faces and vertex order", a.nv, a.nf, b.nv, b.nf);
    if (!rc) rc = geo_param_distortion_measure(a.V, b.V, a.nv, a.F, a.nf, theta, norm, &d, err);
    const char *sn[7] = {"mean_quasi_conformal_error", "mean_area_distortion", "mean_MIPS", "mean_area_MIPS",
                         "mean_MIPS_plus", "mean_abs_angle_distortion", "max_abs_angle_distortion"};
    const double sv[7] = {d.mean_stretch, d.mean_area_distortion, d.mean_mips, d.mean_area_mips, d.mean_mips_plus,
                          d.mean_abs_angle_distortion, d.max_abs_angle_distortion};
    if (!rc) rc = add_fields(rec, &d, err);
    for (int q = 0; q < 7 && !rc; q++) rc = geo_record_add_double(rec, sn[q], sv[q], err);
    if (!rc) rc = uf_write_record_output(sc, "record", rec, err);
    for (int q = 0; q < 7 && !rc; q++) uf_metric_number(sc, sn[q], sv[q]);
    geo_record_free(rec);
    geo_param_distortion_free(&d);
    geo_mesh_free(&a), geo_mesh_free(&b);
    return rc;
}
