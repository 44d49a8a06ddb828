/* bench/volume_bench.c: throughput of the volume kernels, side by side with scipy.
 *
 *     volume_bench [n ...]          (default: 200 256; cubes of n³ voxels)
 *
 * For each size it builds a bleb-cell-like binary (a body sphere with six smaller spheres on
 * its surface, radius ≈ n/4, centred off-grid), times each kernel on it as the reference's
 * curvature chain uses it (EDT, signed distance, Gaussian σ = 3 reflect on the signed
 * distance, gradient, ball(2) dilation, fill holes, trilinear sampling), best of 5, and prints
 * wall time, M voxels/s, the CPU time of all threads and M voxels/s per core (the figure that
 * survives a machine shared with other jobs).  If /usr/bin/python3 has scipy, it then runs
 * bench/volume_bench_scipy.py on the same volume (written to a temporary file; best of 3)
 * and prints its times and the speed-up (scipy wall time / C wall time).
 * The scipy script is found next to this source file (__FILE__), or under $UF_SOURCE_DIR/bench.
 */
#include <math.h>
#include <stdint.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <time.h>
#include <unistd.h>
#ifdef _OPENMP
#include <omp.h>
#endif

#include "stages/core/volume/edt.h"
#include "stages/core/volume/gaussian.h"
#include "stages/core/volume/gradient.h"
#include "stages/core/volume/interp3.h"
#include "stages/core/volume/morphology.h"
#include "stages/core/volume/signed_distance.h"

enum { NKERNELS = 7, REPEAT = 5, SCIPY_REPEAT = 3 };
static const char *const names[NKERNELS] = {"edt",       "signed_distance", "gaussian_s3", "gradient",
                                            "dilate_ball2", "fill_holes",   "interp3_1M"};

static double clock_s(clockid_t id) {
    struct timespec t;
    clock_gettime(id, &t);
    return (double)t.tv_sec + 1e-9 * (double)t.tv_nsec;
}
static double now(void) { return clock_s(CLOCK_MONOTONIC); }

static void make_cell(uint8_t *v, size_t n) {
    const double c = 0.5 * (double)n + 0.3, R = 0.25 * (double)n, rb = 0.4 * R;
    const double dirs[6][3] = {{1, 0, 0}, {-0.6, 0.8, 0}, {0, -0.6, 0.8}, {0.5, 0.5, -0.7}, {-0.7, -0.7, 0.1}, {0, 0.3, -0.95}};
    for (size_t a = 0; a < n; a++)
        for (size_t b = 0; b < n; b++)
            for (size_t k = 0; k < n; k++) {
                double x = (double)a - c, y = (double)b - c + 0.2, z = (double)k - c - 0.1;
                int in = x * x + y * y + z * z <= R * R;
                for (int j = 0; j < 6 && !in; j++) {
                    double l = sqrt(dirs[j][0] * dirs[j][0] + dirs[j][1] * dirs[j][1] + dirs[j][2] * dirs[j][2]);
                    double px = x - R * dirs[j][0] / l, py = y - R * dirs[j][1] / l, pz = z - R * dirs[j][2] / l;
                    in = px * px + py * py + pz * pz <= rb * rb;
                }
                v[(a * n + b) * n + k] = (uint8_t)in;
            }
}

/* Times kernel k once; returns wall seconds (and CPU seconds of all threads in *cpu), or -1
 * on failure. */
static double run(int k, size_t n, const uint8_t *bin, double *phi, double *buf, uint8_t *ubuf, const double *pts,
                  size_t npts, double *cpu) {
    const size_t dims[3] = {n, n, n};
    uint8_t ball[125];
    uf_error err = {0};
    geo_ball(2, ball, &err);
    double t0 = now(), c0 = clock_s(CLOCK_PROCESS_CPUTIME_ID);
    int rc = 0;
    switch (k) {
    case 0: rc = geo_edt(bin, dims, NULL, 0, buf, &err); break;
    case 1: rc = geo_signed_distance(bin, dims, phi, &err); break;
    case 2: rc = geo_gaussian_filter(phi, dims, (const double[3]){3, 3, 3}, GEO_BOUNDARY_REFLECT, 0, 4.0, buf, &err); break;
    case 3: rc = geo_gradient_axis(phi, dims, 0, 1.0, buf, &err); break;
    case 4: rc = geo_binary_dilation(bin, dims, ball, (const size_t[3]){5, 5, 5}, 1, 0, ubuf, &err); break;
    case 5: rc = geo_binary_fill_holes(bin, dims, 6, ubuf, &err); break;
    case 6: rc = geo_interp3_linear(phi, dims, pts, npts, 0, &(double){0.0}, buf, &err); break;
    }
    double t = now() - t0;
    *cpu = clock_s(CLOCK_PROCESS_CPUTIME_ID) - c0;
    if (rc) fprintf(stderr, "%s failed: %s\n", names[k], err.msg);
    return rc ? -1 : t;
}

static int bench_size(size_t n) {
    const size_t nv = n * n * n, npts = 1000000;
    uint8_t *bin = malloc(nv), *ubuf = malloc(nv);
    double *phi = malloc(nv * sizeof *phi), *buf = malloc(nv * sizeof *buf), *pts = malloc(3 * npts * sizeof *pts);
    if (!bin || !ubuf || !phi || !buf || !pts) return fprintf(stderr, "out of memory for %zu³\n", n), 1;
    make_cell(bin, n);
    uint64_t s = 12345;
    for (size_t i = 0; i < 3 * npts; i++) {
        s = s * 6364136223846793005ull + 1442695040888963407ull;
        pts[i] = (double)(s >> 11) * 0x1.0p-53 * (double)(n - 1);
    }
    geo_signed_distance(bin, (const size_t[3]){n, n, n}, phi, &(uf_error){0});
    double best[NKERNELS], cpu[NKERNELS];
    for (int k = 0; k < NKERNELS; k++) {
        best[k] = cpu[k] = INFINITY;
        for (int r = 0; r < REPEAT; r++) {
            double c, t = run(k, n, bin, phi, buf, ubuf, pts, npts, &c);
            if (t >= 0 && t < best[k]) best[k] = t;
            if (t >= 0 && c < cpu[k]) cpu[k] = c;
        }
    }

    /* scipy on the same volume */
    double ref[NKERNELS];
    for (int k = 0; k < NKERNELS; k++) ref[k] = NAN;
    char path[] = "/tmp/uf_volume_bench_XXXXXX";
    int fd = mkstemp(path);
    if (fd >= 0 && access("/usr/bin/python3", X_OK) == 0) {
        FILE *f = fdopen(fd, "wb");
        fwrite(bin, 1, nv, f);
        fclose(f);
        char script[4096], cmd[8192];
        const char *src = getenv("UF_SOURCE_DIR"), *slash = strrchr(__FILE__, '/');
        if (src) snprintf(script, sizeof script, "%s/bench/volume_bench_scipy.py", src);
        else snprintf(script, sizeof script, "%.*svolume_bench_scipy.py", slash ? (int)(slash - __FILE__ + 1) : 0, __FILE__);
        snprintf(cmd, sizeof cmd, "/usr/bin/python3 '%s' '%s' %zu %d", script, path, n, SCIPY_REPEAT);
        FILE *p = popen(cmd, "r");
        char line[256], name[64];
        double t;
        while (p && fgets(line, sizeof line, p))
            if (sscanf(line, "%63s %lf", name, &t) == 2)
                for (int k = 0; k < NKERNELS; k++)
                    if (!strcmp(name, names[k])) ref[k] = t;
        if (p) pclose(p);
    } else if (fd >= 0) {
        close(fd);
    }
    unlink(path);

    int threads = 1;
#ifdef _OPENMP
    threads = omp_get_max_threads();
#endif
    printf("\n%zu³ = %.1f M voxels, %d thread(s)   (voxels/s for interp3 counts the 1M points)\n", n, (double)nv * 1e-6,
           threads);
    printf("%-16s %9s %10s %11s %13s %10s %9s\n", "kernel", "C ms", "C Mvox/s", "C cpu-ms", "Mvox/s/core", "scipy ms",
           "speed-up");
    for (int k = 0; k < NKERNELS; k++) {
        double items = k == 6 ? (double)npts : (double)nv;
        printf("%-16s %9.1f %10.1f %11.1f %13.1f %10.1f %8.1fx\n", names[k], best[k] * 1e3, items / best[k] * 1e-6,
               cpu[k] * 1e3, items / cpu[k] * 1e-6, ref[k] * 1e3, ref[k] / best[k]);
    }
    free(bin);
    free(ubuf);
    free(phi);
    free(buf);
    free(pts);
    return 0;
}

int main(int argc, char **argv) {
    int rc = 0;
    if (argc < 2) {
        rc |= bench_size(200);
        rc |= bench_size(256);
    }
    for (int i = 1; i < argc; i++) rc |= bench_size((size_t)strtoul(argv[i], NULL, 10));
    return rc;
}
