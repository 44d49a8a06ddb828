/* bench/hash_bench.c: hashing throughput, memo hit cost and cache write cost (figures, not pass/fail).
 *
 * 0. What libcrypto's EVP interface (engine/hash.c) costs once per process — the first hash,
 *    which loads the default provider — and per hash of a 100-byte message (CPU time).
 * 1. SHA-256 of a 1 GiB file created in $TMPDIR (or /tmp) and removed afterwards: warm (the
 *    file in the page cache, as right after a stage wrote it) and cold (pages dropped with
 *    fdatasync + POSIX_FADV_DONTNEED first; best effort), next to libcrypto's in-memory
 *    speed as the ceiling (wall and per CPU second).
 * 2. uf_cache_hash_input_file on 2000 small unchanged files in a second run (memo hits:
 *    one stat and a table lookup each), and the memo's load + flush.
 * 3. What one stage's outputs cost the cache: put_file of a 64 KiB object plus put_action,
 *    durable (fdatasync + folder fsync) and not.
 * 4. What a cache hit costs: get_action (read + parse) and touch_action (utimensat), and
 *    what opening an existing cache costs.
 * Usage: hash_bench [size_MiB]   (default 1024)
 */
#include <cjson/cJSON.h>
#include <fcntl.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <sys/resource.h>
#include <sys/stat.h>
#include <time.h>
#include <unistd.h>

#include "engine/cache.h"
#include "engine/fs.h"
#include "engine/hash.h"

static double now(void) {
    struct timespec t;
    clock_gettime(CLOCK_MONOTONIC, &t);
    return (double)t.tv_sec + t.tv_nsec * 1e-9;
}

/* CPU seconds (user + system) of this process: unlike wall time, not inflated when other
 * processes share the cores. */
static double cpu(void) {
    struct rusage ru;
    getrusage(RUSAGE_SELF, &ru);
    return (double)ru.ru_utime.tv_sec + ru.ru_utime.tv_usec * 1e-6 + (double)ru.ru_stime.tv_sec +
           ru.ru_stime.tv_usec * 1e-6;
}

static int die(const uf_error *err) {
    fprintf(stderr, "hash_bench: %s\n", err->msg);
    return 1;
}

static int bench_file(const char *dir, size_t mib) {
    char path[4200];
    snprintf(path, sizeof path, "%s/hash_bench.bin", dir);
    size_t block = (size_t)1 << 20;
    unsigned char *buf = malloc(block);
    unsigned long long x = 88172645463325252ull;
    for (size_t i = 0; i < block; i++) { x ^= x << 13, x ^= x >> 7, x ^= x << 17; buf[i] = (unsigned char)x; }
    int fd = open(path, O_WRONLY | O_CREAT | O_TRUNC, 0600);
    uf_error err = {0};
    for (size_t i = 0; i < mib; i++) {
        buf[i % block] ^= 1; /* no two blocks alike */
        if (uf_fs_write_all(fd, buf, block, path, &err)) { close(fd); unlink(path); return die(&err); }
    }
    fdatasync(fd);
    close(fd);
    double gb = (double)mib * block / 1e9;

    /* best of 3 rounds: the machine is shared, the best round is the closest to the truth */
    uf_hash h;
    double mem = 0, mem_cpu = 0;
    for (int round = 0; round < 3; round++) {
        int reps = 128;
        double t0 = now(), c0 = cpu();
        for (int i = 0; i < reps; i++) uf_hash_bytes(buf, block, &h);
        double r = reps * (double)block / 1e9 / (now() - t0), rc = reps * (double)block / 1e9 / (cpu() - c0);
        if (r > mem) mem = r;
        if (rc > mem_cpu) mem_cpu = rc;
    }
    double t0;

    double c0 = cpu();
    t0 = now();
    if (uf_hash_file(path, &h, &err)) { unlink(path); return die(&err); }
    double warm = gb / (now() - t0), warm_cpu = gb / (cpu() - c0);

    fd = open(path, O_RDONLY);
    int dropped = posix_fadvise(fd, 0, 0, POSIX_FADV_DONTNEED) == 0;
    close(fd);
    c0 = cpu();
    t0 = now();
    if (uf_hash_file(path, &h, &err)) { unlink(path); return die(&err); }
    double cold = gb / (now() - t0), cold_cpu = gb / (cpu() - c0);
    unlink(path);
    free(buf);
    printf("sha256 in memory (libcrypto EVP, 1 MiB buffers)  %.2f GB/s wall, %.2f GB/s per CPU second\n", mem, mem_cpu);
    printf("uf_hash_file, %zu MiB file, in page cache        %.2f GB/s wall, %.2f GB/s per CPU second\n", mib,
           warm, warm_cpu);
    printf("uf_hash_file, %zu MiB file, pages dropped%s      %.2f GB/s wall, %.2f GB/s per CPU second\n", mib,
           dropped ? "" : " (failed)", cold, cold_cpu);
    return 0;
}

static int bench_memo(const char *dir) {
    enum { N = 2000 };
    char cdir[4200], path[4300];
    snprintf(cdir, sizeof cdir, "%s/hash_bench_cache", dir);
    uf_error err = {0};
    uf_fs_remove_tree(cdir, &err);
    uf_cache *c = uf_cache_open(cdir, &err);
    if (!c) return die(&err);
    struct timespec old[2];
    clock_gettime(CLOCK_REALTIME, &old[0]);
    old[0].tv_sec -= 3600;
    old[1] = old[0];
    for (int i = 0; i < N; i++) {
        snprintf(path, sizeof path, "%s/in/%04d.txt", cdir, i);
        if (i == 0) { char d[4300]; snprintf(d, sizeof d, "%s/in", cdir); uf_fs_mkdir_p(d, 0777, &err); }
        char text[64];
        int n = snprintf(text, sizeof text, "input file %d\n", i);
        if (uf_fs_write_atomic(path, NULL, text, (size_t)n, 0644, 0, &err)) return die(&err);
        utimensat(AT_FDCWD, path, old, 0);
    }
    uf_hash h;
    double t0 = now();
    for (int i = 0; i < N; i++) {
        snprintf(path, sizeof path, "%s/in/%04d.txt", cdir, i);
        if (uf_cache_hash_input_file(c, path, &h, &err)) return die(&err);
    }
    double miss = (now() - t0) / N;
    t0 = now();
    if (uf_cache_flush_memo(c, &err)) return die(&err);
    double flush = now() - t0;
    uf_cache_close(c);

    c = uf_cache_open(cdir, &err);
    if (!c) return die(&err);
    t0 = now();
    snprintf(path, sizeof path, "%s/in/%04d.txt", cdir, 0);
    if (uf_cache_hash_input_file(c, path, &h, &err)) return die(&err); /* loads the memo */
    double load = now() - t0;
    t0 = now();
    for (int i = 1; i < N; i++) {
        snprintf(path, sizeof path, "%s/in/%04d.txt", cdir, i);
        if (uf_cache_hash_input_file(c, path, &h, &err)) return die(&err);
    }
    double hit = (now() - t0) / (N - 1);
    size_t hashed = uf_cache_files_hashed(c);
    uf_cache_close(c);
    printf("input file, first run (hash + memoise)            %.1f us/file\n", miss * 1e6);
    printf("input file, next run (memo hit; %zu re-hashed)     %.2f us/file\n", hashed, hit * 1e6);
    printf("memo of %d entries: load %.2f ms, flush %.2f ms\n", N, load * 1e3, flush * 1e3);

    /* 3. one stage's outputs */
    c = uf_cache_open(cdir, &err);
    if (!c) return die(&err);
    size_t osize = 64 * 1024;
    char *obj = malloc(osize);
    for (int durable = 1; durable >= 0; durable--) {
        uf_cache_set_durable(c, durable);
        int reps = 200;
        t0 = now();
        for (int i = 0; i < reps; i++) {
            memset(obj, i + durable * 100, osize);
            char *tmp = uf_cache_tmp_path(c, ".bin", &err);
            int fd = tmp ? open(tmp, O_WRONLY | O_TRUNC) : -1;
            if (fd < 0 || uf_fs_write_all(fd, obj, osize, tmp, &err)) return die(&err);
            close(fd);
            if (uf_cache_put_file(c, tmp, &h, &err)) return die(&err);
            free(tmp);
            char hex[65];
            uf_hash_hex(&h, hex);
            cJSON *a = cJSON_CreateObject();
            cJSON_AddStringToObject(a, "out", hex);
            cJSON_AddNumberToObject(a, "wall", 0.125);
            uf_hash key;
            uf_hash_bytes(&i, sizeof i, &key);
            key.b[0] ^= (unsigned char)durable;
            if (uf_cache_put_action(c, &key, a, &err)) return die(&err);
            cJSON_Delete(a);
        }
        printf("stage outputs: write + put 64 KiB object + action, %-7s %.3f ms\n",
               durable ? "durable" : "no sync", (now() - t0) / reps * 1e3);
    }
    /* 4. a cache hit's cost: read + parse the action, mark it used */
    int reps = 200;
    double t_get = 0, t_touch = 0;
    for (int i = 0; i < reps; i++) {
        uf_hash key;
        uf_hash_bytes(&i, sizeof i, &key);
        key.b[0] ^= 1;
        t0 = now();
        cJSON *a = uf_cache_get_action(c, &key, &err);
        t_get += now() - t0;
        if (!a) { fprintf(stderr, "hash_bench: action %d missing\n", i); return 1; }
        cJSON_Delete(a);
        t0 = now();
        if (uf_cache_touch_action(c, &key, &err)) return die(&err);
        t_touch += now() - t0;
    }
    printf("cache hit: get_action %.1f us, touch_action %.1f us\n", t_get / reps * 1e6, t_touch / reps * 1e6);
    free(obj);
    uf_cache_close(c);
    t0 = now();
    for (int i = 0; i < reps; i++) {
        if (!(c = uf_cache_open(cdir, &err))) return die(&err);
        uf_cache_close(c);
    }
    printf("uf_cache_open + close of an existing cache: %.1f us\n", (now() - t0) / reps * 1e6);
    uf_fs_remove_tree(cdir, &err);
    return 0;
}

/* The first hash of the process (EVP's provider load) and a small hash, in CPU time. */
static void bench_first_use(void) {
    uf_hash h;
    double c0 = cpu();
    uf_hash_bytes("a", 1, &h);
    double first = cpu() - c0;
    char msg[100];
    memset(msg, 'x', sizeof msg);
    enum { N = 200000 };
    c0 = cpu();
    for (int i = 0; i < N; i++) msg[i % 100] ^= 1, uf_hash_bytes(msg, sizeof msg, &h);
    double small = (cpu() - c0) / N;
    printf("sha256 first use in a process (EVP provider load) %.2f ms CPU; a 100-byte message %.3f us CPU\n",
           first * 1e3, small * 1e6);
}

int main(int argc, char **argv) {
    bench_first_use(); /* first: before anything else hashes */
    size_t mib = argc > 1 ? (size_t)strtoul(argv[1], NULL, 10) : 1024;
    const char *dir = getenv("TMPDIR");
    if (!dir || !*dir) dir = "/tmp";
    if (mib == 0) mib = 1;
    int rc = bench_file(dir, mib);
    if (!rc) rc = bench_memo(dir);
    return rc;
}
