/* stages/glue/artifact_volume.c: publishing a volume (or image) artifact.
 *
 * The canonical bytes are already the TIFF users open (pages along the first index, ImageJ
 * spacing), so publishing under another TIFF extension is a byte copy.  A stage that wants
 * the seed's published layout (mesh_S_binary.tif: transposed, uint8 0/255) produces that
 * volume as its own output with geo_volume_transpose and geo_volume_to_u8_255.
 */
#include "stages/glue/artifact.h"

#include <errno.h>
#include <stdio.h>
#include <string.h>
#include <unistd.h>

#include "stages/core/io/tiff_io.h"

static int copy_file(const char *src, const char *dst, uf_error *err) {
    FILE *in = fopen(src, "rb");
    if (!in) return UF_ERR(err, UF_EIO, NULL, "cannot open '%s': %s", src, strerror(errno));
    FILE *out = fopen(dst, "wb");
    if (!out) {
        int e = errno;
        fclose(in);
        return UF_ERR(err, UF_EIO, NULL, "cannot create '%s': %s", dst, strerror(e));
    }
    char buf[1 << 16];
    size_t n;
    int bad = 0, e = 0;
    while ((n = fread(buf, 1, sizeof buf, in)) > 0)
        if (fwrite(buf, 1, n, out) != n) { bad = 1; e = errno; break; }
    if (!bad && ferror(in)) { bad = 1; e = errno; }
    fclose(in);
    if (fclose(out) != 0 && !bad) { bad = 1; e = errno; }
    if (bad) {
        unlink(dst);
        return UF_ERR(err, e == ENOSPC ? UF_ENOSPC : UF_EIO, NULL, "cannot write '%s': %s", dst,
                      strerror(e));
    }
    return 0;
}

int uf_convert_volume(const char *src, const char *dst, const char *ext, uf_error *err) {
    if (!strcmp(ext, "tif") || !strcmp(ext, "tiff")) return copy_file(src, dst, err);
    return UF_ERR(err, UF_EINVAL, NULL, "a volume cannot be published as '.%s' (use .tif)", ext);
}
