/* stages/core/volume/signed_distance.c: signed distance of a binary volume, as the reference.
 *
 * One two-sided EDT (edt.h) gives D_in on the foreground and D_out on the background in phi
 * itself; then the reference's expression voxel by voxel, with D_out = 0 on the foreground
 * and D_in = 0 on the background as scipy's two transforms have there.  No temporary volume.
 */
#include "stages/core/volume/signed_distance.h"

#include "stages/core/volume/edt.h"

int geo_signed_distance(const uint8_t *binary, const size_t dims[3], double *phi, uf_error *err) {
    /* compute: D = distance to the other class, in phi */
    int rc = geo_edt_two_sided(binary, dims, NULL, 0, phi, err);
    if (rc) return rc;
    size_t n = dims[0] * dims[1] * dims[2]; /* checked by geo_edt_two_sided */

    /* res = D_out·neg − (D_in − 1)·pos,  phi = res·(−1), term by term as numpy */
    for (size_t i = 0; i < n; i++) {
        const int pos = binary[i] != 0;
        const double neg_f = pos ? 0.0 : 1.0, pos_f = pos ? 1.0 : 0.0;
        const double d_out = pos ? 0.0 : phi[i], d_in = pos ? phi[i] : 0.0;
        const double res = d_out * neg_f - (d_in - 1.0) * pos_f;
        phi[i] = res * -1.0;
    }
    return 0;
}
