/* tests/core/icosphere.h: trimesh's icosphere for tests — the regular icosahedron (vertices
 * (±1, ±φ, 0) and cyclic permutations, normalised) subdivided `levels` times by edge
 * midpoints re-projected onto the unit sphere, then scaled by R and moved to centre c.
 * Header-only (static functions) so that several tests can share it. */
#ifndef UF_TESTS_CORE_ICOSPHERE_H
#define UF_TESTS_CORE_ICOSPHERE_H

#include <math.h>
#include <stdint.h>
#include <stdlib.h>
#include <string.h>

/* Midpoint cache: an open-addressing table from the vertex pair to the new vertex. */
typedef struct ico_edge { int32_t a, b, v; } ico_edge;

static int32_t ico_midpoint(double *V, int *nv, ico_edge *tab, size_t cap, int32_t a, int32_t b) {
    if (a > b) { int32_t t = a; a = b; b = t; }
    size_t h = ((size_t)a * 2654435761u + (size_t)b * 40503u) % cap;
    while (tab[h].v >= 0) {
        if (tab[h].a == a && tab[h].b == b) return tab[h].v;
        h = (h + 1) % cap;
    }
    double *p = V + 3 * (size_t)*nv, n = 0;
    for (int d = 0; d < 3; d++) { p[d] = (V[3 * a + d] + V[3 * b + d]) / 2; n += p[d] * p[d]; }
    n = sqrt(n);
    for (int d = 0; d < 3; d++) p[d] /= n;
    tab[h].a = a; tab[h].b = b; tab[h].v = *nv;
    return (*nv)++;
}

/* Allocates *V (nv×3) and *F (nf×3); caller frees both with free(). */
static void make_icosphere(int levels, double R, const double c[3], double **Vout, int *nvout, int32_t **Fout, int *nfout) {
    const double t = (1.0 + sqrt(5.0)) / 2.0;
    static const int32_t f0[20][3] = {{0, 11, 5}, {0, 5, 1}, {0, 1, 7}, {0, 7, 10}, {0, 10, 11}, {1, 5, 9}, {5, 11, 4},
                                      {11, 10, 2}, {10, 7, 6}, {7, 1, 8}, {3, 9, 4}, {3, 4, 2}, {3, 2, 6}, {3, 6, 8},
                                      {3, 8, 9}, {4, 9, 5}, {2, 4, 11}, {6, 2, 10}, {8, 6, 7}, {9, 8, 1}};
    int maxv = 12, maxf = 20;
    for (int l = 0; l < levels; l++) { maxv += maxf * 3 / 2; maxf *= 4; }
    double *V = malloc(3 * (size_t)maxv * sizeof *V);
    int32_t *F = malloc(3 * (size_t)maxf * sizeof *F), *G = malloc(3 * (size_t)maxf * sizeof *G);
    /* (±1, ±t, 0), (0, ±1, ±t), (±t, 0, ±1) */
    double raw[12][3] = {{-1, t, 0}, {1, t, 0}, {-1, -t, 0}, {1, -t, 0}, {0, -1, t}, {0, 1, t},
                         {0, -1, -t}, {0, 1, -t}, {t, 0, -1}, {t, 0, 1}, {-t, 0, -1}, {-t, 0, 1}};
    for (int i = 0; i < 12; i++) {
        double n = sqrt(raw[i][0] * raw[i][0] + raw[i][1] * raw[i][1] + raw[i][2] * raw[i][2]);
        for (int d = 0; d < 3; d++) V[3 * i + d] = raw[i][d] / n;
    }
    memcpy(F, f0, sizeof f0);
    int nv = 12, nf = 20;
    for (int l = 0; l < levels; l++) {
        size_t cap = (size_t)nf * 4 + 17;
        ico_edge *tab = malloc(cap * sizeof *tab);
        for (size_t i = 0; i < cap; i++) tab[i].v = -1;
        for (int f = 0; f < nf; f++) {
            int32_t a = F[3 * f], b = F[3 * f + 1], cc = F[3 * f + 2];
            int32_t ab = ico_midpoint(V, &nv, tab, cap, a, b), bc = ico_midpoint(V, &nv, tab, cap, b, cc),
                    ca = ico_midpoint(V, &nv, tab, cap, cc, a);
            int32_t q[4][3] = {{a, ab, ca}, {b, bc, ab}, {cc, ca, bc}, {ab, bc, ca}};
            memcpy(G + 12 * (size_t)f, q, sizeof q);
        }
        free(tab);
        nf *= 4;
        int32_t *s = F; F = G; G = s;
    }
    free(G);
    for (int i = 0; i < nv; i++)
        for (int d = 0; d < 3; d++) V[3 * i + d] = V[3 * i + d] * R + c[d];
    *Vout = V; *nvout = nv; *Fout = F; *nfout = nf;
}

#endif
