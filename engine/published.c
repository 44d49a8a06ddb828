/* engine/published.c: the records of published files and what is found in their place (see
 * published.h). */
#include "engine/published.h"

#include <errno.h>
#include <fcntl.h>
#include <limits.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <unistd.h>

#include "engine/fs.h"
#include "engine/hash.h"
#include "engine/lexpath.h"
#include "engine/owners.h"
#include "engine/stagectx.h"

static int is_hex64(const char *p, size_t n) {
    if (n != 64) return 0;
    for (size_t i = 0; i < 64; i++)
        if (!((p[i] >= '0' && p[i] <= '9') || (p[i] >= 'a' && p[i] <= 'f'))) return 0;
    return 1;
}

int uf_pub_stamp_parse(uf_span s, uf_pub_stamp *out) {
    memset(out, 0, sizeof *out);
    if (!s.p) return -1;
    const char *end = s.p + s.n, *a = s.p;
    const char *sp1 = memchr(a, ' ', s.n);
    if (!sp1 || !is_hex64(a, (size_t)(sp1 - a))) return -1;
    memcpy(out->obj, a, 64);
    const char *b = sp1 + 1;
    const char *sp2 = memchr(b, ' ', (size_t)(end - b));
    if (sp2 && is_hex64(b, (size_t)(sp2 - b))) { /* "<obj> <file> <stat>" */
        memcpy(out->file, b, 64);
        b = sp2 + 1;
    } /* else legacy "<obj> <stat>" */
    out->stat = b;
    out->stat_n = (size_t)(end - b);
    return out->stat_n ? 0 : -1;
}

static void stat_part(const struct stat *sb, char *out, size_t n) {
    long long mt = (long long)sb->st_mtim.tv_sec * 1000000000LL + sb->st_mtim.tv_nsec;
    snprintf(out, n, "%llu:%llu:%llu:%lld", (unsigned long long)sb->st_dev, (unsigned long long)sb->st_ino,
             (unsigned long long)sb->st_size, mt);
}

void uf_pub_stamp_make(const struct stat *sb, const char *obj_hex, const char *file_hex, char *out, size_t n) {
    char st[96];
    stat_part(sb, st, sizeof st);
    snprintf(out, n, "%s %s %s", obj_hex, file_hex, st);
}

int uf_pub_stamp_stat_is(const uf_pub_stamp *p, const struct stat *sb) {
    char st[96];
    stat_part(sb, st, sizeof st);
    return strlen(st) == p->stat_n && memcmp(st, p->stat, p->stat_n) == 0;
}

uf_pub_state uf_pub_check(const char *full, uf_span old, struct stat *sb, int have_sb, char file_hex[65]) {
    file_hex[0] = '\0';
    uf_pub_stamp ps;
    int recorded = uf_pub_stamp_parse(old, &ps) == 0;
    if (have_sb == 0) have_sb = lstat(full, sb) == 0 ? 1 : -1;
    if (have_sb < 0) return recorded ? UF_PUB_MISSING : UF_PUB_NEW;
    if (!S_ISREG(sb->st_mode)) return recorded ? UF_PUB_MODIFIED : UF_PUB_FOREIGN; /* a folder, a link: not ours */
    if (recorded && uf_pub_stamp_stat_is(&ps, sb)) return UF_PUB_SAME;
    uf_hash h;
    uf_error ignored;
    uf_error_clear(&ignored);
    if (uf_hash_file(full, &h, &ignored) != 0) return recorded ? UF_PUB_MODIFIED : UF_PUB_FOREIGN;
    uf_hash_hex(&h, file_hex);
    if (!recorded) return UF_PUB_FOREIGN;
    /* touched, not changed: the bytes published (a legacy stamp knows the artifact's only) */
    return !strcmp(file_hex, ps.file[0] ? ps.file : ps.obj) ? UF_PUB_SAME : UF_PUB_MODIFIED;
}

int uf_pub_backup(const char *results_dir, const char *rel, const char *run_stamp, char *out, size_t n,
                  uf_error *err) {
    char from[PATH_MAX], to[PATH_MAX], shown[128];
    if (snprintf(out, n, "%s/%s/%s", UF_BACKUP_FOLDER, run_stamp, rel) >= (int)n ||
        uf_fs_join_buf(from, sizeof from, results_dir, rel) != 0 || uf_fs_join_buf(to, sizeof to, results_dir, out) != 0)
        return UF_ERR(err, UF_EINVAL, NULL, "the backup path of '%s' is too long", uf_text_short(rel, shown, sizeof shown));
    char *dir = uf_path_dirname(to);
    int rc = dir ? uf_fs_mkdir_p(dir, 0777, err) : UF_ERR(err, UF_ENOMEM, NULL, "out of memory");
    free(dir);
    if (rc) return rc;
    if (rename(from, to) != 0)
        return UF_ERR(err, uf_fs_status_of_errno(errno), NULL, "cannot move '%s' to '%s': %s",
                      uf_text_short(rel, shown, sizeof shown), out, strerror(errno));
    return 0;
}

void uf_pub_backup_undo(const char *results_dir, const char *backup_rel) {
    char path[PATH_MAX];
    if (uf_fs_join_buf(path, sizeof path, results_dir, backup_rel) != 0 || unlink(path) != 0) return;
    /* the folders it emptied, up to and including replaced/ */
    size_t stop = strlen(results_dir);
    for (char *slash = strrchr(path, '/'); slash && (size_t)(slash - path) > stop; slash = strrchr(path, '/')) {
        *slash = '\0';
        if (rmdir(path) != 0) break;
    }
}

static int cmp_str(const void *a, const void *b) { return strcmp(*(char *const *)a, *(char *const *)b); }

char **uf_pub_paths(const uf_workflow *wf, const uf_registry *reg, int publish_all, size_t *n) {
    size_t cap = 16, k = 0;
    char **v = malloc(cap * sizeof *v);
    for (size_t i = 0; v && i < wf->n_stages; i++) {
        const uf_wf_stage *st = &wf->stages[i];
        for (size_t o = 0; st->def->outputs && st->def->outputs[o].name; o++) {
            int named = 0;
            char def[1024];
            for (size_t p = 0; p <= st->n_publish; p++) {
                const char *path = NULL;
                if (p < st->n_publish && !strcmp(st->publish[p].port, st->def->outputs[o].name)) path = st->publish[p].path, named = 1;
                if (p == st->n_publish && !named && publish_all) uf_default_publish_path(st, o, reg, def, sizeof def), path = def;
                if (!path) continue;
                if (k == cap) {
                    char **nv = realloc(v, 2 * cap * sizeof *nv);
                    if (!nv) { uf_pub_paths_free(v, k); return NULL; }
                    v = nv, cap *= 2;
                }
                if (!(v[k] = strdup(path))) { uf_pub_paths_free(v, k); return NULL; }
                k++;
            }
        }
    }
    if (v) qsort(v, k, sizeof *v, cmp_str);
    *n = k;
    return v;
}

void uf_pub_paths_free(char **paths, size_t n) {
    for (size_t i = 0; paths && i < n; i++) free(paths[i]);
    free(paths);
}

int uf_pub_paths_has(char *const *paths, size_t n, const char *rel) {
    return n && bsearch(&rel, paths, n, sizeof *paths, cmp_str) != NULL;
}

int uf_pub_review(const uf_workflow *wf, const uf_registry *reg, const uf_pstate *prev, int publish_all,
                  int leftovers_only, uf_pub_visit f, void *ctx, uf_error *err) {
    size_t n = 0, np = uf_pstate_n_published(prev);
    if (!np) return 0;
    char **now = uf_pub_paths(wf, reg, publish_all, &n);
    if (!now) return UF_ERR(err, UF_ENOMEM, NULL, "out of memory");
    for (int pass = leftovers_only; pass < 2; pass++) {
        for (size_t i = 0; i < np; i++) {
            const char *rel = uf_pstate_published_rel(prev, i);
            int listed = uf_pub_paths_has(now, n, rel);
            char full[PATH_MAX], hex[65];
            struct stat sb;
            if (listed != (pass == 0) || uf_fs_join_buf(full, sizeof full, wf->results_dir, rel) != 0) continue;
            if (pass == 1) {
                if (lstat(full, &sb) == 0) f(ctx, UF_PUB_FOREIGN, rel);
                continue;
            }
            uf_pub_state s = uf_pub_check(full, uf_pstate_published(prev, rel), &sb, 0, hex);
            if (s == UF_PUB_MISSING || s == UF_PUB_MODIFIED) f(ctx, s, rel);
        }
    }
    uf_pub_paths_free(now, n);
    return 0;
}
