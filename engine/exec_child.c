/* engine/exec_child.c: one stage in a child process — start (fork, the child's side,
 * the stage context) and finish (wait status, result file, outputs into the store, the
 * action record) — for the executor's loop in exec.c. */
#include "engine/exec_child.h"

#include <errno.h>
#include <math.h>
#include <fcntl.h>
#include <signal.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <sys/prctl.h>
#include <sys/resource.h>
#include <sys/stat.h>
#include <sys/syscall.h>
#include <sys/wait.h>
#include <time.h>
#include <unistd.h>

#include <cjson/cJSON.h>

#include "engine/clock.h"
#include "engine/fs.h"
#include "engine/heap.h"
#include "engine/plan.h"
#include "engine/stagectx.h"

static void close_fds_from(int lowfd) {
#ifdef SYS_close_range
    if (syscall(SYS_close_range, (unsigned)lowfd, ~0u, 0u) == 0) return;
#endif
    for (int fd = lowfd; fd < 1024; fd++) close(fd);
}

/* In the child, when the result file cannot be written (a full cache disk): the reason, and
 * the stage's own error if it had one, as a "!" line on the progress pipe, so the engine
 * says more than "exited with status 124". */
static void say_why(int pfd, const uf_error *werr, const uf_error *stage_err) {
    char line[UF_FAILURE_MAX], a[UF_FAILURE_MAX], b[UF_FAILURE_MAX];
    uf_error_one_line(werr, a, sizeof a);
    if (stage_err) uf_error_one_line(stage_err, b, sizeof b);
    int n = snprintf(line, sizeof line - 1, "!%s%s%s", a, stage_err ? "; the stage's error: " : "", stage_err ? b : "");
    if (n < 0) return;
    if ((size_t)n > sizeof line - 2) n = (int)sizeof line - 2;
    line[n++] = '\n';
    fcntl(pfd, F_SETFL, 0); /* blocking, so the line is not lost to a full pipe */
    ssize_t w = write(pfd, line, (size_t)n);
    (void)w;
}

/* In the child, before the stage runs: every input object hashes to its name (the cost is
 * one read of the inputs, small beside the stage that reads them). */
static int verify_inputs(uf_cache *c, const uf_workflow *wf, const uf_stage_result *res, size_t i, uf_error *err) {
    const uf_wf_stage *st = &wf->stages[i];
    for (size_t e = 0; e < st->n_inputs; e++) {
        int connected = 0;
        for (size_t b = 0; b < sizeof res[i].in_hashes[e].b; b++) connected |= res[i].in_hashes[e].b[b];
        if (!connected || uf_cache_verify_object(c, &res[i].in_hashes[e], err) == 0) continue;
        uf_error_context(err, "input '%s' from stage '%s'", st->inputs[e].port, st->inputs[e].from_stage);
        return err->code;
    }
    return 0;
}

/* In the child: never returns. */
static void child_main(const uf_workflow *wf, uf_stage_result *res, size_t i, uf_child *ch,
                       uf_cache *c, int sfd, const sigset_t *blocked) {
    (void)sfd;
    prctl(PR_SET_PDEATHSIG, SIGKILL);
    int pfd = ch->pipe_fd;
    if (pfd != 3) {
        if (dup2(pfd, 3) < 0) _exit(120);
        pfd = 3;
    }
    close_fds_from(4);
    /* SIGINT/SIGTERM stay blocked: uf_cancelled() reads them as pending. */
    sigset_t unblock;
    sigemptyset(&unblock);
    sigaddset(&unblock, SIGCHLD);
    sigprocmask(SIG_UNBLOCK, &unblock, NULL);
    (void)blocked;
    const uf_wf_stage *st = &wf->stages[i];
    size_t n_in = uf_port_count(st->def->inputs);
    const char **in_paths = calloc(n_in + 1, sizeof *in_paths);
    char *buf = malloc((n_in + 1) * 4096);
    if (!in_paths || !buf) _exit(121);
    for (size_t e = 0; e < st->n_inputs; e++) {
        long k = uf_port_index(st->def->inputs, st->inputs[e].port);
        if (k < 0) continue;
        int connected = 0;
        for (size_t b = 0; b < sizeof res[i].in_hashes[e].b; b++) connected |= res[i].in_hashes[e].b[b];
        if (!connected) continue;
        uf_cache_object_path(c, &res[i].in_hashes[e], buf + 4096 * (size_t)k, 4096);
        in_paths[k] = buf + 4096 * (size_t)k;
    }
    uf_stage_ctx sc;
    uf_error e;
    uf_error_clear(&e);
    if (uf_stage_ctx_init(&sc, st->def, st->params, in_paths, ch->out_tmp, ch->scratch, pfd, &e) != 0) _exit(122);
    int rc = verify_inputs(c, wf, res, i, &e); /* a hand-edited object is not computed on */
    if (!rc) rc = st->def->run(&sc, &e);
    if (rc == 0 && e.code != UF_OK) rc = e.code;
    uf_error werr;
    uf_error_clear(&werr);
    int wrc = uf_stage_ctx_write_result(&sc, rc, &e, ch->result_path, &werr);
    fflush(NULL);
    if (wrc != 0) say_why(pfd, &werr, rc ? &e : NULL);
    _exit(wrc != 0 ? 124 : rc == 0 ? 0 : 3);
}

void uf_child_free(uf_child *ch, size_t n_outputs) {
    /* everything the run left (result, scratch, unstored outputs) is inside ch->dir */
    if (ch->dir) {
        uf_error e;
        uf_error_clear(&e);
        uf_fs_remove_tree(ch->dir, &e); /* best effort: gc sweeps tmp/ */
        free(ch->dir);
    }
    free(ch->result_path);
    free(ch->scratch);
    for (size_t k = 0; ch->out_tmp && k < n_outputs; k++) free(ch->out_tmp[k]);
    free(ch->out_tmp);
    if (ch->pipe_fd >= 0) close(ch->pipe_fd);
    memset(ch, 0, sizeof *ch);
    ch->pipe_fd = ch->lock_fd = -1;
}

int uf_child_start(uf_cache *c, const uf_workflow *wf, uf_stage_result *res, size_t i,
                       const uf_exec_opts *o, uf_child *ch, int sfd, const sigset_t *blocked,
                       uf_error *err) {
    const uf_wf_stage *st = &wf->stages[i];
    size_t n_out = res[i].n_outputs;
    ch->stage = i;
    /* one private folder under tmp/ per run: outputs (absent until written), the result
     * file (absent if the child crashes) and the scratch folder */
    ch->dir = uf_cache_tmp_path(c, ".run", err);
    if (!ch->dir) return err->code;
    unlink(ch->dir); /* the reserved name becomes a folder */
    if (mkdir(ch->dir, 0700) != 0)
        return UF_ERR(err, uf_fs_status_of_errno(errno), NULL, "cannot create '%s': %s", ch->dir, strerror(errno));
    ch->out_tmp = calloc(n_out + 1, sizeof *ch->out_tmp);
    ch->result_path = uf_fs_join(ch->dir, "result.json");
    ch->scratch = uf_fs_join(ch->dir, "scratch");
    if (!ch->out_tmp || !ch->result_path || !ch->scratch) return UF_ERR(err, UF_ENOMEM, NULL, "out of memory");
    for (size_t k = 0; k < n_out; k++) {
        const uf_format *fmt = uf_registry_format(o->reg, st->def->outputs[k].type);
        char name[300];
        snprintf(name, sizeof name, "out-%zu.%s", k, fmt ? fmt->canonical_ext : "bin");
        if (!(ch->out_tmp[k] = uf_fs_join(ch->dir, name))) return UF_ERR(err, UF_ENOMEM, NULL, "out of memory");
    }
    if (mkdir(ch->scratch, 0700) != 0)
        return UF_ERR(err, uf_fs_status_of_errno(errno), NULL, "cannot create '%s': %s", ch->scratch, strerror(errno));
    int p[2];
    if (pipe(p) != 0) return UF_ERR(err, UF_EIO, NULL, "pipe: %s", strerror(errno));
    for (int k = 0; k < 2; k++) {
        fcntl(p[k], F_SETFD, FD_CLOEXEC);
        fcntl(p[k], F_SETFL, O_NONBLOCK);
    }
    uf_utc_now_iso(res[i].start);
    ch->start = uf_mono_now();
    ch->deadline = st->timeout > 0 ? ch->start + st->timeout : 0;
    fflush(NULL);
    pid_t pid = fork();
    if (pid < 0) {
        close(p[0]);
        close(p[1]);
        return UF_ERR(err, UF_EIO, NULL, "cannot start stage '%s': fork: %s", st->id, strerror(errno));
    }
    if (pid == 0) {
        if (o->heap_tuned) uf_heap_restore();
        close(p[0]);
        ch->pipe_fd = p[1];
        child_main(wf, res, i, ch, c, sfd, blocked);
    }
    close(p[1]);
    ch->pipe_fd = p[0];
    ch->pid = pid;
    if (o->progress) uf_progress_started(o->progress, st->id);
    return 0;
}

void uf_error_one_line(const uf_error *e, char *out, size_t n) {
    char buf[2048];
    uf_error_format(e, buf, sizeof buf);
    char *nl = strchr(buf, '\n');
    if (nl) *nl = '\0';
    int k = e->hint[0] ? snprintf(out, n, "%s (%s)", buf, e->hint) : snprintf(out, n, "%s", buf);
    if (k >= (int)n && n > 4) memcpy(out + n - 4, "...", 4); /* cut, and say so */
}

/* ---- finishing a stage ---- */

/* The child's wall and CPU time and peak memory, as the action records them. */
static void take_usage(uf_stage_result *r, const uf_child *ch, const struct rusage *ru) {
    /* to the microsecond, as rusage counts: short decimals print fast and read well */
    r->wall_s = round((uf_mono_now() - ch->start) * 1e6) / 1e6;
    r->cpu_s = (double)(ru->ru_utime.tv_sec + ru->ru_stime.tv_sec) +
               (double)(ru->ru_utime.tv_usec + ru->ru_stime.tv_usec) / 1e6;
    r->peak_rss_kb = ru->ru_maxrss;
}

/* Why the stage failed, from its wait status and its result file (have_result: the file
 * was read; ok and se: what it says); r->failure stays empty for a clean success. */
static void judge_exit(const uf_wf_stage *st, uf_stage_result *r, const uf_child *ch, int status,
                       int cancelling, int have_result, int ok, const uf_error *se) {
    char sig[32];
    if (WIFSIGNALED(status)) {
        int s = WTERMSIG(status);
        if (ch->timed_out)
            snprintf(r->failure, UF_FAILURE_MAX, "timed out after %g s (killed)", st->timeout);
        else if (cancelling)
            snprintf(r->failure, UF_FAILURE_MAX, "cancelled");
        else
            snprintf(r->failure, UF_FAILURE_MAX, "killed by signal %d (%s)%s", s,
                     uf_signal_name(s, sig, sizeof sig), s == SIGKILL ? "; out of memory?" : "");
    } else if (WIFEXITED(status) && WEXITSTATUS(status) != 0) {
        r->bad_input = have_result && !ok && se->code == UF_EBADINPUT;
        if (have_result && !ok && cancelling && se->code == UF_ECANCEL) /* it saw the cancel and stopped */
            snprintf(r->failure, UF_FAILURE_MAX, "cancelled");
        else if (have_result && !ok) uf_error_one_line(se, r->failure, UF_FAILURE_MAX);
        else if (ch->why[0]) snprintf(r->failure, UF_FAILURE_MAX, "%s", ch->why);
        else snprintf(r->failure, UF_FAILURE_MAX, "exited with status %d", WEXITSTATUS(status));
    } else if (!have_result || !ok) {
        snprintf(r->failure, UF_FAILURE_MAX, "exited without a result");
    }
}

/* Moves each written output into the store (r->out_hashes, r->out_present); a missing
 * required output or a failed put fails the stage.  Returns UF_ENOSPC (err filled) when
 * the store is full, else 0. */
static int store_outputs(uf_cache *c, const uf_wf_stage *st, uf_stage_result *r, uf_child *ch,
                         uf_error *err) {
    int rc = 0;
    for (size_t k = 0; k < r->n_outputs && !r->failure[0]; k++) {
        struct stat sb;
        if (lstat(ch->out_tmp[k], &sb) != 0 || !S_ISREG(sb.st_mode)) {
            r->out_present[k] = 0;
            if (!(st->def->outputs[k].flags & UF_PORT_OPTIONAL))
                snprintf(r->failure, UF_FAILURE_MAX, "did not write required output '%s'",
                         st->def->outputs[k].name);
            continue;
        }
        uf_error pe;
        uf_error_clear(&pe);
        if (uf_cache_put_file(c, ch->out_tmp[k], &r->out_hashes[k], &pe) != 0) {
            uf_error_one_line(&pe, r->failure, UF_FAILURE_MAX);
            if (pe.code == UF_ENOSPC) rc = UF_ERR(err, UF_ENOSPC, NULL, "%s", pe.msg);
            break;
        }
        free(ch->out_tmp[k]);
        ch->out_tmp[k] = NULL;
        r->out_present[k] = 1;
    }
    return rc;
}

/* The action record of a stage that ran (copies of metrics and warnings, or empty ones);
 * NULL when out of memory. */
static cJSON *action_of(const uf_wf_stage *st, const uf_stage_result *r, const cJSON *metrics,
                        const cJSON *warnings) {
    cJSON *a = cJSON_CreateObject();
    char hex[65];
    cJSON_AddStringToObject(a, "stage", st->def->name);
    cJSON_AddNumberToObject(a, "version", st->def->version);
    uf_hash_hex(&r->key, hex);
    cJSON_AddStringToObject(a, "key", hex);
    cJSON *outs = cJSON_AddObjectToObject(a, "outputs");
    for (size_t k = 0; k < r->n_outputs; k++) {
        if (!r->out_present[k]) continue;
        uf_hash_hex(&r->out_hashes[k], hex);
        cJSON_AddStringToObject(outs, st->def->outputs[k].name, hex);
    }
    cJSON_AddItemToObject(a, "metrics", metrics ? cJSON_Duplicate(metrics, 1) : cJSON_CreateObject());
    cJSON_AddItemToObject(a, "warnings", warnings ? cJSON_Duplicate(warnings, 1) : cJSON_CreateArray());
    cJSON_AddStringToObject(a, "start", r->start);
    cJSON_AddNumberToObject(a, "wall_s", r->wall_s);
    cJSON_AddNumberToObject(a, "cpu_s", r->cpu_s);
    cJSON_AddNumberToObject(a, "peak_rss_kb", (double)r->peak_rss_kb);
    if (r->agent) { /* who ran it, so a later run that reuses it can say so (crate_actions.c) */
        cJSON *ag = cJSON_Parse(r->agent);
        if (ag) cJSON_AddItemToObject(a, "agent", ag);
    }
    return a;
}

/* Writes the action under the stage's key; a failed write fails the stage.  Returns
 * UF_ENOSPC (err filled) when the store is full, else 0. */
static int record_action(uf_cache *c, const uf_wf_stage *st, uf_stage_result *r, const cJSON *metrics,
                         const cJSON *warnings, uf_error *err) {
    int rc = 0;
    cJSON *a = action_of(st, r, metrics, warnings);
    uf_error ae;
    uf_error_clear(&ae);
    if (uf_cache_put_action(c, &r->key, a, &ae) != 0) {
        uf_error_one_line(&ae, r->failure, UF_FAILURE_MAX);
        if (ae.code == UF_ENOSPC) rc = UF_ERR(err, UF_ENOSPC, NULL, "%s", ae.msg);
    }
    cJSON_Delete(a);
    return rc;
}

/* The result keeps the child's metrics and warnings (taken, not copied), or empty ones. */
static void keep_metrics(uf_stage_result *r, cJSON *metrics, cJSON *warnings) {
    cJSON_Delete(r->metrics);
    cJSON_Delete(r->warnings);
    r->metrics = metrics ? metrics : cJSON_CreateObject();
    r->warnings = warnings ? warnings : cJSON_CreateArray();
}

/* The outcome (a failure in a cancelled run that says "cancelled" is a skip) and its line. */
static void settle(const uf_wf_stage *st, uf_stage_result *r, int cancelling, const uf_exec_opts *o) {
    if (r->failure[0]) {
        r->outcome = cancelling && !strcmp(r->failure, "cancelled") ? UF_OUT_SKIPPED : UF_OUT_FAILED;
        memset(r->out_present, 0, r->n_outputs);
        if (o->progress) {
            if (r->outcome == UF_OUT_FAILED) uf_progress_failed(o->progress, st->id, r->failure);
            else uf_progress_skipped(o->progress, st->id, r->failure);
        }
    } else {
        r->outcome = UF_OUT_RAN;
        if (o->progress) uf_progress_ran(o->progress, st->id, st->def->name, r->wall_s);
        uf_exec_say_warnings(o, st->id, r);
    }
}

/* Records a reaped child: outputs into the store and the action, or the failure. */
int uf_child_finish(uf_cache *c, const uf_workflow *wf, uf_stage_result *res, uf_child *ch,
                        int status, const struct rusage *ru, int cancelling, const uf_exec_opts *o,
                        uf_error *err) {
    size_t i = ch->stage;
    const uf_wf_stage *st = &wf->stages[i];
    uf_stage_result *r = &res[i];
    take_usage(r, ch, ru);
    int ok = 0, rc = 0;
    uf_error se, re;
    uf_error_clear(&se);
    uf_error_clear(&re);
    cJSON *metrics = NULL, *warnings = NULL;
    int have_result = uf_stage_result_read(ch->result_path, &ok, &se, &metrics, &warnings, &re) == 0;
    judge_exit(st, r, ch, status, cancelling, have_result, ok, &se);
    if (!r->failure[0]) rc = store_outputs(c, st, r, ch, err);
    free(r->agent);
    r->agent = NULL;
    const cJSON *agent = cJSON_GetObjectItemCaseSensitive(wf->metadata, "agent");
    if (!r->failure[0] && agent) r->agent = cJSON_PrintUnformatted(agent); /* NULL when out of memory: not recorded */
    if (!r->failure[0]) rc = record_action(c, st, r, metrics, warnings, err); /* rc is 0 here */
    keep_metrics(r, metrics, warnings);
    if (ch->lock_fd >= 0) uf_cache_unlock(c, ch->lock_fd); /* only after the action is written */
    ch->lock_fd = -1;
    settle(st, r, cancelling, o);
    uf_child_free(ch, r->n_outputs);
    return rc;
}

void uf_child_read_progress(const uf_workflow *wf, uf_child *ch, const uf_exec_opts *o) {
    for (;;) {
        ssize_t k = read(ch->pipe_fd, ch->pbuf + ch->plen, sizeof ch->pbuf - 1 - ch->plen);
        if (k <= 0) {
            if (k == 0) { close(ch->pipe_fd); ch->pipe_fd = -1; }
            break;
        }
        ch->plen += (size_t)k;
        ch->pbuf[ch->plen] = '\0';
        char *nl, *start = ch->pbuf, phase[32] = "";
        double last = -1;
        long iter = 0, n_iter = 0;
        while ((nl = strchr(start, '\n'))) {
            *nl = '\0';
            if (start[0] == '!') snprintf(ch->why, sizeof ch->why, "%s", start + 1);
            else { /* "<fraction>" or "<fraction> <iter> <n_iter> <phase>" (stagectx.c) */
                char *end;
                last = strtod(start, &end);
                iter = n_iter = 0, phase[0] = '\0';
                if (sscanf(end, " %ld %ld %31s", &iter, &n_iter, phase) < 2) iter = n_iter = 0;
            }
            start = nl + 1;
        }
        ch->plen = strlen(start);
        memmove(ch->pbuf, start, ch->plen + 1);
        if (ch->plen >= sizeof ch->pbuf - 1) ch->plen = 0;
        if (last >= 0 && o->progress) uf_progress_step(o->progress, wf->stages[ch->stage].id, last, iter, n_iter, phase);
    }
}
