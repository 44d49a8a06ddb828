/* engine/cli_batch.c: the options of `unwrapflow batch` and `run --executor slurm`. */
#include "engine/cli_batch.h"

#include <limits.h>
#include <signal.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <unistd.h>

#include "engine/batch.h"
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
    int force_all, jobs, max_jobs, report, help;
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

/* Parses argv[2..]; single: `run` (no DATASET, no batch-only options).  Returns -1 when
 * parsed, else an exit status. */
static int parse(int argc, char **argv, int single, bopts *o) {
    const char *cmd = single ? "run" : "batch";
    memset(o, 0, sizeof *o);
    for (int i = 2; i < argc; i++) {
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
        if (!strncmp(a, "-j", 2) && a[2] >= '0' && a[2] <= '9') snprintf(name, sizeof name, "-j"), val = a + 2;
#define IS(s) (!strcmp(name, s))
#define VALUE()                                                                            \
    do {                                                                                   \
        if (!val) {                                                                        \
            if (i + 1 >= argc) return usage_error(cmd, "option '%s' needs a value", name); \
            val = argv[++i];                                                               \
        }                                                                                  \
    } while (0)
        if (IS("--help") || IS("-h")) { o->help = 1; continue; }
        if (IS("--set")) { VALUE(); if (push(&o->sets, val)) return EXIT_FAILED; continue; }
        if (IS("--var")) { VALUE(); if (push(&o->vars, val)) return EXIT_FAILED; continue; }
        if (IS("--target")) { VALUE(); if (push(&o->targets, val)) return EXIT_FAILED; continue; }
        if (IS("--force")) { VALUE(); if (push(&o->forces, val)) return EXIT_FAILED; continue; }
        if (IS("--force-all")) { o->force_all = 1; continue; }
        if (IS("--report")) { o->report = 1; continue; }
        if (IS("--cache")) { VALUE(); o->cache = val; continue; }
        if (IS("--results")) { VALUE(); o->results = val; continue; }
        if (IS("--executor")) {
            VALUE();
            if (strcmp(val, "local") && strcmp(val, "slurm"))
                return usage_error(cmd, "--executor is 'local' or 'slurm', not '%s'", val);
            o->executor = val;
            continue;
        }
        if (IS("--slurm-arg")) { VALUE(); if (push(&o->sbatch, val)) return EXIT_FAILED; continue; }
        if (IS("--slurm-max-jobs") || IS("-j") || IS("--jobs")) {
            VALUE();
            char *end;
            long j = strtol(val, &end, 10);
            if (*end || j < 1 || j > 100000) return usage_error(cmd, "expected a number from 1 to 100000, not '%s'", val);
            if (IS("--slurm-max-jobs")) o->max_jobs = (int)j;
            else o->jobs = (int)j;
            continue;
        }
        if (IS("--slurm-poll")) {
            VALUE();
            char *end;
            double s = strtod(val, &end);
            if (*end || !(s >= 0.05 && s <= 600)) return usage_error(cmd, "--slurm-poll needs seconds from 0.05 to 600, not '%s'", val);
            o->poll_s = s;
            continue;
        }
        if (!single && IS("--var-from")) { VALUE(); o->var_from = val; continue; }
        if (!single && IS("--summary")) { VALUE(); o->summary = val; continue; }
        if (!single && IS("--mem-limit")) {
            VALUE();
            if ((o->mem_mb = uf_resources_parse_mem(val)) <= 0)
                return usage_error(cmd, "--mem-limit needs a size such as 8G or 512M, not '%s'", val);
            continue;
        }
        if (a[0] == '-' && a[1]) return usage_error(cmd, "unknown option '%s'", a);
        if (!o->workflow) { o->workflow = a; continue; }
        if (single) return usage_error(cmd, "unexpected argument '%s'", a);
        if (push(&o->datasets, a)) return EXIT_FAILED;
#undef IS
#undef VALUE
    }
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
    for (int i = 2; i < argc; i++) {
        if (!strcmp(argv[i], "--executor") || !strncmp(argv[i], "--executor=", 11)) return 1;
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
