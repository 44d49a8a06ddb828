/* tests/engine/heap_test.c: the allocator settings for big workflows (engine/heap.c): after
 * uf_heap_prepare, small blocks come from transparent huge pages (where the kernel offers
 * them), and a forked child that restores the defaults allocates normally.  Not run under
 * the sanitizers, whose allocator ignores mallopt. */
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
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

int main(void) {
    UF_RUN(heap_prepare_backs_small_blocks_with_huge_pages);
    return uf_test_done();
}
