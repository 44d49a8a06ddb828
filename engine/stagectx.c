/* engine/stagectx.c: the stage-side accessors of stage.h, and the child's result file.
 *
 * Everything here runs in the stage's child process, except uf_stage_result_read, which
 * the engine calls after the child has exited.  Type mismatches between a stage's code and
 * its schema are programmer errors (assert): the workflow loader has already checked the
 * user's values against the schema. */
#include "engine/stagectx.h"

#include <assert.h>
#include <errno.h>
#include <fcntl.h>
#include <math.h>
#include <signal.h>
#include <stdarg.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <sys/stat.h>
#include <unistd.h>

#include <cjson/cJSON.h>

size_t uf_port_count(const uf_port *ports) {
    size_t n = 0;
    while (ports && ports[n].name) n++;
    return n;
}

long uf_port_index(const uf_port *ports, const char *name) {
    for (size_t i = 0; ports && ports[i].name; i++)
        if (strcmp(ports[i].name, name) == 0) return (long)i;
    return -1;
}

int uf_stage_ctx_init(uf_stage_ctx *sc, const uf_stage *def, const cJSON *params,
                      const char *const *input_paths, char *const *output_paths,
                      const char *scratch, int progress_fd, uf_error *err) {
    memset(sc, 0, sizeof *sc);
    sc->def = def;
    sc->params = params;
    sc->input_paths = input_paths;
    sc->output_paths = output_paths;
    sc->scratch = scratch;
    sc->progress_fd = progress_fd;
    sc->last_progress = -1.0;
    sc->metrics = cJSON_CreateObject();
    sc->warnings = cJSON_CreateArray();
    if (!sc->metrics || !sc->warnings) {
        uf_stage_ctx_free(sc);
        return UF_ERR(err, UF_ENOMEM, NULL, "out of memory creating the stage context");
    }
    return 0;
}

void uf_stage_ctx_free(uf_stage_ctx *sc) {
    if (!sc) return;
    cJSON_Delete(sc->metrics);
    cJSON_Delete(sc->warnings);
    sc->metrics = sc->warnings = NULL;
}

/* ---- parameters ---- */

static const cJSON *param(const uf_stage_ctx *sc, const char *name) {
    const cJSON *p = cJSON_GetObjectItemCaseSensitive(sc->params, name);
    assert(p && "parameter not declared in the stage's schema");
    return p;
}

int uf_param_bool(const uf_stage_ctx *sc, const char *name) {
    const cJSON *p = param(sc, name);
    assert(cJSON_IsBool(p) && "parameter is not a boolean");
    return cJSON_IsTrue(p);
}

long long uf_param_int(const uf_stage_ctx *sc, const char *name) {
    const cJSON *p = param(sc, name);
    assert(cJSON_IsNumber(p) && p->valuedouble == floor(p->valuedouble) && "parameter is not an integer");
    return (long long)p->valuedouble;
}

double uf_param_number(const uf_stage_ctx *sc, const char *name) {
    const cJSON *p = param(sc, name);
    assert(cJSON_IsNumber(p) && "parameter is not a number");
    return p->valuedouble;
}

const char *uf_param_string(const uf_stage_ctx *sc, const char *name) {
    const cJSON *p = param(sc, name);
    if (cJSON_IsNull(p)) return NULL;
    assert(cJSON_IsString(p) && "parameter is not a string");
    return p->valuestring;
}

int uf_param_is_null(const uf_stage_ctx *sc, const char *name) {
    return cJSON_IsNull(param(sc, name));
}

size_t uf_param_array_len(const uf_stage_ctx *sc, const char *name) {
    const cJSON *p = param(sc, name);
    if (cJSON_IsNull(p)) return 0;
    assert(cJSON_IsArray(p) && "parameter is not an array");
    return (size_t)cJSON_GetArraySize(p);
}

double uf_param_array_number(const uf_stage_ctx *sc, const char *name, size_t i) {
    const cJSON *p = param(sc, name);
    assert(cJSON_IsArray(p) && "parameter is not an array");
    const cJSON *e = cJSON_GetArrayItem(p, (int)i);
    assert(cJSON_IsNumber(e) && "array element is not a number");
    return e->valuedouble;
}

const void *uf_param_json(const uf_stage_ctx *sc, const char *name) {
    return param(sc, name);
}

/* ---- artifacts ---- */

const char *uf_input_path(const uf_stage_ctx *sc, const char *port) {
    long i = uf_port_index(sc->def->inputs, port);
    assert(i >= 0 && "input port not declared by the stage");
    return sc->input_paths ? sc->input_paths[i] : NULL;
}

const char *uf_output_path(uf_stage_ctx *sc, const char *port) {
    long i = uf_port_index(sc->def->outputs, port);
    assert(i >= 0 && "output port not declared by the stage");
    return sc->output_paths[i];
}

const char *uf_scratch_dir(uf_stage_ctx *sc) { return sc->scratch; }

/* ---- reporting ---- */

static void set_metric(uf_stage_ctx *sc, const char *name, cJSON *v) {
    if (!v) return;
    if (cJSON_GetObjectItemCaseSensitive(sc->metrics, name))
        cJSON_ReplaceItemInObjectCaseSensitive(sc->metrics, name, v);
    else
        cJSON_AddItemToObject(sc->metrics, name, v);
}

void uf_metric_number(uf_stage_ctx *sc, const char *name, double value) {
    /* JSON has no NaN or infinity: those are recorded as strings. */
    if (isfinite(value)) set_metric(sc, name, cJSON_CreateNumber(value));
    else set_metric(sc, name, cJSON_CreateString(isnan(value) ? "nan" : value > 0 ? "inf" : "-inf"));
}

void uf_metric_bool(uf_stage_ctx *sc, const char *name, int value) {
    set_metric(sc, name, cJSON_CreateBool(value != 0));
}

void uf_metric_string(uf_stage_ctx *sc, const char *name, const char *value) {
    set_metric(sc, name, value ? cJSON_CreateString(value) : cJSON_CreateNull());
}

void uf_warn(uf_stage_ctx *sc, const char *fmt, ...) {
    char buf[1024];
    va_list ap;
    va_start(ap, fmt);
    vsnprintf(buf, sizeof buf, fmt, ap);
    va_end(ap);
    cJSON_AddItemToArray(sc->warnings, cJSON_CreateString(buf));
}

void uf_progress(uf_stage_ctx *sc, double fraction) {
    if (sc->progress_fd < 0 || !(fraction >= 0.0)) return;
    if (fraction > 1.0) fraction = 1.0;
    /* At most ~200 messages per stage: the pipe never fills and the parent stays idle. */
    if (fraction < 1.0 && fraction - sc->last_progress < 0.005) return;
    sc->last_progress = fraction;
    char line[96];
    int n = sc->n_iter > 0 ? snprintf(line, sizeof line, "%.4f %ld %ld %s\n", fraction, (long)(fraction * (double)sc->n_iter + 0.5),
                                      sc->n_iter, sc->phase)
                           : snprintf(line, sizeof line, "%.4f\n", fraction);
    ssize_t w = write(sc->progress_fd, line, (size_t)n); /* non-blocking; a lost tick is fine */
    (void)w;
}

void uf_progress_iterations(uf_stage_ctx *sc, long n_iter, const char *phase) {
    sc->n_iter = n_iter > 0 ? n_iter : 0;
    size_t k = 0; /* one word of printable ASCII: the message is space-separated */
    for (const char *c = phase ? phase : ""; *c && k + 1 < sizeof sc->phase; c++)
        sc->phase[k++] = *c > ' ' && *c < 127 ? *c : '_';
    sc->phase[k] = '\0';
    sc->last_progress = -1.0; /* a new phase reports from its start */
}

int uf_cancelled(const uf_stage_ctx *sc) {
    (void)sc;
    /* The executor blocks SIGINT and SIGTERM in the child and sends SIGTERM to cancel, so
     * a pending signal is the cancel flag, without any global. */
    sigset_t pending;
    if (sigpending(&pending) != 0) return 0;
    return sigismember(&pending, SIGTERM) == 1 || sigismember(&pending, SIGINT) == 1;
}

/* ---- result file ---- */

int uf_stage_ctx_write_result(const uf_stage_ctx *sc, int rc, const uf_error *stage_err,
                              const char *path, uf_error *err) {
    cJSON *r = cJSON_CreateObject();
    if (!r) return UF_ERR(err, UF_ENOMEM, NULL, "out of memory writing the stage result");
    cJSON_AddBoolToObject(r, "ok", rc == 0);
    if (rc != 0) {
        cJSON *e = cJSON_AddObjectToObject(r, "error");
        int code = stage_err && stage_err->code != UF_OK ? (int)stage_err->code : rc;
        cJSON_AddNumberToObject(e, "code", code);
        cJSON_AddStringToObject(e, "msg", stage_err && stage_err->msg[0] ? stage_err->msg
                                                                         : uf_status_name((uf_status)code));
        if (stage_err && stage_err->where.file && stage_err->where.line > 0) {
            cJSON_AddStringToObject(e, "file", stage_err->file[0] ? stage_err->file : stage_err->where.file);
            cJSON_AddNumberToObject(e, "line", stage_err->where.line);
            cJSON_AddNumberToObject(e, "col", stage_err->where.col);
        }
        if (stage_err && stage_err->context[0]) cJSON_AddStringToObject(e, "context", stage_err->context);
        if (stage_err && stage_err->hint[0]) cJSON_AddStringToObject(e, "hint", stage_err->hint);
    }
    cJSON_AddItemReferenceToObject(r, "metrics", sc->metrics);
    cJSON_AddItemReferenceToObject(r, "warnings", sc->warnings);
    char *text = cJSON_PrintUnformatted(r);
    cJSON_Delete(r);
    if (!text) return UF_ERR(err, UF_ENOMEM, NULL, "out of memory writing the stage result");
    int fd = open(path, O_WRONLY | O_CREAT | O_EXCL | O_NOFOLLOW | O_CLOEXEC, 0600);
    if (fd < 0) {
        free(text);
        return UF_ERR(err, UF_EIO, NULL, "cannot create '%s': %s", path, strerror(errno));
    }
    size_t len = strlen(text), off = 0;
    while (off < len) {
        ssize_t w = write(fd, text + off, len - off);
        if (w < 0 && errno == EINTR) continue;
        if (w <= 0) {
            int e = errno;
            close(fd);
            free(text);
            return UF_ERR(err, e == ENOSPC ? UF_ENOSPC : UF_EIO, NULL, "cannot write '%s': %s", path, strerror(e));
        }
        off += (size_t)w;
    }
    free(text);
    if (close(fd) != 0) return UF_ERR(err, UF_EIO, NULL, "cannot write '%s': %s", path, strerror(errno));
    return 0;
}

static char *slurp(const char *path, size_t max) {
    FILE *f = fopen(path, "rb");
    if (!f) return NULL;
    size_t cap = 4096, n = 0;
    char *buf = malloc(cap);
    while (buf) {
        if (n + 1 >= cap) {
            if (cap >= max) break;
            char *nb = realloc(buf, cap * 2);
            if (!nb) { free(buf); buf = NULL; break; }
            buf = nb;
            cap *= 2;
        }
        size_t k = fread(buf + n, 1, cap - 1 - n, f);
        if (k == 0) break;
        n += k;
    }
    fclose(f);
    if (buf) buf[n] = '\0';
    return buf;
}

int uf_stage_result_read(const char *path, int *ok, uf_error *stage_err, cJSON **metrics,
                         cJSON **warnings, uf_error *err) {
    *ok = 0;
    *metrics = *warnings = NULL;
    char *text = slurp(path, 64u << 20);
    if (!text) return UF_ERR(err, UF_EIO, NULL, "no result from the stage ('%s')", path);
    cJSON *r = cJSON_Parse(text);
    free(text);
    if (!cJSON_IsObject(r)) {
        cJSON_Delete(r);
        return UF_ERR(err, UF_EIO, NULL, "unreadable result from the stage ('%s')", path);
    }
    *ok = cJSON_IsTrue(cJSON_GetObjectItemCaseSensitive(r, "ok"));
    const cJSON *e = cJSON_GetObjectItemCaseSensitive(r, "error");
    if (!*ok && stage_err) {
        const cJSON *code = cJSON_GetObjectItemCaseSensitive(e, "code");
        const cJSON *msg = cJSON_GetObjectItemCaseSensitive(e, "msg");
        const cJSON *file = cJSON_GetObjectItemCaseSensitive(e, "file");
        const cJSON *line = cJSON_GetObjectItemCaseSensitive(e, "line");
        const cJSON *col = cJSON_GetObjectItemCaseSensitive(e, "col");
        const cJSON *ctx = cJSON_GetObjectItemCaseSensitive(e, "context");
        const cJSON *hint = cJSON_GetObjectItemCaseSensitive(e, "hint");
        uf_error_clear(stage_err);
        uf_loc loc = {NULL, 0, 0};
        if (cJSON_IsString(file) && cJSON_IsNumber(line)) {
            loc.file = file->valuestring;
            loc.line = line->valueint;
            loc.col = cJSON_IsNumber(col) ? col->valueint : 0;
        }
        int c = cJSON_IsNumber(code) && code->valueint < 0 ? code->valueint : UF_ESTAGE;
        UF_ERR(stage_err, (uf_status)c, loc.file ? &loc : NULL, "%s",
               cJSON_IsString(msg) ? msg->valuestring : "stage failed");
        if (cJSON_IsString(ctx)) uf_error_context(stage_err, "%s", ctx->valuestring);
        if (cJSON_IsString(hint)) uf_error_hint(stage_err, "%s", hint->valuestring);
    }
    cJSON *m = cJSON_DetachItemFromObjectCaseSensitive(r, "metrics");
    cJSON *w = cJSON_DetachItemFromObjectCaseSensitive(r, "warnings");
    cJSON_Delete(r);
    *metrics = cJSON_IsObject(m) ? m : (cJSON_Delete(m), cJSON_CreateObject());
    *warnings = cJSON_IsArray(w) ? w : (cJSON_Delete(w), cJSON_CreateArray());
    return 0;
}

void uf_progress_hook(void *sc, double fraction) { uf_progress(sc, fraction); }
int uf_cancelled_hook(void *sc) { return uf_cancelled(sc); }
