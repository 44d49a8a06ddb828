/* engine/cli.h: the `unwrapflow` command line, as a function of its registry.
 *
 * main() (engine/main.c) is a thin wrapper that hands in the built-in registry; tests
 * build a second binary on their own registry (tests/engine/uf_test_cli.c).
 * Exit status: 0 success, 1 a stage failed (or the run was cancelled, or the disk is
 * full), 2 a usage or workflow error.  Errors go to stderr as "unwrapflow: error: ...". */
#ifndef UF_ENGINE_CLI_H
#define UF_ENGINE_CLI_H

#include "engine/registry.h"
#include "engine/versions.h"

struct uf_report_kit;

int uf_main(int argc, char **argv, const uf_registry *reg);
/* The same, with the versions of the stages' libraries for --version and the provenance
 * (libs may be NULL). */
int uf_main_with_versions(int argc, char **argv, const uf_registry *reg, const uf_lib_versions *libs);
/* The same, with the kit that draws the report's figures and writes zip files
 * (engine/report_kit.h; may be NULL). */
int uf_main_with_kit(int argc, char **argv, const uf_registry *reg, const uf_lib_versions *libs,
                     const struct uf_report_kit *kit);

#endif
