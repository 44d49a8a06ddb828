/* engine/cli_results.c: the commands that read a results folder — `cite`, `report` and
 * `export-crate` (the CLI's other commands are engine/cli.c). */
#include "engine/cli_results.h"

#include <getopt.h>
#include <limits.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include <cjson/cJSON.h>

#include "engine/cite.h"
#include "engine/crate.h"
#include "engine/fs.h"
#include "engine/lexpath.h"
#include "engine/report.h"
#include "engine/report_internal.h"

enum { EXIT_OK = 0, EXIT_FAILED = 1, EXIT_USAGE = 2 };

static int fail(const uf_error *err) {
    char buf[4096];
    uf_error_format(err, buf, sizeof buf);
    fprintf(stderr, "unwrapflow: error: %s", buf);
    if (!buf[0] || buf[strlen(buf) - 1] != '\n') fputc('\n', stderr);
    return err->code == UF_ENOSPC ? EXIT_FAILED : EXIT_USAGE;
}

static int usage(const char *cmd, const char *fmt, const char *a) {
    fprintf(stderr, "unwrapflow: error: ");
    fprintf(stderr, fmt, a);
    fprintf(stderr, "\nsee 'unwrapflow %s --help'\n", cmd);
    return EXIT_USAGE;
}

/* The positional arguments (up to max) and the value of one option (`opt`, with a value,
 * "-o" or "--zip"; `flag` without, "--markdown"); -1 when parsed, else the exit status;
 * *help set for --help.  Parsed with getopt_long, as engine/cli.c's options. */
static int args(int argc, char **argv, const char *cmd, const char **pos, int max, int *npos, const char *opt,
                const char **optval, const char *flag, int *flagval, int *help) {
    *npos = 0;
    struct option longs[4] = {{"help", no_argument, NULL, 'h'}};
    int nl = 1;
    char shorts[8] = "-:h";
    if (opt && opt[1] != '-') { shorts[3] = opt[1], shorts[4] = ':', shorts[5] = '\0'; }
    else if (opt) longs[nl++] = (struct option){opt + 2, required_argument, NULL, 'O'};
    if (flag) longs[nl++] = (struct option){flag + 2, no_argument, NULL, 'F'};
    char **av = argv + 1; /* the command is av[0], which getopt skips */
    int ac = argc - 1, c;
    optind = 0;
    opterr = 0;
    while ((c = getopt_long(ac, av, shorts, longs, NULL)) != -1) {
        if (c == 'h') *help = 1;
        else if (c == 'F') *flagval = 1;
        else if (c == 'O' || (opt && c == opt[1] && opt[1] != '-')) *optval = optarg;
        else if (c == 1 && *npos < max) pos[(*npos)++] = optarg;
        else if (c == 1) return usage(cmd, "unexpected argument '%s'", optarg);
        else if (c == ':') return usage(cmd, "option '%s' needs a value", opt ? opt : av[optind - 1]);
        else if (optopt && optopt < 256 && strncmp(av[optind - 1], "--", 2) != 0) {
            char name[3] = {'-', (char)optopt, '\0'};
            return usage(cmd, "unknown option '%s'", name);
        } else if (optopt == 'F') return usage(cmd, "option '%s' takes no value", flag);
        else return usage(cmd, "unknown option '%s'", av[optind - 1]);
    }
    for (int i = optind; i < ac; i++) { /* operands after "--" */
        if (*npos == max) return usage(cmd, "unexpected argument '%s'", av[i]);
        pos[(*npos)++] = av[i];
    }
    if (!*help && *npos == 0) return usage(cmd, "%s", "missing RESULTS");
    return -1;
}

/* RESULTS made absolute (provenance paths are compared with it) */
static char *absolute(const char *path) {
    char *cwd = uf_path_cwd(), *abs = cwd ? uf_path_absolute(cwd, path) : NULL;
    free(cwd);
    return abs;
}

static char *prov_sha(const char *dir, char hex[65], uf_error *err) {
    char path[PATH_MAX];
    uf_hash h;
    if (uf_fs_join_buf(path, sizeof path, dir, "provenance.json") != 0 || uf_hash_file(path, &h, err) != 0) return NULL;
    uf_hash_hex(&h, hex);
    return hex;
}

int uf_cli_cite(int argc, char **argv, const uf_registry *reg) {
    const char *pos[1];
    int npos, md = 0, help = 0;
    int p = args(argc, argv, "cite", pos, 1, &npos, NULL, NULL, "--markdown", &md, &help);
    if (help) { printf("usage: unwrapflow %s\n\n%s", UF_CLI_CITE_USAGE, UF_CLI_CITE_HELP); return EXIT_OK; }
    if (p >= 0) return p;
    uf_error err;
    uf_error_clear(&err);
    char *dir = absolute(pos[0]), hex[65];
    cJSON *prov = dir ? uf_crate_read_provenance(dir, &err) : NULL;
    char *text = prov && prov_sha(dir, hex, &err) ? uf_cite_text(prov, hex, reg, md) : NULL;
    if (prov && !text && !err.code) UF_ERR(&err, UF_ENOMEM, NULL, "out of memory");
    cJSON_Delete(prov);
    free(dir);
    if (!text) return fail(&err);
    fputs(text, stdout);
    free(text);
    return EXIT_OK;
}

int uf_cli_report(int argc, char **argv, const uf_registry *reg, const uf_report_kit *kit) {
    const char *pos[2], *out = NULL;
    int npos, help = 0;
    int p = args(argc, argv, "report", pos, 2, &npos, "-o", &out, NULL, NULL, &help);
    if (help) { printf("usage: unwrapflow %s\n\n%s", UF_CLI_REPORT_USAGE, UF_CLI_REPORT_HELP); return EXIT_OK; }
    if (p >= 0) return p;
    char *a = absolute(pos[0]), *b = npos > 1 ? absolute(pos[1]) : NULL;
    uf_report_opts o = {.results_a = a, .results_b = b, .out_path = out ? out : b ? "compare.html" : NULL, .reg = reg, .kit = kit};
    uf_error err;
    uf_error_clear(&err);
    int rc = a && (npos < 2 || b) ? uf_report_write(&o, &err) : UF_ERR(&err, UF_ENOMEM, NULL, "out of memory");
    if (!rc) {
        if (o.out_path) printf("wrote '%s'\n", o.out_path);
        else printf("wrote '%s/report.html'\n", a);
    }
    free(a), free(b);
    return rc ? fail(&err) : EXIT_OK;
}

/* README.md of an exported crate: what it is, and the methods paragraph. */
static char *readme(const cJSON *prov, const char *hex, const uf_registry *reg) {
    char *methods = uf_cite_text(prov, hex, reg, 1);
    if (!methods) return NULL;
    const cJSON *wf = cJSON_GetObjectItemCaseSensitive(prov, "workflow");
    rb b = {0};
    rb_printf(&b, "# %s\n\n", rp_s(wf, "name") ? rp_s(wf, "name") : "unwrapflow results");
    if (rp_s(wf, "description") && rp_s(wf, "description")[0]) rb_printf(&b, "%s\n\n", rp_s(wf, "description"));
    rb_put(&b, "The results of one run of an unwrapflow workflow, as an RO-Crate (Provenance Run Crate 0.5): "
               "`ro-crate-metadata.json` describes every file (with its SHA-256), the workflow, its stages and "
               "what each one computed from what; `provenance.json` is unwrapflow's own record of the run; the "
               "workflow files are under `workflow/`, the input files under `inputs/`.\n\n");
    rb_put(&b, methods);
    free(methods);
    if (b.oom) { free(b.p); return NULL; }
    return b.p;
}

static int export_crate(const char *dir, const char *zip, const uf_registry *reg, const uf_report_kit *kit, uf_error *err,
                        size_t *n_files, int *has_license) {
    if (!kit || !kit->zip)
        return UF_ERR(err, UF_ENOTBUILT, NULL, "this program cannot write zip files (it has no report kit)");
    char hex[65];
    cJSON *prov = uf_crate_read_provenance(dir, err);
    if (!prov || !prov_sha(dir, hex, err)) { cJSON_Delete(prov); return err->code; }
    char *text = readme(prov, hex, reg);
    uf_crate_opts o = {.results_dir = dir, .reg = reg, .packed = 1, .readme = text};
    uf_crate cr;
    int rc = text ? uf_crate_build(prov, &o, &cr, err) : UF_ERR(err, UF_ENOMEM, NULL, "out of memory");
    const char *fin = rp_s(prov, "finished");
    long long ms = rp_iso_ms(fin && fin[0] ? fin : rp_s(prov, "started"));
    cJSON_Delete(prov);
    if (rc) { free(text); return rc; }
    uf_zip_entry *e = calloc(cr.n_members + 1, sizeof *e);
    if (!e) rc = UF_ERR(err, UF_ENOMEM, NULL, "out of memory");
    for (size_t i = 0; !rc && i <= cr.n_members; i++) {
        if (i == 0) e[i] = (uf_zip_entry){"ro-crate-metadata.json", NULL, cr.json, strlen(cr.json)};
        else e[i] = (uf_zip_entry){cr.members[i - 1].rel, cr.members[i - 1].src, cr.members[i - 1].data, cr.members[i - 1].n};
    }
    if (!rc) rc = kit->zip(zip, e, cr.n_members + 1, ms >= 0 ? ms / 1000 : 0, err);
    *n_files = cr.n_members + 1;
    *has_license = cr.has_license;
    free(e);
    uf_crate_free(&cr);
    free(text);
    return rc;
}

int uf_cli_export_crate(int argc, char **argv, const uf_registry *reg, const uf_report_kit *kit) {
    const char *pos[1], *zip = NULL;
    int npos, help = 0;
    int p = args(argc, argv, "export-crate", pos, 1, &npos, "--zip", &zip, NULL, NULL, &help);
    if (help) { printf("usage: unwrapflow %s\n\n%s", UF_CLI_EXPORT_USAGE, UF_CLI_EXPORT_HELP); return EXIT_OK; }
    if (p >= 0) return p;
    char *dir = absolute(pos[0]), *def = NULL;
    if (dir && !zip) { /* RESULTS.crate.zip beside the folder */
        def = malloc(strlen(dir) + 16);
        if (def) sprintf(def, "%s.crate.zip", dir);
        zip = def;
    }
    uf_error err;
    uf_error_clear(&err);
    size_t n = 0;
    int lic = 0;
    int rc = dir && zip ? export_crate(dir, zip, reg, kit, &err, &n, &lic) : UF_ERR(&err, UF_ENOMEM, NULL, "out of memory");
    if (!rc) {
        printf("wrote '%s' (%zu files)\n", zip, n);
        if (!lic)
            printf("note: the workflow's metadata gives no licence; repositories such as WorkflowHub and Zenodo ask for "
                   "one (add 'metadata: {license: CC-BY-4.0}' or another SPDX identifier to the workflow file)\n");
    }
    free(dir), free(def);
    return rc ? fail(&err) : EXIT_OK;
}
