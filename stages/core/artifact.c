/* stages/core/artifact.c: canonical artifact files and publish conversions (skeleton). */
#include "stages/core/artifact.h"

static const char *const kMeshExts[] = {"ply", NULL};

static const uf_format kFormats[] = {
    {"mesh", "ply", kMeshExts, NULL},
};

const uf_format *uf_artifact_formats(size_t *n) {
    *n = sizeof kFormats / sizeof kFormats[0];
    return kFormats;
}
