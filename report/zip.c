/* report/zip.c: the kit's zip writer on libzip (see kit.h).
 *
 * libzip writes the archive under a temporary name and renames it into place on
 * zip_close, so a reader sees the old archive or the new one.  The bytes depend only on
 * the entries: each is deflated (zlib, level 6), stamped with the given time as a DOS date
 * and time in UTC (not the local time zone), and given the Unix mode 0644. */
#include "report/kit.h"

#include <stdio.h>
#include <string.h>
#include <sys/stat.h>
#include <time.h>

#include <zip.h>

static int zip_fail(zip_t *z, const char *path, uf_error *err) {
    int rc = UF_ERR(err, UF_EIO, NULL, "cannot write '%s': %s", path, zip_strerror(z));
    zip_discard(z);
    return rc;
}

int uf_report_zip(const char *path, const uf_zip_entry *entries, size_t n, long long mtime, uf_error *err) {
    int zerr = 0;
    zip_t *z = zip_open(path, ZIP_CREATE | ZIP_TRUNCATE, &zerr);
    if (!z) {
        zip_error_t ze;
        zip_error_init_with_code(&ze, zerr);
        UF_ERR(err, UF_EIO, NULL, "cannot write '%s': %s", path, zip_error_strerror(&ze));
        zip_error_fini(&ze);
        return UF_EIO;
    }
    time_t t = (time_t)mtime;
    struct tm tm;
    if (!gmtime_r(&t, &tm) || tm.tm_year < 80) memset(&tm, 0, sizeof tm), tm.tm_year = 80, tm.tm_mday = 1;
    zip_uint16_t dtime = (zip_uint16_t)(tm.tm_hour << 11 | tm.tm_min << 5 | tm.tm_sec / 2);
    zip_uint16_t ddate = (zip_uint16_t)((tm.tm_year - 80) << 9 | (tm.tm_mon + 1) << 5 | tm.tm_mday);
    for (size_t i = 0; i < n; i++) {
        const uf_zip_entry *e = &entries[i];
        struct stat sb;
        if (e->src && stat(e->src, &sb) != 0) {
            zip_discard(z);
            return UF_ERR(err, UF_EIO, NULL, "cannot read '%s' for the zip", e->src);
        }
        zip_source_t *s = e->src ? zip_source_file(z, e->src, 0, -1) : zip_source_buffer(z, e->data, e->n, 0);
        if (!s) return zip_fail(z, path, err);
        zip_int64_t idx = zip_file_add(z, e->name, s, ZIP_FL_ENC_UTF_8 | ZIP_FL_OVERWRITE);
        if (idx < 0) {
            zip_source_free(s);
            return zip_fail(z, path, err);
        }
        if (zip_set_file_compression(z, (zip_uint64_t)idx, ZIP_CM_DEFLATE, 6) < 0 ||
            zip_file_set_dostime(z, (zip_uint64_t)idx, dtime, ddate, 0) < 0 ||
            zip_file_set_external_attributes(z, (zip_uint64_t)idx, 0, ZIP_OPSYS_UNIX, (zip_uint32_t)0100644 << 16) < 0)
            return zip_fail(z, path, err);
    }
    if (zip_close(z) < 0) return zip_fail(z, path, err);
    return 0;
}

const uf_report_kit *uf_report_kit_builtin(void) {
    static const uf_report_kit kKit = {uf_report_figures, uf_report_zip};
    return &kKit;
}
