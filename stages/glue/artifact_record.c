/* stages/glue/artifact_record.c: publishing a record artifact as .json.
 *
 * The canonical bytes are the MAT file; .json is the record read back and written in the
 * layout of geo_record_write_json (stages/core/io/record_json.c). */
#include "stages/glue/artifact.h"

#include <string.h>

#include "stages/core/io/mat_io.h"
#include "stages/core/io/record_json.h"

int uf_convert_record(const char *src, const char *dst, const char *ext, uf_error *err) {
    if (strcmp(ext, "json"))
        return UF_ERR(err, UF_EINVAL, NULL, "a record cannot be published as '.%s' (use .mat or "
                      ".json)", ext);
    geo_record *r = geo_record_read_mat(src, err);
    if (!r) return err->code;
    int rc = geo_record_write_json(dst, r, err);
    geo_record_free(r);
    return rc;
}
