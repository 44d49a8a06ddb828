/* stages/core/mesh_io.c: geo_mesh_read, the reader chosen by the file's extension.
 *
 * The per-format code lives in mesh_obj.c, mesh_off.c and mesh_ply.c (+ mesh_ply_header.c);
 * the shared scanner in mesh_scan.c.
 */
#include "stages/core/mesh_io.h"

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
