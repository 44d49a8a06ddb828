/* engine/cli_results.h: the commands of the CLI that read a results folder (internal to
 * the CLI: engine/cli.c lists and dispatches them, engine/cli_results.c runs them). */
#ifndef UF_ENGINE_CLI_RESULTS_H
#define UF_ENGINE_CLI_RESULTS_H

#include "engine/registry.h"
#include "engine/report_kit.h"

#define UF_CLI_CITE_USAGE "cite RESULTS [--markdown]"
#define UF_CLI_CITE_HELP                                                                          \
    "Prints a methods paragraph for a paper from RESULTS/provenance.json: what ran, in order,\n" \
    "with the parameters that differ from each stage's defaults, unwrapflow's version and commit,\n" \
    "the libraries' versions, the input files' SHA-256, and the reference to cite for u-Unwrap3D.\n\n" \
    "  --markdown               Markdown instead of plain text\n"
#define UF_CLI_REPORT_USAGE "report RESULTS [RESULTS_B] [-o FILE]"
#define UF_CLI_REPORT_HELP                                                                        \
    "Writes one self-contained HTML page (no network, figures inline) about the run in RESULTS:\n" \
    "the stage graph, the run's figures and quality panel, each stage's parameters, metrics,\n"   \
    "warnings and output files.  With RESULTS_B, compares the two runs (parameters that differ,\n" \
    "metrics and output hashes that changed, figures side by side).\n\n"                         \
    "  -o FILE                  where to write it (default RESULTS/report.html; compare.html for two)\n"
#define UF_CLI_EXPORT_USAGE "export-crate RESULTS [--zip FILE]"
#define UF_CLI_EXPORT_HELP                                                                        \
    "Packs RESULTS as an RO-Crate for upload (WorkflowHub, Zenodo): a zip holding\n"              \
    "ro-crate-metadata.json, provenance.json, the files the run published, the workflow files,\n" \
    "the input files and a README.md with the methods paragraph.\n\n"                            \
    "  --zip FILE               the zip to write (default RESULTS.crate.zip beside the folder)\n"

int uf_cli_cite(int argc, char **argv, const uf_registry *reg);
int uf_cli_report(int argc, char **argv, const uf_registry *reg, const uf_report_kit *kit);
int uf_cli_export_crate(int argc, char **argv, const uf_registry *reg, const uf_report_kit *kit);

#endif
