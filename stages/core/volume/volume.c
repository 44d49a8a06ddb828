/* stages/core/volume/volume.c: the dense 3D volume type: allocation, copy, transpose, 0/255 form.
 *
 * Sizes are checked before anything is allocated: the element count and byte size must not
 * overflow size_t, and the byte size must not exceed the machine's physical memory (a
 * volume larger than RAM would only thrash or be killed later, so it is refused with a
 * message naming the shape).  Everything else here is plain loops over C-order data.
 */
#include "stages/core/volume/volume.h"

#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <unistd.h>

static const char *const kDtypeNames[] = {"uint8", "uint16", "float32", "float64"};

size_t geo_dtype_size(geo_dtype t) {
    switch (t) {
    case GEO_U8: return 1;
    case GEO_U16: return 2;
    case GEO_F32: return 4;
    case GEO_F64: return 8;
    }
    return 0;
}

const char *geo_dtype_name(geo_dtype t) {
    return (unsigned)t < sizeof kDtypeNames / sizeof kDtypeNames[0] ? kDtypeNames[t] : "unknown";
}

void geo_volume_init(geo_volume *v) {
    memset(v, 0, sizeof *v);
    v->spacing[0] = v->spacing[1] = v->spacing[2] = 1.0;
    v->components = 1;
}

void geo_volume_free(geo_volume *v) {
    if (!v) return;
    free(v->data);
    geo_volume_init(v);
}

size_t geo_volume_components(const geo_volume *v) {
    return v->components ? v->components : 1;
}

size_t geo_volume_count(const geo_volume *v) {
    return v->data ? v->dims[0] * v->dims[1] * v->dims[2] * geo_volume_components(v) : 0;
}

/* Physical memory in bytes, or 0 when the system does not say. */
static size_t physical_memory(void) {
    long pages = sysconf(_SC_PHYS_PAGES), page = sysconf(_SC_PAGESIZE);
    if (pages <= 0 || page <= 0) return 0;
    if ((unsigned long)pages > SIZE_MAX / (unsigned long)page) return SIZE_MAX;
    return (size_t)pages * (size_t)page;
}

int geo_volume_bytes(size_t n0, size_t n1, size_t n2, geo_dtype t, size_t *bytes, uf_error *err) {
    size_t es = geo_dtype_size(t);
    if (!es) return UF_ERR(err, UF_EINVAL, NULL, "unknown volume dtype %d", (int)t);
    if (!n0 || !n1 || !n2)
        return UF_ERR(err, UF_EINVAL, NULL, "volume shape '%zux%zux%zu' has a zero dimension",
                      n0, n1, n2);
    if (n1 > SIZE_MAX / n0 || n2 > SIZE_MAX / (n0 * n1) || es > SIZE_MAX / (n0 * n1 * n2))
        return UF_ERR(err, UF_ENOMEM, NULL,
                      "volume shape '%zux%zux%zu' of %s overflows the address space", n0, n1,
                      n2, geo_dtype_name(t));
    *bytes = n0 * n1 * n2 * es;
    return 0;
}

int geo_volume_bytes_c(size_t n0, size_t n1, size_t n2, size_t C, geo_dtype t, size_t *bytes, uf_error *err) {
    if (!C) return UF_ERR(err, UF_EINVAL, NULL, "a volume needs at least one component per voxel");
    int rc = geo_volume_bytes(n0, n1, n2, t, bytes, err);
    if (rc) return rc;
    if (*bytes > SIZE_MAX / C)
        return UF_ERR(err, UF_ENOMEM, NULL, "volume shape '%zux%zux%zux%zu' of %s overflows the address space", n0, n1,
                      n2, C, geo_dtype_name(t));
    *bytes *= C;
    return 0;
}

int geo_volume_dims_count(const size_t dims[3], size_t *n, uf_error *err) {
    size_t c = 1;
    for (int d = 0; d < 3; d++) {
        if (dims[d] == 0) return UF_ERR(err, UF_EINVAL, NULL, "volume dimension %d is zero", d);
        if (c > SIZE_MAX / dims[d] / sizeof(double))
            return UF_ERR(err, UF_ENOMEM, NULL, "volume %zux%zux%zu is too large", dims[0], dims[1], dims[2]);
        c *= dims[d];
    }
    *n = c;
    return 0;
}

/* The shape as text: "n0xn1xn2", with "xC" when C > 1. */
static void shape_text(size_t n0, size_t n1, size_t n2, size_t C, char *out, size_t n) {
    if (C > 1) snprintf(out, n, "%zux%zux%zux%zu", n0, n1, n2, C);
    else snprintf(out, n, "%zux%zux%zu", n0, n1, n2);
}

int geo_volume_alloc_c(geo_volume *v, size_t n0, size_t n1, size_t n2, size_t C, geo_dtype t, uf_error *err) {
    size_t bytes = 0, mem;
    geo_volume_free(v);
    int rc = geo_volume_bytes_c(n0, n1, n2, C, t, &bytes, err);
    if (rc) return rc;
    char shape[100];
    shape_text(n0, n1, n2, C, shape, sizeof shape);
    mem = physical_memory();
    if (mem && bytes > mem)
        return UF_ERR(err, UF_ENOMEM, NULL,
                      "volume shape '%s' of %s needs %.3g GiB, more than this "
                      "machine's %.3g GiB of memory", shape, geo_dtype_name(t),
                      (double)bytes / 1073741824.0, (double)mem / 1073741824.0);
    v->data = calloc(1, bytes);
    if (!v->data)
        return UF_ERR(err, UF_ENOMEM, NULL, "out of memory allocating a '%s' %s volume "
                      "(%.3g GiB)", shape, geo_dtype_name(t), (double)bytes / 1073741824.0);
    v->dims[0] = n0;
    v->dims[1] = n1;
    v->dims[2] = n2;
    v->components = C;
    v->dtype = t;
    return 0;
}

int geo_volume_alloc(geo_volume *v, size_t n0, size_t n1, size_t n2, geo_dtype t, uf_error *err) {
    return geo_volume_alloc_c(v, n0, n1, n2, 1, t, err);
}

int geo_volume_copy(geo_volume *dst, const geo_volume *src, uf_error *err) {
    int rc = geo_volume_alloc_c(dst, src->dims[0], src->dims[1], src->dims[2], geo_volume_components(src), src->dtype, err);
    if (rc) return rc;
    memcpy(dst->data, src->data, geo_volume_count(src) * geo_dtype_size(src->dtype));
    memcpy(dst->spacing, src->spacing, sizeof dst->spacing);
    dst->calibrated = src->calibrated;
    dst->channels_last = src->channels_last;
    return 0;
}

void geo_volume_set_spacing(geo_volume *v, const double spacing[3]) {
    memcpy(v->spacing, spacing, sizeof v->spacing);
    v->calibrated = 1;
}

/* Copies the output block j0 ∈ [a0,b0) × j1 ∈ [a1,b1) × j2 ∈ [a2,b2) of a transpose, with
 * input strides s[k] (in elements) for output axis k and output sizes m1, m2. */
#define TRANSPOSE_BLOCK(T)                                                                   \
    do {                                                                                     \
        const T *src_ = in->data;                                                            \
        T *dst_ = out->data;                                                                 \
        for (size_t j0 = a[0]; j0 < b[0]; j0++)                                              \
            for (size_t j1 = a[1]; j1 < b[1]; j1++) {                                        \
                const T *row_ = src_ + j0 * s[0] + j1 * s[1];                                \
                T *o_ = dst_ + (j0 * m[1] + j1) * m[2];                                      \
                for (size_t j2 = a[2]; j2 < b[2]; j2++) o_[j2] = row_[j2 * s[2]];            \
            }                                                                                \
    } while (0)

/* out[j0,j1,j2] = in[i] where i[perm[k]] = j[k] (numpy's a.transpose(perm)); the input
 * offset of output index j is Σ_k j_k · stride_in[perm[k]], with C-order input strides
 * (n1·n2, n2, 1).  The output is written in order; when the input's contiguous axis is
 * not the output's last, the two axes are walked in 64×64 tiles so that both the reads
 * and the writes stay in cache. */
int geo_volume_transpose(const geo_volume *in, const int perm[3], geo_volume *out, uf_error *err) {
    int seen[3] = {0, 0, 0};
    for (int k = 0; k < 3; k++) {
        if (perm[k] < 0 || perm[k] > 2 || seen[perm[k]]++)
            return UF_ERR(err, UF_EINVAL, NULL, "axes '(%d,%d,%d)' are not a permutation of (0,1,2)",
                          perm[0], perm[1], perm[2]);
    }
    if (in == out) return UF_ERR(err, UF_EINVAL, NULL, "transpose cannot work in place");
    const size_t stride_in[3] = {in->dims[1] * in->dims[2], in->dims[2], 1};
    const size_t m[3] = {in->dims[perm[0]], in->dims[perm[1]], in->dims[perm[2]]};
    const size_t s[3] = {stride_in[perm[0]], stride_in[perm[1]], stride_in[perm[2]]};
    const size_t C = geo_volume_components(in);
    int rc = geo_volume_alloc_c(out, m[0], m[1], m[2], C, in->dtype, err);
    if (rc) return rc;
    for (int k = 0; k < 3; k++) out->spacing[k] = in->spacing[perm[k]];
    out->calibrated = in->calibrated;
    if (C > 1) { /* each voxel's C values move together: plain loops, a memcpy per voxel */
        const size_t vb = C * geo_dtype_size(in->dtype);
        const unsigned char *src = in->data;
        unsigned char *dst = out->data;
        for (size_t j0 = 0; j0 < m[0]; j0++)
            for (size_t j1 = 0; j1 < m[1]; j1++)
                for (size_t j2 = 0; j2 < m[2]; j2++)
                    memcpy(dst + ((j0 * m[1] + j1) * m[2] + j2) * vb, src + (j0 * s[0] + j1 * s[1] + j2 * s[2]) * vb, vb);
        return 0;
    }
    enum { TILE = 64 };
    const int q = perm[0] == 2 ? 0 : perm[1] == 2 ? 1 : 2; /* output axis of the input's last */
    const int r = q == 2 ? 0 : 1 - q;                         /* the remaining axis when q < 2 */
    const size_t nr = q == 2 ? 1 : m[r], tq = q == 2 ? m[2] : TILE, t2 = tq;
    for (size_t ir = 0; ir < nr; ir++) /* one r slice at a time keeps a tile in cache */
        for (size_t aq = 0; aq < m[q]; aq += tq)
            for (size_t a2 = 0; a2 < m[2]; a2 += t2) {
                size_t a[3] = {0, 0, a2}, b[3] = {m[0], m[1], a2 + t2 < m[2] ? a2 + t2 : m[2]};
                if (q != 2) {
                    a[q] = aq;
                    b[q] = aq + tq < m[q] ? aq + tq : m[q];
                    a[r] = ir;
                    b[r] = ir + 1;
                }
                switch (in->dtype) {
                case GEO_U8: TRANSPOSE_BLOCK(uint8_t); break;
                case GEO_U16: TRANSPOSE_BLOCK(uint16_t); break;
                case GEO_F32: TRANSPOSE_BLOCK(float); break;
                case GEO_F64: TRANSPOSE_BLOCK(double); break;
                }
            }
    return 0;
}

/* out = 255 where in != 0 (NaN counts as non-zero, as numpy's astype(bool)), else 0. */
int geo_volume_to_u8_255(const geo_volume *in, geo_volume *out, uf_error *err) {
    if (in == out) return UF_ERR(err, UF_EINVAL, NULL, "to_u8_255 cannot work in place");
    int rc = geo_volume_alloc_c(out, in->dims[0], in->dims[1], in->dims[2], geo_volume_components(in), GEO_U8, err);
    if (rc) return rc;
    memcpy(out->spacing, in->spacing, sizeof out->spacing);
    out->calibrated = in->calibrated;
    const size_t n = geo_volume_count(in);
    uint8_t *o = out->data;
    switch (in->dtype) {
    case GEO_U8: {
        const uint8_t *p = in->data;
        for (size_t i = 0; i < n; i++) o[i] = p[i] ? 255 : 0;
        break;
    }
    case GEO_U16: {
        const uint16_t *p = in->data;
        for (size_t i = 0; i < n; i++) o[i] = p[i] ? 255 : 0;
        break;
    }
    case GEO_F32: {
        const float *p = in->data;
        for (size_t i = 0; i < n; i++) o[i] = p[i] != 0.0f ? 255 : 0;
        break;
    }
    case GEO_F64: {
        const double *p = in->data;
        for (size_t i = 0; i < n; i++) o[i] = p[i] != 0.0 ? 255 : 0;
        break;
    }
    }
    return 0;
}
