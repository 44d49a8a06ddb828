/* stages/glue/artifact_mesh.c: publishing a mesh artifact as .obj, .off or .ply.
 *
 * The canonical bytes are PLY binary little-endian (mesh_io.h); publish converts them to
 * the format the publish name's extension asks for: obj in trimesh's export style (what
 * u-Unwrap3D's files look like), off, or ply (the canonical bytes themselves).
 */
#include <string.h>
#include <strings.h>

#include "stages/glue/artifact.h"
#include "stages/core/io/mesh_io.h"

int uf_convert_mesh(const char *src, const char *dst, const char *ext, uf_error *err) {
    int (*write)(const char *, const geo_mesh *, uf_error *) = NULL;
    if (strcasecmp(ext, "obj") == 0) write = geo_mesh_write_obj;
    else if (strcasecmp(ext, "off") == 0) write = geo_mesh_write_off;
    else if (strcasecmp(ext, "ply") == 0) write = geo_mesh_write_ply;
    else return UF_ERR(err, UF_EINVAL, NULL, "a mesh cannot be published as '.%s' (use .obj, .off or .ply)", ext);
    geo_mesh m;
    geo_mesh_init(&m);
    int rc = geo_mesh_read_ply(src, &m, err);
    if (!rc) rc = write(dst, &m, err);
    geo_mesh_free(&m);
    return rc;
}
