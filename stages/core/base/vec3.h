/* stages/core/base/vec3.h: 3-vectors as double[3] — difference, dot and cross products, norm.
 *
 * Header-only (static inline): a call compiles to the operations of the expression written
 * out, in the same order, so replacing a hand-written product by these changes no bit:
 *   geo_vec3_sub:   o = a − b, component by component
 *   geo_vec3_dot:   (a0·b0 + a1·b1) + a2·b2
 *   geo_vec3_cross: o = (a1·b2 − a2·b1, a2·b0 − a0·b2, a0·b1 − a1·b0)
 *   geo_vec3_norm:  √dot(a, a)
 * The output of sub and cross must not alias an input.
 */
#ifndef UF_STAGES_CORE_BASE_VEC3_H
#define UF_STAGES_CORE_BASE_VEC3_H

#include <math.h>

static inline void geo_vec3_sub(const double a[3], const double b[3], double o[3]) {
    o[0] = a[0] - b[0], o[1] = a[1] - b[1], o[2] = a[2] - b[2];
}

static inline double geo_vec3_dot(const double a[3], const double b[3]) {
    return a[0] * b[0] + a[1] * b[1] + a[2] * b[2];
}

static inline void geo_vec3_cross(const double a[3], const double b[3], double o[3]) {
    o[0] = a[1] * b[2] - a[2] * b[1];
    o[1] = a[2] * b[0] - a[0] * b[2];
    o[2] = a[0] * b[1] - a[1] * b[0];
}

static inline double geo_vec3_norm(const double a[3]) { return sqrt(geo_vec3_dot(a, a)); }

#endif
