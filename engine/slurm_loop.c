/* engine/slurm_loop.c: submitting the job arrays, polling them, cancelling them (slurm.h). */
#include <errno.h>
#include <math.h>
#include <poll.h>
#include <signal.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <sys/signalfd.h>
#include <unistd.h>

#include <cjson/cJSON.h>

#include "engine/clock.h"
#include "engine/fs.h"
#include "engine/progress.h"
#include "engine/slurm.h"
#include "engine/slurm_internal.h"

/* ---- small helpers ---- */

/* s single-quoted for sh. */
static void shq(char *out, size_t n, const char *s) {
    size_t k = 0;
    if (k + 1 < n) out[k++] = '\'';
    for (; *s && k + 5 < n; s++) {
        if (*s == '\'') { memcpy(out + k, "'\\''", 4); k += 4; }
        else out[k++] = *s;
    }
    if (k + 1 < n) out[k++] = '\'';
    out[k] = '\0';
}

static uf_progress_sink *sink(sl_run *S) { return S->eo->progress; }

/* The id the lines show: "<dataset>/<stage>". */
static const char *shown(sl_run *S, const sl_task *t) { return S->b->merged.stages[t->m].id; }

static void log_path(const sl_run *S, const sl_task *t, char *out, size_t n) {
    snprintf(out, n, "%s/log/%s.%zu.out", S->dir, t->group->id, t->ds);
}

/* The last lines of a failed task's log, indented under its FAILED line. */
static void say_log_tail(sl_run *S, const sl_task *t) {
    uf_progress_sink *p = sink(S);
    if (!p || !p->f) return;
    char path[4200];
    log_path(S, t, path, sizeof path);
    size_t n = 0;
    int enoent = 0;
    uf_error e;
    uf_error_clear(&e);
    char *text = uf_fs_read_all(path, &n, &enoent, &e);
    uf_progress_flush(p);
    if (!text) { fprintf(p->f, "    (no log at %s)\n", path); return; }
    size_t lines = 0, at = n;
    while (at > 0 && lines < 13) if (text[--at] == '\n') lines++;
    if (at > 0) at++;
    fprintf(p->f, "    %s:\n", path);
    for (char *l = text + at, *nl; l < text + n; l = nl + 1) {
        nl = strchr(l, '\n');
        if (!nl) nl = text + n;
        if (nl > l) fprintf(p->f, "    | %.*s\n", (int)(nl - l), l);
    }
    fflush(p->f);
    free(text);
}

/* The value of `key=` in scontrol's one-line output. */
static void field(const char *text, const char *key, char *out, size_t n) {
    out[0] = '\0';
    size_t kl = strlen(key);
    for (const char *p = text; (p = strstr(p, key)) != NULL; p += kl) {
        if ((p == text || p[-1] == ' ' || p[-1] == '\n') && p[kl] == '=') {
            const char *v = p + kl + 1;
            size_t len = strcspn(v, " \n");
            snprintf(out, n, "%.*s", (int)len, v);
            return;
        }
    }
}

/* ---- ending a task ---- */

static void settle(sl_run *S, sl_task *t, int state) {
    uf_stage_result *r = &S->b->res[t->m];
    const uf_wf_stage *st = &S->b->merged.stages[t->m];
    uf_progress_sink *p = sink(S);
    t->state = state;
    r->start[0] = '\0';
    if (state == T_OK) {
        r->outcome = t->ran ? UF_OUT_RAN : UF_OUT_CACHED;
        char what[256];
        snprintf(what, sizeof what, "%s; job %s on %s", st->def->name, t->job, t->node[0] ? t->node : "?");
        if (p && t->ran) uf_progress_ran(p, shown(S, t), what, r->wall_s);
        else if (p) uf_progress_cached(p, shown(S, t), what);
    } else if (state == T_FAILED) {
        r->outcome = UF_OUT_FAILED;
        S->any_failed = 1;
        char line[UF_FAILURE_MAX + 64];
        snprintf(line, sizeof line, "%s (job %s)", t->failure, t->job);
        if (p) uf_progress_failed(p, shown(S, t), line);
        say_log_tail(S, t);
    } else {
        r->outcome = UF_OUT_SKIPPED;
        if (p) uf_progress_skipped(p, shown(S, t), t->failure);
    }
}

/* The same dataset's task of an upstream group that did not succeed, or NULL. */
static const sl_task *failed_upstream(sl_run *S, const sl_task *t) {
    const sl_group *g = t->group;
    for (size_t z = 0; z < g->n_ups; z++) {
        const sl_group *u = &S->groups[g->ups[z]];
        for (size_t k = 0; k < u->n_tasks; k++)
            if (u->tasks[k].ds == t->ds && (u->tasks[k].state == T_FAILED || u->tasks[k].state == T_DROPPED ||
                                            u->tasks[k].state == T_CANCELLED))
                return &u->tasks[k];
    }
    return NULL;
}

/* Reads what its job wrote; 1 when there was a status file. */
static int read_status(sl_run *S, sl_task *t) {
    char path[4200];
    snprintf(path, sizeof path, "%s/status/%s.%zu.json", S->dir, t->group->id, t->ds);
    size_t n = 0;
    int enoent = 0;
    uf_error e;
    uf_error_clear(&e);
    char *text = uf_fs_read_all(path, &n, &enoent, &e);
    cJSON *s = text ? cJSON_ParseWithLength(text, n) : NULL;
    free(text);
    if (!s) return 0;
    const cJSON *state = cJSON_GetObjectItemCaseSensitive(s, "state");
    const cJSON *node = cJSON_GetObjectItemCaseSensitive(s, "node");
    const cJSON *why = cJSON_GetObjectItemCaseSensitive(s, "failure");
    const cJSON *reason = cJSON_GetObjectItemCaseSensitive(s, "reason");
    const cJSON *wall = cJSON_GetObjectItemCaseSensitive(s, "wall_s");
    if (cJSON_IsString(node)) snprintf(t->node, sizeof t->node, "%s", node->valuestring);
    if (cJSON_IsString(reason)) snprintf(t->reason, sizeof t->reason, "%s", reason->valuestring);
    if (cJSON_IsNumber(wall)) S->b->res[t->m].wall_s = wall->valuedouble;
    const char *st = cJSON_IsString(state) ? state->valuestring : "";
    if (!strcmp(st, "ran") || !strcmp(st, "cached")) {
        t->ran = !strcmp(st, "ran");
        settle(S, t, T_OK);
    } else if (!strcmp(st, "cancelled") && S->cancelled) {
        snprintf(t->failure, sizeof t->failure, "cancelled");
        settle(S, t, T_CANCELLED);
    } else {
        snprintf(t->failure, sizeof t->failure, "%s", !strcmp(st, "cancelled") ? "its job was cancelled (scancel, or a time limit)"
                                                     : cJSON_IsString(why) && why->valuestring[0] ? why->valuestring
                                                     : "failed");
        settle(S, t, T_FAILED);
    }
    cJSON_Delete(s);
    return 1;
}

/* A task gone from the queue: its status file, else sacct, else scontrol show job. */
static void finish_task(sl_run *S, sl_task *t) {
    if (read_status(S, t)) return;
    const sl_task *up = failed_upstream(S, t);
    if (up) {
        snprintf(t->failure, sizeof t->failure, "upstream '%s' failed", up->group->id);
        settle(S, t, T_DROPPED);
        return;
    }
    char state[64] = "", reason[128] = "", code[32] = "", node[64] = "";
    char *out = NULL, *eout = NULL;
    if (!S->sacct_off && uf_slurm_have("sacct")) {
        const char *argv[] = {"sacct", "-n", "-P", "-X", "-j", t->job, "-o", "State,ExitCode,NodeList", NULL};
        int rc = uf_slurm_cmd(argv, &out, &eout);
        if (rc == 0 && out && out[0]) sscanf(out, "%63[^|]|%31[^|]|%63[^\n]", state, code, node);
        else S->sacct_off = 1; /* accounting off ("Slurm accounting storage is disabled") */
        free(out), free(eout);
        out = eout = NULL;
    }
    if (!state[0]) {
        const char *argv[] = {"scontrol", "-o", "show", "job", t->job, NULL};
        if (uf_slurm_cmd(argv, &out, &eout) == 0 && out) {
            field(out, "JobState", state, sizeof state);
            field(out, "Reason", reason, sizeof reason);
            field(out, "ExitCode", code, sizeof code);
            field(out, "NodeList", node, sizeof node);
        }
        free(out), free(eout);
    }
    if (node[0] && strcmp(node, "(null)")) snprintf(t->node, sizeof t->node, "%s", node);
    if (S->cancelled) {
        snprintf(t->failure, sizeof t->failure, "cancelled");
        settle(S, t, T_CANCELLED);
    } else if (!strncmp(state, "CANCELLED", 9) && !strcmp(reason, "DependencyNeverSatisfied")) {
        snprintf(t->failure, sizeof t->failure, "an upstream job failed");
        settle(S, t, T_DROPPED);
    } else {
        char lp[4200];
        log_path(S, t, lp, sizeof lp);
        snprintf(t->failure, sizeof t->failure, "its job ended %s%s%s%s%s without a status (killed, out of memory, a time limit or a node failure?)",
                 state[0] ? state : "(state unknown: no accounting, and slurmctld forgot it)", reason[0] && strcmp(reason, "None") ? ", " : "",
                 reason[0] && strcmp(reason, "None") ? reason : "", code[0] ? ", exit code " : "", code);
        settle(S, t, T_FAILED);
    }
}

/* ---- submitting ---- */

/* "0-4,6,9-10" (and "%N" with a cap) of the live tasks' dataset indices. */
static void array_spec(const sl_group *g, int cap, char *out, size_t n) {
    size_t k = 0;
    out[0] = '\0';
    for (size_t i = 0; i < g->n_tasks; i++) {
        if (g->tasks[i].state != T_WAIT) continue;
        size_t j = i;
        while (j + 1 < g->n_tasks && g->tasks[j + 1].state == T_WAIT && g->tasks[j + 1].ds == g->tasks[j].ds + 1) j++;
        k += (size_t)snprintf(out + k, k < n ? n - k : 0, "%s%zu", k ? "," : "", g->tasks[i].ds);
        if (j > i) k += (size_t)snprintf(out + k, k < n ? n - k : 0, "-%zu", g->tasks[j].ds);
        i = j;
    }
    if (cap > 0 && k < n) snprintf(out + k, n - k, "%%%d", cap);
}

typedef struct args {
    char *v[96];
    int n;
} args;

static void add(args *a, const char *fmt, const char *s) {
    if (a->n >= 94) return;
    size_t len = strlen(fmt) + (s ? strlen(s) : 0) + 1;
    char *x = malloc(len);
    if (!x) return;
    snprintf(x, len, fmt, s ? s : "");
    a->v[a->n++] = x;
    a->v[a->n] = NULL;
}

static void args_free(args *a) {
    for (int i = 0; i < a->n; i++) free(a->v[i]);
    a->n = 0;
}

/* Submits group g's live tasks (one array, or one job for a single dataset). */
static void submit(sl_run *S, sl_group *g) {
    uf_batch_run *b = S->b;
    const uf_slurm_opts *so = &b->o->slurm_opts;
    int array = b->n > 1;
    args a = {{0}, 0};
    char buf[8192], dep[2048] = "";
    size_t dk = 0;
    for (size_t z = 0; z < g->n_ups; z++) {
        const sl_group *u = &S->groups[g->ups[z]];
        if (u->finished || !u->job_id) continue;
        dk += (size_t)snprintf(dep + dk, dk < sizeof dep ? sizeof dep - dk : 0, "%s%ld", dk ? ":" : array ? "aftercorr:" : "afterok:",
                               u->job_id);
    }
    add(&a, "%s", "sbatch");
    add(&a, "%s", "--parsable");
    add(&a, "--job-name=uf-%s", g->id);
    add(&a, "--chdir=%s", S->cwd);
    add(&a, "%s", "--kill-on-invalid-dep=yes");
    snprintf(buf, sizeof buf, array ? "%s/log/%s.%%a.out" : "%s/log/%s.0.out", S->dir, g->id);
    add(&a, "--output=%s", buf);
    if (dep[0]) add(&a, "--dependency=%s", dep);
    if (array) {
        array_spec(g, so->max_jobs, buf, sizeof buf);
        add(&a, "--array=%s", buf);
    }
    for (size_t i = 0; i < so->n_sbatch; i++) add(&a, "%s", so->sbatch[i]);
    if (g->res.partition) add(&a, "--partition=%s", g->res.partition);
    if (g->res.time) add(&a, "--time=%s", g->res.time);
    if (g->res.cpus_per_task > 0) snprintf(buf, sizeof buf, "%d", g->res.cpus_per_task), add(&a, "--cpus-per-task=%s", buf);
    if (g->res.mem_mb > 0) snprintf(buf, sizeof buf, "%.0fM", ceil(g->res.mem_mb)), add(&a, "--mem=%s", buf);
    for (size_t i = 0; i < g->res.n_sbatch; i++) add(&a, "%s", g->res.sbatch[i]);
    char self[4200], desc[4200], wrap[8600];
    shq(self, sizeof self, so->self);
    snprintf(buf, sizeof buf, "%s/desc/%s.", S->dir, g->id);
    shq(desc, sizeof desc, buf);
    if (array) snprintf(wrap, sizeof wrap, "exec %s _job %s\"$SLURM_ARRAY_TASK_ID\"'.json'", self, desc);
    else snprintf(wrap, sizeof wrap, "exec %s _job %s'0.json'", self, desc);
    add(&a, "--wrap=%s", wrap);
    char *out = NULL, *eout = NULL;
    int rc = uf_slurm_cmd((const char *const *)a.v, &out, &eout);
    long id = rc == 0 && out ? strtol(out, NULL, 10) : 0;
    args_free(&a);
    g->submitted = 1;
    if (id <= 0) {
        char *nl = eout ? strchr(eout, '\n') : NULL;
        if (nl && nl[1] == '\0') *nl = '\0';
        for (size_t i = 0; i < g->n_tasks; i++) {
            sl_task *t = &g->tasks[i];
            if (t->state != T_WAIT) continue;
            snprintf(t->failure, sizeof t->failure, "sbatch failed (status %d): %s", rc, eout && eout[0] ? eout : "no message");
            settle(S, t, T_FAILED);
        }
        g->finished = 1;
    } else {
        g->job_id = id;
        S->submissions++;
        for (size_t i = 0; i < g->n_tasks; i++) {
            sl_task *t = &g->tasks[i];
            if (t->state != T_WAIT) continue;
            t->state = T_QUEUED;
            S->tasks_submitted++;
            if (array) snprintf(t->job, sizeof t->job, "%ld_%zu", id, t->ds);
            else snprintf(t->job, sizeof t->job, "%ld", id);
        }
    }
    free(out), free(eout);
}

static size_t queued(const sl_run *S) {
    size_t n = 0;
    for (size_t g = 0; g < S->n_groups; g++)
        for (size_t k = 0; k < S->groups[g].n_tasks; k++) n += S->groups[g].tasks[k].state == T_QUEUED;
    return n;
}

/* Submits every group whose upstream groups are submitted, within --slurm-max-jobs;
 * returns how many groups remain unsubmitted. */
static size_t submit_ready(sl_run *S) {
    size_t left = 0;
    int cap = S->b->o->slurm_opts.max_jobs;
    for (size_t gi = 0; gi < S->n_groups; gi++) {
        sl_group *g = &S->groups[gi];
        if (g->submitted) continue;
        int ready = 1;
        for (size_t z = 0; z < g->n_ups; z++) ready &= S->groups[g->ups[z]].submitted;
        if (!ready) { left++; continue; }
        size_t live = 0;
        for (size_t k = 0; k < g->n_tasks; k++) { /* a dataset whose upstream failed has nothing to run */
            sl_task *t = &g->tasks[k];
            const sl_task *up = t->state == T_WAIT ? failed_upstream(S, t) : NULL;
            if (up) {
                snprintf(t->failure, sizeof t->failure, "upstream '%s' failed", up->group->id);
                settle(S, t, T_DROPPED);
            }
            live += t->state == T_WAIT;
        }
        if (live == 0) { g->submitted = g->finished = 1; continue; }
        size_t q = queued(S);
        if (cap > 0 && q > 0 && q + live > (size_t)cap) { left++; continue; }
        submit(S, g);
    }
    return left;
}

/* ---- polling ---- */

static sl_task *task_by_job(sl_run *S, long id, long task) {
    for (size_t g = 0; g < S->n_groups; g++) {
        if (S->groups[g].job_id != id) continue;
        for (size_t k = 0; k < S->groups[g].n_tasks; k++)
            if (task < 0 || (long)S->groups[g].tasks[k].ds == task) return &S->groups[g].tasks[k];
    }
    return NULL;
}

/* One squeue for all our jobs; tasks no longer listed have ended.  0, or -1 when squeue
 * could not answer (nothing is concluded then). */
static int poll_queue(sl_run *S) {
    char ids[8192] = "";
    size_t k = 0;
    for (size_t g = 0; g < S->n_groups; g++) {
        int live = 0;
        for (size_t i = 0; i < S->groups[g].n_tasks; i++) live |= S->groups[g].tasks[i].state == T_QUEUED;
        if (live && k + 24 < sizeof ids) k += (size_t)snprintf(ids + k, sizeof ids - k, "%s%ld", k ? "," : "", S->groups[g].job_id);
    }
    if (!k) return 0;
    const char *argv[] = {"squeue", "-h", "-r", "-j", ids, "-o", "%i|%T|%N", NULL};
    char *out = NULL, *eout = NULL;
    int rc = uf_slurm_cmd(argv, &out, &eout);
    if (rc != 0 && eout && strstr(eout, "Invalid job id")) { /* one of them purged already: ask for all of ours */
        free(out), free(eout);
        const char *me[] = {"squeue", "-h", "-r", "--me", "-o", "%i|%T|%N", NULL};
        rc = uf_slurm_cmd(me, &out, &eout);
    }
    if (rc != 0) {
        free(out), free(eout);
        return -1;
    }
    for (size_t g = 0; g < S->n_groups; g++)
        for (size_t i = 0; i < S->groups[g].n_tasks; i++) S->groups[g].tasks[i].running |= 0;
    unsigned char *seen = calloc(S->b->merged.n_stages + 1, 1);
    for (char *l = out, *nl; l && *l; l = nl ? nl + 1 : NULL) {
        nl = strchr(l, '\n');
        if (nl) *nl = '\0';
        char *end;
        long id = strtol(l, &end, 10), task = -1;
        if (*end == '_') task = strtol(end + 1, &end, 10);
        char *bar = strchr(l, '|');
        if (!bar) continue;
        char *state = bar + 1, *bar2 = strchr(state, '|');
        if (bar2) *bar2 = '\0';
        sl_task *t = task_by_job(S, id, task);
        if (!t || t->state != T_QUEUED) continue;
        if (seen) seen[t->m] = 1;
        if (!strcmp(state, "RUNNING") && !t->running) {
            t->running = 1;
            if (bar2 && bar2[1]) snprintf(t->node, sizeof t->node, "%s", bar2 + 1);
            snprintf(S->b->res[t->m].start, sizeof S->b->res[t->m].start, "running");
            if (sink(S)) uf_progress_started(sink(S), shown(S, t));
        }
    }
    for (size_t g = 0; seen && g < S->n_groups; g++) {
        sl_group *gr = &S->groups[g];
        for (size_t i = 0; i < gr->n_tasks; i++)
            if (gr->tasks[i].state == T_QUEUED && !seen[gr->tasks[i].m]) finish_task(S, &gr->tasks[i]);
        int done = gr->submitted;
        for (size_t i = 0; i < gr->n_tasks; i++) done &= gr->tasks[i].state != T_QUEUED && gr->tasks[i].state != T_WAIT;
        gr->finished = done;
    }
    free(seen);
    free(out), free(eout);
    return 0;
}

/* scancel exactly the job ids this run submitted that still have tasks in the queue. */
static void cancel_all(sl_run *S) {
    const char *argv[256];
    char ids[250][24];
    int n = 0;
    argv[n++] = "scancel";
    for (size_t g = 0; g < S->n_groups && n < 250; g++) {
        sl_group *gr = &S->groups[g];
        int live = 0;
        for (size_t i = 0; i < gr->n_tasks; i++) {
            if (gr->tasks[i].state == T_WAIT) {
                snprintf(gr->tasks[i].failure, sizeof gr->tasks[i].failure, "cancelled");
                settle(S, &gr->tasks[i], T_CANCELLED);
            }
            live |= gr->tasks[i].state == T_QUEUED;
        }
        gr->submitted = 1;
        if (!live) continue;
        snprintf(ids[n], sizeof ids[n], "%ld", gr->job_id);
        argv[n] = ids[n];
        n++;
    }
    argv[n] = NULL;
    if (n == 1) return;
    char *out = NULL, *eout = NULL;
    int rc = uf_slurm_cmd(argv, &out, &eout);
    uf_progress_sink *p = sink(S);
    if (p && p->f) {
        uf_progress_flush(p);
        fprintf(p->f, "  cancelling %d job%s of this run:", n - 1, n == 2 ? "" : "s");
        for (int i = 1; i < n; i++) fprintf(p->f, " %s", argv[i]);
        fprintf(p->f, "%s%s\n", rc ? " (scancel: " : "", rc ? (eout ? eout : "failed") : "");
        if (rc) fprintf(p->f, ")\n");
    }
    free(out), free(eout);
}

int sl_loop(sl_run *S, uf_error *err) {
    sigset_t mask, old;
    sigemptyset(&mask);
    sigaddset(&mask, SIGINT);
    sigaddset(&mask, SIGTERM);
    sigaddset(&mask, SIGHUP);
    sigprocmask(SIG_BLOCK, &mask, &old);
    S->sfd = signalfd(-1, &mask, SFD_CLOEXEC | SFD_NONBLOCK);
    double poll_s = S->b->o->slurm_opts.poll_s > 0 ? S->b->o->slurm_opts.poll_s : 0.5;
    double give_up = 0, last_ok = uf_mono_now(), warned = 0;
    int rc = 0;
    for (;;) {
        size_t left = S->cancelled ? 0 : submit_ready(S);
        size_t q = queued(S);
        if (q == 0 && left == 0) break;
        if (q == 0 && left > 0) { /* nothing runs, nothing can be submitted: the datasets' graphs disagree */
            rc = UF_ERR(err, UF_EINVAL, NULL, "the datasets' stages depend on each other in different orders; "
                        "cannot chain one job array per stage");
            uf_error_hint(err, "give datasets that extend the same workflow without reordering its stages");
            break;
        }
        struct pollfd pf = {S->sfd, POLLIN, 0};
        if (poll(&pf, S->sfd >= 0 ? 1 : 0, (int)(poll_s * 1000)) > 0) {
            struct signalfd_siginfo si;
            while (read(S->sfd, &si, sizeof si) == (ssize_t)sizeof si) {
                if (S->cancelled) { give_up = uf_mono_now(); continue; } /* a second one: stop waiting */
                S->cancelled = 1;
                S->cancel_sig = (int)si.ssi_signo;
                give_up = uf_mono_now() + 60;
                cancel_all(S);
            }
        }
        if (poll_queue(S) == 0) last_ok = uf_mono_now();
        else if (uf_mono_now() - last_ok > 30 && uf_mono_now() - warned > 60 && sink(S) && sink(S)->f) {
            uf_progress_flush(sink(S));
            fprintf(sink(S)->f, "  warning: squeue has not answered for %.0f s; still waiting for the jobs\n",
                    uf_mono_now() - last_ok);
            warned = uf_mono_now();
        }
        if (S->cancelled && uf_mono_now() >= give_up) {
            for (size_t g = 0; g < S->n_groups; g++)
                for (size_t i = 0; i < S->groups[g].n_tasks; i++)
                    if (S->groups[g].tasks[i].state == T_QUEUED) {
                        snprintf(S->groups[g].tasks[i].failure, UF_FAILURE_MAX, "cancelled");
                        settle(S, &S->groups[g].tasks[i], T_CANCELLED);
                    }
            break;
        }
    }
    if (sink(S)) uf_progress_end(sink(S));
    if (S->sfd >= 0) {
        close(S->sfd);
        S->sfd = -1;
    }
    sigprocmask(SIG_SETMASK, &old, NULL);
    if (sink(S) && sink(S)->f)
        fprintf(sink(S)->f, "  slurm: %zu submission%s, %zu task%s\n", S->submissions, S->submissions == 1 ? "" : "s",
                S->tasks_submitted, S->tasks_submitted == 1 ? "" : "s");
    return rc;
}
