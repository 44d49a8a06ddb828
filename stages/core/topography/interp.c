/* stages/core/topography/interp.c: RegularGridInterpolator look-ups on voxel grids (see interp.h).
 *
 * Every point is independent: locate the cell per axis (floor, clamped to the last cell),
 * form the corner weights in scipy's product order and add the corners in scipy's order.
 * One gather per point serves all three components of a vector field.
 */
#include "stages/core/topography/interp.h"

#include <math.h>
#include <stdlib.h>
#include <string.h>

#include "stages/core/topography/interp_spline.h"

int geo_topo_method_parse(const char *name, geo_topo_method *out, uf_error *err) {
    if (!strcmp(name, "linear") || !strcmp(name, "slinear")) return *out = GEO_TOPO_LINEAR, 0;
    if (!strcmp(name, "nearest")) return *out = GEO_TOPO_NEAREST, 0;
    if (!strcmp(name, "cubic")) return *out = GEO_TOPO_CUBIC, 0;
    if (!strcmp(name, "quintic")) return *out = GEO_TOPO_QUINTIC, 0;
    if (!strcmp(name, "pchip")) return *out = GEO_TOPO_PCHIP, 0;
    return UF_ERR(err, UF_EINVAL, NULL,
                  "unknown interpolation method '%s'; expected 'linear', 'nearest', 'slinear', 'cubic', 'quintic' or "
                  "'pchip'", name);
}

double geo_topo_cast_uint8(double x) {
    if (!(x > -2147483648.0 && x < 2147483648.0)) return 0.0; /* NaN, or cvttsd2si's 0x80000000 */
    return (double)(uint8_t)(uint32_t)(int32_t)x;
}

/* Cell and weights of one point along each axis; 0 when inside, 1 outside, 2 for NaN. */
static inline int locate(const size_t dims[3], const double q[3], size_t lo[3], double t[3]) {
    int nan = 0, out = 0;
    for (int d = 0; d < 3; d++) {
        const double x = q[d];
        if (isnan(x)) {
            nan = 1, lo[d] = 0, t[d] = 0.0;
            continue;
        }
        if (x < 0.0 || x > (double)(dims[d] - 1)) out = 1;
        double f = floor(x), top = (double)(dims[d] - 2);
        if (f < 0.0) f = 0.0;
        if (f > top) f = top;
        lo[d] = (size_t)f;
        t[d] = (x - f) / 1.0; /* (x − grid[i]) / (grid[i+1] − grid[i]) */
    }
    return nan ? 2 : out;
}

static inline double weight(const double t[3], int c) {
    const int c0 = c >> 2 & 1, c1 = c >> 1 & 1, c2 = c & 1;
    return ((1.0 * (c0 ? t[0] : 1.0 - t[0])) * (c1 ? t[1] : 1.0 - t[1])) * (c2 ? t[2] : 1.0 - t[2]);
}

static inline size_t corner(const size_t dims[3], const size_t lo[3], int c) {
    return ((lo[0] + (size_t)(c >> 2 & 1)) * dims[1] + lo[1] + (size_t)(c >> 1 & 1)) * dims[2] + lo[2] +
           (size_t)(c & 1);
}

static inline double value_at(const void *vol, geo_dtype dt, size_t e) {
    switch (dt) {
    case GEO_U8: return (double)((const uint8_t *)vol)[e];
    case GEO_U16: return (double)((const uint16_t *)vol)[e];
    case GEO_F32: return (double)((const float *)vol)[e];
    default: return ((const double *)vol)[e];
    }
}

static int check_dims(const size_t dims[3], geo_dtype dt, uf_error *err) {
    size_t c = 1;
    for (int d = 0; d < 3; d++) {
        if (dims[d] < 2)
            return UF_ERR(err, UF_EINVAL, NULL, "the grid needs at least 2 samples per axis, axis %d has %zu", d,
                          dims[d]);
        if (c > SIZE_MAX / dims[d] / geo_dtype_size(dt))
            return UF_ERR(err, UF_ENOMEM, NULL, "volume %zux%zux%zu is too large", dims[0], dims[1], dims[2]);
        c *= dims[d];
    }
    return 0;
}

/* The spline methods: fill and NaN decided first, the spline for the points inside. */
static int map_spline(const void *vol, geo_dtype dtype, const size_t dims[3], const double *pts, size_t n,
                      geo_topo_method method, int cast_uint8, double fill_value, double *out, uf_error *err) {
    unsigned char *skip = malloc(n ? n : 1);
    if (!skip) return UF_ERR(err, UF_ENOMEM, NULL, "out of memory for %zu points", n);
    for (size_t k = 0; k < n; k++) {
        size_t lo[3];
        double t[3];
        const int where = locate(dims, pts + 3 * k, lo, t);
        skip[k] = where != 0;
        if (where) out[k] = where == 2 ? NAN : fill_value;
    }
    int rc = geo_topo_spline_interp(vol, dtype, dims, pts, n, method == GEO_TOPO_QUINTIC ? 5 : 3,
                                    method == GEO_TOPO_PCHIP, skip, out, err);
    free(skip);
    for (size_t k = 0; !rc && cast_uint8 && k < n; k++) out[k] = geo_topo_cast_uint8(out[k]);
    return rc;
}

int geo_topo_map_intensity(const void *vol, geo_dtype dtype, const size_t dims[3], const double *pts, size_t n,
                           geo_topo_method method, int cast_uint8, double fill_value, double *out, uf_error *err) {
    int rc = check_dims(dims, dtype, err);
    if (rc) return rc;
    if (method == GEO_TOPO_CUBIC || method == GEO_TOPO_QUINTIC || method == GEO_TOPO_PCHIP)
        return map_spline(vol, dtype, dims, pts, n, method, cast_uint8, fill_value, out, err);
#ifdef _OPENMP
#pragma omp parallel for schedule(static)
#endif
    for (size_t k = 0; k < n; k++) {
        size_t lo[3];
        double t[3], v = 0.0;
        const int where = locate(dims, pts + 3 * k, lo, t);
        if (where == 2) v = NAN;
        else if (where == 1) v = fill_value;
        else if (method == GEO_TOPO_NEAREST) {
            const int c = (t[0] > 0.5) << 2 | (t[1] > 0.5) << 1 | (t[2] > 0.5);
            v = value_at(vol, dtype, corner(dims, lo, c));
        } else
            for (int c = 0; c < 8; c++) v = v + value_at(vol, dtype, corner(dims, lo, c)) * weight(t, c);
        out[k] = cast_uint8 ? geo_topo_cast_uint8(v) : v;
    }
    return 0;
}

geo_topo_field geo_topo_field_of(const size_t dims[3], const double *c0, const double *c1, const double *c2,
                                 size_t stride) {
    geo_topo_field f = {{dims[0], dims[1], dims[2]}, {c0, c1, c2}, stride, {0, 0, 0}, {dims[0], dims[1], dims[2]},
                        {0, 0, 0}, {dims[0], dims[1], dims[2]}};
    return f;
}

/* All three components of f at q; 1 on a miss. */
static inline int sample_one(const geo_topo_field *f, const double q[3], double v[3]) {
    size_t lo[3];
    double t[3];
    v[0] = v[1] = v[2] = 0.0;
    const int where = locate(f->dims, q, lo, t);
    if (where == 2) {
        v[0] = v[1] = v[2] = NAN;
        return 0;
    }
    if (where == 1) return 0;
    for (int d = 0; d < 3; d++)
        if (lo[d] < f->lo[d] || lo[d] + 1 >= f->hi[d]) {
            v[0] = v[1] = v[2] = NAN;
            return 1;
        }
    const size_t s = f->stride, s1 = f->sdims[1], s2 = f->sdims[2];
    const size_t b0 = lo[0] - f->origin[0], b1 = lo[1] - f->origin[1], b2 = lo[2] - f->origin[2];
    for (int c = 0; c < 8; c++) {
        const double w = weight(t, c);
        const size_t e = (((b0 + (size_t)(c >> 2 & 1)) * s1 + b1 + (size_t)(c >> 1 & 1)) * s2 + b2 + (size_t)(c & 1)) * s;
        v[0] = v[0] + f->c[0][e] * w;
        v[1] = v[1] + f->c[1][e] * w;
        v[2] = v[2] + f->c[2][e] * w;
    }
    return 0;
}

size_t geo_topo_field_sample(const geo_topo_field *f, const double *P, size_t n, double *out) {
    size_t miss = 0;
#ifdef _OPENMP
#pragma omp parallel for schedule(static) reduction(+ : miss)
#endif
    for (size_t k = 0; k < n; k++) miss += (size_t)sample_one(f, P + 3 * k, out + 3 * k);
    return miss;
}

static inline double clip(double x, double hi) { return x < 0.0 ? 0.0 : x > hi ? hi : x; }

int geo_topo_uv_depth_to_xyz(const double *T, const size_t dims[3], const double *duv, size_t n, double *xyz,
                             uf_error *err) {
    int rc = check_dims(dims, GEO_F64, err);
    if (rc) return rc;
    if (dims[0] * dims[1] * dims[2] > SIZE_MAX / 3 / sizeof(double))
        return UF_ERR(err, UF_ENOMEM, NULL, "topography space %zux%zux%zu is too large", dims[0], dims[1], dims[2]);
    const geo_topo_field f = geo_topo_field_of(dims, T, T + 1, T + 2, 3);
    const double hi[3] = {(double)(dims[0] - 1), (double)(dims[1] - 1), (double)(dims[2] - 1)};
#ifdef _OPENMP
#pragma omp parallel for schedule(static)
#endif
    for (size_t k = 0; k < n; k++) {
        const double q[3] = {clip(duv[3 * k], hi[0]), clip(duv[3 * k + 1], hi[1]), clip(duv[3 * k + 2], hi[2])};
        (void)sample_one(&f, q, xyz + 3 * k);
    }
    return 0;
}
