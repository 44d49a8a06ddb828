/* bench/engine_bench.c: what the engine costs around the stages (figures, not pass/fail).
 *
 * Runs the CLI built on the test registry (uf_test_cli) as a process, as a user would:
 * 1. a no-op rerun of a 20-stage chain, every stage cached (target ≤ 10 ms wall);
 * 2. a no-op rerun of a 5000-stage binary tree, every stage cached (target ≤ 100 ms);
 * 3. the engine's overhead per executed stage: a --force-all run of 100 independent trivial
 *    stages, minus a no-op run of the same workflow, divided by 100 (target ≤ 5 ms), with a
 *    durable cache (fdatasync + folder fsync per object and action) and without;
 * 4. for scale: a bare fork + _exit + wait of this process, and exec of /bin/true.
 * Each figure: the minimum and the median of several runs (wall), and the CPU time
 * (user + system, of the process and its children) and minor page faults of the median run.
 * Faults are the steadiest figure on a shared machine, and a large part of the time on this
 * VM: a fault costs 25-45 us here (the "for scale" lines measure one).
 * Usage: engine_bench PATH/uf_test_cli [runs]   (default 15)
 */
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <sys/mman.h>
#include <sys/resource.h>
#include <sys/wait.h>
#include <time.h>
#include <unistd.h>

static double now(void) {
    struct timespec t;
    clock_gettime(CLOCK_MONOTONIC, &t);
    return (double)t.tv_sec + 1e-9 * (double)t.tv_nsec;
}

static double cpu_of(const struct rusage *ru) {
    return (double)ru->ru_utime.tv_sec + 1e-6 * (double)ru->ru_utime.tv_usec + (double)ru->ru_stime.tv_sec +
           1e-6 * (double)ru->ru_stime.tv_usec;
}

/* Runs argv with stdout/stderr to /dev/null; wall seconds, CPU seconds in *cpu, minor page
 * faults in *faults. */
static double run(char *const argv[], const char *durable, double *cpu, long *faults) {
    fflush(stdout); /* or the child's freopen would write our buffer again */
    double t0 = now();
    pid_t pid = fork();
    if (pid == 0) {
        if (!freopen("/dev/null", "w", stdout) || !freopen("/dev/null", "w", stderr)) _exit(126);
        if (durable) setenv("UNWRAPFLOW_DURABLE", durable, 1);
        execv(argv[0], argv);
        _exit(127);
    }
    int status;
    struct rusage ru;
    wait4(pid, &status, 0, &ru);
    double t = now() - t0;
    if (cpu) *cpu = cpu_of(&ru);
    if (faults) *faults = ru.ru_minflt;
    if (!WIFEXITED(status) || WEXITSTATUS(status) != 0) fprintf(stderr, "engine_bench: %s failed\n", argv[0]);
    return t;
}

static int cmp(const void *a, const void *b) {
    double x = *(const double *)a, y = *(const double *)b;
    return x < y ? -1 : x > y;
}

typedef struct fig { double min, median, cpu; long faults; } fig;

static fig repeat(char *const argv[], const char *durable, int n) {
    double *t = calloc((size_t)n, sizeof *t), *c = calloc((size_t)n, sizeof *c);
    long *pf = calloc((size_t)n, sizeof *pf);
    for (int i = 0; i < n; i++) t[i] = run(argv, durable, &c[i], &pf[i]);
    double *s = calloc((size_t)n, sizeof *s);
    memcpy(s, t, (size_t)n * sizeof *s);
    qsort(s, (size_t)n, sizeof *s, cmp);
    fig f = {s[0], s[n / 2], 0, 0};
    for (int i = 0; i < n; i++)
        if (t[i] == s[n / 2]) f.cpu = c[i], f.faults = pf[i];
    free(pf);
    free(t);
    free(c);
    free(s);
    return f;
}

/* Writes a workflow of n t_count stages: chain (each reads the previous), tree (stage i reads
 * (i-1)/2) or flat (no inputs). */
static void workflow(const char *path, int n, const char *shape) {
    FILE *f = fopen(path, "w");
    if (!f) { perror(path); exit(1); }
    fprintf(f, "name: bench_%s_%d\nresults: res_%s_%d\nstages:\n", shape, n, shape, n);
    for (int i = 0; i < n; i++) {
        fprintf(f, "  s%d:\n    run: t_count\n", i);
        if (i > 0 && strcmp(shape, "flat") != 0)
            fprintf(f, "    inputs: {in: s%d.out}\n", strcmp(shape, "chain") == 0 ? i - 1 : (i - 1) / 2);
        fprintf(f, "    params: {counter: /dev/null, tag: s%d}\n", i);
    }
    fclose(f);
}

int main(int argc, char **argv) {
    if (argc < 2) {
        fprintf(stderr, "usage: engine_bench PATH/uf_test_cli [runs]\n");
        return 2;
    }
    int runs = argc > 2 ? atoi(argv[2]) : 15;
    if (runs < 3) runs = 3;
    char dir[] = "/tmp/uf_engine_bench.XXXXXX";
    if (!mkdtemp(dir)) { perror("mkdtemp"); return 1; }
    char w20[256], w5000[256], w100[256];
    snprintf(w20, sizeof w20, "%s/chain20.yaml", dir);
    snprintf(w5000, sizeof w5000, "%s/tree5000.yaml", dir);
    snprintf(w100, sizeof w100, "%s/flat100.yaml", dir);
    workflow(w20, 20, "chain");
    workflow(w5000, 5000, "tree");
    workflow(w100, 100, "flat");
    char *cli = argv[1];

    char *r20[] = {cli, "run", w20, NULL};
    run(r20, "0", NULL, NULL);
    fig a = repeat(r20, NULL, runs);
    printf("no-op rerun, 20 stages cached:    min %7.1f ms  median %7.1f ms  cpu %6.1f ms  faults %5ld   (target <= 10 ms)\n",
           a.min * 1e3, a.median * 1e3, a.cpu * 1e3, a.faults);

    char *r5000[] = {cli, "run", w5000, NULL};
    double t = run(r5000, "0", NULL, NULL);
    printf("(first run of 5000 stages, not durable: %.1f s, %.2f ms per stage)\n", t, t / 5000 * 1e3);
    fig b = repeat(r5000, NULL, runs < 7 ? runs : 7);
    printf("no-op rerun, 5000 stages cached:  min %7.1f ms  median %7.1f ms  cpu %6.1f ms  faults %5ld   (target <= 100 ms)\n",
           b.min * 1e3, b.median * 1e3, b.cpu * 1e3, b.faults);

    char *r100[] = {cli, "run", w100, NULL};
    char *f100[] = {cli, "run", w100, "--force-all", NULL};
    run(r100, "0", NULL, NULL);
    fig base = repeat(r100, NULL, runs);
    for (int durable = 1; durable >= 0; durable--) {
        fig forced = repeat(f100, durable ? "1" : "0", runs < 7 ? runs : 7);
        printf("overhead per executed stage (%s): min %5.2f ms  median %5.2f ms  cpu %5.2f ms   (target <= 5 ms)\n",
               durable ? "durable" : "no sync", (forced.min - base.min) / 100 * 1e3,
               (forced.median - base.median) / 100 * 1e3, (forced.cpu - base.cpu) / 100 * 1e3);
    }

    /* scale of this machine: a bare fork and an exec */
    double t0 = now();
    struct rusage ru0, ru1;
    getrusage(RUSAGE_CHILDREN, &ru0);
    fflush(stdout);
    for (int i = 0; i < 200; i++) {
        pid_t p = fork();
        if (p == 0) _exit(0);
        int st;
        waitpid(p, &st, 0);
    }
    getrusage(RUSAGE_CHILDREN, &ru1);
    printf("for scale: fork + _exit + wait  %.2f ms wall each (children cpu %.2f ms)\n", (now() - t0) / 200 * 1e3,
           (cpu_of(&ru1) - cpu_of(&ru0)) / 200 * 1e3);
    char *tr[] = {"/bin/true", NULL};
    fig tf = repeat(tr, NULL, runs);
    printf("for scale: exec /bin/true       min %.2f ms  median %.2f ms  faults %ld\n", tf.min * 1e3, tf.median * 1e3,
           tf.faults);
    /* and one page fault: first touches of fresh anonymous memory */
    enum { PAGES = 2000 };
    char *mem = mmap(NULL, (size_t)PAGES * 4096, PROT_READ | PROT_WRITE, MAP_PRIVATE | MAP_ANONYMOUS, -1, 0);
    if (mem != MAP_FAILED) {
        t0 = now();
        for (size_t i = 0; i < PAGES; i++) mem[i * 4096] = 1;
        printf("for scale: a page fault         %.1f us\n", (now() - t0) / PAGES * 1e6);
        munmap(mem, (size_t)PAGES * 4096);
    }

    char cmd[300];
    snprintf(cmd, sizeof cmd, "rm -rf '%s'", dir);
    return system(cmd) == 0 ? 0 : 1;
}
