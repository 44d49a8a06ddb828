/* tests/engine/test_stages.c: the test-only stages (see test_stages.h), their schemas inline. */
#include "tests/engine/test_stages.h"

#include <ctype.h>
#include <errno.h>
#include <signal.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <time.h>

#include "engine/fs.h"
#include "engine/stage.h"

static int count_run(uf_stage_ctx *sc, uf_error *err) {
    const char *path = uf_param_string(sc, "counter");
    const char *tag = uf_param_string(sc, "tag");
    FILE *f = path ? fopen(path, "a") : NULL;
    if (!f) return UF_ERR(err, UF_EIO, NULL, "cannot append to counter '%s'", path ? path : "(null)");
    fprintf(f, "%s\n", tag ? tag : "?");
    fclose(f);
    return 0;
}

/* The file's bytes (NULL, n = 0, when path is NULL or unreadable). */
static char *read_file(const char *path, size_t *n) {
    uf_error err = {0};
    *n = 0;
    return path ? uf_fs_read_all(path, n, NULL, &err) : NULL;
}

static int write_out(uf_stage_ctx *sc, const char *a, size_t na, const char *b, size_t nb, uf_error *err) {
    FILE *f = fopen(uf_output_path(sc, "out"), "wb");
    if (!f) return UF_ERR(err, UF_EIO, NULL, "cannot write output");
    if (na) fwrite(a, 1, na, f);
    if (nb) fwrite(b, 1, nb, f);
    fclose(f);
    return 0;
}

static int t_count_run(uf_stage_ctx *sc, uf_error *err) {
    int rc = count_run(sc, err);
    if (rc) return rc;
    size_t n = 0;
    char *in = read_file(uf_input_path(sc, "in"), &n);
    char line[256];
    int k = snprintf(line, sizeof line, "tag=%s value=%.17g delta=%.17g\n", uf_param_string(sc, "tag"),
                     uf_param_number(sc, "value"), uf_param_number(sc, "delta"));
    uf_progress(sc, 0.5);
    uf_metric_number(sc, "value", uf_param_number(sc, "value"));
    uf_metric_string(sc, "tag", uf_param_string(sc, "tag"));
    if (uf_param_number(sc, "value") < 0) uf_warn(sc, "value %g is negative", uf_param_number(sc, "value"));
    rc = write_out(sc, in, n, line, (size_t)k, err);
    free(in);
    uf_progress(sc, 1.0);
    return rc;
}

static int t_const_run(uf_stage_ctx *sc, uf_error *err) {
    int rc = count_run(sc, err);
    return rc ? rc : write_out(sc, "constant\n", 9, NULL, 0, err);
}

static int t_read_run(uf_stage_ctx *sc, uf_error *err) {
    int rc = count_run(sc, err);
    if (rc) return rc;
    size_t n = 0;
    char *b = read_file(uf_param_string(sc, "file"), &n);
    if (!b) return UF_ERR(err, UF_EIO, NULL, "cannot read '%s'", uf_param_string(sc, "file"));
    rc = write_out(sc, b, n, NULL, 0, err);
    free(b);
    return rc;
}

static int t_fail_run(uf_stage_ctx *sc, uf_error *err) {
    count_run(sc, err);
    return UF_ERR(err, UF_EINVAL, NULL, "deliberate failure of '%s'", uf_param_string(sc, "tag"));
}

static int t_segv_run(uf_stage_ctx *sc, uf_error *err) {
    count_run(sc, err);
    signal(SIGSEGV, SIG_DFL); /* under the sanitizers, die of the signal, not of ASan's report */
    raise(SIGSEGV);
    return 0;
}

static int t_signal_run(uf_stage_ctx *sc, uf_error *err) {
    count_run(sc, err);
    int sig = (int)uf_param_int(sc, "signal");
    signal(sig, SIG_DFL);
    raise(sig); /* SIGABRT as abort() does, SIGKILL as the OOM killer does */
    return 0;
}

static int t_sleep_run(uf_stage_ctx *sc, uf_error *err) {
    int rc = count_run(sc, err);
    if (rc) return rc;
    double s = uf_param_number(sc, "seconds");
    struct timespec t0, t;
    clock_gettime(CLOCK_MONOTONIC, &t0);
    for (;;) {
        clock_gettime(CLOCK_MONOTONIC, &t);
        double e = (double)(t.tv_sec - t0.tv_sec) + 1e-9 * (double)(t.tv_nsec - t0.tv_nsec);
        if (e >= s) break;
        if (uf_cancelled(sc)) return UF_ERR(err, UF_ECANCEL, NULL, "cancelled");
        uf_progress(sc, e / s);
        struct timespec d = {0, 10 * 1000 * 1000};
        nanosleep(&d, NULL);
    }
    char line[64];
    int k = snprintf(line, sizeof line, "slept %g\n", s);
    return write_out(sc, line, (size_t)k, NULL, 0, err);
}

static int t_pair_run(uf_stage_ctx *sc, uf_error *err) {
    int rc = count_run(sc, err);
    if (rc) return rc;
    size_t na = 0, nb = 0;
    char *a = read_file(uf_input_path(sc, "a"), &na), *b = read_file(uf_input_path(sc, "b"), &nb);
    rc = write_out(sc, a, na, b, nb, err);
    free(a);
    free(b);
    return rc;
}

static const uf_port kInOpt[] = {{"in", "text", UF_PORT_OPTIONAL, "any text"}, {NULL, NULL, 0, NULL}};
static const uf_port kIn[] = {{"in", "text", 0, "any text"}, {NULL, NULL, 0, NULL}};
static const uf_port kPairIn[] = {{"a", "text", 0, "first"}, {"b", "text", 0, "second"}, {NULL, NULL, 0, NULL}};
static const uf_port kOut[] = {{"out", "text", 0, "the text"}, {NULL, NULL, 0, NULL}};

#define COUNTER "\"counter\": {\"type\": \"string\", \"description\": \"file a line is appended to per run\"}, " \
                "\"tag\": {\"type\": \"string\", \"default\": \"x\", \"description\": \"the line\"}"
static const char kCountSchema[] = "{\"type\": \"object\", \"properties\": {" COUNTER ", "
    "\"value\": {\"type\": \"number\", \"default\": 1, \"description\": \"a number\"}, "
    "\"delta\": {\"type\": \"number\", \"default\": 1e-4, \"exclusiveMinimum\": 0, \"description\": \"a step\"}}, "
    "\"required\": [\"counter\"]}";
static const char kPlainSchema[] = "{\"type\": \"object\", \"properties\": {" COUNTER "}, \"required\": [\"counter\"]}";
static const char kReadSchema[] = "{\"type\": \"object\", \"properties\": {" COUNTER ", "
    "\"file\": {\"type\": \"string\", \"format\": \"input-file\", \"description\": \"file to read\"}}, "
    "\"required\": [\"counter\", \"file\"]}";
static const char kSignalSchema[] = "{\"type\": \"object\", \"properties\": {" COUNTER ", "
    "\"signal\": {\"type\": \"integer\", \"minimum\": 1, \"maximum\": 31, \"description\": \"signal number\"}}, "
    "\"required\": [\"counter\", \"signal\"]}";
static const char kSleepSchema[] = "{\"type\": \"object\", \"properties\": {" COUNTER ", "
    "\"seconds\": {\"type\": \"number\", \"default\": 1, \"minimum\": 0, \"description\": \"how long\"}}, "
    "\"required\": [\"counter\"]}";

#define STAGES(count_version)                                                                  \
    {"t_const", 1, "constant output", kIn, kOut, t_const_run},                                 \
    {"t_count", count_version, "counts its runs", kInOpt, kOut, t_count_run},                  \
    {"t_fail", 1, "fails with an error", NULL, kOut, t_fail_run},                              \
    {"t_pair", 1, "concatenates two inputs", kPairIn, kOut, t_pair_run},                       \
    {"t_read", 1, "reads an input file", NULL, kOut, t_read_run},                              \
    {"t_segv", 1, "segfaults", NULL, kOut, t_segv_run},                                        \
    {"t_signal", 1, "dies of a signal", NULL, kOut, t_signal_run},                             \
    {"t_sleep", 1, "sleeps", NULL, kOut, t_sleep_run}

static const uf_stage kStagesV1[] = {STAGES(1)};
static const uf_stage kStagesV2[] = {STAGES(2)};

static const uf_schema_src kSchemas[] = {
    {"t_const", kPlainSchema}, {"t_count", kCountSchema}, {"t_fail", kPlainSchema}, {"t_pair", kPlainSchema},
    {"t_read", kReadSchema},   {"t_segv", kPlainSchema},  {"t_signal", kSignalSchema},
    {"t_sleep", kSleepSchema},
};

static int upper(const char *src, const char *dst, const char *ext, uf_error *err) {
    (void)ext;
    FILE *in = fopen(src, "rb"), *out = fopen(dst, "wb");
    if (!in || !out) {
        if (in) fclose(in);
        if (out) fclose(out);
        return UF_ERR(err, UF_EIO, NULL, "cannot convert '%s'", src);
    }
    int ch;
    while ((ch = fgetc(in)) != EOF) fputc(toupper(ch), out);
    fclose(in);
    /* as converters often do: the path, not the reason (the engine adds it, publish.c) */
    if (fclose(out) != 0) return UF_ERR(err, UF_EIO, NULL, "cannot write '%s'", dst);
    return 0;
}

/* What `show` prints beside a text artifact: its size in bytes, counted here. */
static int describe(const char *path, char *out, size_t n, uf_error *err) {
    FILE *in = fopen(path, "rb");
    if (!in) return UF_ERR(err, UF_EIO, NULL, "cannot open '%s'", path);
    long k = 0;
    while (fgetc(in) != EOF) k++;
    fclose(in);
    snprintf(out, n, "text of %ld characters", k);
    return 0;
}

static const char *const kTextExts[] = {"txt", "up", NULL};
static const uf_format kFormats[] = {{"text", "txt", kTextExts, upper, 0, describe}};

void uf_test_registry(uf_registry *out, int version) {
    out->stages = version == 2 ? kStagesV2 : kStagesV1;
    out->n_stages = sizeof kStagesV1 / sizeof kStagesV1[0];
    out->schemas = kSchemas;
    out->n_schemas = sizeof kSchemas / sizeof kSchemas[0];
    out->formats = kFormats;
    out->n_formats = sizeof kFormats / sizeof kFormats[0];
    out->load = NULL;
}
