/* stages/core/topography/interp.c: RegularGridInterpolator look-ups on voxel grids (see interp.h).
 *
 * Every point is independent: locate the cell per axis (floor, clamped to the last cell),
 * form the corner weights in scipy's product order and add the corners in scipy's order.
 * One gather per point serves all three components of a vector field.
 */
#include "stages/core/topography/interp.h"

#include <math.h>
#include <string.h>

int geo_topo_method_parse(const char *name, geo_topo_method *out, uf_error *err) {
    if (!strcmp(name, "linear") || !strcmp(name, "slinear")) return *out = GEO_TOPO_LINEAR, 0;
    if (!strcmp(name, "nearest")) return *out = GEO_TOPO_NEAREST, 0;
    if (!strcmp(name, "cubic") || !strcmp(name, "quintic") || !strcmp(name, "pchip"))
        return UF_ERR(err, UF_EINVAL, NULL, "interpolation method '%s' is not implemented; use 'linear' or 'nearest'",
                      name);
    return UF_ERR(err, UF_EINVAL, NULL, "unknown interpolation method '%s'; expected 'linear' or 'nearest'", name);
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

int geo_topo_map_intensity(const void *vol, geo_dtype dtype, const size_t dims[3], const double *pts, size_t n,
                           geo_topo_method method, int cast_uint8, double fill_value, double *out, uf_error *err) {
    int rc = check_dims(dims, dtype, err);
    if (rc) return rc;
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

/* All three components of f at q. */
static inline void sample_one(const geo_topo_field *f, const double q[3], double v[3]) {
    size_t lo[3];
    double t[3];
    v[0] = v[1] = v[2] = 0.0;
    const int where = locate(f->dims, q, lo, t);
    if (where == 2) {
        v[0] = v[1] = v[2] = NAN;
        return;
    }
    if (where == 1) return;
    const size_t s = f->stride;
    for (int c = 0; c < 8; c++) {
        const double w = weight(t, c);
        const size_t e = corner(f->dims, lo, c) * s;
        v[0] = v[0] + f->c[0][e] * w;
        v[1] = v[1] + f->c[1][e] * w;
        v[2] = v[2] + f->c[2][e] * w;
    }
}

void geo_topo_field_sample(const geo_topo_field *f, const double *P, size_t n, double *out) {
#ifdef _OPENMP
#pragma omp parallel for schedule(static)
#endif
    for (size_t k = 0; k < n; k++) sample_one(f, P + 3 * k, out + 3 * k);
}

static inline double clip(double x, double hi) { return x < 0.0 ? 0.0 : x > hi ? hi : x; }

int geo_topo_uv_depth_to_xyz(const double *T, const size_t dims[3], const double *duv, size_t n, double *xyz,
                             uf_error *err) {
    int rc = check_dims(dims, GEO_F64, err);
    if (rc) return rc;
    if (dims[0] * dims[1] * dims[2] > SIZE_MAX / 3 / sizeof(double))
        return UF_ERR(err, UF_ENOMEM, NULL, "topography space %zux%zux%zu is too large", dims[0], dims[1], dims[2]);
    const geo_topo_field f = {{dims[0], dims[1], dims[2]}, {T, T + 1, T + 2}, 3};
    const double hi[3] = {(double)(dims[0] - 1), (double)(dims[1] - 1), (double)(dims[2] - 1)};
#ifdef _OPENMP
#pragma omp parallel for schedule(static)
#endif
    for (size_t k = 0; k < n; k++) {
        const double q[3] = {clip(duv[3 * k], hi[0]), clip(duv[3 * k + 1], hi[1]), clip(duv[3 * k + 2], hi[2])};
        sample_one(&f, q, xyz + 3 * k);
    }
    return 0;
}
