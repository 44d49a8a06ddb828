/* tests/engine/published_test.c: the results folder holds what the workflow lists and
 * nothing is lost in it (engine/published.h): unlisted outputs stay in the cache (`show`,
 * --publish-all into debug/), files an earlier run published are reported, a hand edit is
 * kept and reported, a removed file is restored, --overwrite keeps a backup, and the
 * provenance's hash of every published file is its sha256sum. */
#include <fcntl.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <sys/stat.h>
#include <unistd.h>

#include <cjson/cJSON.h>

#include "engine/published.h"
#include "tests/engine/run_helpers.h"
#include "tests/test.h"

static const char kWf[] =
    "name: pub\nresults: res\nstages:\n"
    "  a: {run: t_count, params: {counter: %1$s/count, tag: a}}\n"
    "  b: {run: t_count, inputs: {in: a.out}, params: {counter: %1$s/count, tag: b}, publish: {out: [b/out.txt, b/out.up]}}\n"
    "  c: {run: t_count, inputs: {in: a.out}, params: {counter: %1$s/count, tag: c}, publish: {out: c/out.txt}}\n";

typedef struct fx { char *dir; char wf[4096], res[4200]; } fx;

static void fx_init(fx *f) {
    f->dir = uf_test_tmpdir();
    char text[4096];
    th_fill(text, sizeof text, kWf, f->dir);
    th_path(f->wf, sizeof f->wf, f->dir, "wf.yaml");
    th_write(f->wf, text);
    th_path(f->res, sizeof f->res, f->dir, "res");
}

static int has(const char *hay, const char *needle) {
    int ok = hay && strstr(hay, needle);
    if (!ok) fprintf(stderr, "--- expected: %s\n--- in:\n%s\n", needle, hay ? hay : "(null)");
    return ok;
}

static int exists(const fx *f, const char *rel) {
    char p[8400];
    th_path(p, sizeof p, f->res, rel);
    return access(p, F_OK) == 0;
}

static char *read_rel(const fx *f, const char *rel) {
    char p[8400];
    th_path(p, sizeof p, f->res, rel);
    return th_read(p);
}

static void run(const fx *f, th_run *r, const char *set, int publish_all, int overwrite, int status) {
    uf_run_opts o = {0};
    const char *sets[1] = {set};
    o.sets = sets, o.n_sets = set ? 1 : 0;
    o.publish_all = publish_all, o.overwrite = overwrite, o.status = status;
    th_run_wf(f->wf, 1, &o, r);
}

/* The files under res/ (without the engine's own), one per line, sorted. */
static char *listing(const fx *f) {
    char cmd[8400];
    snprintf(cmd, sizeof cmd, "cd '%s' && find . -type f ! -name provenance.json ! -name ro-crate-metadata.json | sort",
             f->res);
    FILE *p = popen(cmd, "r");
    static char buf[8192];
    size_t n = p ? fread(buf, 1, sizeof buf - 1, p) : 0;
    buf[n] = '\0';
    if (p) pclose(p);
    return buf;
}

static void only_the_listed_outputs_are_published_and_the_rest_is_reachable(void) {
    fx f;
    fx_init(&f);
    th_run r;
    run(&f, &r, NULL, 0, 0, 0);
    CHECK_INT(r.rc, 0);
    th_run_free(&r);
    CHECK_STR(listing(&f), "./b/out.txt\n./b/out.up\n./c/out.txt\n"); /* not a/out.txt */
    /* show: where a's output is in the cache, and a copy of it */
    uf_run_opts o = {0};
    char out_dir[4300];
    th_path(out_dir, sizeof out_dir, f.dir, "shown");
    o.status = 1, o.show_stage = "a", o.show_dir = out_dir;
    const char *t[1] = {"a"};
    o.targets = t, o.n_targets = 1;
    th_run_wf(f.wf, 1, &o, &r);
    CHECK_INT(r.rc, 0);
    CHECK(has(r.out, "a (t_count), key "));
    CHECK(has(r.out, "  27 B  text of 27 characters  /")); /* what the format's describe says of it (27: the text below) */
    CHECK(has(r.out, "/objects/sha256/"));
    CHECK(has(r.out, "(not published; run --publish-all puts it in debug/)"));
    th_run_free(&r);
    char shown[4400];
    th_path(shown, sizeof shown, out_dir, "out.txt");
    char *text = th_read(shown);
    CHECK_STR(text, "tag=a value=1 delta=0.0001\n");
    free(text);
    /* --publish-all: the unlisted output in debug/<stage>/<port>.<ext> */
    run(&f, &r, NULL, 1, 0, 0);
    CHECK_INT(r.rc, 0);
    th_run_free(&r);
    CHECK_STR(listing(&f), "./b/out.txt\n./b/out.up\n./c/out.txt\n./debug/a/out.txt\n");
    /* a run without it leaves debug/ in place and says so; so does status */
    run(&f, &r, NULL, 0, 0, 0);
    CHECK_INT(r.rc, 0);
    CHECK(has(r.log, "note: left in place: 1 file an earlier run published and this workflow no longer does"));
    CHECK(has(r.log, "debug/a/out.txt"));
    th_run_free(&r);
    CHECK(exists(&f, "debug/a/out.txt"));
    run(&f, &r, NULL, 0, 0, 1);
    CHECK_INT(r.rc, 0);
    CHECK(has(r.out, "  left over   debug/a/out.txt (published by an earlier run"));
    th_run_free(&r);
    th_remove_dir(f.dir);
}

static void a_hand_edit_is_kept_and_reported_and_a_removed_file_restored(void) {
    fx f;
    fx_init(&f);
    th_run r;
    run(&f, &r, NULL, 0, 0, 0);
    CHECK_INT(r.rc, 0);
    th_run_free(&r);
    char path[4400];
    th_path(path, sizeof path, f.res, "b/out.txt");
    th_write(path, "fixed in an editor\n");
    th_path(path, sizeof path, f.res, "c/out.txt");
    unlink(path);
    run(&f, &r, NULL, 0, 0, 1); /* status */
    CHECK_INT(r.rc, 0);
    CHECK(has(r.out, "  modified    b/out.txt (changed since it was published"));
    CHECK(has(r.out, "  missing     c/out.txt (run publishes it again)"));
    th_run_free(&r);
    /* a rerun with new contents for every file: the edit is kept, the run fails saying so,
     * the rest is published (c restored, b/out.up anew) */
    run(&f, &r, "a.value=2", 0, 0, 0);
    CHECK(r.rc != 0);
    CHECK(has(r.err, "1 published file was changed by hand since the last run and not overwritten: 'b/out.txt'"));
    CHECK(has(r.err, "--overwrite"));
    CHECK(has(r.log, "note: restored 'c/out.txt' (it had been removed)"));
    th_run_free(&r);
    char *text = read_rel(&f, "b/out.txt");
    CHECK_STR(text, "fixed in an editor\n");
    free(text);
    text = read_rel(&f, "c/out.txt");
    CHECK_STR(text, "tag=a value=2 delta=0.0001\ntag=c value=1 delta=0.0001\n");
    free(text);
    text = read_rel(&f, "b/out.up");
    CHECK_STR(text, "TAG=A VALUE=2 DELTA=0.0001\nTAG=B VALUE=1 DELTA=0.0001\n");
    free(text);
    /* again: still kept (nothing was lost to the failed run) */
    run(&f, &r, "a.value=2", 0, 0, 0);
    CHECK(r.rc != 0);
    th_run_free(&r);
    text = read_rel(&f, "b/out.txt");
    CHECK_STR(text, "fixed in an editor\n");
    free(text);
    th_remove_dir(f.dir);
}

static void overwrite_replaces_a_hand_edit_and_keeps_it_in_replaced(void) {
    fx f;
    fx_init(&f);
    th_run r;
    run(&f, &r, NULL, 0, 0, 0);
    th_run_free(&r);
    char path[4400];
    th_path(path, sizeof path, f.res, "b/out.txt");
    th_write(path, "fixed in an editor\n");
    run(&f, &r, "a.value=3", 0, 1, 0);
    CHECK_INT(r.rc, 0);
    CHECK(has(r.log, "note: replaced 'b/out.txt' (--overwrite); your version is now 'replaced/"));
    const char *at = r.log ? strstr(r.log, "your version is now '") : NULL;
    char backup[512] = "";
    if (at) sscanf(at + strlen("your version is now '"), "%511[^']", backup);
    th_run_free(&r);
    CHECK(strncmp(backup, "replaced/", 9) == 0 && strstr(backup, "/b/out.txt"));
    char *text = read_rel(&f, backup);
    CHECK_STR(text, "fixed in an editor\n");
    free(text);
    text = read_rel(&f, "b/out.txt");
    CHECK_STR(text, "tag=a value=3 delta=0.0001\ntag=b value=1 delta=0.0001\n");
    free(text);
    /* a file there that no run of the workflow recorded (a fresh cache) is moved aside the
     * same way, unless it holds the very bytes the run writes (b/out.txt now) */
    th_path(path, sizeof path, f.res, "c/out.txt");
    th_write(path, "someone else's\n");
    uf_run_opts o = {0};
    char cache2[4300];
    th_path(cache2, sizeof cache2, f.dir, "cache2");
    const char *sets[1] = {"a.value=3"};
    o.sets = sets, o.n_sets = 1, o.cache_dir = cache2;
    th_run_wf(f.wf, 1, &o, &r);
    CHECK_INT(r.rc, 0);
    CHECK(has(r.log, "note: replaced 'c/out.txt', which this workflow had not published; it is now 'replaced/"));
    CHECK(!strstr(r.log, "'b/out.txt'"));
    th_run_free(&r);
    text = read_rel(&f, "c/out.txt");
    CHECK_STR(text, "tag=a value=3 delta=0.0001\ntag=c value=1 delta=0.0001\n");
    free(text);
    th_remove_dir(f.dir);
}

/* sha256sum of results/rel, as the coreutils tool computes it. */
static void sha256sum(const char *abs, char hex[65]) {
    char cmd[4400];
    snprintf(cmd, sizeof cmd, "sha256sum '%s'", abs);
    FILE *p = popen(cmd, "r");
    hex[0] = '\0';
    if (p && fscanf(p, "%64s", hex) != 1) hex[0] = '\0';
    if (p) pclose(p);
}

static void every_published_file_has_its_sha256sum_in_the_provenance(void) {
    fx f;
    fx_init(&f);
    th_run r;
    for (int round = 0; round < 2; round++) { /* a run that writes, then a no-op rerun */
        run(&f, &r, NULL, round, 0, 0);
        CHECK_INT(r.rc, 0);
        th_run_free(&r);
        char *text = read_rel(&f, "provenance.json");
        cJSON *doc = text ? cJSON_Parse(text) : NULL;
        free(text);
        int n = 0, converted = 0;
        const cJSON *st, *o, *pf;
        cJSON_ArrayForEach(st, cJSON_GetObjectItemCaseSensitive(doc, "stages")) {
            cJSON_ArrayForEach(o, cJSON_GetObjectItemCaseSensitive(st, "outputs")) {
                const char *art = cJSON_GetStringValue(cJSON_GetObjectItemCaseSensitive(o, "sha256"));
                const cJSON *paths = cJSON_GetObjectItemCaseSensitive(o, "published");
                CHECK_INT(cJSON_GetArraySize(cJSON_GetObjectItemCaseSensitive(o, "published_files")), cJSON_GetArraySize(paths));
                cJSON_ArrayForEach(pf, cJSON_GetObjectItemCaseSensitive(o, "published_files")) {
                    const char *p = cJSON_GetStringValue(cJSON_GetObjectItemCaseSensitive(pf, "path"));
                    const char *h = cJSON_GetStringValue(cJSON_GetObjectItemCaseSensitive(pf, "sha256"));
                    char want[65];
                    sha256sum(p ? p : "/nonexistent", want);
                    CHECK(h && want[0] && !strcmp(h, want));
                    if (h && art && strcmp(h, art)) converted++;
                    n++;
                }
            }
        }
        CHECK_INT(n, round ? 4 : 3); /* with --publish-all, a's debug/ copy too */
        CHECK_INT(converted, 1);     /* b/out.up is not the artifact's bytes */
        cJSON_Delete(doc);
    }
    th_remove_dir(f.dir);
}

/* The stamps: this version's, and the earlier "<artifact> <stat>" a plan state written before
 * it holds, which reads as recorded with the file's hash unknown (a file untouched since is
 * the same; one whose bytes are no longer the artifact's is modified). */
static void stamps_read_both_layouts_and_tell_same_from_modified(void) {
    char *dir = uf_test_tmpdir(), path[4300], stamp[UF_PUB_STAMP_MAX], legacy[UF_PUB_STAMP_MAX], hex[65];
    th_path(path, sizeof path, dir, "f.txt");
    th_write(path, "abc");
    /* sha256("abc") */
    const char *h = "ba7816bf8f01cfea414140de5dae2223b00361a396177a9cb410ff61f20015ad";
    struct stat sb;
    CHECK_INT(lstat(path, &sb), 0);
    uf_pub_stamp_make(&sb, h, h, stamp, sizeof stamp);
    uf_pub_stamp ps;
    CHECK_INT(uf_pub_stamp_parse((uf_span){stamp, strlen(stamp)}, &ps), 0);
    CHECK_STR(ps.obj, h);
    CHECK_STR(ps.file, h);
    CHECK(uf_pub_stamp_stat_is(&ps, &sb));
    snprintf(legacy, sizeof legacy, "%s %s", h, strchr(strchr(stamp, ' ') + 1, ' ') + 1);
    CHECK_INT(uf_pub_stamp_parse((uf_span){legacy, strlen(legacy)}, &ps), 0);
    CHECK_STR(ps.file, "");
    CHECK(uf_pub_stamp_stat_is(&ps, &sb));
    CHECK(uf_pub_stamp_parse((uf_span){"junk", 4}, &ps) != 0);
    struct stat now;
    CHECK_INT(uf_pub_check(path, (uf_span){legacy, strlen(legacy)}, &now, 0, hex), UF_PUB_SAME);
    CHECK_INT(uf_pub_check(path, (uf_span){stamp, strlen(stamp)}, &now, 0, hex), UF_PUB_SAME);
    unlink(path);
    th_write(path, "abc"); /* written again with the same bytes: another inode, the same hash */
    CHECK_INT(uf_pub_check(path, (uf_span){stamp, strlen(stamp)}, &now, 0, hex), UF_PUB_SAME);
    th_write(path, "abd");
    struct timespec later[2] = {{sb.st_mtim.tv_sec + 5, 0}, {sb.st_mtim.tv_sec + 5, 0}}; /* an edit comes later */
    CHECK_INT(utimensat(AT_FDCWD, path, later, 0), 0);
    CHECK_INT(uf_pub_check(path, (uf_span){stamp, strlen(stamp)}, &now, 0, hex), UF_PUB_MODIFIED);
    CHECK_INT(uf_pub_check(path, (uf_span){legacy, strlen(legacy)}, &now, 0, hex), UF_PUB_MODIFIED);
    CHECK_INT(uf_pub_check(path, (uf_span){NULL, 0}, &now, 0, hex), UF_PUB_FOREIGN);
    unlink(path);
    CHECK_INT(uf_pub_check(path, (uf_span){stamp, strlen(stamp)}, &now, 0, hex), UF_PUB_MISSING);
    CHECK_INT(uf_pub_check(path, (uf_span){NULL, 0}, &now, 0, hex), UF_PUB_NEW);
    th_remove_dir(dir);
}

int main(void) {
    UF_RUN(stamps_read_both_layouts_and_tell_same_from_modified);
    UF_RUN(only_the_listed_outputs_are_published_and_the_rest_is_reachable);
    UF_RUN(a_hand_edit_is_kept_and_reported_and_a_removed_file_restored);
    UF_RUN(overwrite_replaces_a_hand_edit_and_keeps_it_in_replaced);
    UF_RUN(every_published_file_has_its_sha256sum_in_the_provenance);
    return uf_test_done();
}
