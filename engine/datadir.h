/* engine/datadir.h: where the example workflows, the bundled data and the docs are.
 *
 * Installed (cmake --install), they are in <prefix>/share/unwrapflow/ beside <prefix>/bin/
 * (CMakeLists.txt); in a build tree, in the source tree it was configured from.  Found from
 * the executable's own path (/proc/self/exe), so a moved installation still finds them. */
#ifndef UF_ENGINE_DATADIR_H
#define UF_ENGINE_DATADIR_H

#include <stddef.h>

/* The folder (with workflows/ in it) into out; 0, or -1 when there is none. */
int uf_data_dir(char *out, size_t n);

#endif
