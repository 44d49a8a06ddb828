/* tests/engine/cache_fixture.c: helpers shared by the cache tests (fresh caches, aged
 * files, the full integrity check).  Test-only code. */
#include "tests/engine/cache_fixture.h"

#include <cjson/cJSON.h>
#include <dirent.h>
#include <fcntl.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <sys/stat.h>
#include <time.h>
#include <unistd.h>

#include "engine/fs.h"
#include "tests/test.h"

uf_cache *open_fresh(char **dir_out) {
    char *dir = uf_test_tmpdir(), path[4200];
    snprintf(path, sizeof path, "%s/cache", dir);
    uf_error err = {0};
    uf_cache *c = uf_cache_open(path, &err);
    if (!c) uf_test_fail_(__FILE__, __LINE__, "open failed: %s", err.msg);
    *dir_out = dir;
    return c;
}

void cleanup(uf_cache *c, char *dir) {
    uf_cache_close(c);
    uf_error err = {0};
    uf_fs_remove_tree(dir, &err);
    free(dir);
}

/* Puts n bytes as an object through a tmp path. */
int put_bytes(uf_cache *c, const void *data, size_t n, uf_hash *h, uf_error *err) {
    char *tmp = uf_cache_tmp_path(c, ".bin", err);
    if (!tmp) return err->code;
    int fd = open(tmp, O_WRONLY | O_TRUNC);
    int rc = uf_fs_write_all(fd, data, n, tmp, err);
    close(fd);
    if (!rc) rc = uf_cache_put_file(c, tmp, h, err);
    free(tmp);
    return rc;
}

void key_of(const char *s, uf_hash *h) { uf_hash_bytes(s, strlen(s), h); }

void set_mtime(const char *path, double age_s) {
    struct timespec t[2];
    clock_gettime(CLOCK_REALTIME, &t[0]);
    t[0].tv_sec -= (time_t)age_s;
    t[1] = t[0];
    if (utimensat(AT_FDCWD, path, t, AT_SYMLINK_NOFOLLOW) != 0) uf_test_fail_(__FILE__, __LINE__, "utimensat '%s'", path);
}

int count_entries(const char *dir) {
    DIR *d = opendir(dir);
    int n = 0;
    struct dirent *e;
    while (d && (e = readdir(d)) != NULL) n += strcmp(e->d_name, ".") && strcmp(e->d_name, "..");
    if (d) closedir(d);
    return n;
}

int count_tmp_files(const char *tmp) {
    DIR *d = opendir(tmp);
    int n = 0;
    struct dirent *e;
    while (d && (e = readdir(d)) != NULL) {
        if (!strcmp(e->d_name, ".") || !strcmp(e->d_name, "..")) continue;
        if (strncmp(e->d_name, "run-", 4) != 0) { n++; continue; }
        if (strchr(e->d_name, '.')) continue; /* its lock */
        char sub[4400];
        snprintf(sub, sizeof sub, "%s/%s", tmp, e->d_name);
        n += count_entries(sub);
    }
    if (d) closedir(d);
    return n;
}

/* Re-hashes every object (must match its name) and parses every action; returns the
 * numbers seen through *objects / *actions; counts failures as test failures. */
void check_integrity(uf_cache *c, int *objects, int *actions) {
    char top[4200], sub[4600], path[5000];
    *objects = *actions = 0;
    snprintf(top, sizeof top, "%s/objects/sha256", uf_cache_dir(c));
    DIR *d = opendir(top);
    struct dirent *e;
    while (d && (e = readdir(d)) != NULL) {
        if (e->d_name[0] == '.') continue;
        snprintf(sub, sizeof sub, "%s/%s", top, e->d_name);
        DIR *s = opendir(sub);
        struct dirent *o;
        while (s && (o = readdir(s)) != NULL) {
            if (o->d_name[0] == '.') continue;
            char hex[65], got[65];
            snprintf(hex, sizeof hex, "%.2s%.62s", e->d_name, o->d_name);
            snprintf(path, sizeof path, "%s/%s", sub, o->d_name);
            uf_hash h;
            uf_error err = {0};
            CHECK_OK(uf_hash_file(path, &h, &err), &err);
            uf_hash_hex(&h, got);
            CHECK_STR(got, hex);
            (*objects)++;
        }
        if (s) closedir(s);
    }
    if (d) closedir(d);
    snprintf(top, sizeof top, "%s/actions", uf_cache_dir(c));
    d = opendir(top);
    while (d && (e = readdir(d)) != NULL) {
        if (e->d_name[0] == '.') continue;
        uf_hash key;
        char hex[65];
        snprintf(hex, sizeof hex, "%.64s", e->d_name);
        CHECK_INT(uf_hash_from_hex(hex, &key), 0);
        uf_error err = {0};
        cJSON *a = uf_cache_get_action(c, &key, &err);
        CHECK(a != NULL);
        cJSON_Delete(a);
        (*actions)++;
    }
    if (d) closedir(d);
}

void write_text(const char *path, const char *s, double age_s) {
    FILE *f = fopen(path, "w");
    fputs(s, f);
    fclose(f);
    set_mtime(path, age_s);
}
