/* tests/core/plot/colormap_test.c: matplotlib's tables bit for bit, the lookup rule, get_colors,
 * and the spec's uint8 Spectral_r table (Appendix A of step0-1_surface_and_cmcf.md). */
#include "stages/core/plot/colormap.h"

#include <stdint.h>
#include <stdlib.h>
#include <sys/wait.h>

#include "tests/test.h"

/* Reads the spec's Appendix A: 256 (R,G,B) triples after the "## Appendix A" heading. */
static int read_appendix(int rgb[256][3]) {
    char path[4096];
    snprintf(path, sizeof path, "%s/reference/step0-1_surface_and_cmcf.md", uf_test_shared_dir());
    FILE *f = fopen(path, "r");
    if (!f) return -1;
    char line[4096];
    int in = 0, n = 0;
    while (fgets(line, sizeof line, f) && n < 256) {
        if (!strncmp(line, "## Appendix A", 13)) { in = 1; continue; }
        if (!in) continue;
        char *c = strchr(line, ':');
        if (!c || !strchr(line, '(')) continue;
        int idx = atoi(line);
        if (idx != n) break;
        for (char *p = strchr(c, '('); p && n < 256; p = strchr(p + 1, '(')) {
            if (sscanf(p, "(%d,%d,%d)", &rgb[n][0], &rgb[n][1], &rgb[n][2]) == 3) n++;
        }
    }
    fclose(f);
    return n;
}

static void spectral_r_should_equal_the_spec_appendix_as_uint8(void) {
    int want[256][3];
    int n = read_appendix(want);
    if (n < 0) { uf_test_skip("spec not found"); return; }
    CHECK_INT(n, 256);
    geo_colormap cm;
    uf_error err = {0};
    CHECK_OK(geo_colormap_get("Spectral_r", &cm, &err), &err);
    int bad = 0;
    for (int i = 0; i < n; i++)
        for (int c = 0; c < 3; c++) {
            int got = (int)floor(255.0 * cm.lut[i][c]);
            if (got != want[i][c]) {
                if (bad < 5) fprintf(stderr, "entry %d channel %d: %d vs %d\n", i, c, got, want[i][c]);
                bad++;
            }
        }
    CHECK_INT(bad, 0);
}

/* Sample entries quoted in the spec (§4), and the map's own end colours. */
static void spectral_r_should_hold_the_spec_sample_doubles_and_end_colours(void) {
    geo_colormap cm;
    uf_error err = {0};
    CHECK_OK(geo_colormap_get("Spectral_r", &cm, &err), &err);
    CHECK(cm.lut[0][0] == 0.3686274509803922 && cm.lut[0][1] == 0.30980392156862746 &&
          cm.lut[0][2] == 0.6352941176470588);
    CHECK(cm.lut[1][0] == 0.36186082276047676 && cm.lut[1][1] == 0.3185697808535179 &&
          cm.lut[1][2] == 0.6394463667820068);
    CHECK(cm.lut[128][0] == 0.9999231064975009 && cm.lut[128][1] == 0.9976163014225298 &&
          cm.lut[128][2] == 0.7450211457131872);
    CHECK(cm.lut[255][0] == 158 / 255.0 && cm.lut[255][1] == 1 / 255.0 && cm.lut[255][2] == 66 / 255.0);
    CHECK(cm.lut[17][3] == 1.0);
    CHECK_OK(geo_colormap_get("gray", &cm, &err), &err);
    CHECK(cm.lut[0][0] == 0 && cm.lut[255][2] == 1);
    CHECK_OK(geo_colormap_get("jet_r", &cm, &err), &err);
    CHECK(cm.lut[0][0] == 0.5 && cm.lut[0][1] == 0 && cm.lut[0][2] == 0); /* jet's dark red end */
}

/* The verification list of spec §4, through get_colors(h, Spectral_r, vmin=-1, vmax=1). */
static void get_colors_should_give_the_spec_uint8_colours(void) {
    geo_colormap cm;
    uf_error err = {0};
    CHECK_OK(geo_colormap_get("Spectral_r", &cm, &err), &err);
    const double h[7] = {0.0, -1.0, 1.0, 7.0, -7.0, NAN, 2.0 * (127.9999 / 256.0) - 1.0};
    const int want[7][3] = {{254, 254, 189}, {94, 79, 162}, {158, 1, 66}, {158, 1, 66},
                            {94, 79, 162}, {0, 0, 0}, {254, 254, 190}};
    double rgba[7 * 4];
    uint8_t u8[7 * 4];
    const geo_colors_opts o = {.has_vmin = 1, .has_vmax = 1, .vmin = -1, .vmax = 1};
    double used[2];
    CHECK_OK(geo_get_colors(&cm, h, 7, &o, rgba, used, &err), &err);
    geo_colors_to_u8(rgba, 7, u8);
    for (int i = 0; i < 7; i++) {
        for (int c = 0; c < 3; c++) CHECK_INT(u8[4 * i + c], want[i][c]);
        CHECK_INT(u8[4 * i + 3], 255);
    }
    CHECK(rgba[4 * 5 + 3] == 0.0 && rgba[3] == 1.0); /* NaN is transparent, others opaque */
    CHECK(used[0] == -1 && used[1] == 1);
}

static void get_colors_limits_bg_label_and_errors(void) {
    geo_colormap cm;
    uf_error err = {0};
    CHECK_OK(geo_colormap_get("viridis", &cm, &err), &err);
    const double h[5] = {2, NAN, 4, 3, 6};
    double rgba[20], used[2];
    geo_colors_opts o = {0};
    CHECK_OK(geo_get_colors(&cm, h, 5, &o, rgba, used, &err), &err);
    CHECK(used[0] == 2 && used[1] == 6); /* data limits, NaN ignored */
    CHECK(!memcmp(rgba, cm.lut[0], 32) && !memcmp(rgba + 16, cm.lut[255], 32));
    CHECK(!memcmp(rgba + 8, cm.lut[128], 32)); /* t = 0.5 → 128 */
    CHECK(!memcmp(rgba + 4, cm.bad, 32));
    o.has_bg_label = 1;
    o.bg_label = 4;
    CHECK_OK(geo_get_colors(&cm, h, 5, &o, rgba, used, &err), &err);
    CHECK(rgba[8] == 0 && rgba[9] == 0 && rgba[10] == 0 && rgba[11] == 0);
    o = (geo_colors_opts){.has_vmin = 1, .has_vmax = 1, .vmin = 3, .vmax = 3};
    CHECK_OK(geo_get_colors(&cm, h, 5, &o, rgba, used, &err), &err);
    CHECK(!memcmp(rgba + 16, cm.lut[0], 32)); /* vmin == vmax: t = 0 */
    o.vmin = 5;
    CHECK_INT(geo_get_colors(&cm, h, 5, &o, rgba, used, &err), UF_EINVAL);
    CHECK(strstr(err.msg, "vmin") != NULL);
    uf_error_clear(&err);
    CHECK_INT(geo_colormap_get("Spectral_rr", &cm, &err), UF_EINVAL);
    CHECK(strstr(err.msg, "'Spectral_rr'") != NULL);
    uf_error_clear(&err);
    CHECK_INT(geo_colormap_get("spectral", &cm, &err), UF_EINVAL);
}

/* One Python run for both matplotlib checks (startup dominates): it writes every name's
 * Colormap._lut (256 rows) and u-Unwrap3D's get_colors recipe (Normalize, the map, bg_label
 * zeroed) on the values in h.txt, as hex floats, to mpl.txt.  Exit status 77: no matplotlib. */
enum { NV = 600 };
static double g_h[NV];
static char g_out[1024];
static int g_python = -1; /* -1 not run, 0 ok, 77 absent, else failed */

static const char kScript[] =
    "import sys\n"
    "try:\n"
    "    import numpy as np, matplotlib\n"
    "    from matplotlib import pyplot as plt\n"
    "except ImportError:\n"
    "    sys.exit(77)\n"
    "h = np.array([float.fromhex(s) for s in open(sys.argv[1]).read().split()])\n"
    "out = open(sys.argv[2], 'w')\n"
    "for name in sys.argv[3].split(','):\n"
    "    c = matplotlib.colormaps[name]; c._init()\n"
    "    for r in c._lut[:256]: out.write(' '.join(float(v).hex() for v in r) + '\\n')\n"
    "for name, vmin, vmax, bg in [('Spectral_r', -1, 1, None), ('coolwarm', -0.7, 2.1, 0.25),\n"
    "                             ('RdBu_r', None, None, None), ('jet', -1, None, None)]:\n"
    "    col = matplotlib.colormaps[name](plt.Normalize(vmin, vmax)(h))\n"
    "    if bg is not None: col[h == bg] = 0\n"
    "    for r in col: out.write(' '.join(float(v).hex() for v in r) + '\\n')\n";

/* Values at both sides of every bin edge of [-1, 1], a sweep of [-3, 3], and a bg label. */
static int run_matplotlib(void) {
    if (g_python != -1) return g_python;
    for (int i = 0; i < NV; i++) {
        if (i < 512) g_h[i] = -1.0 + 2.0 * ((i / 2) / 256.0) + (i % 2 ? 1e-12 : -1e-12);
        else g_h[i] = -3.0 + 6.0 * (i - 512) / 87.0;
    }
    g_h[10] = 0.25;
    char *dir = uf_test_tmpdir(), vals[1100], py[1100], names[512] = "";
    snprintf(vals, sizeof vals, "%s/h.txt", dir);
    snprintf(py, sizeof py, "%s/c.py", dir);
    snprintf(g_out, sizeof g_out, "%s/mpl.txt", dir);
    FILE *f = fopen(vals, "w");
    for (int i = 0; i < NV; i++) fprintf(f, "%a\n", g_h[i]);
    fclose(f);
    f = fopen(py, "w");
    fputs(kScript, f);
    fclose(f);
    const char *const *n = geo_colormap_names();
    for (int k = 0; n[k]; k++) {
        if (k) strcat(names, ",");
        strcat(names, n[k]);
    }
    char cmd[4096];
    snprintf(cmd, sizeof cmd, "/usr/bin/python3 %s %s %s %s 2>/dev/null", py, vals, g_out, names);
    int rc = system(cmd);
    g_python = WIFEXITED(rc) ? WEXITSTATUS(rc) : 1;
    free(dir);
    return g_python;
}

/* Compares the next `rows` rows of fp with rgba bit for bit; returns the number differing. */
static int compare_rows(FILE *fp, const double *rgba, int rows, int *read) {
    int bad = 0;
    double v[4];
    for (*read = 0; *read < rows && fscanf(fp, "%la %la %la %la", &v[0], &v[1], &v[2], &v[3]) == 4;
         (*read)++)
        bad += memcmp(v, rgba + 4 * *read, sizeof v) != 0;
    return bad;
}

static void every_table_should_equal_matplotlib_bit_for_bit(void) {
    int rc = run_matplotlib();
    if (rc == 77 || rc == 127) { uf_test_skip("/usr/bin/python3 with matplotlib not found"); return; }
    CHECK_INT(rc, 0);
    FILE *fp = fopen(g_out, "r");
    if (!fp) return;
    const char *const *names = geo_colormap_names();
    for (int k = 0; names[k]; k++) {
        geo_colormap m;
        uf_error err = {0};
        CHECK_OK(geo_colormap_get(names[k], &m, &err), &err);
        int rows = 0, bad = compare_rows(fp, &m.lut[0][0], GEO_CMAP_N, &rows);
        CHECK_INT(rows, GEO_CMAP_N);
        if (bad) fprintf(stderr, "%s: %d entries differ\n", names[k], bad);
        CHECK_INT(bad, 0);
    }
    fclose(fp);
}

static void get_colors_should_equal_matplotlib_on_edge_values(void) {
    int rc = run_matplotlib();
    if (rc == 77 || rc == 127) { uf_test_skip("/usr/bin/python3 with matplotlib not found"); return; }
    CHECK_INT(rc, 0);
    FILE *fp = fopen(g_out, "r");
    if (!fp) return;
    char line[512];
    int skip = 0;
    for (const char *const *n = geo_colormap_names(); *n; n++) skip += GEO_CMAP_N;
    for (int i = 0; i < skip && fgets(line, sizeof line, fp); i++) continue;
    const char *names[4] = {"Spectral_r", "coolwarm", "RdBu_r", "jet"};
    const geo_colors_opts opts[4] = {
        {.has_vmin = 1, .has_vmax = 1, .vmin = -1, .vmax = 1},
        {.has_vmin = 1, .has_vmax = 1, .vmin = -0.7, .vmax = 2.1, .has_bg_label = 1, .bg_label = 0.25},
        {0},
        {.has_vmin = 1, .vmin = -1}};
    static double rgba[NV * 4];
    for (int k = 0; k < 4; k++) {
        geo_colormap m;
        uf_error err = {0};
        CHECK_OK(geo_colormap_get(names[k], &m, &err), &err);
        CHECK_OK(geo_get_colors(&m, g_h, NV, &opts[k], rgba, NULL, &err), &err);
        int rows = 0, bad = compare_rows(fp, rgba, NV, &rows);
        CHECK_INT(rows, NV);
        if (bad) fprintf(stderr, "%s: %d colours differ\n", names[k], bad);
        CHECK_INT(bad, 0);
    }
    fclose(fp);
}

int main(void) {
    UF_RUN(spectral_r_should_equal_the_spec_appendix_as_uint8);
    UF_RUN(spectral_r_should_hold_the_spec_sample_doubles_and_end_colours);
    UF_RUN(get_colors_should_give_the_spec_uint8_colours);
    UF_RUN(get_colors_limits_bg_label_and_errors);
    UF_RUN(every_table_should_equal_matplotlib_bit_for_bit);
    UF_RUN(get_colors_should_equal_matplotlib_on_edge_values);
    return uf_test_done();
}
