/* stages/core/volume/components.c: the largest connected component (see components.h).
 *
 * One raster scan; each unlabelled foreground voxel seeds a breadth-first flood over its
 * 6 or 26 neighbours, with the voxel indices of the component queued in one array (each
 * voxel enters it once, so n entries suffice).  The winner is the first component of the
 * largest size; a second pass keeps it.  Labels are 32-bit (a volume of more than 2^32-1
 * components is not a segmentation anyone has). */
#include "stages/core/volume/components.h"

#include <stdlib.h>
#include <string.h>

int geo_largest_component_u8(uint8_t *mask, const size_t dims[3], int connectivity, size_t *n_components, size_t *kept,
                             uf_error *err) {
    const size_t n0 = dims[0], n1 = dims[1], n2 = dims[2], n = n0 * n1 * n2;
    if (connectivity != 1 && connectivity != 2)
        return UF_ERR(err, UF_EINVAL, NULL, "connectivity must be 1 or 2, got %d", connectivity);
    uint32_t *lab = calloc(n ? n : 1, sizeof *lab);
    size_t *queue = malloc((n ? n : 1) * sizeof *queue);
    if (!lab || !queue) {
        free(lab), free(queue);
        return UF_ERR(err, UF_ENOMEM, NULL, "out of memory labelling a %zu-voxel volume", n);
    }
    uint32_t next = 0, best = 0;
    size_t best_size = 0;
    for (size_t s = 0; s < n; s++) {
        if (!mask[s] || lab[s]) continue;
        const uint32_t l = ++next;
        size_t head = 0, tail = 0;
        queue[tail++] = s;
        lab[s] = l;
        while (head < tail) {
            const size_t v = queue[head++], i = v / (n1 * n2), j = (v / n2) % n1, k = v % n2;
            for (int di = -1; di <= 1; di++)
                for (int dj = -1; dj <= 1; dj++)
                    for (int dk = -1; dk <= 1; dk++) {
                        int m = abs(di) + abs(dj) + abs(dk);
                        if (m == 0 || (connectivity == 1 && m > 1)) continue;
                        if ((di < 0 && i == 0) || (di > 0 && i + 1 == n0) || (dj < 0 && j == 0) ||
                            (dj > 0 && j + 1 == n1) || (dk < 0 && k == 0) || (dk > 0 && k + 1 == n2))
                            continue;
                        const size_t u = ((i + (size_t)di) * n1 + j + (size_t)dj) * n2 + k + (size_t)dk;
                        if (mask[u] && !lab[u]) lab[u] = l, queue[tail++] = u;
                    }
        }
        if (tail > best_size) best_size = tail, best = l;
    }
    for (size_t s = 0; s < n; s++) mask[s] = best && lab[s] == best;
    free(lab), free(queue);
    if (n_components) *n_components = next;
    if (kept) *kept = best_size;
    return 0;
}
