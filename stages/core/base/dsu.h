/* stages/core/base/dsu.h: union-find (a disjoint-set union) on an int32 parent array.
 *
 * p[0..n-1] starts as p[i] = i (geo_dsu_init).  geo_dsu_find halves the path it walks;
 * geo_dsu_union makes the smaller of the two roots the root of the merged set, so the root
 * of every set is its smallest member whatever the order of the unions (callers number
 * components by their lowest element with it).  Header-only; the caller owns p.
 */
#ifndef UF_STAGES_CORE_BASE_DSU_H
#define UF_STAGES_CORE_BASE_DSU_H

#include <stdint.h>

static inline void geo_dsu_init(int32_t *p, int32_t n) {
    for (int32_t i = 0; i < n; i++) p[i] = i;
}

static inline int32_t geo_dsu_find(int32_t *p, int32_t x) {
    while (p[x] != x) { p[x] = p[p[x]]; x = p[x]; }
    return x;
}

static inline void geo_dsu_union(int32_t *p, int32_t a, int32_t b) {
    a = geo_dsu_find(p, a);
    b = geo_dsu_find(p, b);
    if (a < b) p[b] = a;
    else if (b < a) p[a] = b;
}

#endif
