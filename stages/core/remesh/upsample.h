/* stages/core/remesh/upsample.h: one round of triangle-mesh subdivision, with libigl 2.5's exact
 * vertex and face order (u-Unwrap3D's upsample_mesh).
 *
 *   V  nv×3 double, row-major;  F  nf×3 int32, 0-based.  Output arrays caller-owned (free()).
 *
 * Edge midpoint ids (inplane and loop): faces are scanned in order and their edges j = 0,1,2
 * (corner j to corner j+1); an edge not yet numbered gets the next id, and its twin in the
 * neighbouring face (libigl's triangle_triangle_adjacency: the other face of an undirected
 * edge used by exactly two faces; an edge of 1 or ≥ 3 faces has no twin here) gets the same
 * id.  New vertices = the old ones followed by the edge vertices in id order.  A face
 * (v0,v1,v2) with edge vertices m0 (v0v1), m1 (v1v2), m2 (v2v0) becomes, in this order,
 * (v0,m0,m2), (v1,m1,m0), (m0,m1,m2), (m1,v2,m2): orientation preserved, nf' = 4 nf, and on
 * a closed genus-0 mesh nv' = 4 nv − 6.
 *   GEO_UPSAMPLE_INPLANE     igl::upsample: edge vertex ½(a+b), old vertices unchanged.
 *   GEO_UPSAMPLE_LOOP        igl::loop: an edge with a twin gets 3/8(a+b) + 1/8(c+d) (c, d the
 *                            opposite corners), a boundary edge ½(a+b); an old interior vertex
 *                            of valence n gets (1 − nβ)v + β Σ neighbours, β = 3/16 for n = 3
 *                            and 3/(8n) otherwise (Warren's weights, as libigl); an old
 *                            vertex on a boundary edge ¾v + ⅛(b₁ + b₂), b₁, b₂ its two
 *                            boundary neighbours (the first two, at a non-manifold vertex).
 *   GEO_UPSAMPLE_BARYCENTER  igl::false_barycentric_subdivision: the face barycentres appended
 *                            in face order; face i (a,b,c) with centre g = nv + i becomes
 *                            (a,b,g), (b,c,g), (c,a,g); nf' = 3 nf.
 */
#ifndef UF_STAGES_CORE_REMESH_UPSAMPLE_H
#define UF_STAGES_CORE_REMESH_UPSAMPLE_H

#include <stdint.h>

#include "base/error.h"

typedef enum geo_upsample_method {
    GEO_UPSAMPLE_INPLANE = 0,
    GEO_UPSAMPLE_LOOP,
    GEO_UPSAMPLE_BARYCENTER
} geo_upsample_method;

/* "inplane", "loop", "barycenter" → method; UF_EINVAL (quoting the name) otherwise. */
int geo_upsample_method_parse(const char *name, geo_upsample_method *out, uf_error *err);

/* One subdivision round as above.  Errors: UF_ENOMEM (also when the counts overflow). */
int geo_upsample(const double *V, int nv, const int32_t *F, int nf, geo_upsample_method method, double **Vo,
                 int *nvo, int32_t **Fo, int *nfo, uf_error *err);

#endif
