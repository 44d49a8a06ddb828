/* engine/cli_batch.c: the options of `unwrapflow batch` and `run --executor slurm`. */
#include "engine/cli_batch.h"

#include <limits.h>
#include <signal.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <unistd.h>

#include "engine/batch.h"
#include "engine/cli_opts.h"
#include "engine/resources.h"
#include "engine/slurm.h"

enum { EXIT_OK = 0, EXIT_FAILED = 1, EXIT_USAGE = 2, EXIT_DATASETS = 10 };

typedef struct list {
    const char **v;
    size_t n;
} list;

static int push(list *l, const char *s) {
    const char **v = realloc(l->v, (l->n + 1) * sizeof *v);
    if (!v) return -1;
    v[l->n++] = s;
    l->v = v;
    return 0;
}

typedef struct bopts {
    const char *workflow, *var_from, *cache, *results, *summary, *executor;
    list datasets, sets, vars, targets, forces, sbatch;
    int force_all, jobs, max_jobs, report, help, publish_all, overwrite;
    double mem_mb, poll_s;
} bopts;

static void bopts_free(bopts *o) {
    free(o->datasets.v), free(o->sets.v), free(o->vars.v), free(o->targets.v), free(o->forces.v), free(o->sbatch.v);
}

static int usage_error(const char *cmd, const char *fmt, const char *a) {
    fprintf(stderr, "unwrapflow: error: ");
    fprintf(stderr, fmt, a);
    fprintf(stderr, "\nsee 'unwrapflow %s --help'\n", cmd);
    return EXIT_USAGE;
}

/* The long options; batch-only ones are not offered to `run --executor` (unknown there). */
enum { OPT_SET = 256, OPT_VAR, OPT_TARGET, OPT_FORCE, OPT_FORCE_ALL, OPT_REPORT, OPT_CACHE, OPT_RESULTS, OPT_EXECUTOR,
       OPT_SLURM_ARG, OPT_SLURM_MAX_JOBS, OPT_SLURM_POLL, OPT_PUBLISH_ALL, OPT_OVERWRITE, OPT_DRY_RUN, OPT_EXPLAIN,
       OPT_VAR_FROM, OPT_SUMMARY, OPT_MEM_LIMIT };
static const struct { struct option opt; int batch_only; } kOptions[] = {
    {{"help", no_argument, NULL, 'h'}, 0},
    {{"set", required_argument, NULL, OPT_SET}, 0},
    {{"var", required_argument, NULL, OPT_VAR}, 0},
    {{"target", required_argument, NULL, OPT_TARGET}, 0},
    {{"force", required_argument, NULL, OPT_FORCE}, 0},
    {{"force-all", no_argument, NULL, OPT_FORCE_ALL}, 0},
    {{"report", no_argument, NULL, OPT_REPORT}, 0},
    {{"cache", required_argument, NULL, OPT_CACHE}, 0},
    {{"results", required_argument, NULL, OPT_RESULTS}, 0},
    {{"jobs", required_argument, NULL, 'j'}, 0},
    {{"executor", required_argument, NULL, OPT_EXECUTOR}, 0},
    {{"slurm-arg", required_argument, NULL, OPT_SLURM_ARG}, 0},
    {{"slurm-max-jobs", required_argument, NULL, OPT_SLURM_MAX_JOBS}, 0},
    {{"slurm-poll", required_argument, NULL, OPT_SLURM_POLL}, 0},
    {{"publish-all", no_argument, NULL, OPT_PUBLISH_ALL}, 0},
    {{"overwrite", no_argument, NULL, OPT_OVERWRITE}, 0},
    {{"dry-run", no_argument, NULL, OPT_DRY_RUN}, 0}, /* refused with words, not "unknown" */
    {{"explain", no_argument, NULL, OPT_EXPLAIN}, 0},
    {{"var-from", required_argument, NULL, OPT_VAR_FROM}, 1},
    {{"summary", required_argument, NULL, OPT_SUMMARY}, 1},
    {{"mem-limit", required_argument, NULL, OPT_MEM_LIMIT}, 1},
};
enum { N_OPTIONS = sizeof kOptions / sizeof kOptions[0] };

static int operand(bopts *o, int single, const char *cmd, const char *a) {
    if (!o->workflow) { o->workflow = a; return -1; }
    if (single) return usage_error(cmd, "unexpected argument '%s'", a);
    return push(&o->datasets, a) ? EXIT_FAILED : -1;
}

/* One option's value into o; -1 when taken, else an exit status. */
static int take(int c, const char *val, int single, const char *cmd, bopts *o) {
    char *end;
    switch (c) {
    case 'h': o->help = 1; return -1;
    case OPT_SET: return push(&o->sets, val) ? EXIT_FAILED : -1;
    case OPT_VAR: return push(&o->vars, val) ? EXIT_FAILED : -1;
    case OPT_TARGET: return push(&o->targets, val) ? EXIT_FAILED : -1;
    case OPT_FORCE: return push(&o->forces, val) ? EXIT_FAILED : -1;
    case OPT_SLURM_ARG: return push(&o->sbatch, val) ? EXIT_FAILED : -1;
    case OPT_FORCE_ALL: o->force_all = 1; return -1;
    case OPT_REPORT: o->report = 1; return -1;
    case OPT_PUBLISH_ALL: o->publish_all = 1; return -1;
    case OPT_OVERWRITE: o->overwrite = 1; return -1;
    case OPT_CACHE: o->cache = val; return -1;
    case OPT_RESULTS: o->results = val; return -1;
    case OPT_VAR_FROM: o->var_from = val; return -1;
    case OPT_SUMMARY: o->summary = val; return -1;
    case OPT_DRY_RUN: case OPT_EXPLAIN: /* the plan is each dataset's: no joint one to print */
        fprintf(stderr, "unwrapflow: error: option '%s' is not supported with %s\n"
                        "  note: 'unwrapflow run DATASET --dry-run --explain' (without --executor) prints what would run "
                        "for one dataset, and why\nsee 'unwrapflow %s --help'\n",
                c == OPT_DRY_RUN ? "--dry-run" : "--explain", single ? "--executor" : "batch", cmd);
        return EXIT_USAGE;
    case OPT_EXECUTOR:
        if (strcmp(val, "local") && strcmp(val, "slurm")) return usage_error(cmd, "--executor is 'local' or 'slurm', not '%s'", val);
        o->executor = val;
        return -1;
    case 'j': case OPT_SLURM_MAX_JOBS: {
        long j = strtol(val, &end, 10);
        if (!val[0] || *end || j < 1 || j > 100000) return usage_error(cmd, "expected a number from 1 to 100000, not '%s'", val);
        *(c == 'j' ? &o->jobs : &o->max_jobs) = (int)j;
        return -1;
    }
    case OPT_SLURM_POLL: {
        double s = strtod(val, &end);
        if (!val[0] || *end || !(s >= 0.05 && s <= 600)) return usage_error(cmd, "--slurm-poll needs seconds from 0.05 to 600, not '%s'", val);
        o->poll_s = s;
        return -1;
    }
    case OPT_MEM_LIMIT:
        if ((o->mem_mb = uf_resources_parse_mem(val)) <= 0)
            return usage_error(cmd, "--mem-limit needs a size such as 8G or 512M, not '%s'", val);
        return -1;
    default: return usage_error(cmd, "%s", "internal: an option without a meaning");
    }
}

/* Parses argv[2..] with getopt_long as engine/cli.c does (engine/cli_opts.h); single: `run`
 * (no DATASET, no batch-only options).  Returns -1 when parsed, else an exit status. */
static int parse(int argc, char **argv, int single, bopts *o) {
    const char *cmd = single ? "run" : "batch";
    memset(o, 0, sizeof *o);
    struct option longs[N_OPTIONS + 1];
    size_t nl = 0;
    for (size_t i = 0; i < N_OPTIONS; i++)
        if (!single || !kOptions[i].batch_only) longs[nl++] = kOptions[i].opt;
    memset(&longs[nl], 0, sizeof longs[nl]);
    char **av = argv + 1; /* getopt skips av[0]; argv is not permuted (the provenance records it) */
    int ac = argc - 1, c, rc;
    optind = 0; /* a full re-initialisation (GNU) */
    opterr = 0;
    while ((c = getopt_long(ac, av, "-:hj:", longs, NULL)) != -1) {
        if (c == ':' || c == '?') return uf_cli_option_error(c, av, longs, cmd);
        rc = c == 1 ? operand(o, single, cmd, optarg) : take(c, optarg, single, cmd, o);
        if (rc >= 0) return rc;
    }
    for (int i = optind; i < ac; i++) /* operands after "--" */
        if ((rc = operand(o, single, cmd, av[i])) >= 0) return rc;
    if (!o->help && !o->workflow) return usage_error(cmd, "%s", "missing WORKFLOW");
    return -1;
}

static int report_error(const uf_error *err) {
    char buf[4096];
    uf_error_format(err, buf, sizeof buf);
    fprintf(stderr, "unwrapflow: error: %s", buf);
    if (!buf[0] || buf[strlen(buf) - 1] != '\n') fputc('\n', stderr);
    switch (err->code) {
    case UF_ESTAGE: case UF_ECANCEL: case UF_ENOSPC: case UF_EIO: return EXIT_FAILED;
    default: return EXIT_USAGE;
    }
}

static int run_batch(int argc, char **argv, const uf_registry *reg, const uf_lib_versions *libs,
                     const struct uf_report_kit *kit, int single) {
    bopts o;
    int p = parse(argc, argv, single, &o);
    if (p >= 0 || o.help) {
        if (o.help) printf("usage: unwrapflow %s\n\n%s", UF_CLI_BATCH_USAGE, UF_CLI_BATCH_HELP);
        bopts_free(&o);
        return p >= 0 ? p : EXIT_OK;
    }
    char self[PATH_MAX];
    ssize_t n = readlink("/proc/self/exe", self, sizeof self - 1);
    self[n > 0 ? n : 0] = '\0';
    uf_batch_opts bo = {0};
    bo.workflow = o.workflow;
    bo.datasets = o.datasets.v, bo.n_datasets = o.datasets.n;
    bo.var_from = o.var_from;
    bo.sets = o.sets.v, bo.n_sets = o.sets.n;
    bo.vars = o.vars.v, bo.n_vars = o.vars.n;
    bo.targets = o.targets.v, bo.n_targets = o.targets.n;
    bo.forces = o.forces.v, bo.n_forces = o.forces.n;
    bo.force_all = o.force_all;
    bo.jobs = single && o.jobs <= 0 ? 1 : o.jobs;
    bo.mem_budget_mb = o.mem_mb;
    bo.cache_dir = o.cache;
    bo.results_dir = o.results;
    bo.summary_dir = o.summary;
    bo.single = single;
    bo.slurm = o.executor && !strcmp(o.executor, "slurm");
    bo.slurm_opts.max_jobs = o.max_jobs;
    bo.slurm_opts.poll_s = o.poll_s;
    bo.slurm_opts.self = self;
    bo.slurm_opts.sbatch = o.sbatch.v, bo.slurm_opts.n_sbatch = o.sbatch.n;
    bo.argc = argc, bo.argv = argv;
    bo.out = stdout, bo.log = stderr, bo.log_tty = -1;
    bo.libs = libs, bo.kit = kit, bo.report = o.report;
    bo.publish_all = o.publish_all, bo.overwrite = o.overwrite;
    signal(SIGPIPE, SIG_IGN);
    uf_error err;
    uf_error_clear(&err);
    size_t n_failed = 0;
    int rc = uf_batch(&bo, reg, &n_failed, &err);
    bopts_free(&o);
    fflush(stdout);
    if (rc) return report_error(&err);
    if (single || n_failed == 0) return EXIT_OK;
    return EXIT_DATASETS + (int)(n_failed > 100 ? 100 : n_failed);
}

int uf_cli_batch(int argc, char **argv, const uf_registry *reg, const uf_lib_versions *libs,
                 const struct uf_report_kit *kit) {
    return run_batch(argc, argv, reg, libs, kit, 0);
}

int uf_cli_wants_executor(int argc, char **argv) {
    /* as getopt_long reads run's options: "--executor", "--executor=...", or a prefix of it
     * that is no other option's ("--exe"; "--ex" is ambiguous with --explain), before "--" */
    for (int i = 2; i < argc && strcmp(argv[i], "--"); i++) {
        const char *a = argv[i];
        size_t n = strncmp(a, "--", 2) ? 0 : strcspn(a + 2, "=");
        if (n >= 3 && n <= 8 && !strncmp(a + 2, "executor", n)) return 1;
    }
    return 0;
}

int uf_cli_run_executor(int argc, char **argv, const uf_registry *reg, const uf_lib_versions *libs,
                        const struct uf_report_kit *kit) {
    return run_batch(argc, argv, reg, libs, kit, 1);
}

int uf_cli_job(int argc, char **argv, const uf_registry *reg, const uf_lib_versions *libs) {
    if (argc != 3) {
        fprintf(stderr, "usage: unwrapflow _job DESCRIPTION.json  (run by the Slurm executor's jobs)\n");
        return EXIT_USAGE;
    }
    return uf_slurm_job_main(argv[2], reg, libs);
}
