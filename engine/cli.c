/* engine/cli.c: `unwrapflow` commands — run, status, dag, validate, stages, schema, gc, fsck;
 * cite, report and export-crate are in engine/cli_results.c — their options and help
 * texts, and the mapping from errors to exit statuses. */
#include "engine/cli.h"

#include <signal.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <sys/stat.h>

#include <cjson/cJSON.h>

#include "engine/cache.h"
#include "engine/cli_batch.h"
#include "engine/cli_results.h"
#include "engine/fs.h"
#include "engine/graph.h"
#include "engine/heap.h"
#include "engine/run.h"
#include "engine/spell.h"
#include "engine/stagectx.h"
#include "engine/workflow.h"

enum { EXIT_OK = 0, EXIT_FAILED = 1, EXIT_USAGE = 2 };

static const struct { const char *name, *usage, *help; } kCommands[] = {
    {"run", "run WORKFLOW [options]",
     "Runs the workflow: every stage whose inputs or params changed, reusing the cache for the rest.\n\n"
     "  --set STAGE.PARAM=VALUE  override a param (repeatable)\n"
     "  --var NAME=VALUE         override a var (repeatable)\n"
     "  --target STAGE           run only STAGE and what it needs (repeatable)\n"
     "  --force STAGE            recompute STAGE even when cached (repeatable)\n"
     "  --force-all              recompute every stage\n"
     "  -j N, --jobs N           run up to N stages at once (default 1)\n"
     "  --dry-run                print what would run, run nothing\n"
     "  --explain                print why each stage runs\n"
     "  --cache DIR              cache folder (default $UNWRAPFLOW_CACHE or .unwrapflow next to the workflow)\n"
     "  --results DIR            results folder (default the workflow's `results:`)\n"
     "  --report                 also write RESULTS/report.html (see 'unwrapflow report')\n"
     "  --executor slurm         run each stage as a Slurm job (see 'unwrapflow batch --help')\n"},
    {"status", "status WORKFLOW [--set ...] [--var ...] [--target STAGE] [--cache DIR]",
     "Prints each stage: up to date, or why it would run.  Runs nothing.\n"},
    {"dag", "dag WORKFLOW [--format dot|mermaid] [--set ...] [--var ...]",
     "Prints the dependency graph as Graphviz dot (default) or a Mermaid flowchart.\n"},
    {"validate", "validate WORKFLOW [--set ...] [--var ...]",
     "Checks the workflow (names, types, ranges, references, cycles) without running it.\n"},
    {"stages", "stages", "Lists the stages this build knows, with their versions.\n"},
    {"schema", "schema STAGE", "Prints a stage's parameters (type, default, range, description) and ports.\n"},
    {"gc", "gc [--cache DIR] [--keep-days N]",
     "Removes cached objects and actions no run used in the last N days (default 30),\n"
     "never what the newest run of a workflow used.\n"},
    {"fsck", "fsck [--cache DIR] [--repair]",
     "Checks the whole cache: every object hashes to its name, every action reads and names\n"
     "objects that are there and intact, every plan state agrees with the actions.  Exit status 1\n"
     "when something is wrong.\n\n"
     "  --repair                 remove what is corrupt, so the next run computes it again\n"},
    {"batch", UF_CLI_BATCH_USAGE, UF_CLI_BATCH_HELP}, /* engine/cli_batch.c */
    {"cite", UF_CLI_CITE_USAGE, UF_CLI_CITE_HELP},
    {"report", UF_CLI_REPORT_USAGE, UF_CLI_REPORT_HELP},
    {"export-crate", UF_CLI_EXPORT_USAGE, UF_CLI_EXPORT_HELP},
};
enum { N_COMMANDS = sizeof kCommands / sizeof kCommands[0] };

static void usage(FILE *f) {
    fprintf(f, "usage: unwrapflow COMMAND [options]\n\ncommands:\n");
    for (size_t i = 0; i < N_COMMANDS; i++) fprintf(f, "  unwrapflow %s\n", kCommands[i].usage);
    fprintf(f, "\n  unwrapflow --version    engine and library versions\n"
               "  unwrapflow COMMAND --help\n\n"
               "exit status: 0 success, 1 a stage failed, 2 usage or workflow error\n");
}

static int command_help(const char *cmd) {
    for (size_t i = 0; i < N_COMMANDS; i++)
        if (strcmp(kCommands[i].name, cmd) == 0) {
            printf("usage: unwrapflow %s\n\n%s", kCommands[i].usage, kCommands[i].help);
            return EXIT_OK;
        }
    return EXIT_USAGE;
}

static int usage_error(const char *fmt, const char *a, const char *cmd) {
    fprintf(stderr, "unwrapflow: error: ");
    fprintf(stderr, fmt, a);
    fprintf(stderr, "\n");
    if (cmd) fprintf(stderr, "see 'unwrapflow %s --help'\n", cmd);
    else fprintf(stderr, "see 'unwrapflow --help'\n");
    return EXIT_USAGE;
}

static int report(const uf_error *err) {
    char buf[4096];
    uf_error_format(err, buf, sizeof buf);
    fprintf(stderr, "unwrapflow: error: %s", buf);
    if (!buf[0] || buf[strlen(buf) - 1] != '\n') fputc('\n', stderr);
    switch (err->code) {
    case UF_ESTAGE: case UF_ECANCEL: case UF_ENOSPC: return EXIT_FAILED;
    default: return EXIT_USAGE;
    }
}

/* ---- options ---- */

typedef struct opts {
    const char *positional;
    const char **sets, **vars, **targets, **forces;
    size_t n_sets, n_vars, n_targets, n_forces;
    int force_all, jobs, dry_run, explain, help, repair, report;
    const char *cache, *results, *format;
    double keep_days;
} opts;

static int push(const char ***list, size_t *n, const char *v) {
    const char **l = realloc(*list, (*n + 1) * sizeof *l);
    if (!l) return -1;
    l[(*n)++] = v;
    *list = l;
    return 0;
}

static void opts_free(opts *o) {
    free(o->sets);
    free(o->vars);
    free(o->targets);
    free(o->forces);
}

/* Which options a command takes. */
enum { O_WF = 1, O_RUN = 2, O_LOAD = 4, O_CACHE = 8, O_TARGET = 16, O_FORMAT = 32, O_GC = 64, O_STAGE = 128, O_FSCK = 256 };

static int parse(int argc, char **argv, int first, const char *cmd, unsigned allowed, opts *o) {
    memset(o, 0, sizeof *o);
    o->jobs = 1;
    o->keep_days = 30;
    for (int i = first; i < argc; i++) {
        const char *a = argv[i], *val = NULL;
        char name[64];
        const char *eq = strncmp(a, "--", 2) == 0 ? strchr(a, '=') : NULL;
        if (eq && (size_t)(eq - a) < sizeof name) {
            memcpy(name, a, (size_t)(eq - a));
            name[eq - a] = '\0';
            val = eq + 1;
        } else {
            snprintf(name, sizeof name, "%s", a);
        }
#define WANT(flag) (allowed & (flag))
#define VALUE()                                                                       \
    do {                                                                              \
        if (!val) {                                                                   \
            if (i + 1 >= argc) return usage_error("option '%s' needs a value", name, cmd); \
            val = argv[++i];                                                          \
        }                                                                             \
    } while (0)
        if (!strcmp(name, "--help") || !strcmp(name, "-h")) { o->help = 1; continue; }
        if (WANT(O_LOAD) && !strcmp(name, "--set")) { VALUE(); if (push(&o->sets, &o->n_sets, val)) return EXIT_USAGE; continue; }
        if (WANT(O_LOAD) && !strcmp(name, "--var")) { VALUE(); if (push(&o->vars, &o->n_vars, val)) return EXIT_USAGE; continue; }
        if (WANT(O_TARGET) && !strcmp(name, "--target")) { VALUE(); if (push(&o->targets, &o->n_targets, val)) return EXIT_USAGE; continue; }
        if (WANT(O_CACHE) && !strcmp(name, "--cache")) { VALUE(); o->cache = val; continue; }
        if (WANT(O_CACHE) && !strcmp(name, "--results")) { VALUE(); o->results = val; continue; }
        if (WANT(O_FORMAT) && !strcmp(name, "--format")) { VALUE(); o->format = val; continue; }
        if (WANT(O_RUN)) {
            if (!strcmp(name, "--force")) { VALUE(); if (push(&o->forces, &o->n_forces, val)) return EXIT_USAGE; continue; }
            if (!strcmp(name, "--force-all")) { o->force_all = 1; continue; }
            if (!strcmp(name, "--dry-run")) { o->dry_run = 1; continue; }
            if (!strcmp(name, "--explain")) { o->explain = 1; continue; }
            if (!strcmp(name, "--report")) { o->report = 1; continue; }
            if (!strcmp(name, "-j") || !strcmp(name, "--jobs") || (!strncmp(a, "-j", 2) && a[2] >= '0' && a[2] <= '9')) {
                if (a[1] == 'j' && a[2]) val = a + 2;
                VALUE();
                char *end;
                long j = strtol(val, &end, 10);
                if (*end || j < 1 || j > 1024) return usage_error("-j needs a number of jobs from 1 to 1024, not '%s'", val, cmd);
                o->jobs = (int)j;
                continue;
            }
        }
        if (WANT(O_GC) && !strcmp(name, "--keep-days")) {
            VALUE();
            char *end;
            double d = strtod(val, &end);
            if (*end || !(d >= 0)) return usage_error("--keep-days needs a number of days ≥ 0, not '%s'", val, cmd);
            o->keep_days = d;
            continue;
        }
        if ((WANT(O_GC) || WANT(O_FSCK)) && !strcmp(name, "--cache")) { VALUE(); o->cache = val; continue; }
        if (WANT(O_FSCK) && !strcmp(name, "--repair")) { o->repair = 1; continue; }
        if (a[0] == '-' && a[1]) return usage_error("unknown option '%s'", a, cmd);
        if ((WANT(O_WF) || WANT(O_STAGE)) && !o->positional) { o->positional = a; continue; }
        return usage_error("unexpected argument '%s'", a, cmd);
#undef WANT
#undef VALUE
    }
    if (!o->help && (allowed & (O_WF | O_STAGE)) && !o->positional)
        return usage_error("%s", allowed & O_WF ? "missing WORKFLOW" : "missing STAGE", cmd);
    return -1; /* parsed */
}

/* ---- commands ---- */

static int cmd_run(int argc, char **argv, const uf_registry *reg, const uf_lib_versions *libs, const uf_report_kit *kit,
                   int status) {
    opts o;
    const char *cmd = status ? "status" : "run";
    int p = parse(argc, argv, 2, cmd, O_WF | O_LOAD | O_CACHE | O_TARGET | (status ? 0 : O_RUN), &o);
    if (p >= 0 || o.help) {
        opts_free(&o);
        return p >= 0 ? p : command_help(cmd);
    }
    uf_run_opts ro = {0};
    ro.workflow = o.positional;
    ro.sets = o.sets; ro.n_sets = o.n_sets;
    ro.vars = o.vars; ro.n_vars = o.n_vars;
    ro.targets = o.targets; ro.n_targets = o.n_targets;
    ro.forces = o.forces; ro.n_forces = o.n_forces;
    ro.force_all = o.force_all;
    ro.jobs = o.jobs;
    ro.dry_run = o.dry_run;
    ro.status = status;
    ro.explain = o.explain;
    ro.cache_dir = o.cache;
    ro.results_dir = o.results;
    ro.argc = argc;
    ro.argv = argv;
    ro.out = stdout;
    ro.log = stderr;
    ro.log_tty = -1;
    ro.libs = libs;
    ro.report = o.report;
    ro.kit = kit;
    /* a big workflow (some 600 stages and more): its no-op rerun is mostly fresh memory */
    struct stat sb;
    if (ro.workflow && stat(ro.workflow, &sb) == 0 && sb.st_size >= (64 << 10)) ro.heap_tuned = uf_heap_prepare((size_t)64 << 20);
    /* a reader that goes away (`run ... | head -1`) must not kill the run before its
     * provenance: writes then fail with EPIPE, and the executor, which keeps SIGPIPE
     * blocked while stages run, still reads it and cancels (exec.c) */
    signal(SIGPIPE, SIG_IGN);
    uf_error err;
    uf_error_clear(&err);
    int rc = uf_run(&ro, reg, &err);
    opts_free(&o);
    fflush(stdout);
    return rc ? report(&err) : EXIT_OK;
}

static uf_workflow *load(const opts *o, const uf_registry *reg, uf_error *err) {
    uf_load_opts lo = {o->sets, o->n_sets, o->vars, o->n_vars, NULL, NULL};
    return uf_workflow_load(o->positional, &lo, reg, err);
}

static int cmd_dag(int argc, char **argv, const uf_registry *reg) {
    opts o;
    int p = parse(argc, argv, 2, "dag", O_WF | O_LOAD | O_FORMAT, &o);
    if (p >= 0 || o.help) { opts_free(&o); return p >= 0 ? p : command_help("dag"); }
    uf_error err;
    uf_error_clear(&err);
    uf_workflow *wf = load(&o, reg, &err);
    int rc = wf ? uf_dag_write(wf, o.format ? o.format : "dot", stdout, &err) : err.code;
    uf_workflow_free(wf);
    opts_free(&o);
    return rc ? report(&err) : EXIT_OK;
}

static int cmd_validate(int argc, char **argv, const uf_registry *reg) {
    opts o;
    int p = parse(argc, argv, 2, "validate", O_WF | O_LOAD, &o);
    if (p >= 0 || o.help) { opts_free(&o); return p >= 0 ? p : command_help("validate"); }
    uf_error err;
    uf_error_clear(&err);
    uf_workflow *wf = load(&o, reg, &err);
    if (wf) printf("%s: ok (%zu stage%s)\n", o.positional, wf->n_stages, wf->n_stages == 1 ? "" : "s");
    uf_workflow_free(wf);
    opts_free(&o);
    return wf ? EXIT_OK : report(&err);
}

static int cmd_stages(int argc, char **argv, const uf_registry *reg) {
    opts o;
    int p = parse(argc, argv, 2, "stages", 0, &o);
    opts_free(&o);
    if (p >= 0 || o.help) return p >= 0 ? p : command_help("stages");
    size_t w = 0;
    for (size_t i = 0; i < reg->n_stages; i++) w = strlen(reg->stages[i].name) > w ? strlen(reg->stages[i].name) : w;
    for (size_t i = 0; i < reg->n_stages; i++)
        printf("%-*s  v%-3d %s\n", (int)w, reg->stages[i].name, reg->stages[i].version,
               reg->stages[i].summary ? reg->stages[i].summary : "");
    return EXIT_OK;
}

static void print_ports(const char *title, const uf_port *ports) {
    printf("\n%s:\n", title);
    if (!ports || !ports[0].name) { printf("  (none)\n"); return; }
    for (size_t i = 0; ports[i].name; i++)
        printf("  %-22s %-7s %s%s\n", ports[i].name, ports[i].type, ports[i].flags & UF_PORT_OPTIONAL ? "(optional) " : "",
               ports[i].summary ? ports[i].summary : "");
}

static int cmd_schema(int argc, char **argv, const uf_registry *reg) {
    opts o;
    int p = parse(argc, argv, 2, "schema", O_STAGE, &o);
    if (p >= 0 || o.help) { opts_free(&o); return p >= 0 ? p : command_help("schema"); }
    const uf_stage *st = uf_registry_stage(reg, o.positional);
    if (!st) {
        const char **names = calloc(reg->n_stages + 1, sizeof *names);
        for (size_t i = 0; names && i < reg->n_stages; i++) names[i] = reg->stages[i].name;
        const char *close = names ? uf_spell_closest(o.positional, names, reg->n_stages) : NULL;
        fprintf(stderr, "unwrapflow: error: unknown stage '%s'\n", o.positional);
        if (close) fprintf(stderr, "  note: did you mean '%s'?\n", close);
        free(names);
        opts_free(&o);
        return EXIT_USAGE;
    }
    printf("%s (version %d): %s\n\nparameters:\n", st->name, st->version, st->summary ? st->summary : "");
    const char *text = uf_registry_schema(reg, st->name);
    cJSON *s = text ? cJSON_Parse(text) : NULL;
    const cJSON *props = cJSON_GetObjectItemCaseSensitive(s, "properties");
    const cJSON *req = cJSON_GetObjectItemCaseSensitive(s, "required");
    if (!props || !props->child) printf("  (none)\n");
    for (const cJSON *pr = props ? props->child : NULL; pr; pr = pr->next) {
        char line[1024];
        size_t k = 0;
        const cJSON *type = cJSON_GetObjectItemCaseSensitive(pr, "type");
        char *tj = cJSON_IsString(type) ? NULL : cJSON_PrintUnformatted(type);
        k += (size_t)snprintf(line + k, sizeof line - k, "%s", cJSON_IsString(type) ? type->valuestring : tj ? tj : "any");
        free(tj);
        const cJSON *fmt = cJSON_GetObjectItemCaseSensitive(pr, "format");
        if (cJSON_IsString(fmt) && !strcmp(fmt->valuestring, "input-file")) k += (size_t)snprintf(line + k, sizeof line - k, ", input file");
        int required = 0;
        for (const cJSON *r = req ? req->child : NULL; r; r = r->next) required |= cJSON_IsString(r) && !strcmp(r->valuestring, pr->string);
        if (required) k += (size_t)snprintf(line + k, sizeof line - k, ", required");
        static const char *const kKeys[] = {"default", "minimum", "exclusiveMinimum", "maximum", "exclusiveMaximum", "enum"};
        for (size_t q = 0; q < sizeof kKeys / sizeof kKeys[0] && k < sizeof line; q++) {
            const cJSON *v = cJSON_GetObjectItemCaseSensitive(pr, kKeys[q]);
            if (!v) continue;
            char *vj = cJSON_PrintUnformatted(v);
            k += (size_t)snprintf(line + k, sizeof line - k, ", %s %s", kKeys[q], vj ? vj : "?");
            free(vj);
        }
        const cJSON *d = cJSON_GetObjectItemCaseSensitive(pr, "description");
        printf("  %-22s %s\n", pr->string, line);
        if (cJSON_IsString(d)) printf("  %-22s %s\n", "", d->valuestring);
    }
    cJSON_Delete(s);
    print_ports("inputs", st->inputs);
    print_ports("outputs", st->outputs);
    opts_free(&o);
    return EXIT_OK;
}

static int cmd_gc(int argc, char **argv) {
    opts o;
    int p = parse(argc, argv, 2, "gc", O_GC, &o);
    if (p >= 0 || o.help) { opts_free(&o); return p >= 0 ? p : command_help("gc"); }
    const char *env = getenv("UNWRAPFLOW_CACHE");
    const char *dir = o.cache ? o.cache : env && env[0] ? env : ".unwrapflow";
    uf_error err;
    uf_error_clear(&err);
    uf_cache *c = uf_cache_open(dir, &err);
    uf_gc_stats s = {0};
    int rc = c ? uf_cache_gc(c, o.keep_days, &s, &err) : err.code;
    uf_cache_close(c);
    opts_free(&o);
    if (rc) return report(&err);
    printf("gc %s: removed %zu action%s, %zu object%s and %zu state file%s (%.1f MB), kept %zu actions and %zu "
           "objects\n", dir, s.actions_removed, s.actions_removed == 1 ? "" : "s", s.objects_removed,
           s.objects_removed == 1 ? "" : "s", s.state_removed, s.state_removed == 1 ? "" : "s",
           (double)s.bytes_freed / 1e6, s.actions_kept, s.objects_kept);
    return EXIT_OK;
}

static void print_problem(void *ctx, const char *problem, int repaired) {
    (void)ctx;
    printf("  %s%s\n", problem, repaired ? " (removed)" : "");
}

static int cmd_fsck(int argc, char **argv) {
    opts o;
    int p = parse(argc, argv, 2, "fsck", O_FSCK, &o);
    if (p >= 0 || o.help) { opts_free(&o); return p >= 0 ? p : command_help("fsck"); }
    const char *env = getenv("UNWRAPFLOW_CACHE");
    const char *dir = o.cache ? o.cache : env && env[0] ? env : ".unwrapflow";
    uf_error err;
    uf_error_clear(&err);
    struct stat sb;
    if (stat(dir, &sb) != 0) { /* fsck looks; it does not make a cache */
        opts_free(&o);
        return usage_error("no cache at '%s'", dir, "fsck");
    }
    uf_cache *c = uf_cache_open(dir, &err);
    uf_fsck_stats s = {0};
    int rc = c ? uf_cache_fsck(c, o.repair, print_problem, NULL, &s, &err) : err.code;
    uf_cache_close(c);
    int repair = o.repair;
    opts_free(&o);
    if (rc) return report(&err);
    printf("fsck %s: %zu object%s, %zu action%s and %zu plan state%s checked: ", dir, s.objects, s.objects == 1 ? "" : "s",
           s.actions, s.actions == 1 ? "" : "s", s.states, s.states == 1 ? "" : "s");
    if (!s.problems) printf("no problems\n");
    else printf("%zu problem%s, %zu removed%s\n", s.problems, s.problems == 1 ? "" : "s", s.repaired,
                repair || !s.problems ? "" : " (run with --repair to remove them)");
    return s.problems > s.repaired ? EXIT_FAILED : EXIT_OK;
}

static int cmd_version(const uf_lib_versions *libs) {
    printf("unwrapflow %s (commit %s)\n", uf_engine_version(), uf_engine_commit());
    cJSON *v = uf_versions_json(libs, NULL);
    for (const cJSON *e = v ? v->child : NULL; e; e = e->next) printf("  %-10s %s\n", e->string, e->valuestring);
    cJSON_Delete(v);
    return EXIT_OK;
}

int uf_main_with_kit(int argc, char **argv, const uf_registry *reg, const uf_lib_versions *libs, const uf_report_kit *kit) {
    if (argc < 2) {
        usage(stderr);
        return EXIT_USAGE;
    }
    const char *cmd = argv[1];
    if (!strcmp(cmd, "--help") || !strcmp(cmd, "-h")) { usage(stdout); return EXIT_OK; }
    if (!strcmp(cmd, "help")) {
        if (argc > 2 && command_help(argv[2]) == EXIT_OK) return EXIT_OK;
        usage(argc > 2 ? stderr : stdout);
        return argc > 2 ? EXIT_USAGE : EXIT_OK;
    }
    if (!strcmp(cmd, "--version") || !strcmp(cmd, "version")) return cmd_version(libs);
    /* batch, run --executor slurm and the jobs' hidden _job: engine/cli_batch.c */
    if (!strcmp(cmd, "batch")) return uf_cli_batch(argc, argv, reg, libs, kit);
    if (!strcmp(cmd, "_job")) return uf_cli_job(argc, argv, reg, libs);
    if (!strcmp(cmd, "run") && uf_cli_wants_executor(argc, argv)) return uf_cli_run_executor(argc, argv, reg, libs, kit);
    if (!strcmp(cmd, "run")) return cmd_run(argc, argv, reg, libs, kit, 0);
    if (!strcmp(cmd, "status")) return cmd_run(argc, argv, reg, libs, kit, 1);
    if (!strcmp(cmd, "dag")) return cmd_dag(argc, argv, reg);
    if (!strcmp(cmd, "validate")) return cmd_validate(argc, argv, reg);
    if (!strcmp(cmd, "stages")) return cmd_stages(argc, argv, reg);
    if (!strcmp(cmd, "schema")) return cmd_schema(argc, argv, reg);
    if (!strcmp(cmd, "gc")) return cmd_gc(argc, argv);
    if (!strcmp(cmd, "fsck")) return cmd_fsck(argc, argv);
    if (!strcmp(cmd, "cite")) return uf_cli_cite(argc, argv, reg);
    if (!strcmp(cmd, "report")) return uf_cli_report(argc, argv, reg, kit);
    if (!strcmp(cmd, "export-crate")) return uf_cli_export_crate(argc, argv, reg, kit);
    const char *names[N_COMMANDS];
    for (size_t i = 0; i < N_COMMANDS; i++) names[i] = kCommands[i].name;
    const char *close = uf_spell_closest(cmd, names, N_COMMANDS);
    fprintf(stderr, "unwrapflow: error: unknown command '%s'\n", cmd);
    if (close) fprintf(stderr, "  note: did you mean '%s'?\n", close);
    fprintf(stderr, "see 'unwrapflow --help'\n");
    return EXIT_USAGE;
}

int uf_main_with_versions(int argc, char **argv, const uf_registry *reg, const uf_lib_versions *libs) {
    return uf_main_with_kit(argc, argv, reg, libs, NULL);
}

int uf_main(int argc, char **argv, const uf_registry *reg) {
    return uf_main_with_versions(argc, argv, reg, NULL);
}
