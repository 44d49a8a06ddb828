/* tests/core/cmcf_fixtures.h: small meshes for the cMCF tests — tetrahedron, cube,
 * icosphere, torus, a minimal OBJ reader (v / f lines) and a MAT double reader (matio).
 * Static functions, included by each test file that needs them. */
#ifndef UF_TESTS_CORE_CMCF_FIXTURES_H
#define UF_TESTS_CORE_CMCF_FIXTURES_H

#include <math.h>
#include <stdint.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

typedef struct fx_mesh {
    double *V;
    int32_t *F;
    int nv, nf;
} fx_mesh;

static inline void fx_free(fx_mesh *m) {
    free(m->V), free(m->F);
    memset(m, 0, sizeof *m);
}

static inline fx_mesh fx_make(const double *V, int nv, const int32_t *F, int nf) {
    fx_mesh m = {malloc(sizeof(double) * 3 * (size_t)nv), malloc(sizeof(int32_t) * 3 * (size_t)nf), nv, nf};
    memcpy(m.V, V, sizeof(double) * 3 * (size_t)nv);
    memcpy(m.F, F, sizeof(int32_t) * 3 * (size_t)nf);
    return m;
}

static inline fx_mesh fx_tetrahedron(void) {
    static const double V[] = {0, 0, 0, 1, 0, 0, 0, 1, 0, 0, 0, 1};
    static const int32_t F[] = {0, 2, 1, 0, 1, 3, 0, 3, 2, 1, 2, 3};
    return fx_make(V, 4, F, 4);
}

static inline fx_mesh fx_cube(void) {
    static const double V[] = {0, 0, 0, 1, 0, 0, 1, 1, 0, 0, 1, 0, 0, 0, 1, 1, 0, 1, 1, 1, 1, 0, 1, 1};
    static const int32_t F[] = {0, 2, 1, 0, 3, 2, 4, 5, 6, 4, 6, 7, 0, 1, 5, 0, 5, 4,
                                1, 2, 6, 1, 6, 5, 2, 3, 7, 2, 7, 6, 3, 0, 4, 3, 4, 7};
    return fx_make(V, 8, F, 12);
}

/* icosphere: icosahedron subdivided `sub` times (midpoints projected), radius r, centre c */
static inline fx_mesh fx_icosphere(int sub, double r, const double c[3]) {
    const double t = (1.0 + sqrt(5.0)) / 2.0;
    double v0[] = {-1, t, 0, 1, t, 0, -1, -t, 0, 1, -t, 0, 0, -1, t, 0, 1, t,
                   0, -1, -t, 0, 1, -t, t, 0, -1, t, 0, 1, -t, 0, -1, -t, 0, 1};
    int32_t f0[] = {0, 11, 5, 0, 5, 1, 0, 1, 7, 0, 7, 10, 0, 10, 11, 1, 5, 9, 5, 11, 4, 11, 10, 2,
                    10, 7, 6, 7, 1, 8, 3, 9, 4, 3, 4, 2, 3, 2, 6, 3, 6, 8, 3, 8, 9, 4, 9, 5,
                    2, 4, 11, 6, 2, 10, 8, 6, 7, 9, 8, 1};
    int nv = 12, nf = 20;
    int maxv = 12 * 4 * (1 << (2 * sub)), maxf = 20 * (1 << (2 * sub));
    double *V = malloc(sizeof(double) * 3 * (size_t)maxv);
    int32_t *F = malloc(sizeof(int32_t) * 3 * (size_t)maxf);
    memcpy(V, v0, sizeof v0), memcpy(F, f0, sizeof f0);
    for (int i = 0; i < 12; i++) {
        double n = sqrt(V[3 * i] * V[3 * i] + V[3 * i + 1] * V[3 * i + 1] + V[3 * i + 2] * V[3 * i + 2]);
        for (int d = 0; d < 3; d++) V[3 * i + d] /= n;
    }
    for (int s = 0; s < sub; s++) { /* midpoints projected at every level, as trimesh */
        int32_t *key = malloc(sizeof(int32_t) * 3 * (size_t)nf * 2), *val = key + 3 * nf;
        int nk = 0;
        int32_t *G = malloc(sizeof(int32_t) * 12 * (size_t)nf);
        for (int f = 0; f < nf; f++) {
            int32_t m[3];
            for (int e = 0; e < 3; e++) {
                int a = F[3 * f + e], b = F[3 * f + (e + 1) % 3];
                int lo = a < b ? a : b, hi = a < b ? b : a, id = -1;
                for (int k = 0; k < nk; k++)
                    if (key[k] == lo * 1000003 + hi) id = val[k];
                if (id < 0) {
                    id = nv++;
                    double n = 0;
                    for (int d = 0; d < 3; d++) V[3 * id + d] = 0.5 * (V[3 * a + d] + V[3 * b + d]), n += V[3 * id + d] * V[3 * id + d];
                    for (int d = 0; d < 3; d++) V[3 * id + d] /= sqrt(n);
                    key[nk] = lo * 1000003 + hi, val[nk++] = id;
                }
                m[e] = id;
            }
            int32_t a = F[3 * f], b = F[3 * f + 1], c2 = F[3 * f + 2];
            int32_t q[12] = {a, m[0], m[2], b, m[1], m[0], c2, m[2], m[1], m[0], m[1], m[2]};
            memcpy(G + 12 * f, q, sizeof q);
        }
        free(key);
        free(F);
        F = G, nf *= 4;
        F = realloc(F, sizeof(int32_t) * 3 * (size_t)(maxf > nf ? maxf : nf));
    }
    for (int i = 0; i < nv; i++) {
        double n = sqrt(V[3 * i] * V[3 * i] + V[3 * i + 1] * V[3 * i + 1] + V[3 * i + 2] * V[3 * i + 2]);
        for (int d = 0; d < 3; d++) V[3 * i + d] = c[d] + r * V[3 * i + d] / n;
    }
    fx_mesh m = {V, F, nv, nf};
    return m;
}

/* torus: nu×nv grid, radii R > r, centred at c */
static inline fx_mesh fx_torus(int nu, int nw, double R, double r, const double c[3]) {
    fx_mesh m = {malloc(sizeof(double) * 3 * (size_t)(nu * nw)), malloc(sizeof(int32_t) * 6 * (size_t)(nu * nw)),
                 nu * nw, 2 * nu * nw};
    for (int i = 0; i < nu; i++)
        for (int j = 0; j < nw; j++) {
            double a = 2 * M_PI * i / nu, b = 2 * M_PI * j / nw;
            double *p = m.V + 3 * (i * nw + j);
            p[0] = c[0] + (R + r * cos(b)) * cos(a), p[1] = c[1] + (R + r * cos(b)) * sin(a), p[2] = c[2] + r * sin(b);
            int i1 = (i + 1) % nu, j1 = (j + 1) % nw;
            int32_t *f = m.F + 6 * (i * nw + j);
            f[0] = i * nw + j, f[1] = i1 * nw + j, f[2] = i1 * nw + j1;
            f[3] = i * nw + j, f[4] = i1 * nw + j1, f[5] = i * nw + j1;
        }
    return m;
}

/* "v x y z ..." and "f a b c" (1-based; a/b/c forms: first number) lines only */
static inline int fx_read_obj(const char *path, fx_mesh *m) {
    FILE *fp = fopen(path, "r");
    if (!fp) return -1;
    int cv = 1024, cf = 1024;
    m->V = malloc(sizeof(double) * 3 * (size_t)cv), m->F = malloc(sizeof(int32_t) * 3 * (size_t)cf);
    m->nv = m->nf = 0;
    char line[512];
    while (fgets(line, sizeof line, fp)) {
        if (line[0] == 'v' && line[1] == ' ') {
            if (m->nv == cv) cv *= 2, m->V = realloc(m->V, sizeof(double) * 3 * (size_t)cv);
            double *p = m->V + 3 * m->nv++;
            if (sscanf(line + 2, "%lf %lf %lf", p, p + 1, p + 2) != 3) return fclose(fp), -1;
        } else if (line[0] == 'f' && line[1] == ' ') {
            if (m->nf == cf) cf *= 2, m->F = realloc(m->F, sizeof(int32_t) * 3 * (size_t)cf);
            int32_t *f = m->F + 3 * m->nf++;
            char *s = line + 2;
            for (int k = 0; k < 3; k++) {
                long x = strtol(s, &s, 10);
                while (*s && *s != ' ' && *s != '\t') s++;
                f[k] = (int32_t)(x - 1);
            }
        }
    }
    fclose(fp);
    return 0;
}

/* next whitespace-separated token of an OFF file, skipping '#' comments */
static inline int fx_tok(FILE *fp, char *buf, int n) {
    int c, k = 0;
    for (;;) {
        c = fgetc(fp);
        if (c == '#')
            while (c != '\n' && c != EOF) c = fgetc(fp);
        if (c == EOF) return -1;
        if (c != ' ' && c != '\n' && c != '\t' && c != '\r') break;
    }
    while (c != EOF && c != ' ' && c != '\n' && c != '\t' && c != '\r' && k < n - 1) buf[k++] = (char)c, c = fgetc(fp);
    buf[k] = 0;
    return 0;
}

/* OFF: "OFF", counts, vertices, then faces "3 a b c" (triangles only) */
static inline int fx_read_off(const char *path, fx_mesh *m) {
    FILE *fp = fopen(path, "r");
    if (!fp) return -1;
    char t[64];
    int ok = !fx_tok(fp, t, 64) && !strcmp(t, "OFF");
    ok = ok && !fx_tok(fp, t, 64), m->nv = atoi(t);
    ok = ok && !fx_tok(fp, t, 64), m->nf = atoi(t);
    ok = ok && !fx_tok(fp, t, 64);
    if (!ok) return fclose(fp), -1;
    m->V = malloc(sizeof(double) * 3 * (size_t)m->nv), m->F = malloc(sizeof(int32_t) * 3 * (size_t)m->nf);
    for (int i = 0; i < 3 * m->nv; i++) {
        if (fx_tok(fp, t, 64)) return fclose(fp), -1;
        m->V[i] = strtod(t, NULL);
    }
    for (int f = 0; f < m->nf; f++) {
        if (fx_tok(fp, t, 64) || atoi(t) != 3) return fclose(fp), -1;
        for (int k = 0; k < 3; k++) {
            if (fx_tok(fp, t, 64)) return fclose(fp), -1;
            m->F[3 * f + k] = atoi(t);
        }
    }
    fclose(fp);
    return 0;
}

/* Euler number V − E + F (referenced vertices, unique undirected edges), as trimesh */
static inline int fx_euler(const fx_mesh *m) {
    long *e = malloc(sizeof(long) * 3 * (size_t)m->nf);
    for (int f = 0; f < m->nf; f++)
        for (int k = 0; k < 3; k++) {
            long a = m->F[3 * f + k], b = m->F[3 * f + (k + 1) % 3];
            e[3 * f + k] = a < b ? a * m->nv + b : b * m->nv + a;
        }
    int ne = 0;
    for (int i = 0; i < 3 * m->nf; i++) {
        int dup = 0;
        for (int j = 0; j < i && !dup; j++) dup = e[j] == e[i];
        ne += !dup;
    }
    free(e);
    char *used = calloc((size_t)m->nv, 1);
    int nu = 0;
    for (int k = 0; k < 3 * m->nf; k++) nu += !used[m->F[k]], used[m->F[k]] = 1;
    free(used);
    return nu - ne + m->nf;
}

#endif
