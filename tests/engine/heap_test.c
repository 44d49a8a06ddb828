/* tests/engine/heap_test.c: the allocator settings for big workflows (engine/heap.c): after
 * uf_heap_prepare, small blocks come from transparent huge pages (where the kernel offers
 * them), and a forked child that restores the defaults allocates normally; the stages'
 * settings (uf_heap_for_stages) keep big blocks' pages for reuse, in huge pages.  Not run under
 * the sanitizers, whose allocator ignores mallopt. */
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <sys/resource.h>
#include <sys/wait.h>
#include <unistd.h>

#include "engine/heap.h"
#include "tests/test.h"

/* A field of /proc/self/smaps_rollup in kB, or -1. */
static long rollup_kb(const char *field) {
    FILE *f = fopen("/proc/self/smaps_rollup", "r");
    char line[256];
    long v = -1;
    size_t n = strlen(field);
    while (f && fgets(line, sizeof line, f))
        if (strncmp(line, field, n) == 0 && line[n] == ':') v = strtol(line + n + 1, NULL, 10);
    if (f) fclose(f);
    return v;
}

/* 1 when the kernel gives huge pages to memory that asks for them ("always" or "madvise"). */
static int thp_available(void) {
    FILE *f = fopen("/sys/kernel/mm/transparent_hugepage/enabled", "r");
    char line[128] = "";
    if (f) {
        if (!fgets(line, sizeof line, f)) line[0] = '\0';
        fclose(f);
    }
    return strstr(line, "[always]") || strstr(line, "[madvise]");
}

static void heap_prepare_backs_small_blocks_with_huge_pages(void) {
    CHECK_INT(uf_heap_prepare(1 << 20), 0); /* less than one huge page: nothing to gain */
    long before = rollup_kb("AnonHugePages");
    CHECK_INT(uf_heap_prepare((size_t)64 << 20), 1);
    enum { N = 100000 };
    char **blocks = malloc(N * sizeof *blocks);
    CHECK(blocks != NULL);
    for (int i = 0; i < N; i++) { /* 16 MB in blocks of the size of a parsed YAML node */
        blocks[i] = malloc(160);
        CHECK(blocks[i] != NULL);
        memset(blocks[i], i & 0xff, 160);
    }
    long after = rollup_kb("AnonHugePages");
    if (thp_available() && before >= 0) CHECK(after - before >= 8 * 1024);
    else printf("  (no transparent huge pages here: only the settings were checked)\n");
    /* a child back on the defaults allocates and frees as anywhere else */
    pid_t pid = fork();
    if (pid == 0) {
        uf_heap_restore();
        char *big = malloc((size_t)32 << 20);
        if (!big) _exit(1);
        memset(big, 1, (size_t)32 << 20);
        free(big);
        _exit(0);
    }
    int status = 0;
    CHECK(pid > 0 && waitpid(pid, &status, 0) == pid);
    CHECK(WIFEXITED(status) && WEXITSTATUS(status) == 0);
    for (int i = 0; i < N; i++) CHECK(blocks[i][159] == (char)(i & 0xff));
    for (int i = 0; i < N; i++) free(blocks[i]);
    free(blocks);
}

/* Where the blocks escape to, so the compiler cannot drop malloc, memset and free. */
static char *volatile g_sink;

/* Minor page faults of this process so far. */
static long minflt(void) {
    struct rusage ru;
    getrusage(RUSAGE_SELF, &ru);
    return ru.ru_minflt;
}

/* In a fresh child (set = 1: after uf_heap_for_stages; 2: after uf_heap_prepare and the
 * child's uf_heap_restore, as a big workflow's stage gets it): 256 MB allocated, touched and
 * freed four times over.  The child exits 0 when the faults stay under what two passes over
 * the block in small pages cost (2 x 65536: the pages are reused), with huge pages under an
 * eighth of one pass (some 2 MiB ranges may fall back to small pages), else 1. */
static int stage_heap_child(int set, int thp) {
    pid_t pid = fork();
    if (pid == 0) {
        if (set == 1 && !uf_heap_for_stages()) _exit(3);
        if (set == 2) {
            if (!uf_heap_for_stages() || !uf_heap_prepare((size_t)64 << 20)) _exit(3);
            pid_t inner = fork(); /* the stage's own child, as exec_child.c forks it */
            if (inner != 0) {
                int st = 0;
                _exit(inner > 0 && waitpid(inner, &st, 0) == inner && WIFEXITED(st) ? WEXITSTATUS(st) : 4);
            }
            uf_heap_restore();
        }
        const size_t n = (size_t)256 << 20, pages = n / 4096;
        long f0 = minflt();
        for (int k = 0; k < 4; k++) {
            char *big = malloc(n);
            if (!big) _exit(2);
            g_sink = big;
            memset(g_sink, k + 1, n);
            free(g_sink);
        }
        long used = minflt() - f0;
        _exit(used < (long)(thp ? pages / 8 : 2 * pages) ? 0 : 1);
    }
    int status = 0;
    if (pid <= 0 || waitpid(pid, &status, 0) != pid || !WIFEXITED(status)) return -1;
    return WEXITSTATUS(status);
}

/* The kernels' pattern (a volume-sized array per iteration) reuses its pages instead of
 * faulting them in again (glibc's defaults: 4 x 65536 faults), huge pages where offered. */
static void stage_settings_reuse_big_blocks_and_back_them_with_huge_pages(void) {
    int thp = thp_available();
    if (!thp) printf("  (no transparent huge pages here: only the reuse was checked)\n");
    CHECK_INT(stage_heap_child(1, thp), 0);
    CHECK_INT(stage_heap_child(2, thp), 0);
}

int main(void) {
    UF_RUN(heap_prepare_backs_small_blocks_with_huge_pages);
    UF_RUN(stage_settings_reuse_big_blocks_and_back_them_with_huge_pages);
    return uf_test_done();
}
