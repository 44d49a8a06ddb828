/* stages/core/mesh/mesh.c: the geo_mesh type — allocation, copy, named scalars, invariants.
 *
 * A mesh owns every array it points to; every function leaves a failed output empty (a
 * freshly initialised struct), so a caller frees exactly once whatever happened.
 */
#include "stages/core/mesh/mesh.h"

#include <math.h>
#include <stdlib.h>
#include <string.h>

void geo_mesh_init(geo_mesh *m) {
    memset(m, 0, sizeof *m);
}

void geo_mesh_free(geo_mesh *m) {
    if (!m) return;
    free(m->V);
    free(m->F);
    free(m->rgba);
    for (int i = 0; i < m->n_scalars; i++) {
        free(m->scalar_names[i]);
        free(m->scalars[i]);
    }
    free(m->scalar_names);
    free(m->scalars);
    geo_mesh_init(m);
}

int geo_mesh_alloc(geo_mesh *m, int nv, int nf, uf_error *err) {
    geo_mesh_free(m);
    if (nv < 0 || nf < 0 || nv > GEO_MESH_MAX_ELEMS || nf > GEO_MESH_MAX_ELEMS)
        return UF_ERR(err, UF_ENOMEM, NULL, "mesh of %d vertices and %d faces is too large", nv, nf);
    /* calloc(0) may return NULL: allocate at least one element so NULL means failure */
    m->V = calloc((size_t)(nv ? nv : 1) * 3, sizeof *m->V);
    m->F = calloc((size_t)(nf ? nf : 1) * 3, sizeof *m->F);
    if (!m->V || !m->F) {
        geo_mesh_free(m);
        return UF_ERR(err, UF_ENOMEM, NULL, "out of memory for a mesh of %d vertices and %d faces", nv, nf);
    }
    m->nv = nv;
    m->nf = nf;
    return 0;
}

static void *dup_bytes(const void *src, size_t n) {
    void *p = malloc(n ? n : 1);
    if (p && n) memcpy(p, src, n);
    return p;
}

int geo_mesh_copy(geo_mesh *dst, const geo_mesh *src, uf_error *err) {
    if (dst == src) return 0;
    int rc = geo_mesh_alloc(dst, src->nv, src->nf, err);
    if (rc) return rc;
    memcpy(dst->V, src->V, (size_t)src->nv * 3 * sizeof *src->V);
    memcpy(dst->F, src->F, (size_t)src->nf * 3 * sizeof *src->F);
    if (src->rgba) {
        dst->rgba = dup_bytes(src->rgba, (size_t)src->nv * 4);
        if (!dst->rgba) goto oom;
    }
    for (int i = 0; i < src->n_scalars; i++)
        if (geo_mesh_set_scalar(dst, src->scalar_names[i], src->scalars[i], err)) {
            geo_mesh_free(dst);
            return err ? err->code : UF_ENOMEM;
        }
    return 0;
oom:
    geo_mesh_free(dst);
    return UF_ERR(err, UF_ENOMEM, NULL, "out of memory copying a mesh");
}

/* Scalar names become PLY property names: a letter or '_', then letters, digits, '_'. */
static int valid_scalar_name(const char *s) {
    if (!s || !*s || strlen(s) > 64) return 0;
    if (!(s[0] == '_' || (s[0] >= 'a' && s[0] <= 'z') || (s[0] >= 'A' && s[0] <= 'Z'))) return 0;
    for (const char *p = s; *p; p++)
        if (!(*p == '_' || (*p >= 'a' && *p <= 'z') || (*p >= 'A' && *p <= 'Z') || (*p >= '0' && *p <= '9')))
            return 0;
    return 1;
}

int geo_mesh_set_scalar(geo_mesh *m, const char *name, const double *values, uf_error *err) {
    if (!valid_scalar_name(name))
        return UF_ERR(err, UF_EINVAL, NULL, "invalid vertex scalar name '%.64s'", name ? name : "");
    double *copy = dup_bytes(values, (size_t)m->nv * sizeof *values);
    if (!copy) return UF_ERR(err, UF_ENOMEM, NULL, "out of memory for vertex scalar '%s'", name);
    for (int i = 0; i < m->n_scalars; i++)
        if (strcmp(m->scalar_names[i], name) == 0) {
            free(m->scalars[i]);
            m->scalars[i] = copy;
            return 0;
        }
    size_t n = (size_t)m->n_scalars + 1;
    char **names = realloc(m->scalar_names, n * sizeof *names);
    if (names) m->scalar_names = names;
    double **arrays = names ? realloc(m->scalars, n * sizeof *arrays) : NULL;
    if (arrays) m->scalars = arrays;
    char *nm = arrays ? dup_bytes(name, strlen(name) + 1) : NULL;
    if (!nm) {
        free(copy);
        return UF_ERR(err, UF_ENOMEM, NULL, "out of memory for vertex scalar '%s'", name);
    }
    m->scalar_names[m->n_scalars] = nm;
    m->scalars[m->n_scalars] = copy;
    m->n_scalars++;
    return 0;
}

const double *geo_mesh_scalar(const geo_mesh *m, const char *name) {
    for (int i = 0; i < m->n_scalars; i++)
        if (strcmp(m->scalar_names[i], name) == 0) return m->scalars[i];
    return NULL;
}

int geo_mesh_check(const geo_mesh *m, uf_error *err) {
    if (m->nv < 0 || m->nf < 0 || m->nv > GEO_MESH_MAX_ELEMS || m->nf > GEO_MESH_MAX_ELEMS)
        return UF_ERR(err, UF_EINVAL, NULL, "mesh counts %d vertices, %d faces out of range", m->nv, m->nf);
    if ((m->nv && !m->V) || (m->nf && !m->F))
        return UF_ERR(err, UF_EINTERNAL, NULL, "mesh arrays missing");
    for (size_t i = 0; i < (size_t)m->nv * 3; i++)
        if (!isfinite(m->V[i]))
            return UF_ERR(err, UF_EINVAL, NULL, "vertex %zu has a non-finite coordinate", i / 3);
    for (size_t i = 0; i < (size_t)m->nf * 3; i++)
        if (m->F[i] < 0 || m->F[i] >= m->nv)
            return UF_ERR(err, UF_EINVAL, NULL, "face %zu has vertex index %d out of range [0, %d)",
                          i / 3, (int)m->F[i], m->nv);
    for (int s = 0; s < m->n_scalars; s++)
        if (!valid_scalar_name(m->scalar_names[s]) || (m->nv && !m->scalars[s]))
            return UF_ERR(err, UF_EINVAL, NULL, "vertex scalar %d is malformed", s);
    return 0;
}
