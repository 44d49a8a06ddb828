/* tests/e2e/bleb_cell_workflow_test.c: the seed workflow (workflows/bleb_cell.yaml) run by the
 * real CLI on the oracle's blobby_vox mesh: every published file of Steps 0–4 under the seed's
 * names (none of the shrinkwrap's: blobby's cMCF reference is genus 0, so the seed skips it),
 * the Step 0–1 contents against u-Unwrap3D's own outputs, the provenance, and a rerun that
 * computes nothing; then Steps 5–7: the topography space (its layout, slice N_in = the uv map,
 * no step against the outward direction), the topographic binary and mesh, the flattening;
 * every published byte and cache key as the kept list (published_list.h). */
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <sys/stat.h>

#include <cjson/cJSON.h>

#include "stages/core/io/mat_io.h"
#include "stages/core/io/mesh_io.h"
#include "stages/core/io/tiff_io.h"
#include "tests/e2e/published_list.h"
#include "tests/test.h"

static char g_tmp[4096], g_results[4200], g_cache[4200], g_mesh[4096];

static int run_cli_into(const char *results, const char *extra, char *out, size_t n) {
    char cmd[16384];
    snprintf(
        cmd, sizeof cmd,
        "'%s/unwrapflow' run '%s/workflows/bleb_cell.yaml' --var meshfile='%s' --results '%s' --cache '%s' %s 2>&1",
        getenv("UF_BINARY_DIR") ? getenv("UF_BINARY_DIR") : ".", uf_test_source_dir(), g_mesh, results, g_cache, extra);
    FILE *p = popen(cmd, "r");
    if (!p) return -1;
    size_t k = fread(out, 1, n - 1, p);
    out[k] = '\0';
    return pclose(p);
}

static int run_cli(const char *extra, char *out, size_t n) { return run_cli_into(g_results, extra, out, n); }

static int exists(const char *rel) {
    char p[8192];
    struct stat st;
    snprintf(p, sizeof p, "%s/%s", g_results, rel);
    return stat(p, &st) == 0 && st.st_size > 0;
}

static geo_record *read_result(const char *rel) {
    char p[8192];
    uf_error err = {0};
    snprintf(p, sizeof p, "%s/%s", g_results, rel);
    geo_record *r = geo_record_read_mat(p, &err);
    if (!r) uf_test_fail_(__FILE__, __LINE__, "%s: %s", rel, err.msg);
    return r;
}

static geo_record *read_oracle(const char *rel) {
    char p[8192];
    uf_error err = {0};
    snprintf(p, sizeof p, "%s/reference/oracle/blobby_vox/%s", uf_test_shared_dir(), rel);
    return geo_record_read_mat(p, &err);
}

static void seed_workflow_should_publish_steps_0_and_1_as_the_reference(void) {
    char out[65536];
    int rc = run_cli("", out, sizeof out);
    if (rc != 0) fprintf(stderr, "%s\n", out);
    CHECK_INT(rc, 0);
    static const char *const kFiles[] = {
        "Step0_input_surface_S/mesh_S_binary.tif", "Step0_input_surface_S/input_mesh_S.obj",
        "Step0_input_surface_S/curvature_stats.mat", "Step1_cMCF_reference/MCF_iterations_blobby_vox.mat",
        "Step1_cMCF_reference/MCF_convergence_measures_blobby_vox.mat", "Step1_cMCF_reference/cMCF_mesh_S.obj",
        "Step1_cMCF_reference/MCF_iterations_blobby_vox.png", "Step1_cMCF_reference/unwrap_cMCF_Sref_mesh.obj",
        "Step1_cMCF_reference/curvature_stats_genus0_Sref.mat",
        "Step2_conformal_sphere/conformal_sphere_param_Sref_blobby_vox.obj",
        "Step3_equiareal_sphere/equiareal_sphere_param_Sref_blobby_vox.obj",
        "Step3_equiareal_sphere/area-distortion_relax_iterations_blobby_vox.png", "Step4_uv_map/uv_H_color.tif",
        "Step4_uv_map/uv_H_color.png", "Step4_uv_map/uv_mapping_params.mat", "provenance.json"};
    for (size_t i = 0; i < sizeof kFiles / sizeof kFiles[0]; i++)
        if (!exists(kFiles[i])) uf_test_fail_(__FILE__, __LINE__, "missing %s", kFiles[i]);
    /* blobby's cMCF reference is genus 0: the seed skips the shrinkwrap, and exports none of it */
    static const char *const kAbsent[] = {
        "Step1_cMCF_reference/shrinkwrap_blobby_vox_cMCF-Sref.obj",
        "Step1_cMCF_reference/input_Sref_to_shrinkwrapping_blobby_vox.obj",
        "Step1_cMCF_reference/initial_genus0_shrinkwrap_Sref_blobby_vox.obj",
        "Step1_cMCF_reference/shrinkwrap_final-iter_blobby_vox_cMCF-Sref.obj"};
    for (size_t i = 0; i < sizeof kAbsent / sizeof kAbsent[0]; i++)
        if (exists(kAbsent[i])) uf_test_fail_(__FILE__, __LINE__, "%s published for a genus-0 input", kAbsent[i]);

    /* curvature_stats: the seed's three keys; surf_H as the reference's */
    geo_record *cs = read_result("Step0_input_surface_S/curvature_stats.mat"), *oh = read_oracle("step0_surf_H.mat");
    const geo_field *h = cs ? geo_record_get(cs, "surf_H") : NULL, *rh = oh ? geo_record_get(oh, "surf_H") : NULL;
    CHECK(cs && geo_record_get(cs, "voxel_size") && geo_record_get(cs, "surf_H_colors"));
    if (h && rh && h->dims[1] == rh->dims[1]) {
        double d = 0;
        for (size_t i = 0; i < h->dims[1]; i++) d = fmax(d, fabs(((double *)h->data)[i] - ((double *)rh->data)[i]));
        CHECK(d < 1e-12);
    } else {
        CHECK(!"surf_H missing");
    }
    /* the change points and the chosen index, exactly */
    geo_record *m = read_result("Step1_cMCF_reference/MCF_convergence_measures_blobby_vox.mat"),
               *om = read_oracle("MCF_convergence_measures.mat");
    const geo_field *inds = m ? geo_record_get(m, "inds") : NULL, *oinds = om ? geo_record_get(om, "inds") : NULL;
    CHECK(inds && oinds && inds->dims[1] == oinds->dims[1]);
    if (inds && oinds && inds->dims[1] == oinds->dims[1] && inds->cls == GEO_CLASS_INT64)
        for (size_t i = 0; i < inds->dims[1]; i++) CHECK_INT(((int64_t *)inds->data)[i], ((int64_t *)oinds->data)[i]);
    geo_record_free(cs); geo_record_free(oh); geo_record_free(m); geo_record_free(om);

    /* a rerun computes nothing */
    rc = run_cli("", out, sizeof out);
    CHECK_INT(rc, 0);
    if (strstr(out, "ran ")) fprintf(stderr, "second run:\n%s\n", out);
    CHECK(strstr(out, "ran ") == NULL);
    CHECK(strstr(out, "cached  cmcf_reference") != NULL);
}

/* `unwrapflow show` of the topography stage: its space is a volume of float32 triples of the
 * .mat's shape, with the .mat's topographic_map values (T, column-major (d, u, v, c)). */
static void space_volume_should_be_the_mats_map(const geo_field *T) {
    char cmd[16384], out[8192], dir[4300], path[4400];
    snprintf(dir, sizeof dir, "%s/shown", g_tmp);
    snprintf(cmd, sizeof cmd, "'%s/unwrapflow' show '%s/workflows/bleb_cell.yaml' topography --var meshfile='%s' --cache '%s' -o '%s' 2>&1",
             getenv("UF_BINARY_DIR") ? getenv("UF_BINARY_DIR") : ".", uf_test_source_dir(), g_mesh, g_cache, dir);
    FILE *p = popen(cmd, "r");
    size_t k = p ? fread(out, 1, sizeof out - 1, p) : 0;
    out[k] = '\0';
    CHECK_INT(p ? pclose(p) : -1, 0);
    const size_t D = T->dims[0], M = T->dims[1], N = T->dims[2];
    char want[128];
    snprintf(want, sizeof want, "  float32 %zux%zux%zux3  ", D, M, N);
    if (!strstr(out, "  space          volume ") || !strstr(out, want) || !strstr(out, "  record         record "))
        uf_test_fail_(__FILE__, __LINE__, "show said:\n%s(wanted %s)", out, want);
    snprintf(path, sizeof path, "%s/space.tif", dir);
    geo_volume v;
    geo_volume_init(&v);
    uf_error err = {0};
    CHECK_OK(geo_volume_read_tiff(path, &v, &err), &err);
    CHECK(v.dims[0] == D && v.dims[1] == M && v.dims[2] == N && geo_volume_components(&v) == 3 && v.dtype == GEO_F32);
    if (v.dims[0] == D && v.dims[1] == M && v.dims[2] == N && geo_volume_components(&v) == 3 && v.dtype == GEO_F32) {
        long differ = 0;
        for (size_t d = 0; d < D; d++)
            for (size_t u = 0; u < M; u++)
                for (size_t w = 0; w < N; w++)
                    for (size_t c = 0; c < 3; c++)
                        differ += ((const float *)v.data)[((d * M + u) * N + w) * 3 + c] != ((const float *)T->data)[d + D * (u + M * (w + N * c))];
        CHECK_INT(differ, 0);
    }
    geo_volume_free(&v);
}

/* The seed's Step 5-7 files after the run above: the space's layout and no folding, the
 * topographic binary, the coloured topographic mesh, the flattened sheet and its image. */
static void seed_workflow_should_publish_steps_5_to_7(void) {
    static const char *const kFiles[] = {
        "Step5_topography_space/topographic_volume_space.mat", "Step6_topography_mesh/topography_binary.tif",
        "Step6_topography_mesh/topographic_binary_mid_cross_sections.png",
        "Step6_topography_mesh/curvature_topographic_mesh_blobby_vox.obj",
        "Step7_topographic_cMCF/Topo_cMCF_iterations_blobby_vox.mat",
        "Step7_topographic_cMCF/Topo_cMCF_convergence_measures_blobby_vox.mat",
        "Step7_topographic_cMCF/topo_cMCF_flow/curvature_final_blobby_vox.obj",
        "Step7_topographic_cMCF/remapped_curvature_color.tif", "Step7_topographic_cMCF/remapped_curvature_color.png"};
    for (size_t i = 0; i < sizeof kFiles / sizeof kFiles[0]; i++)
        if (!exists(kFiles[i])) uf_test_fail_(__FILE__, __LINE__, "missing %s", kFiles[i]);
    geo_record *sp = read_result("Step5_topography_space/topographic_volume_space.mat");
    geo_record *uv = read_result("Step4_uv_map/uv_mapping_params.mat");
    const geo_field *T = sp ? geo_record_get(sp, "topographic_map") : NULL, *S = uv ? geo_record_get(uv, "uv_map") : NULL;
    const geo_field *ni = sp ? geo_record_get(sp, "N_inside") : NULL, *no = sp ? geo_record_get(sp, "N_outside") : NULL;
    CHECK(T && S && ni && no && T->cls == GEO_CLASS_SINGLE && T->rank == 4 && S->cls == GEO_CLASS_SINGLE);
    if (T && S && ni && no && T->rank == 4 && S->rank == 3 && ni->cls == GEO_CLASS_INT64) {
        const size_t D = T->dims[0], M = T->dims[1], N = T->dims[2];
        const long N_in = (long)((int64_t *)ni->data)[0], N_out = (long)((int64_t *)no->data)[0];
        CHECK_INT(N_in, 25);
        CHECK_INT((long)D, N_in + N_out + 1);
        CHECK(M == S->dims[0] && N == S->dims[1] && T->dims[3] == 3);
        const float *t = T->data, *s = S->data;
#define AT(d, u, v, c) t[(d) + D * ((u) + M * ((v) + N * (c)))]
        double worst = 0;
        long against = 0, steps = 0;
        for (size_t u = 1; u + 1 < M; u++)
            for (size_t v = 0; v + 1 < N; v++) {
                double o[3];
                for (int c = 0; c < 3; c++) {
                    worst = fmax(worst, fabs(AT((size_t)N_in, u, v, c) - s[u + M * (v + N * c)]));
                    o[c] = AT((size_t)N_in + 1, u, v, c) - AT((size_t)N_in - 1, u, v, c);
                }
                for (size_t d = 0; d + 1 < D; d++) { /* every step moves along the local outward direction, */
                    double dot = 0;                  /* except where clipping flattened it onto a box face */
                    int clipped = 0;
                    for (int c = 0; c < 3; c++) {
                        dot += (AT(d + 1, u, v, c) - AT(d, u, v, c)) * o[c];
                        clipped |= AT(d + 1, u, v, c) == 0 || AT(d, u, v, c) == 0;
                    }
                    if (!clipped) against += !(dot > 0), steps++;
                }
            }
#undef AT
        CHECK(worst < 1e-4);
        if (against) fprintf(stderr, "%ld of %ld steps against the outward direction\n", against, steps);
        CHECK_INT(against, 0);
        space_volume_should_be_the_mats_map(T);
    }
    geo_record_free(sp), geo_record_free(uv);
    geo_record *it = read_result("Step7_topographic_cMCF/Topo_cMCF_iterations_blobby_vox.mat");
    const geo_field *v = it ? geo_record_get(it, "v") : NULL;
    CHECK(v && v->rank == 3 && v->dims[1] == 3 && v->dims[2] == 11);
    if (v && v->rank == 3 && v->dims[2] == 11) { /* the last iterate is flat */
        const size_t n = v->dims[0];
        const double *last = (const double *)v->data + 3 * n * 10;
        double lo = INFINITY, hi = -INFINITY;
        for (size_t i = 0; i < n; i++) lo = fmin(lo, last[i]), hi = fmax(hi, last[i]);
        CHECK(hi - lo < 0.5);
    }
    geo_record_free(it);
}

/* The seed's own files (the "Example 1" text, /work/shared/seed: every skio.imsave,
 * spio.savemat, plt.savefig and mesh.export, matplotlib's extension-less names as .png),
 * for a cell whose cMCF reference is genus 0: the seed then skips the shrinkwrap's four
 * exports (shrinkwrap_, input_Sref_to_shrinkwrapping_, initial_genus0_shrinkwrap_Sref_,
 * shrinkwrap_final-iter_), so 18 of its 22. */
static const char *const kSeedFiles[] = {
    "Step0_input_surface_S/mesh_S_binary.tif", "Step0_input_surface_S/input_mesh_S.obj",
    "Step0_input_surface_S/curvature_stats.mat", "Step1_cMCF_reference/MCF_iterations_blobby_vox.mat",
    "Step1_cMCF_reference/cMCF_mesh_S.obj", "Step1_cMCF_reference/MCF_convergence_measures_blobby_vox.mat",
    "Step1_cMCF_reference/MCF_iterations_blobby_vox.png",
    "Step1_cMCF_reference/final_shrinkwrap_blobby_vox_cMCF_Sref.obj",
    "Step1_cMCF_reference/unwrap_cMCF_Sref_mesh.obj", "Step1_cMCF_reference/curvature_stats_genus0_Sref.mat",
    "Step2_conformal_sphere/conformal_sphere_param_Sref_blobby_vox.obj",
    "Step3_equiareal_sphere/area-distortion_relax_iterations_blobby_vox.png",
    "Step3_equiareal_sphere/equiareal_sphere_param_Sref_blobby_vox.obj", "Step4_uv_map/uv_mapping_params.mat",
    "Step4_uv_map/uv_H_color.tif", "Step5_topography_space/topographic_volume_space.mat",
    "Step6_topography_mesh/curvature_topographic_mesh_blobby_vox.obj", "Step6_topography_mesh/topography_binary.tif"};
/* What the workflow lists beyond them, each for a reason its comments give: a .ply beside
 * each mesh people look at (MeshLab), the plots as SVG, PNG previews, the tutorial's Step 7. */
static const char *const kExtraFiles[] = {
    "Step0_input_surface_S/input_mesh_S.ply", "Step1_cMCF_reference/cMCF_mesh_S.ply",
    "Step1_cMCF_reference/final_shrinkwrap_blobby_vox_cMCF_Sref.ply", "Step1_cMCF_reference/unwrap_cMCF_Sref_mesh.ply",
    "Step2_conformal_sphere/conformal_sphere_param_Sref_blobby_vox.ply",
    "Step3_equiareal_sphere/equiareal_sphere_param_Sref_blobby_vox.ply",
    "Step3_equiareal_sphere/area-distortion_relax_iterations_blobby_vox.svg", "Step4_uv_map/uv_H_color.png",
    "Step6_topography_mesh/curvature_topographic_mesh_blobby_vox.ply",
    "Step6_topography_mesh/topographic_binary_mid_cross_sections.png",
    "Step7_topographic_cMCF/Topo_cMCF_iterations_blobby_vox.mat",
    "Step7_topographic_cMCF/Topo_cMCF_convergence_measures_blobby_vox.mat",
    "Step7_topographic_cMCF/topo_cMCF_flow/curvature_final_blobby_vox.obj",
    "Step7_topographic_cMCF/topo_cMCF_flow/curvature_final_blobby_vox.ply",
    "Step7_topographic_cMCF/remapped_curvature_color.tif", "Step7_topographic_cMCF/remapped_curvature_color.png"};

static int in_list(const char *rel, const char *const *list, size_t n) {
    for (size_t i = 0; i < n; i++)
        if (!strcmp(rel, list[i])) return 1;
    return 0;
}

/* By default the results hold the seed's files and what the workflow lists, nothing else:
 * no per-stage folders of intermediate outputs (they stay in the cache). */
static void seed_workflow_should_publish_the_seeds_files_and_nothing_else(void) {
    enum { NS = sizeof kSeedFiles / sizeof kSeedFiles[0], NE = sizeof kExtraFiles / sizeof kExtraFiles[0] };
    CHECK_INT(NS, 18);
    for (size_t i = 0; i < NS; i++)
        if (!exists(kSeedFiles[i])) uf_test_fail_(__FILE__, __LINE__, "the seed's %s is not published", kSeedFiles[i]);
    char cmd[8400], line[4096];
    snprintf(cmd, sizeof cmd, "cd '%s' && find . -type f", g_results);
    FILE *p = popen(cmd, "r");
    int n = 0;
    while (p && fgets(line, sizeof line, p)) {
        line[strcspn(line, "\n")] = '\0';
        const char *rel = line + 2;
        if (!strcmp(rel, "provenance.json") || !strcmp(rel, "ro-crate-metadata.json")) continue;
        n++;
        if (!in_list(rel, kSeedFiles, NS) && !in_list(rel, kExtraFiles, NE))
            uf_test_fail_(__FILE__, __LINE__, "'%s' is published, but is neither the seed's nor listed", rel);
    }
    if (p) pclose(p);
    CHECK_INT(n, NS + NE);
}

/* Every published file's hash in provenance.json is its sha256sum (coreutils, not ours). */
static void provenance_should_give_every_published_file_its_sha256sum(void) {
    char cmd[24000], line[8400];
    snprintf(cmd, sizeof cmd,
             "cd '%s' && python3 -c \"import json; d = json.load(open('provenance.json')); "
             "[print(f['sha256'] + '  ' + f['path']) for s in d['stages'] for o in s['outputs'].values() "
             "for f in o['published_files']]\" > '%s/claimed.sha256' && sha256sum --quiet -c '%s/claimed.sha256' && "
             "wc -l < '%s/claimed.sha256'",
             g_results, g_tmp, g_tmp, g_tmp);
    FILE *p = popen(cmd, "r");
    int n = 0;
    if (p && fgets(line, sizeof line, p)) n = atoi(line);
    int rc = p ? pclose(p) : -1;
    CHECK_INT(rc, 0);
    CHECK_INT(n, (int)(sizeof kSeedFiles / sizeof kSeedFiles[0] + sizeof kExtraFiles / sizeof kExtraFiles[0]));
}

/* after the first test's run: the same results folder, byte for byte as the kept list */
static void seed_workflow_should_publish_the_listed_bytes_under_the_listed_keys(void) {
    uf_check_published(g_results, "blobby_vox");
}

/* The stage ids that provenance.json of `results` says were not cache hits, as ",a,b,...,"
 * in run order (caller frees), or NULL. */
static char *stages_that_ran(const char *results) {
    char path[8192];
    snprintf(path, sizeof path, "%s/provenance.json", results);
    char *text = uf_test_read_file(path, NULL);
    cJSON *doc = text ? cJSON_Parse(text) : NULL;
    free(text);
    if (!doc) return NULL;
    size_t cap = 8192, len = 1;
    char *ids = calloc(cap, 1);
    if (ids) ids[0] = ',';
    const cJSON *st;
    cJSON_ArrayForEach(st, cJSON_GetObjectItemCaseSensitive(doc, "stages")) {
        const char *id = cJSON_GetStringValue(cJSON_GetObjectItemCaseSensitive(st, "id"));
        const char *cache = cJSON_GetStringValue(cJSON_GetObjectItemCaseSensitive(st, "cache"));
        if (!ids || !id || (cache && !strcmp(cache, "hit")) || len + strlen(id) + 2 > cap) continue;
        len += (size_t)snprintf(ids + len, cap - len, "%s,", id);
    }
    cJSON_Delete(doc);
    return ids;
}

/* 1 when `ran` (",a,b,", from stages_that_ran) holds exactly the ids of `want` (",x,y,"),
 * whatever the order the scheduler chose; else says both. */
static int same_stage_set(const char *ran, const char *want) {
    int same = ran != NULL;
    for (const char *p = want + 1; same && *p; p = strchr(p, ',') + 1) {
        char id[64], pat[70];
        snprintf(id, sizeof id, "%.*s", (int)(strchr(p, ',') - p), p);
        snprintf(pat, sizeof pat, ",%s,", id);
        same = strstr(ran, pat) != NULL;
    }
    if (same) same = strlen(ran) == strlen(want);
    if (!same) fprintf(stderr, "ran: %s\nwanted: %s\n", ran ? ran : "(no provenance)", want);
    return same;
}

static int same_file(const char *a, const char *b) {
    size_t na = 0, nb = 0;
    char *x = uf_test_read_file(a, &na), *y = uf_test_read_file(b, &nb);
    int same = x && y && na == nb && !memcmp(x, y, na);
    free(x), free(y);
    return same;
}

/* trimesh's mesh.volume: Σ_f (c_x/6)(x0 + x1 + x2), c = (v1 − v0) × (v2 − v0); the enclosed
 * volume of a closed mesh, ± the volume under an open (d, u, v) sheet (written here again,
 * independently of the stages' own). */
static double trimesh_volume(const geo_mesh *m) {
    double s = 0;
    for (int f = 0; f < m->nf; f++) {
        const double *a = m->V + 3 * (size_t)m->F[3 * f], *b = m->V + 3 * (size_t)m->F[3 * f + 1],
                     *c = m->V + 3 * (size_t)m->F[3 * f + 2];
        s += ((b[1] - a[1]) * (c[2] - a[2]) - (b[2] - a[2]) * (c[1] - a[1])) / 6.0 * (a[0] + b[0] + c[0]);
    }
    return s;
}

static int is_mesh_file(const char *path) {
    const char *e = strrchr(path, '.');
    return e && (!strcmp(e, ".obj") || !strcmp(e, ".ply") || !strcmp(e, ".off"));
}

/* Issue 15: every mesh the seed workflow publishes faces outward (trimesh's volume > 0) — over
 * every published file provenance.json lists.  The one documented exception (marching_cubes_
 * mesh_binary's header, docs/workflow-format.md): the raw marching-cubes sheet of an open
 * binary keeps the reference's orientation, which its metrics say (watertight false,
 * signed_volume < 0), and orient_topographic_mesh turns next. */
static void every_published_mesh_should_face_outward(void) {
    char path[8192];
    snprintf(path, sizeof path, "%s/provenance.json", g_results);
    char *text = uf_test_read_file(path, NULL);
    cJSON *doc = text ? cJSON_Parse(text) : NULL;
    free(text);
    CHECK(doc != NULL);
    int meshes = 0, sheets = 0;
    const cJSON *st, *out, *pub;
    cJSON_ArrayForEach(st, cJSON_GetObjectItemCaseSensitive(doc, "stages")) {
        const char *fn = cJSON_GetStringValue(cJSON_GetObjectItemCaseSensitive(st, "stage"));
        const cJSON *metrics = cJSON_GetObjectItemCaseSensitive(st, "metrics");
        cJSON_ArrayForEach(out, cJSON_GetObjectItemCaseSensitive(st, "outputs"))
            cJSON_ArrayForEach(pub, cJSON_GetObjectItemCaseSensitive(out, "published")) {
            const char *file = cJSON_GetStringValue(pub);
            if (!file || !is_mesh_file(file)) continue;
            geo_mesh m;
            uf_error err = {0};
            geo_mesh_init(&m);
            if (geo_mesh_read(file, &m, &err)) {
                uf_test_fail_(__FILE__, __LINE__, "%s: %s", file, err.msg);
                continue;
            }
            const double vol = trimesh_volume(&m);
            meshes++;
            const int open_mc = fn && !strcmp(fn, "marching_cubes_mesh_binary") &&
                                cJSON_IsFalse(cJSON_GetObjectItemCaseSensitive(metrics, "watertight"));
            const cJSON *sv = cJSON_GetObjectItemCaseSensitive(metrics, "signed_volume");
            if (open_mc && cJSON_IsNumber(sv) && sv->valuedouble < 0 && fabs(sv->valuedouble - vol) <= 1e-9 * fabs(vol))
                sheets++;
            else if (!(vol > 0)) uf_test_fail_(__FILE__, __LINE__, "%s faces inward (volume %g)", file, vol);
            geo_mesh_free(&m);
        }
    }
    cJSON_Delete(doc);
    fprintf(stderr, "  %d published meshes checked (%d open marching-cubes sheets as the reference's)\n", meshes,
            sheets);
    CHECK(meshes >= 12);
    CHECK(sheets <= 1);
}

/* Issue 15: the voxel size only divides H before it is coloured (get_colors' scale), so a
 * rerun with another voxel size on the same cache runs exactly the colour stages and what
 * exports colours (set_vertex_colors, the uv map's colour channels, the flattened image, the
 * curvature_stats record that stores the voxel size); cMCF, the sphere maps, the topography
 * space and the topographic flow are cache hits, and the files they publish are unchanged. */
/* A change of colour scale alone (vmin of the three get_colors stages) reruns the colour
 * stages and what exports colours, nothing else: no geometry, no volume. */
static void a_colour_scale_change_should_rerun_only_colour_stages(void) {
    char out[65536], other[4300];
    snprintf(other, sizeof other, "%s/results_vmin", g_tmp);
    int rc = run_cli_into(other, "--set curvature_colors.vmin=-2 --set sref_colors.vmin=-2 --set topo_colors.vmin=-2", out,
                          sizeof out);
    if (rc != 0) fprintf(stderr, "%s\n", out);
    CHECK_INT(rc, 0);
    char *ran = stages_that_ran(other);
    static const char kWant[] = ",curvature_colors,curvature_stats,cmcf_reference_colors,sref_colors,conformal_colors,"
                                "equiareal_colors,uv,topo_colors,topo_flat_colors,topo_flat_image,";
    CHECK(same_stage_set(ran, kWant));
    free(ran);
}

static void a_display_only_change_should_rerun_only_the_colour_and_export_stages(void) {
    char out[65536], other[4300];
    snprintf(other, sizeof other, "%s/results_0.104", g_tmp);
    int rc = run_cli_into(other, "--var voxel_size=0.104", out, sizeof out);
    if (rc != 0) fprintf(stderr, "%s\n", out);
    CHECK_INT(rc, 0);
    char *ran = stages_that_ran(other);
    /* The colour stages and exports, and the stages whose volumes carry the voxel size as their
     * TIFF calibration (binary, sref_binary, the topographic binary and curvature volume) or
     * read it (curvature's mean_H_um, the topography's alpha_step_um; sref and sref_props, the
     * meshes of the recalibrated binary, come out the same bytes).  Not cMCF, the shrinkwrap,
     * the sphere maps or the topographic flow: nothing heavy. */
    static const char kWant[] = ",binary,curvature,curvature_colors,curvature_stats,cmcf_reference_colors,"
                                "sref_binary,sref,sref_props,sref_colors,sref_H,conformal_colors,equiareal_colors,uv,"
                                "topography,topo_binary,topo_H_volume,topo_H,topo_colors,topo_flat_colors,"
                                "topo_flat_image,";
    CHECK(same_stage_set(ran, kWant));
    free(ran);
    /* geometry published beside the colours: the same bytes; the colours: changed */
    static const char *const kSame[] = {"Step1_cMCF_reference/MCF_iterations_blobby_vox.mat",
                                        "Step4_uv_map/uv_mapping_params.mat",
                                        "Step5_topography_space/topographic_volume_space.mat",
                                        "Step7_topographic_cMCF/Topo_cMCF_iterations_blobby_vox.mat"};
    static const char *const kChanged[] = {"Step0_input_surface_S/input_mesh_S.obj",
                                           "Step1_cMCF_reference/cMCF_mesh_S.obj",
                                           "Step3_equiareal_sphere/equiareal_sphere_param_Sref_blobby_vox.obj",
                                           "Step7_topographic_cMCF/remapped_curvature_color.png"};
    for (int i = 0; i < 4; i++) {
        char a[8400], b[8400];
        snprintf(a, sizeof a, "%s/%s", g_results, kSame[i]), snprintf(b, sizeof b, "%s/%s", other, kSame[i]);
        if (!same_file(a, b)) uf_test_fail_(__FILE__, __LINE__, "%s changed with the voxel size", kSame[i]);
        snprintf(a, sizeof a, "%s/%s", g_results, kChanged[i]), snprintf(b, sizeof b, "%s/%s", other, kChanged[i]);
        if (same_file(a, b))
            uf_test_fail_(__FILE__, __LINE__, "%s kept its colours for another voxel size", kChanged[i]);
    }
}

int main(void) {
    char *t = uf_test_tmpdir();
    snprintf(g_tmp, sizeof g_tmp, "%s", t);
    free(t);
    snprintf(g_results, sizeof g_results, "%s/results", g_tmp);
    snprintf(g_cache, sizeof g_cache, "%s/cache", g_tmp);
    snprintf(g_mesh, sizeof g_mesh, "%s/reference/oracle/blobby_vox/blobby_vox.obj", uf_test_shared_dir());
    struct stat st;
    if (stat(g_mesh, &st) != 0) {
        uf_test_skip("the oracle mesh is not there (shared/reference/oracle)");
        return uf_test_done();
    }
    UF_RUN(seed_workflow_should_publish_steps_0_and_1_as_the_reference);
    UF_RUN(seed_workflow_should_publish_steps_5_to_7);
    UF_RUN(seed_workflow_should_publish_the_seeds_files_and_nothing_else);
    UF_RUN(provenance_should_give_every_published_file_its_sha256sum);
    UF_RUN(seed_workflow_should_publish_the_listed_bytes_under_the_listed_keys);
    UF_RUN(every_published_mesh_should_face_outward);
    UF_RUN(a_display_only_change_should_rerun_only_the_colour_and_export_stages);
    UF_RUN(a_colour_scale_change_should_rerun_only_colour_stages);
    char cmd[8300];
    snprintf(cmd, sizeof cmd, "rm -rf '%s'", g_tmp);
    if (system(cmd) != 0) fprintf(stderr, "could not remove %s\n", g_tmp);
    return uf_test_done();
}
