/* tests/engine/fs_test.c: the POSIX helpers of engine/fs.h.
 *
 * Paths, mkdir -p, atomic replacement (content, mode, no temporary left behind), copies
 * (content equal, an independent inode, read-only targets, files larger than the copy
 * buffer, across file systems when /dev/shm exists), tree removal that does not follow
 * symlinks, and a real full disk: a 64 KiB tmpfs mounted for the test (root only; skipped
 * with a message when mount fails).
 */
#include <dirent.h>
#include <errno.h>
#include <fcntl.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <sys/stat.h>
#include <unistd.h>

#include "engine/fs.h"
#include "tests/test.h"

static void write_file(const char *path, const char *data, size_t n) {
    FILE *f = fopen(path, "wb");
    if (!f) { uf_test_fail_(__FILE__, __LINE__, "cannot write '%s'", path); return; }
    fwrite(data, 1, n, f);
    fclose(f);
}

static int count_entries(const char *dir) {
    DIR *d = opendir(dir);
    int n = 0;
    struct dirent *e;
    while (d && (e = readdir(d)) != NULL) n += strcmp(e->d_name, ".") && strcmp(e->d_name, "..");
    if (d) closedir(d);
    return n;
}

static void join_should_add_exactly_one_separator(void) {
    char buf[16];
    char *s = uf_fs_join("a", "b");
    CHECK_STR(s, "a/b");
    free(s);
    s = uf_fs_join("a/", "b");
    CHECK_STR(s, "a/b");
    free(s);
    s = uf_fs_join("a", "/abs");
    CHECK_STR(s, "/abs");
    free(s);
    s = uf_fs_join("", "b");
    CHECK_STR(s, "b");
    free(s);
    s = uf_fs_join("a", "");
    CHECK_STR(s, "a");
    free(s);
    CHECK_INT(uf_fs_join_buf(buf, sizeof buf, "abcdefgh", "ijklmnop"), -1);
    CHECK_STR(buf, "");
    CHECK_INT(uf_fs_join_buf(buf, sizeof buf, "abc", "def"), 0);
    CHECK_STR(buf, "abc/def");
}

static void errno_should_map_full_disks_to_enospc(void) {
    CHECK_INT(uf_fs_status_of_errno(ENOSPC), UF_ENOSPC);
    CHECK_INT(uf_fs_status_of_errno(EDQUOT), UF_ENOSPC);
    CHECK_INT(uf_fs_status_of_errno(ENOMEM), UF_ENOMEM);
    CHECK_INT(uf_fs_status_of_errno(EACCES), UF_EIO);
}

static void mkdir_p_should_create_parents_and_accept_existing_folders(void) {
    char *dir = uf_test_tmpdir(), path[4200];
    uf_error err = {0};
    snprintf(path, sizeof path, "%s/a/b//c/", dir);
    CHECK_OK(uf_fs_mkdir_p(path, 0777, &err), &err);
    struct stat st;
    snprintf(path, sizeof path, "%s/a/b/c", dir);
    CHECK(stat(path, &st) == 0 && S_ISDIR(st.st_mode));
    CHECK_OK(uf_fs_mkdir_p(path, 0777, &err), &err);
    snprintf(path, sizeof path, "%s/file", dir);
    write_file(path, "x", 1);
    CHECK_INT(uf_fs_mkdir_p(path, 0777, &err), UF_EIO);
    CHECK(strstr(err.msg, "a file of that name exists") != NULL);
    uf_error_clear(&err);
    snprintf(path, sizeof path, "%s/file/sub", dir);
    CHECK_INT(uf_fs_mkdir_p(path, 0777, &err), UF_EIO);
    CHECK(strstr(err.msg, dir) != NULL);
    CHECK_OK(uf_fs_remove_tree(dir, &err), &err);
    free(dir);
}

static void write_atomic_should_replace_the_file_and_leave_no_temporary(void) {
    char *dir = uf_test_tmpdir(), path[4200];
    uf_error err = {0};
    snprintf(path, sizeof path, "%s/out.txt", dir);
    CHECK_OK(uf_fs_write_atomic(path, NULL, "first", 5, 0644, UF_FS_DURABLE, &err), &err);
    CHECK_OK(uf_fs_write_atomic(path, NULL, "second!", 7, 0640, 0, &err), &err);
    size_t n = 0;
    char *text = uf_fs_read_all(path, &n, NULL, &err);
    CHECK_STR(text, "second!");
    CHECK_INT(n, 7);
    free(text);
    struct stat st;
    CHECK(stat(path, &st) == 0 && (st.st_mode & 0777) == 0640);
    CHECK_INT(count_entries(dir), 1);
    /* a temporary folder that does not exist: an error naming it, target unchanged */
    char bad[4300];
    snprintf(bad, sizeof bad, "%s/nope", dir);
    CHECK(uf_fs_write_atomic(path, bad, "third", 5, 0644, 0, &err) == UF_EIO);
    CHECK(strstr(err.msg, bad) != NULL);
    text = uf_fs_read_all(path, NULL, NULL, &err);
    CHECK_STR(text, "second!");
    free(text);
    CHECK_OK(uf_fs_remove_tree(dir, &err), &err);
    free(dir);
}

static void read_all_should_flag_a_missing_file(void) {
    uf_error err = {0};
    int enoent = 0;
    CHECK(uf_fs_read_all("/nonexistent/x", NULL, &enoent, &err) == NULL);
    CHECK_INT(enoent, 1);
    CHECK_INT(err.code, UF_EIO);
}

static void copy_should_make_an_independent_equal_file(void) {
    char *dir = uf_test_tmpdir(), src[4200], dst[4200];
    uf_error err = {0};
    snprintf(src, sizeof src, "%s/src.bin", dir);
    snprintf(dst, sizeof dst, "%s/dst.bin", dir);
    size_t n = 3u * (1u << 20) + 5;
    char *data = malloc(n);
    for (size_t i = 0; i < n; i++) data[i] = (char)(i * 2654435761u >> 13);
    write_file(src, data, n);
    write_file(dst, "old", 3);
    chmod(dst, 0444); /* a read-only published file is replaced, not written through */
    CHECK_OK(uf_fs_copy_file(src, dst, 0644, &err), &err);
    size_t m = 0;
    char *back = uf_fs_read_all(dst, &m, NULL, &err);
    CHECK_INT(m, n);
    CHECK(back && memcmp(back, data, n) == 0);
    free(back);
    struct stat a, b;
    CHECK(stat(src, &a) == 0 && stat(dst, &b) == 0);
    CHECK(a.st_ino != b.st_ino);
    CHECK_INT(b.st_mode & 0777, 0644);
    /* editing the copy leaves the source alone */
    write_file(dst, "edited", 6);
    back = uf_fs_read_all(src, &m, NULL, &err);
    CHECK_INT(m, n);
    CHECK(back && memcmp(back, data, n) == 0);
    free(back);
    /* the atomic variant, and a copy across file systems when there is a tmpfs */
    CHECK_OK(uf_fs_copy_file_atomic(src, dst, 0444, UF_FS_DURABLE, &err), &err);
    back = uf_fs_read_all(dst, &m, NULL, &err);
    CHECK(m == n && back && memcmp(back, data, n) == 0);
    free(back);
    CHECK_INT(count_entries(dir), 2);
    char shm[64];
    snprintf(shm, sizeof shm, "/dev/shm/uf-fs-test-%d", (int)getpid());
    if (access("/dev/shm", W_OK) == 0) {
        CHECK_OK(uf_fs_copy_file(src, shm, 0644, &err), &err);
        back = uf_fs_read_all(shm, &m, NULL, &err);
        CHECK(m == n && back && memcmp(back, data, n) == 0);
        free(back);
        unlink(shm);
    }
    free(data);
    CHECK_OK(uf_fs_remove_tree(dir, &err), &err);
    free(dir);
}

static void copy_of_a_missing_file_or_a_folder_should_fail_naming_it(void) {
    char *dir = uf_test_tmpdir(), dst[4200];
    uf_error err = {0};
    snprintf(dst, sizeof dst, "%s/dst", dir);
    CHECK_INT(uf_fs_copy_file("/nonexistent/src", dst, 0644, &err), UF_EIO);
    CHECK(strstr(err.msg, "'/nonexistent/src'") != NULL);
    uf_error_clear(&err);
    CHECK_INT(uf_fs_copy_file(dir, dst, 0644, &err), UF_EIO);
    CHECK(strstr(err.msg, "not a regular file") != NULL);
    CHECK(access(dst, F_OK) != 0);
    CHECK_OK(uf_fs_remove_tree(dir, &err), &err);
    free(dir);
}

static void remove_tree_should_not_follow_symlinks(void) {
    char *dir = uf_test_tmpdir(), *outside = uf_test_tmpdir(), path[4200], target[4200];
    uf_error err = {0};
    snprintf(path, sizeof path, "%s/a/b", dir);
    CHECK_OK(uf_fs_mkdir_p(path, 0777, &err), &err);
    snprintf(path, sizeof path, "%s/a/b/f", dir);
    write_file(path, "x", 1);
    chmod(path, 0444);
    snprintf(target, sizeof target, "%s/keep", outside);
    write_file(target, "keep", 4);
    snprintf(path, sizeof path, "%s/a/link", dir);
    CHECK(symlink(outside, path) == 0);
    CHECK_OK(uf_fs_remove_tree(dir, &err), &err);
    CHECK(access(dir, F_OK) != 0);
    CHECK(access(target, F_OK) == 0);
    CHECK_OK(uf_fs_remove_tree(dir, &err), &err); /* missing: fine */
    CHECK_OK(uf_fs_remove_tree(outside, &err), &err);
    free(dir);
    free(outside);
}

/* Mounts a 64 KiB tmpfs at dir; 1 on success. */
static int mount_tiny(const char *dir) {
    char cmd[4300];
    snprintf(cmd, sizeof cmd, "mount -t tmpfs -o size=64k tmpfs '%s' >/dev/null 2>&1", dir);
    return system(cmd) == 0;
}

static void unmount(const char *dir) {
    char cmd[4300];
    snprintf(cmd, sizeof cmd, "umount '%s' >/dev/null 2>&1", dir);
    if (system(cmd) != 0) fprintf(stderr, "note: could not unmount '%s'\n", dir);
}

static void a_full_disk_should_give_enospc_and_leave_the_target_unchanged(void) {
    char *dir = uf_test_tmpdir(), path[4200], src[4200];
    uf_error err = {0};
    if (!mount_tiny(dir)) { uf_test_skip("cannot mount a tmpfs (not root?): full-disk test skipped"); rmdir(dir); free(dir); return; }
    snprintf(path, sizeof path, "%s/target", dir);
    CHECK_OK(uf_fs_write_atomic(path, NULL, "old", 3, 0644, 0, &err), &err);
    size_t n = 256 * 1024;
    char *big = calloc(1, n);
    CHECK_INT(uf_fs_write_atomic(path, NULL, big, n, 0644, UF_FS_DURABLE, &err), UF_ENOSPC);
    CHECK(strstr(err.msg, dir) != NULL);
    CHECK(strstr(err.hint, "unchanged") != NULL);
    char *text = uf_fs_read_all(path, NULL, NULL, &err);
    CHECK_STR(text, "old");
    free(text);
    CHECK_INT(count_entries(dir), 1);
    /* a copy that does not fit: dst removed, no temporary left */
    char *other = uf_test_tmpdir();
    snprintf(src, sizeof src, "%s/big", other);
    write_file(src, big, n);
    snprintf(path, sizeof path, "%s/copy", dir);
    uf_error_clear(&err);
    CHECK_INT(uf_fs_copy_file(src, path, 0644, &err), UF_ENOSPC);
    CHECK(access(path, F_OK) != 0);
    uf_error_clear(&err);
    CHECK_INT(uf_fs_copy_file_atomic(src, path, 0644, 0, &err), UF_ENOSPC);
    CHECK(access(path, F_OK) != 0);
    CHECK_INT(count_entries(dir), 1);
    free(big);
    unmount(dir);
    CHECK_OK(uf_fs_remove_tree(dir, &err), &err);
    CHECK_OK(uf_fs_remove_tree(other, &err), &err);
    free(dir);
    free(other);
}

int main(void) {
    UF_RUN(join_should_add_exactly_one_separator);
    UF_RUN(errno_should_map_full_disks_to_enospc);
    UF_RUN(mkdir_p_should_create_parents_and_accept_existing_folders);
    UF_RUN(write_atomic_should_replace_the_file_and_leave_no_temporary);
    UF_RUN(read_all_should_flag_a_missing_file);
    UF_RUN(copy_should_make_an_independent_equal_file);
    UF_RUN(copy_of_a_missing_file_or_a_folder_should_fail_naming_it);
    UF_RUN(remove_tree_should_not_follow_symlinks);
    UF_RUN(a_full_disk_should_give_enospc_and_leave_the_target_unchanged);
    return uf_test_done();
}
