/* stages/core/plot/colormap.h: matplotlib's colormaps, bit for bit, and get_colors.
 *
 * A geo_colormap is matplotlib's 256-entry lookup table (Colormap._lut) for one of the
 * named maps, built the way matplotlib 3.6 builds it (LinearSegmentedColormap's
 * _create_lookup_table, from_list on ColorBrewer lists, ListedColormap for viridis, the
 * "_r" reversal), so every entry is the same double matplotlib holds.  Names: Spectral,
 * RdBu, coolwarm, jet, gray, viridis, each also with "_r".
 *
 * Lookup (matplotlib Colormap.__call__ on floats, N = 256):  u = 256·t;  t = NaN → bad;
 * u < 0 → under;  u == 256 → entry 255;  u > 256 → over;  else entry floor(u).  Under is
 * entry 0, over entry 255, bad (0,0,0,0): none of the named maps sets its own extremes.
 *
 * get_colors (u-Unwrap3D's Visualisation.colors.get_colors = Normalize then the map):
 *     t = (h − vmin) / (vmax − vmin)   (subtract, then divide; no clipping)
 *     vmin / vmax unset → the data min / max, ignoring NaN (matplotlib's autoscale would
 *         take NaN as the limit and colour everything bad: a deliberate difference);
 *     vmin == vmax → t = 0 for every finite h (matplotlib also maps NaN to entry 0 there;
 *         we keep NaN bad);  vmin > vmax → UF_EINVAL as matplotlib's ValueError;
 *     bg_label set → entries with h == bg_label get (0,0,0,0).
 * The seed then takes uint8(255·rgb): truncation, see geo_colors_to_u8.
 *
 * Plain data; nothing to free.
 */
#ifndef UF_STAGES_CORE_PLOT_COLORMAP_H
#define UF_STAGES_CORE_PLOT_COLORMAP_H

#include <stddef.h>
#include <stdint.h>

#include "base/error.h"

#define GEO_CMAP_N 256

typedef struct geo_colormap {
    char name[32];
    double lut[GEO_CMAP_N][4]; /* RGBA in [0,1] */
    double under[4], over[4], bad[4];
} geo_colormap;

/* The supported names, NULL-terminated (static storage). */
const char *const *geo_colormap_names(void);
/* Fills cm with the named map (case-sensitive); UF_EINVAL listing the names otherwise. */
int geo_colormap_get(const char *name, geo_colormap *cm, uf_error *err);
/* The colour of one normalised value t (rgba[4]), by the lookup rule above. */
void geo_colormap_lookup(const geo_colormap *cm, double t, double rgba[4]);

typedef struct geo_colors_opts {
    int has_vmin, has_vmax;   /* 0: take the limit from the data */
    double vmin, vmax;
    int has_bg_label;
    double bg_label;
} geo_colors_opts;

/* rgba (n×4, row-major, caller-allocated) = get_colors(values, cm, ...) as above.  The limits
 * used are stored in used[0..1] when used is not NULL (NaN when every value is NaN). */
int geo_get_colors(const geo_colormap *cm, const double *values, size_t n,
                   const geo_colors_opts *o, double *rgba, double used[2], uf_error *err);
/* out (n×4 uint8) = (uint8)(255·rgb) truncated, as numpy's astype(uint8), and alpha 255 (as
 * trimesh stores vertex_colors set from n×3 uint8). */
void geo_colors_to_u8(const double *rgba, size_t n, uint8_t *out);

#endif
