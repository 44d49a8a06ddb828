/* stages/core/io/mesh_io.c: geo_mesh_read, the reader chosen by the file's extension.
 *
 * The per-format code lives in mesh_obj.c, mesh_off.c and mesh_ply.c (+ ply_header.c);
 * the shared scanner in mesh_scan.c.
 */
#include "stages/core/io/mesh_io.h"
#include "stages/core/io/mesh_scan.h"

#include <stdlib.h>
#include <string.h>
#include <strings.h>

int geo_mesh_read(const char *path, geo_mesh *out, uf_error *err) {
    const char *dot = strrchr(path, '.');
    const char *slash = strrchr(path, '/');
    uf_loc loc = {path, 0, 0};
    if (dot && (!slash || dot > slash)) {
        if (strcasecmp(dot, ".obj") == 0) return geo_mesh_read_obj(path, out, err);
        if (strcasecmp(dot, ".off") == 0) return geo_mesh_read_off(path, out, err);
        if (strcasecmp(dot, ".ply") == 0) return geo_mesh_read_ply(path, out, err);
    }
    geo_mesh_free(out);
    UF_ERR(err, UF_EINVAL, &loc, "unsupported mesh file extension in '%s'", path);
    uf_error_hint(err, "use a .obj, .off or .ply file");
    return UF_EINVAL;
}

/* The whole file in memory, then the format's parser (one error path for all formats). */
static int read_with(const char *path, int (*parse)(const char *, size_t, const char *, geo_mesh *, uf_error *),
                     geo_mesh *out, uf_error *err) {
    char *buf;
    size_t len;
    int rc = geo_scan_file(path, &buf, &len, err);
    if (rc) return rc;
    rc = parse(buf, len, path, out, err);
    free(buf);
    return rc;
}

int geo_mesh_read_obj(const char *path, geo_mesh *out, uf_error *err) { return read_with(path, geo_mesh_parse_obj, out, err); }
int geo_mesh_read_off(const char *path, geo_mesh *out, uf_error *err) { return read_with(path, geo_mesh_parse_off, out, err); }
int geo_mesh_read_ply(const char *path, geo_mesh *out, uf_error *err) { return read_with(path, geo_mesh_parse_ply, out, err); }
