/* bench/marching_cubes_bench.c: throughput of the marching cubes kernel, side by side with skimage.
 *
 *     marching_cubes_bench [n ...]      (default: 200 256; cubes of n³ voxels)
 *
 * For each size it builds a bleb-cell-like 0/1 volume (a body sphere of radius n/4 with six
 * blebs, off-grid) and times geo_marching_cubes, best of 5, on (a) the uint8 0/1 volume at
 * level 0.5 and (b) a smooth float32 field (distance-like, level 0), printing wall time,
 * M voxels/s and the output sizes.  If /usr/bin/python3 has skimage it then runs
 * bench/marching_cubes_bench_skimage.py on the same volumes (written to temporary files; best
 * of 3) and prints skimage.measure.marching_cubes' time and the speed-up (skimage / C).
 * The script is found next to this source file (__FILE__), or under $UF_SOURCE_DIR/bench.
 */
#include <math.h>
#include <stdint.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <time.h>
#include <unistd.h>

#include "stages/core/isosurface/marching_cubes.h"

enum { REPEAT = 5 };

static double now(void) {
    struct timespec t;
    clock_gettime(CLOCK_MONOTONIC, &t);
    return (double)t.tv_sec + 1e-9 * (double)t.tv_nsec;
}

/* f < 0 inside: the union of a body sphere and six blebs. */
static void make_cell(uint8_t *b, float *f, size_t n) {
    const double c = 0.5 * (double)n + 0.3, R = 0.25 * (double)n, rb = 0.4 * R;
    const double dirs[6][3] = {{1, 0, 0}, {-0.6, 0.8, 0}, {0, -0.6, 0.8}, {0.5, 0.5, -0.7}, {-0.7, -0.7, 0.1}, {0, 0.3, -0.95}};
    for (size_t a = 0; a < n; a++)
        for (size_t j = 0; j < n; j++)
            for (size_t k = 0; k < n; k++) {
                double x = (double)a - c, y = (double)j - c + 0.2, z = (double)k - c - 0.1;
                double d = sqrt(x * x + y * y + z * z) - R;
                for (int m = 0; m < 6; m++) {
                    double l = sqrt(dirs[m][0] * dirs[m][0] + dirs[m][1] * dirs[m][1] + dirs[m][2] * dirs[m][2]);
                    double px = x - R * dirs[m][0] / l, py = y - R * dirs[m][1] / l, pz = z - R * dirs[m][2] / l;
                    d = fmin(d, sqrt(px * px + py * py + pz * pz) - rb);
                }
                size_t i = (a * n + j) * n + k;
                b[i] = d < 0;
                f[i] = (float)-d; /* bright inside, as a smoothed binary */
            }
}

static double bench(const void *v, geo_dtype t, size_t n, double level, int *nv, int *nf) {
    size_t dims[3] = {n, n, n};
    geo_mc_opts o = geo_mc_opts_default();
    o.level = level;
    double best = INFINITY;
    for (int r = 0; r < REPEAT; r++) {
        double *V;
        int32_t *F;
        uf_error err;
        uf_error_clear(&err);
        double t0 = now();
        if (geo_marching_cubes(v, t, dims, &o, &V, nv, &F, nf, &err)) {
            fprintf(stderr, "marching cubes failed: %s\n", err.msg);
            exit(1);
        }
        best = fmin(best, now() - t0);
        free(V);
        free(F);
    }
    return best;
}

static const char *script_path(char *buf, size_t n) {
    const char *src = getenv("UF_SOURCE_DIR");
    snprintf(buf, n, "%s", __FILE__);
    char *slash = strrchr(buf, '/');
    if (slash) {
        snprintf(slash + 1, n - (size_t)(slash + 1 - buf), "marching_cubes_bench_skimage.py");
        if (access(buf, R_OK) == 0) return buf;
    }
    if (src) snprintf(buf, n, "%s/bench/marching_cubes_bench_skimage.py", src);
    return access(buf, R_OK) == 0 ? buf : NULL;
}

static void skimage_times(const uint8_t *b, const float *f, size_t n, const double c_time[2]) {
    char script[4096], dir[] = "/tmp/uf_mc_bench.XXXXXX", cmd[16384];
    if (access("/usr/bin/python3", X_OK) != 0 || !script_path(script, sizeof script) || !mkdtemp(dir)) {
        printf("  skimage: skipped (no /usr/bin/python3 or script)\n");
        return;
    }
    char pb[4200], pf[4200];
    snprintf(pb, sizeof pb, "%s/b.u8", dir);
    snprintf(pf, sizeof pf, "%s/f.f32", dir);
    FILE *o = fopen(pb, "wb");
    if (o) fwrite(b, 1, n * n * n, o), fclose(o);
    o = fopen(pf, "wb");
    if (o) fwrite(f, sizeof(float), n * n * n, o), fclose(o);
    snprintf(cmd, sizeof cmd, "/usr/bin/python3 '%s' '%s' '%s' %zu 3 2>/dev/null", script, pb, pf, n);
    FILE *p = popen(cmd, "r");
    char name[64];
    double s;
    int k = 0;
    while (p && fscanf(p, "%63s %lf", name, &s) == 2 && k < 2) {
        printf("  skimage %-8s %8.3f s  %7.1f M voxels/s   C is %.1fx faster\n", name, s,
               (double)(n * n * n) / s / 1e6, s / c_time[k]);
        k++;
    }
    if (p && pclose(p) != 0 && k == 0) printf("  skimage: not available\n");
    snprintf(cmd, sizeof cmd, "rm -rf '%s'", dir);
    if (system(cmd) != 0) fprintf(stderr, "could not remove %s\n", dir);
}

int main(int argc, char **argv) {
    size_t sizes[8] = {200, 256};
    int ns = 2;
    if (argc > 1) {
        ns = 0;
        for (int i = 1; i < argc && ns < 8; i++) sizes[ns++] = (size_t)strtoul(argv[i], NULL, 10);
    }
    for (int s = 0; s < ns; s++) {
        size_t n = sizes[s], nvox = n * n * n;
        uint8_t *b = malloc(nvox);
        float *f = malloc(nvox * sizeof(float));
        if (!b || !f) return 1;
        make_cell(b, f, n);
        int nv, nf;
        double t[2];
        printf("marching cubes, %zu^3 = %.1f M voxels (best of %d)\n", n, (double)nvox / 1e6, REPEAT);
        t[0] = bench(b, GEO_U8, n, 0.5, &nv, &nf);
        printf("  C       binary   %8.3f s  %7.1f M voxels/s   %d vertices, %d faces\n", t[0], (double)nvox / t[0] / 1e6, nv, nf);
        t[1] = bench(f, GEO_F32, n, 0.0, &nv, &nf);
        printf("  C       smooth   %8.3f s  %7.1f M voxels/s   %d vertices, %d faces\n", t[1], (double)nvox / t[1] / 1e6, nv, nf);
        skimage_times(b, f, n, t);
        free(b);
        free(f);
    }
    return 0;
}
