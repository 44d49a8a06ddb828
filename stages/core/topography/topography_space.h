/* stages/core/topography/topography_space.h: u-Unwrap3D's build_topography_space_from_Suv — the
 * (d, u, v) topography space of a uv-parameterised reference surface.
 *
 * Inputs (mesh frame: the volume's axis i is the points' coordinate i, voxel centres at
 * integers):
 *   Sref_uv      M×N×3 doubles, the reference surface S_ref on the uv grid (rows u: pole to
 *                pole, columns v: longitude, column N−1 = column 0)
 *   Sref_binary  S0×S1×S2 bytes (non-zero = inside), the voxelised S_ref, C order
 *   external     optional unit vector field on the S grid (pointing inward) replacing the
 *                outward EDT field; then nothing is padded
 *   outer_pts    optional n×3 points the outward stack must reach (the step count rule)
 *   source_mask  optional S0×S1×S2 bytes: sources of the point-source Poisson problem
 * Algorithm, with p = pad_size and α = alpha_step:
 *   α auto: ½(mean |S(r,c+1) − S(r,c)| + mean |S(r+1,c) − S(r,c)|), means as numpy's
 *     (pairwise sums in blocks of 8192).
 *   Padding (no external field): B = Sref_binary padded by p zeros, X₀ = Sref_uv + p,
 *     outer_pts + p; G_out = field.h of the signed distance of B (σ = 1).
 *   Outward (outer_method):
 *     forward_euler    propagate.h with d_step −α, half-window w = min(M,N) // int(factor),
 *                      clipped to the padded box every step;
 *     active_contours  mesh_flow.h on the uv mesh with step −α (robust L, γ 1, α 0.1, β 0.5,
 *                      eps 1e-20), back to the grid as uv_mesh.h.  The reference then
 *                      silently turns inner_sdf_method into a tuple (the harmonic field is
 *                      not built, the inner flow uses G_out) and inner_method into
 *                      'active_contours' — kept unless fix_outer_active_contours.
 *     Steps: outer_n_dists (ceil), or ceil(H/α) + floor(outer_pad_dist/α) from the Hausdorff
 *     distance H between X₀ and outer_pts (needed then).
 *   Inner field: 'harmonic': Bd = zoom(255·B, 1/ds)/255 > 0.5, the Poisson distance on Bd
 *     (poisson.h; sources from the padded, down-sampled source mask), resized to B's shape
 *     (resample.h), G_in = field.h of it (σ = 3).  Any other method: G_in = G_out.
 *   Inward (inner_method, inner_n_dists steps):
 *     active_contours  mesh_flow.h with step +α along G_in, no clipping; the grid rebuilt with
 *                      the reference's pole-row bug unless fix_pole_rows (uv_mesh.h);
 *     forward_euler    propagate.h along G_in with d_step +α for 'harmonic' and −α otherwise
 *                      (the reference's sign bug: along the inward EDT field −α moves
 *                      outward) — +α always with fix_inner_forward_euler_sign.
 *   Stack: T = [inner K_in, …, inner 1, inner 0, outer 1, …, outer K_out]: slice K_in is S_ref
 *     (from the inner stack), D = K_in + K_out + 1; minus p when padded; each coordinate i
 *     clipped to [0, S_i − 1].
 *
 * Output: *T malloc'd D×M×N×3 doubles (mesh-frame x,y,z), owned by the caller.  Determinism:
 * every kernel underneath is thread-count independent.  Threads: the active-contour system
 * (its robust Laplacian and CHOLMOD factor; it does not depend on the fields) is made on a
 * second thread while the fields and the outward flow are computed, after the Poisson problem
 * (both order by METIS, whose random generator is process-wide); meanwhile the calling
 * thread's OpenMP team is one smaller, and restored when the factor is done.  Memory: about four padded volumes of
 * doubles at the peak (the fields are built one after the other), plus the stacks.
 */
#ifndef UF_STAGES_CORE_TOPOGRAPHY_TOPOGRAPHY_SPACE_H
#define UF_STAGES_CORE_TOPOGRAPHY_TOPOGRAPHY_SPACE_H

#include <stddef.h>
#include <stdint.h>

#include "base/error.h"
#include "stages/core/topography/interp.h"
#include "stages/core/topography/poisson.h"

typedef enum geo_topo_method_kind { GEO_TOPO_FORWARD_EULER = 0, GEO_TOPO_ACTIVE_CONTOURS } geo_topo_method_kind;

typedef struct geo_topo_space_opts {
    int pad_size;                    /* 50 */
    int alpha_auto;                  /* 1: alpha_step = None */
    double alpha_step;
    int outer_n_auto;                /* 1: outer_n_dists = None */
    double outer_n_dists;
    double outer_pad_dist;           /* 20 (the seed passes 10) */
    geo_topo_method_kind outer_method;     /* forward_euler */
    double outer_smooth_win_factor;  /* 16 */
    double inner_n_dists;            /* 10 (the seed passes 25) */
    int inner_harmonic;              /* 1: inner_sdf_method = 'harmonic' */
    double inner_harmonic_ds;        /* 4 */
    geo_topo_method_kind inner_method;     /* active_contours */
    /* switches for the reference's bugs, all 0 = the reference */
    int fix_pole_rows;
    int antipodal_pole_padding;
    int fix_outer_active_contours;
    int fix_inner_forward_euler_sign;
    int fix_source_offset;
    geo_topo_poisson_solver poisson_solver;
    int inner_direct_solve;          /* 0: the inward flow's shifted 1-ring solve; 1: its direct
                                      * 2-ring one (mesh_flow.h; tests, benchmarks) */
    /* optional hooks: progress in [0,1] over the whole call; cancelled → UF_ECANCEL */
    void (*progress)(void *user, double fraction);
    int (*cancelled)(void *user);
    void *user;
} geo_topo_space_opts;

/* The signature's defaults (not the seed's call). */
geo_topo_space_opts geo_topo_space_opts_default(void);

typedef struct geo_topo_space_inputs {
    const double *Sref_uv;
    int M, N;
    const uint8_t *Sref_binary;
    size_t dims[3];
    const geo_topo_field *external;  /* NULL: built from the binary (dims must equal dims) */
    const double *outer_pts;         /* NULL or n_outer×3 */
    size_t n_outer;
    const uint8_t *source_mask;      /* NULL or dims */
    /* NULL, or the Poisson distance on the down-sampled grid to use instead of solving for it
     * (q0×q1×q2 as the down-sampling gives): to reproduce a reference run exactly, whose LU
     * leaves ~1e-14 of round-off on the background that the normalisations turn into unit
     * vectors (docs/COMPATIBILITY.md) */
    const double *poisson_u;
} geo_topo_space_inputs;

typedef struct geo_topo_space_result {
    double *T;            /* D×M×N×3 */
    int D, M, N, N_in, N_out;
    double alpha_step;
    double hausdorff;     /* NaN when not computed */
    int harmonic_used;    /* 1 when the inward field was the Poisson one */
    geo_topo_poisson_stats poisson;
    size_t poisson_dims[3];
    double *poisson_u;    /* the Poisson distance on the down-sampled grid (owned), or NULL */
    long inner_flips;     /* intrinsic Delaunay flips of the inward Laplacian */
    int inner_shifted;    /* 1 when the inward flow used the shifted 1-ring factor */
    double inner_nnz_factor; /* entries of the inward flow's factor */
    /* wall seconds per phase */
    double t_outer_field, t_outer, t_poisson, t_inner_field, t_inner_laplacian, t_inner_factor, t_inner_steps, t_total;
} geo_topo_space_result;

void geo_topo_space_result_free(geo_topo_space_result *r);

/* Builds the space (see above) into *out (freed first).  Returns 0; UF_EINVAL for bad inputs
 * or options (messages name the parameter), UF_ENOMEM, UF_ENUMERIC (a solve), UF_ECANCEL. */
int geo_topo_build_space(const geo_topo_space_inputs *in, const geo_topo_space_opts *o, geo_topo_space_result *out,
                         uf_error *err);

/* The automatic α of Sref_uv (M×N×3), as above. */
double geo_topo_auto_alpha(const double *Sref_uv, int M, int N);

#endif
