/* tests/e2e/report_browser_test.c: the report, the crate and the export of a real run,
 * through the unwrapflow executable, and the report opened in a real browser.
 *
 * tests/data/report/small_cell.yaml (a small synthetic cell through the seed's Steps 1-4,
 * and a stage that fails) runs twice — the second time with one parameter changed and
 * --report, so it has cached stages, stages that ran, a failure and a skipped stage; then:
 *   - its crate, in place and as exported by `export-crate --zip` (unpacked with Python's
 *     zipfile), meets every MUST and SHOULD of the profiles (tests/tools/check_crate.py),
 *     and exporting twice gives the same zip;
 *   - `cite` names the stage functions of the run;
 *   - report.html, and `report A B` of the two runs, load in headless chromium (Debian's,
 *     scripts/install-deps.sh) with nothing on its console, and every figure of the page has
 *     a non-zero size both as laid out and as decoded (a copy of the page with a script that
 *     measures them, read back with --dump-dom); the screenshots are kept in the build folder
 *     as report_browser_test.png and report_browser_test_compare.png.
 * Where chromium cannot start, the browser part is skipped with a message saying so. */
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <sys/stat.h>
#include <sys/wait.h>

#include "engine/fs.h"
#include "tests/test.h"

static char g_tmp[512], g_bin[512], g_src[512], g_wf[700], g_res[700], g_res2[700], g_cache[700];

static int sh(const char *cmd) {
    int rc = system(cmd);
    return WIFEXITED(rc) ? WEXITSTATUS(rc) : 128;
}

static int unwrapflow(const char *args, const char *log) {
    char cmd[32768];
    snprintf(cmd, sizeof cmd, "cd '%s' && '%s/unwrapflow' %s >'%s/%s' 2>&1", g_tmp, g_bin, args, g_tmp, log);
    return sh(cmd);
}

static char *slurp(const char *path) {
    uf_error err;
    uf_error_clear(&err);
    return uf_fs_read_all(path, NULL, NULL, &err);
}

static int check_profiles(const char *dir, int packed) {
    char cmd[32768];
    snprintf(cmd, sizeof cmd, "/usr/bin/python3 '%s/tests/tools/check_crate.py' '%s' '%s/tests/data/ro-crate'%s >'%s/check.log' 2>&1",
             g_src, dir, g_src, packed ? " --packed" : "", g_tmp);
    int rc = sh(cmd);
    if (rc) {
        snprintf(cmd, sizeof cmd, "grep -v '^ok' '%s/check.log' >&2", g_tmp);
        sh(cmd);
    }
    return rc;
}

static void runs_should_write_a_crate_that_meets_the_profiles(void) {
    char args[8192];
    snprintf(args, sizeof args, "run '%s' --results '%s' --cache '%s'", g_wf, g_res, g_cache);
    CHECK_INT(unwrapflow(args, "run1.log"), 1); /* 'broken' fails */
    snprintf(args, sizeof args, "run '%s' --results '%s' --cache '%s' --var relax_iters=60 --report", g_wf, g_res, g_cache);
    CHECK_INT(unwrapflow(args, "run2.log"), 1);
    snprintf(args, sizeof args, "run '%s' --results '%s' --cache '%s'", g_wf, g_res2, g_cache); /* B: all cached */
    CHECK_INT(unwrapflow(args, "run3.log"), 1);
    char path[2048];
    snprintf(path, sizeof path, "%s/run2.log", g_tmp);
    char *log = slurp(path);
    CHECK(log && strstr(log, "cached  surface") && strstr(log, "ran     equiareal") && strstr(log, "FAILED  broken"));
    free(log);
    CHECK_INT(check_profiles(g_res, 0), 0);
}

static void export_should_pack_a_crate_that_meets_the_profiles(void) {
    char args[8192], zip[2048], zip2[2048], out[2048], cmd[32768];
    snprintf(zip, sizeof zip, "%s/small.crate.zip", g_tmp);
    snprintf(zip2, sizeof zip2, "%s/again.crate.zip", g_tmp);
    snprintf(args, sizeof args, "export-crate '%s' --zip '%s'", g_res, zip);
    CHECK_INT(unwrapflow(args, "export.log"), 0);
    snprintf(args, sizeof args, "export-crate '%s' --zip '%s'", g_res, zip2);
    CHECK_INT(unwrapflow(args, "export2.log"), 0);
    snprintf(cmd, sizeof cmd, "cmp -s '%s' '%s'", zip, zip2);
    CHECK_INT(sh(cmd), 0); /* deterministic */
    snprintf(out, sizeof out, "%s/unpacked", g_tmp);
    snprintf(cmd, sizeof cmd, "/usr/bin/python3 -c 'import sys, zipfile; z = zipfile.ZipFile(sys.argv[1]); "
             "assert z.testzip() is None; assert z.namelist()[0] == \"ro-crate-metadata.json\"; z.extractall(sys.argv[2])' "
             "'%s' '%s'", zip, out);
    CHECK_INT(sh(cmd), 0);
    CHECK_INT(check_profiles(out, 1), 0);
    snprintf(cmd, sizeof cmd, "%s/unpacked/README.md", g_tmp);
    char *readme = slurp(cmd);
    CHECK(readme && strstr(readme, "# small_cell") && strstr(readme, "`synthetic_cell` version 2") &&
          strstr(readme, "2023.04.12.536640"));
    free(readme);
    snprintf(cmd, sizeof cmd, "%s/unpacked/workflow/small_cell.yaml", g_tmp);
    struct stat sb;
    CHECK(stat(cmd, &sb) == 0);
}

static void cite_should_name_the_stages(void) {
    char args[2048], path[2048];
    snprintf(args, sizeof args, "cite '%s'", g_res);
    CHECK_INT(unwrapflow(args, "cite.txt"), 0);
    snprintf(path, sizeof path, "%s/cite.txt", g_tmp);
    char *t = slurp(path);
    CHECK(t && strstr(t, "(1) surface, synthetic_cell version 2: body_radii = [14,16,15]") &&
          strstr(t, "equiareal, area_distortion_flow_relax_sphere version 2: max_iter = 60") && strstr(t, "stage broken failed"));
    free(t);
}

static void report_should_be_the_same_bytes_in_another_process(void) {
    char args[8192], cmd[32768];
    /* in the results folder, so its links are relative as run --report made them */
    snprintf(args, sizeof args, "report '%s' -o '%s/again.html'", g_res, g_res);
    CHECK_INT(unwrapflow(args, "again.log"), 0);
    snprintf(cmd, sizeof cmd, "cmp -s '%s/report.html' '%s/again.html' && rm '%s/again.html'", g_res, g_res, g_res);
    CHECK_INT(sh(cmd), 0); /* the figures too: cairo's surface numbers are renumbered */
}

/* chromium with the flags of a test: headless, no sandbox (containers), no network of its
 * own, a fresh profile */
static void chromium(char *out, size_t n, const char *profile, const char *extra, const char *url, const char *log) {
    snprintf(out, n, "cd '%s' && timeout 120 chromium --headless --no-sandbox --disable-gpu --disable-background-networking "
             "--disable-component-update --disable-sync --no-first-run --user-data-dir='%s/%s' %s '%s' >'%s/%s' 2>&1",
             g_tmp, g_tmp, profile, extra, url, g_tmp, log);
}

/* no line the page wrote to the console (the report has no script: any is a problem) */
static void no_console_messages(const char *log) {
    char path[2048];
    snprintf(path, sizeof path, "%s/%s", g_tmp, log);
    char *t = slurp(path);
    CHECK(t != NULL);
    for (char *line = t ? strtok(t, "\n") : NULL; line; line = strtok(NULL, "\n"))
        if (strstr(line, ":CONSOLE") || strstr(line, "Uncaught"))
            uf_test_fail_(__FILE__, __LINE__, "the page wrote to the console: %s", line);
    free(t);
}

static void screenshot(const char *page, const char *png, const char *profile, const char *log) {
    char cmd[32768], extra[2048], url[2048];
    snprintf(extra, sizeof extra, "--enable-logging=stderr --v=0 --window-size=1280,2000 --screenshot='%s/%s'", g_bin, png);
    snprintf(url, sizeof url, "file://%s", page);
    chromium(cmd, sizeof cmd, profile, extra, url, log);
    CHECK_INT(sh(cmd), 0);
    no_console_messages(log);
    char path[2048];
    struct stat sb;
    snprintf(path, sizeof path, "%s/%s", g_bin, png);
    CHECK(stat(path, &sb) == 0 && sb.st_size > 20000); /* a page, not a blank */
}

/* Every <img class="figure"> laid out and decoded with a non-zero size, as a script in a
 * copy of the page measures them on load; returns how many figures. */
static int figures_measured(const char *page) {
    char *html = slurp(page), copy[2048], cmd[32768], url[2100];
    if (!html) return -1;
    int n = 0;
    for (const char *p = html; (p = strstr(p, "<img class=\"figure\"")); p++) n++;
    static const char kScript[] =
        "<script>window.addEventListener('load', function () {\n"
        "  var im = document.querySelectorAll('img.figure'), bad = 0;\n"
        "  for (var i = 0; i < im.length; i++) {\n"
        "    var r = im[i].getBoundingClientRect();\n"
        "    im[i].setAttribute('data-size', r.width + 'x' + r.height + ' ' + im[i].naturalWidth + 'x' + im[i].naturalHeight);\n"
        "    if (!(r.width > 0 && r.height > 0 && im[i].naturalWidth > 0 && im[i].naturalHeight > 0)) bad++;\n"
        "  }\n"
        "  document.body.setAttribute('data-figures', im.length + ' ' + bad);\n"
        "});</script>\n";
    char *end = strstr(html, "</body>");
    snprintf(copy, sizeof copy, "%s/measured.html", g_tmp);
    FILE *f = fopen(copy, "w");
    if (!f || !end) { free(html); if (f) fclose(f); return -1; }
    fwrite(html, 1, (size_t)(end - html), f);
    fputs(kScript, f);
    fputs(end, f);
    fclose(f);
    free(html);
    snprintf(url, sizeof url, "file://%s", copy);
    chromium(cmd, sizeof cmd, "profile-dom", "--dump-dom", url, "dom.html");
    CHECK_INT(sh(cmd), 0);
    snprintf(copy, sizeof copy, "%s/dom.html", g_tmp);
    char *dom = slurp(copy), want[64];
    snprintf(want, sizeof want, "data-figures=\"%d 0\"", n);
    if (!dom || !strstr(dom, want)) {
        const char *got = dom ? strstr(dom, "data-figures=") : NULL;
        uf_test_fail_(__FILE__, __LINE__, "figures measured: want %s, got %.40s", want, got ? got : "(none: the page did not load)");
    }
    free(dom);
    return n;
}

static void report_should_load_in_a_browser_with_every_figure_drawn(void) {
    char cmd[2048], page[2048], compare[2048], args[16384];
    snprintf(cmd, sizeof cmd, "timeout 60 chromium --headless --no-sandbox --version >/dev/null 2>&1");
    if (sh(cmd) != 0) {
        uf_test_skip("chromium cannot start here (install it with scripts/install-deps.sh): the report was not "
                     "opened in a browser");
        return;
    }
    snprintf(page, sizeof page, "%s/report.html", g_res);
    screenshot(page, "report_browser_test.png", "profile-shot", "shot.log");
    int n = figures_measured(page);
    CHECK(n >= 9); /* the graph, the cMCF curve, the relaxation, the uv map, the Euler numbers,
                      the inverted faces, the two histograms, the input-to-reference distance */
    char *html = uf_test_read_file(page, NULL);
    CHECK(html && strstr(html, "distance from the vertices of 'surface' to the surface of 'reference'"));
    free(html);
    snprintf(compare, sizeof compare, "%s/compare.html", g_tmp);
    snprintf(args, sizeof args, "report '%s' '%s' -o '%s'", g_res2, g_res, compare);
    CHECK_INT(unwrapflow(args, "compare.log"), 0);
    screenshot(compare, "report_browser_test_compare.png", "profile-compare", "compare_shot.log");
}

int main(void) {
    char *tmp = uf_test_tmpdir();
    snprintf(g_tmp, sizeof g_tmp, "%s", tmp);
    free(tmp);
    snprintf(g_bin, sizeof g_bin, "%s", getenv("UF_BINARY_DIR") ? getenv("UF_BINARY_DIR") : ".");
    snprintf(g_src, sizeof g_src, "%s", uf_test_source_dir());
    snprintf(g_wf, sizeof g_wf, "%s/tests/data/report/small_cell.yaml", g_src);
    snprintf(g_res, sizeof g_res, "%s/res", g_tmp);
    snprintf(g_res2, sizeof g_res2, "%s/res_b", g_tmp);
    snprintf(g_cache, sizeof g_cache, "%s/cache", g_tmp);
    UF_RUN(runs_should_write_a_crate_that_meets_the_profiles);
    UF_RUN(export_should_pack_a_crate_that_meets_the_profiles);
    UF_RUN(cite_should_name_the_stages);
    UF_RUN(report_should_be_the_same_bytes_in_another_process);
    UF_RUN(report_should_load_in_a_browser_with_every_figure_drawn);
    char cmd[2048];
    snprintf(cmd, sizeof cmd, "rm -rf '%s'", g_tmp);
    int rc = uf_test_done();
    if (!rc) sh(cmd); /* kept for a look when something failed */
    return rc;
}
