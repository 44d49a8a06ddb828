/* engine/cli.c: `unwrapflow` commands — run, status, show, dag, validate, stages, schema, gc, fsck;
 * cite, report and export-crate are in engine/cli_results.c — their options and help
 * texts, and the mapping from errors to exit statuses. */
#include "engine/cli.h"

#include <getopt.h>
#include <signal.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <sys/stat.h>
#include <unistd.h>

#include <cjson/cJSON.h>

#include "engine/cache.h"
#include "engine/cli_batch.h"
#include "engine/cli_opts.h"
#include "engine/cli_results.h"
#include "engine/datadir.h"
#include "engine/fs.h"
#include "engine/graph.h"
#include "engine/heap.h"
#include "engine/resources.h"
#include "engine/run.h"
#include "engine/schedule.h"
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
     "  -j N, --jobs N           run up to N stages at once (default: the number of cores); waiting\n"
     "                           stages start longest remaining chain first (by the last run's times)\n"
     "  --mem-limit SIZE         stages running at once need at most SIZE together (8G, 512M;\n"
     "                           default: the machine's memory); a stage's need is its `resources:\n"
     "                           mem`, else its peak memory when it last ran\n"
     "  --dry-run                print what would run, run nothing\n"
     "  --explain                print why each stage runs\n"
     "  --cache DIR              cache folder (default $UNWRAPFLOW_CACHE or .unwrapflow next to the workflow)\n"
     "  --results DIR            results folder (default the workflow's `results:`)\n"
     "  --report                 also write RESULTS/report.html (see 'unwrapflow report')\n"
     "  --publish-all            also publish the outputs the workflow does not list, into\n"
     "                           RESULTS/debug/STAGE/PORT.EXT (else they stay in the cache: see 'show')\n"
     "  --overwrite              replace published files changed by hand since they were published\n"
     "                           (without it they are kept and the run fails; with it each is first\n"
     "                           moved to RESULTS/replaced/TIME/PATH)\n"
     "  --executor slurm         run each stage as a Slurm job (see 'unwrapflow batch --help')\n"},
    {"status", "status WORKFLOW [--set ...] [--var ...] [--target STAGE] [--cache DIR] [--publish-all]",
     "Prints each stage: up to date, or why it would run; then the published files that are not\n"
     "as published: modified (by hand: run keeps them), missing (run publishes them again), or\n"
     "left over (published by an earlier run, no longer by the workflow; with --publish-all,\n"
     "debug/ counts as published).  Runs nothing.\n"},
    {"show", "show WORKFLOW STAGE [PORT] [-o DIR] [--set ...] [--var ...] [--cache DIR]",
     "Prints where STAGE's outputs (or PORT's) are in the cache, for the workflow as it is now,\n"
     "with their types, sizes and published paths.  Runs nothing.\n\n"
     "  -o DIR                   also copy them to DIR/PORT.EXT\n"},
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

/* After a workflow that is not there: where the installed examples are, and how to run one
 * (copied with the data its paths name, as they resolve against the workflow's folder). */
static void note_examples(const char *wf) {
    struct stat sb;
    char dir[4096], p[4400];
    if (!wf || stat(wf, &sb) == 0 || uf_data_dir(dir, sizeof dir) != 0) return;
    const char *base = strrchr(wf, '/');
    base = base ? base + 1 : wf;
    snprintf(p, sizeof p, "%s/workflows/%s%s", dir, base, strstr(base, ".yaml") ? "" : ".yaml");
    if (access(p, R_OK) == 0)
        fprintf(stderr, "  note: '%s' is an example workflow, installed in %s/workflows/; copy it with the data it "
                        "reads and run the copy (its results and cache go next to it):\n"
                        "    cp -r '%s/workflows' '%s/data' . && unwrapflow run workflows/%s\n",
                base, dir, dir, dir, strrchr(p, '/') + 1);
    else fprintf(stderr, "  note: the example workflows are in %s/workflows/\n", dir);
}

/* ---- options ---- */

typedef struct opts {
    const char *positional;
    const char *more[2]; /* `show`'s STAGE and PORT after its WORKFLOW */
    size_t n_more;
    const char **sets, **vars, **targets, **forces;
    size_t n_sets, n_vars, n_targets, n_forces;
    int force_all, jobs, dry_run, explain, help, repair, report, publish_all, overwrite;
    const char *cache, *results, *format, *out_dir;
    double keep_days;
    double mem_limit_mb; /* --mem-limit (0: not given) */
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
enum { O_WF = 1, O_RUN = 2, O_LOAD = 4, O_CACHE = 8, O_TARGET = 16, O_FORMAT = 32, O_GC = 64, O_STAGE = 128, O_FSCK = 256,
       O_SHOW = 512, O_PUBLISH = 1024 };

/* The long options, each with the commands (O_ flags) that take it; getopt_long sees only
 * those of the command at hand, so another command's option is "unknown" there. */
enum { OPT_SET = 256, OPT_VAR, OPT_TARGET, OPT_FORCE, OPT_FORCE_ALL, OPT_DRY_RUN, OPT_EXPLAIN, OPT_REPORT, OPT_CACHE,
       OPT_RESULTS, OPT_FORMAT, OPT_KEEP_DAYS, OPT_REPAIR, OPT_PUBLISH_ALL, OPT_OVERWRITE, OPT_EXECUTOR, OPT_MEM_LIMIT };
static const struct { struct option opt; unsigned want; } kOptions[] = {
    {{"help", no_argument, NULL, 'h'}, ~0u},
    {{"set", required_argument, NULL, OPT_SET}, O_LOAD},
    {{"var", required_argument, NULL, OPT_VAR}, O_LOAD},
    {{"target", required_argument, NULL, OPT_TARGET}, O_TARGET},
    {{"cache", required_argument, NULL, OPT_CACHE}, O_CACHE | O_GC | O_FSCK},
    {{"results", required_argument, NULL, OPT_RESULTS}, O_CACHE},
    {{"format", required_argument, NULL, OPT_FORMAT}, O_FORMAT},
    {{"force", required_argument, NULL, OPT_FORCE}, O_RUN},
    {{"force-all", no_argument, NULL, OPT_FORCE_ALL}, O_RUN},
    {{"dry-run", no_argument, NULL, OPT_DRY_RUN}, O_RUN},
    {{"explain", no_argument, NULL, OPT_EXPLAIN}, O_RUN},
    {{"report", no_argument, NULL, OPT_REPORT}, O_RUN},
    {{"publish-all", no_argument, NULL, OPT_PUBLISH_ALL}, O_PUBLISH},
    {{"overwrite", no_argument, NULL, OPT_OVERWRITE}, O_RUN},
    {{"executor", required_argument, NULL, OPT_EXECUTOR}, O_RUN}, /* engine/cli_batch.c parses run then */
    {{"jobs", required_argument, NULL, 'j'}, O_RUN},
    {{"mem-limit", required_argument, NULL, OPT_MEM_LIMIT}, O_RUN},
    {{"keep-days", required_argument, NULL, OPT_KEEP_DAYS}, O_GC},
    {{"repair", no_argument, NULL, OPT_REPAIR}, O_FSCK},
};
enum { N_OPTIONS = sizeof kOptions / sizeof kOptions[0] };

static int parse(int argc, char **argv, int first, const char *cmd, unsigned allowed, opts *o) {
    memset(o, 0, sizeof *o);
    o->jobs = 0; /* not given: run takes the number of cores, the other commands 1 */
    o->keep_days = 30;
    struct option longs[N_OPTIONS + 1];
    size_t nl = 0;
    for (size_t i = 0; i < N_OPTIONS; i++)
        if ((kOptions[i].want & allowed) || kOptions[i].opt.val == 'h') longs[nl++] = kOptions[i].opt;
    memset(&longs[nl], 0, sizeof longs[nl]);
    /* "-": operands in order (argv is not permuted: the provenance records it as given);
     * ":": a missing value is reported here, not by getopt */
    const char *shorts = allowed & O_RUN ? "-:hj:" : allowed & O_SHOW ? "-:ho:" : "-:h";
    char **av = argv + first - 1; /* getopt skips av[0] */
    int ac = argc - first + 1, c;
    optind = 0; /* a full re-initialisation (GNU): the CLI may be called more than once */
    opterr = 0;
    while ((c = getopt_long(ac, av, shorts, longs, NULL)) != -1) {
        const char *val = optarg;
        switch (c) {
        case 'h': o->help = 1; break;
        case OPT_SET: if (push(&o->sets, &o->n_sets, val)) return EXIT_USAGE; break;
        case OPT_VAR: if (push(&o->vars, &o->n_vars, val)) return EXIT_USAGE; break;
        case OPT_TARGET: if (push(&o->targets, &o->n_targets, val)) return EXIT_USAGE; break;
        case OPT_FORCE: if (push(&o->forces, &o->n_forces, val)) return EXIT_USAGE; break;
        case OPT_FORCE_ALL: o->force_all = 1; break;
        case OPT_DRY_RUN: o->dry_run = 1; break;
        case OPT_EXPLAIN: o->explain = 1; break;
        case OPT_REPORT: o->report = 1; break;
        case OPT_CACHE: o->cache = val; break;
        case OPT_RESULTS: o->results = val; break;
        case OPT_FORMAT: o->format = val; break;
        case OPT_REPAIR: o->repair = 1; break;
        case OPT_PUBLISH_ALL: o->publish_all = 1; break;
        case OPT_OVERWRITE: o->overwrite = 1; break;
        case 'o': o->out_dir = val; break;
        case 'j': {
            char *end;
            long j = strtol(val, &end, 10);
            if (!val[0] || *end || j < 1 || j > 1024) return usage_error("-j needs a number of jobs from 1 to 1024, not '%s'", val, cmd);
            o->jobs = (int)j;
            break;
        }
        case OPT_MEM_LIMIT: {
            double mb = uf_resources_parse_mem(val);
            if (!(mb > 0)) return usage_error("--mem-limit needs a size such as 8G or 512M, not '%s'", val, cmd);
            o->mem_limit_mb = mb;
            break;
        }
        case OPT_KEEP_DAYS: {
            char *end;
            double d = strtod(val, &end);
            if (!val[0] || *end || !(d >= 0)) return usage_error("--keep-days needs a number of days ≥ 0, not '%s'", val, cmd);
            o->keep_days = d;
            break;
        }
        case 1: /* an operand */
            if ((allowed & (O_WF | O_STAGE)) && !o->positional) { o->positional = val; break; }
            if ((allowed & O_SHOW) && o->n_more < 2) { o->more[o->n_more++] = val; break; }
            return usage_error("unexpected argument '%s'", val, cmd);
        case OPT_EXECUTOR: /* routed to engine/cli_batch.c before parsing (uf_cli_wants_executor) */
            return usage_error("option '%s' was not expected here", "--executor", cmd);
        default: /* ':' a missing value; '?' unknown, ambiguous, or a value given to a flag */
            return uf_cli_option_error(c, av, longs, cmd);
        }
    }
    for (int i = optind; i < ac; i++) { /* operands after "--" */
        if ((allowed & (O_WF | O_STAGE)) && !o->positional) o->positional = av[i];
        else if ((allowed & O_SHOW) && o->n_more < 2) o->more[o->n_more++] = av[i];
        else return usage_error("unexpected argument '%s'", av[i], cmd);
    }
    if (!o->help && (allowed & (O_WF | O_STAGE)) && !o->positional)
        return usage_error("%s", allowed & O_WF ? "missing WORKFLOW" : "missing STAGE", cmd);
    if (!o->help && (allowed & O_SHOW) && !o->n_more) return usage_error("%s", "missing STAGE", cmd);
    return -1; /* parsed */
}

/* ---- commands ---- */

static int cmd_run(int argc, char **argv, const uf_registry *reg, const uf_lib_versions *libs, const uf_report_kit *kit,
                   int status) {
    opts o;
    const char *cmd = status ? "status" : "run";
    int p = parse(argc, argv, 2, cmd, O_WF | O_LOAD | O_CACHE | O_TARGET | O_PUBLISH | (status ? 0 : O_RUN), &o);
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
    ro.jobs = o.jobs > 0 ? o.jobs : uf_schedule_cores();
    ro.mem_budget_mb = o.mem_limit_mb;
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
    ro.publish_all = o.publish_all;
    ro.overwrite = o.overwrite;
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
    fflush(stdout);
    if (rc) {
        rc = report(&err);
        note_examples(o.positional);
    }
    opts_free(&o);
    return rc;
}

static int cmd_show(int argc, char **argv, const uf_registry *reg, const uf_lib_versions *libs) {
    opts o;
    int p = parse(argc, argv, 2, "show", O_WF | O_LOAD | O_CACHE | O_SHOW, &o);
    if (p >= 0 || o.help) { opts_free(&o); return p >= 0 ? p : command_help("show"); }
    uf_run_opts ro = {0};
    ro.workflow = o.positional;
    ro.sets = o.sets; ro.n_sets = o.n_sets;
    ro.vars = o.vars; ro.n_vars = o.n_vars;
    ro.targets = &o.more[0]; ro.n_targets = 1; /* plan only what the stage needs */
    ro.jobs = 1;
    ro.status = 1;
    ro.cache_dir = o.cache;
    ro.results_dir = o.results;
    ro.argc = argc, ro.argv = argv;
    ro.out = stdout;
    ro.log_tty = -1;
    ro.libs = libs;
    ro.show_stage = o.more[0];
    ro.show_port = o.n_more > 1 ? o.more[1] : NULL;
    ro.show_dir = o.out_dir;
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
    int rc = wf ? EXIT_OK : report(&err);
    if (!wf) note_examples(o.positional);
    uf_workflow_free(wf);
    opts_free(&o);
    return rc;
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
    if (uf_cache_expect(dir, &err) != 0) { /* gc looks; it does not make a cache */
        opts_free(&o);
        return report(&err);
    }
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
    if (uf_cache_expect(dir, &err) != 0) { /* fsck looks; it does not make a cache */
        opts_free(&o);
        return report(&err);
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
    const uf_reference_version *ref = uf_reference();
    printf("unwrapflow %s (commit %s)\nfollows %s %s (commit %.12s, %s)\nlinked with:\n", uf_engine_version(),
           uf_engine_commit(), ref->name, ref->version, ref->commit, ref->url);
    cJSON *v = uf_versions_json(libs, NULL);
    for (const cJSON *e = v ? v->child : NULL; e; e = e->next) printf("  %-12s %s\n", e->string, e->valuestring);
    char data[4096];
    if (uf_data_dir(data, sizeof data) == 0) printf("example workflows, data and docs: %s\n", data);
    cJSON_Delete(v);
    return EXIT_OK;
}

int uf_main_with_kit(int argc, char **argv, const uf_registry *reg, const uf_lib_versions *libs, const uf_report_kit *kit) {
    (void)uf_heap_for_stages(); /* the stages' children inherit it (heap.h says why) */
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
    if (!strcmp(cmd, "show")) return cmd_show(argc, argv, reg, libs);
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
