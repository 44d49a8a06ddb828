/* engine/cli_batch.h: `unwrapflow batch`, `run --executor slurm` and the hidden `_job`
 * (engine/cli_batch.c), kept apart from cli.c, which only dispatches to them. */
#ifndef UF_ENGINE_CLI_BATCH_H
#define UF_ENGINE_CLI_BATCH_H

#include "engine/registry.h"
#include "engine/versions.h"

struct uf_report_kit;

#define UF_CLI_BATCH_USAGE "batch WORKFLOW [DATASET ...] [-j N] [--var-from NAME=GLOB] [options]"
#define UF_CLI_BATCH_HELP                                                                                  \
    "Runs WORKFLOW over many datasets, scheduling all their stages together; each dataset gets its\n"      \
    "own results folder and provenance, and a table (batch.csv, batch.json) sums them up.\n"             \
    "A DATASET is a workflow file that extends WORKFLOW, or a file for the var named by --var-from.\n\n" \
    "  --var-from NAME=GLOB     one dataset per file matching GLOB, given to var NAME\n"                 \
    "  -j N, --jobs N           stages at once (default: the number of cores)\n"                          \
    "  --mem-limit SIZE         memory the running stages' needs may add up to (default: the machine's)\n" \
    "  --set, --var, --target, --force, --force-all, --cache DIR, --report, --publish-all, --overwrite\n" \
    "                           as for 'run', in every dataset (and its results folder)\n"               \
    "  --summary DIR            where batch.csv and batch.json go (default: the results folders' parent)\n" \
    "  --executor local|slurm   run the stages here (default) or as Slurm job arrays\n"                   \
    "  --slurm-max-jobs N       at most N of our Slurm tasks queued or running at once\n"                 \
    "  --slurm-poll SECONDS     how often to ask squeue (default 0.5)\n"                                    \
    "  --slurm-arg ARG          an extra sbatch argument for every job (repeatable)\n"                    \
    "(--dry-run and --explain are not supported here: see 'run --dry-run --explain' of one dataset)\n\n" \
    "exit status: 0 every dataset succeeded, 10+N when N datasets failed (110: 100 or more),\n"           \
    "1 cancelled or an engine error, 2 a usage or workflow error\n"

/* `unwrapflow batch ...` */
int uf_cli_batch(int argc, char **argv, const uf_registry *reg, const uf_lib_versions *libs,
                 const struct uf_report_kit *kit);
/* 1 when `unwrapflow run ...` asks for another executor (--executor slurm). */
int uf_cli_wants_executor(int argc, char **argv);
/* `unwrapflow run WORKFLOW --executor slurm ...`: one dataset, run's exit statuses. */
int uf_cli_run_executor(int argc, char **argv, const uf_registry *reg, const uf_lib_versions *libs,
                        const struct uf_report_kit *kit);
/* `unwrapflow _job DESCRIPTION.json`: one stage in a Slurm job (engine/slurm_job.c). */
int uf_cli_job(int argc, char **argv, const uf_registry *reg, const uf_lib_versions *libs);

#endif
