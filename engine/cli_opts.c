/* engine/cli_opts.c: the words for an option getopt_long refused (engine/cli_opts.h). */
#include "engine/cli_opts.h"

#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "engine/spell.h"

const char *uf_cli_option_name(char *const *argv, int at, char *buf, size_t n) {
    const char *a = argv[at];
    const char *eq = strncmp(a, "--", 2) == 0 ? strchr(a, '=') : NULL;
    snprintf(buf, n, "%.*s", eq ? (int)(eq - a) : (int)strlen(a), a);
    return buf;
}

static int fail(const char *cmd) {
    fprintf(stderr, "see 'unwrapflow %s --help'\n", cmd);
    return 2;
}

/* "unknown option", or "ambiguous" for a prefix of several, with the closest name. */
static int unknown_option(const char *given, const struct option *longs, const char *cmd) {
    size_t n = 0;
    while (longs[n].name) n++;
    const char **names = calloc(n + 1, sizeof *names), **match = calloc(n + 1, sizeof *match);
    size_t nm = 0, len = strlen(given) > 2 ? strlen(given) - 2 : 0;
    for (size_t i = 0; names && match && i < n; i++) {
        names[i] = longs[i].name;
        if (!strncmp(given, "--", 2) && len && !strncmp(longs[i].name, given + 2, len)) match[nm++] = longs[i].name;
    }
    fprintf(stderr, "unwrapflow: error: ");
    if (nm > 1) {
        fprintf(stderr, "option '%s' is ambiguous:", given);
        for (size_t i = 0; i < nm; i++) fprintf(stderr, "%s --%s", i ? "," : "", match[i]);
        fprintf(stderr, "\n");
    } else {
        fprintf(stderr, "unknown option '%s'\n", given);
        const char *close =
            names && !strncmp(given, "--", 2) && given[2] ? uf_spell_closest(given + 2, names, n) : NULL;
        if (close) fprintf(stderr, "  note: did you mean '--%s'?\n", close);
    }
    free(names);
    free(match);
    return fail(cmd);
}

int uf_cli_option_error(int c, char *const *av, const struct option *longs, const char *cmd) {
    char name[64];
    const char *at = av[optind - 1];
    if (c == ':') {
        fprintf(stderr, "unwrapflow: error: option '%s' needs a value\n",
                uf_cli_option_name(av, optind - 1, name, sizeof name));
        return fail(cmd);
    }
    if (optopt && optopt < 256 && strncmp(at, "--", 2) != 0) {
        fprintf(stderr, "unwrapflow: error: unknown option '-%c'\n", optopt);
        return fail(cmd);
    }
    if (optopt && !strncmp(at, "--", 2) && strchr(at, '=')) {
        fprintf(stderr, "unwrapflow: error: option '%s' takes no value\n",
                uf_cli_option_name(av, optind - 1, name, sizeof name));
        return fail(cmd);
    }
    return unknown_option(uf_cli_option_name(av, optind - 1, name, sizeof name), longs, cmd);
}
