/* engine/cli_opts.h: what the CLI's getopt_long parsers (engine/cli.c, engine/cli_batch.c)
 * share: the words for an option getopt_long refused (internal to the CLI).
 *
 * The conventions: long options with a value as "--opt VALUE" or "--opt=VALUE", short ones
 * as "-j N" or "-jN", any unambiguous prefix of a long option, operands kept in order (the
 * optstring starts with '-', argv is not permuted), "--" before operands that start with '-'. */
#ifndef UF_ENGINE_CLI_OPTS_H
#define UF_ENGINE_CLI_OPTS_H

#include <getopt.h>
#include <stddef.h>

/* The option getopt_long stopped at, as the user wrote it ("--cache=x" → "--cache"), in buf. */
const char *uf_cli_option_name(char *const *argv, int at, char *buf, size_t n);
/* After getopt_long returned c, ':' or '?' (optstring starting "-:", opterr = 0), on av and
 * longs (NULL-terminated) as given to it: prints "unwrapflow: error: ..." — needs a value,
 * unknown option (with the closest long option as "did you mean"), "is ambiguous" with the
 * options it could be, or "takes no value" — and "see 'unwrapflow CMD --help'".  Returns 2. */
int uf_cli_option_error(int c, char *const *av, const struct option *longs, const char *cmd);

#endif
