/* stages/core/isosurface/marching_cubes.h: iso-surface of a 3D array, topologically consistent (Lewiner).
 *
 * geo_marching_cubes extracts the level set {f = level} of the trilinear interpolant of a
 * volume as a triangle mesh, with the case analysis of Lewiner et al. 2003 ("Efficient
 * implementation of Marching Cubes' cases with topological guarantees"), the algorithm of
 * skimage.measure.marching_cubes(method='lewiner'): ambiguous faces are resolved by the
 * asymptotic decider, interior ambiguities (cases 4, 6, 7, 10, 12, 13) by Lewiner's interior
 * tests, and some cases get an interior vertex (the "vertex 12" of the paper).
 *
 * Input   vol: dims[0]·dims[1]·dims[2] values of type `dtype` (GEO_U8, GEO_U16, GEO_F32 or
 *         GEO_F64), C order (the last index fastest), each dim >= 2.  Values are converted to
 *         float32 first, as skimage does; a corner is "inside" when value - level > 0 (in
 *         double).  Cubes are visited with axis 0 outermost, axis 2 innermost.
 * Output  V (nv×3 double): one vertex per cut grid edge (shared by the cubes around it, so the
 *         mesh is indexed), plus one interior vertex per cube whose tiling needs it; in
 *         creation order, deterministic.  Coordinates are voxel indices (x0,x1,x2) = (i0,i1,i2)
 *         times spacing[0..2].  An edge vertex sits at t = |d0|/(|d0|+|d1|) of its edge,
 *         computed as skimage does (weights 1/(2.2e-16 + |d|)) and rounded to float32 before
 *         the spacing is applied (skimage stores float32 vertices); an interior vertex is the
 *         mean of the 8 corners weighted by 1/(2.2e-16 + |d|).
 *         F (nf×3 int32, 0-based).  Winding: by default as skimage's ('descent') output, the
 *         right-hand normals point towards HIGHER values, i.e. INTO a bright object (negative
 *         signed volume for a closed bright surface).  opts.outward = 1 reverses every face so
 *         that normals point towards lower values (outward for a bright object; positive
 *         volume), which is what later stages want; geo_mc_flip_faces does the same afterwards.
 *
 * Topology.  With opts.skimage_compat = 0 (default) the mesh is a closed 2-manifold wherever
 * the surface does not reach the array border, on any input: every edge is in exactly two
 * faces, consistently oriented, and each vertex's faces form one fan.  Two details make that
 * hold where skimage's output does not (its 0/1 outputs have edges in four faces):
 *   - a triangle edge between two vertices of one cube face ("face chord") could be drawn by
 *     the cube on the other side too.  The tilings avoid them except in the tubes of cases
 *     7.4.2, 10.1.2, 12.1.2 and 13.5.2, which cannot; when a cube draws a chord on its lower
 *     face that the cube below already drew, it splits its own two triangles at the chord's
 *     midpoint (one extra vertex, two extra faces);
 *   - where a face corner is exactly at the level (sign(A)·(AC-BD) = 0) Lewiner joins the
 *     minority sign of each cube on its own, which neighbours can disagree on; here the
 *     saddle sign decides.
 * A face whose saddle value equals the level (|AC - BD| < 2.2e-16: every ambiguous face of a
 * 0/1 volume at 0.5) joins its positive corners, as Lewiner's tests do, so a 0/1 volume gives
 * the surface of its 18-connected foreground (6-connected background): voxels touching along
 * an edge only are joined, which can add handles on voxel staircases.  For a 6-connected
 * foreground run it on 1 - b (the faces then point away from the object).
 * opts.skimage_compat = 1 drops both details: the vertex set and the face count then equal
 * skimage's on every input (tested on random float, 0/1 and integer volumes); with 0 they
 * are equal except for the rare split chords and corners at the level.  The triangles
 * themselves differ where the tilings choose other diagonals, and so does the creation order
 * of the vertices (on a test ball against skimage: same 1868 vertices and 3732 faces, volume 4039.01
 * against 4038.75, another first vertex).
 * Degenerate faces (a corner exactly at the level puts vertices on top of each other) are
 * kept, as skimage's default allow_degenerate=True; geo_mc_remove_degenerate then does what
 * allow_degenerate=False does (u-Unwrap3D's marching_cubes_mesh_binary uses it).
 *
 * Ownership: on success *V and *F are malloc'ed arrays the caller frees with free(); on
 * failure they are NULL and the counts 0.  A volume without any crossing gives nv = nf = 0
 * (not an error; skimage raises).
 */
#ifndef UF_STAGES_CORE_ISOSURFACE_MARCHING_CUBES_H
#define UF_STAGES_CORE_ISOSURFACE_MARCHING_CUBES_H

#include <stddef.h>
#include <stdint.h>

#include "base/error.h"
#include "stages/core/volume/volume.h"

/* Largest vertex or face count of the output (indices are int32). */
#define GEO_MC_MAX_VERTS 0x3fffffff

typedef struct geo_mc_opts {
    double level;        /* iso level */
    double spacing[3];   /* multiplies coordinate k; {1,1,1} for voxel units */
    int outward;         /* 0: skimage winding (towards higher values); 1: reversed */
    int skimage_compat;  /* 1: exactly skimage's vertices and face count (not always manifold) */
} geo_mc_opts;

/* The defaults: level 0.5, spacing 1, skimage winding, consistent ties. */
geo_mc_opts geo_mc_opts_default(void);

int geo_marching_cubes(const void *vol, geo_dtype dtype, const size_t dims[3],
                       const geo_mc_opts *opts, double **V, int *nv, int32_t **F, int *nf,
                       uf_error *err);

/* skimage's allow_degenerate=False (remove_degenerate_faces), in place: faces with two
 * corners at equal float32 positions are dropped and those corners merged (each face in
 * order sets both labels to the smaller of their current labels); the vertices that keep
 * their own label stay, in order, and the kept faces are renumbered through the labels (one
 * step, as skimage does).  *nv and *nf shrink; the arrays keep their allocation.  Returns 0,
 * or UF_ENOMEM. */
int geo_mc_remove_degenerate(double *V, int *nv, int32_t *F, int *nf, uf_error *err);

/* Reverses the corner order of every face in place: (a,b,c) -> (c,b,a). */
void geo_mc_flip_faces(int32_t *F, int nf);

/* ---- internal: the case tables (stages/core/isosurface/marching_cubes_tables.c, generated by
 * tests/tools/mc_tables_gen.py).  Corner k of a cube is at offset (x,y,z) = (i2,i1,i0) of
 * {(0,0,0),(1,0,0),(1,1,0),(0,1,0),(0,0,1),(1,0,1),(1,1,1),(0,1,1)}; edges 0-3 run around z=0
 * (edge k from corner k to the next), 4-7 around z=1, 8-11 are the vertical edges from corner
 * k-8 to k-4; "edge" 12 is the interior vertex.  Faces 0..5 have the corners (A,B,C,D) =
 * (0,4,5,1) (1,5,6,2) (2,6,7,3) (3,7,4,0) (0,3,2,1) (4,7,6,5).  Triangles are wound with
 * right-hand normals (in x,y,z) towards the positive side. */
typedef struct geo_mc_config {
    unsigned char n_faces;   /* ambiguous faces of this sign configuration */
    unsigned char faces[6];  /* their face ids; bit i of the pattern = face i's positives joined */
    unsigned char tie_pos;   /* skimage_compat, a face corner at the level: positives joined (1) */
    unsigned short first;    /* index of pattern 0 in geo_mc_entries */
} geo_mc_config;

typedef struct geo_mc_entry {
    unsigned char test;      /* 0 none; 1 Lewiner's z-slice test (cases 4, 10); 2 edge test */
    signed char s;           /* sign of the test (+1: about the positive region) */
    unsigned char edge;      /* reference edge of the edge test */
    unsigned short tiling[2];/* tiling when the test is false / true (equal when no test) */
} geo_mc_entry;

typedef struct geo_mc_tiling {
    unsigned short first;    /* first triangle in geo_mc_triangles */
    unsigned char n;         /* number of triangles */
    unsigned short chord_first; /* first face chord in geo_mc_chords */
    unsigned char n_chords;  /* interior edges of the tiling that lie on a cube face */
} geo_mc_tiling;

extern const geo_mc_config geo_mc_configs[256];
extern const geo_mc_entry geo_mc_entries[];
extern const geo_mc_tiling geo_mc_tilings[];
extern const unsigned char geo_mc_triangles[][3];
/* face chords: edge u, edge w, 1 when on a lower face (x, y or z = 0) of the cube */
extern const unsigned char geo_mc_chords[][3];
extern const int geo_mc_n_entries;
extern const int geo_mc_n_tilings;

#endif
