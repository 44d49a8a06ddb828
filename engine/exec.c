/* engine/exec.c: the local executor (see exec.h).
 *
 * One loop, no threads: signals (SIGCHLD, and SIGINT, SIGTERM, SIGHUP and SIGPIPE, which all
 * cancel the run) arrive on a signalfd, so the
 * engine keeps no global flag; children's progress arrives on pipes; poll(2) waits on
 * both with a timeout set by the nearest stage deadline.  Each pass over the topological
 * order decides every stage whose inputs are known, so the number of passes is bounded by
 * the number of completions, and a no-op rerun is a single pass. */
#include "engine/exec.h"

#include <errno.h>
#include <fcntl.h>
#include <math.h>
#include <poll.h>
#include <signal.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <sys/prctl.h>
#include <sys/resource.h>
#include <sys/signalfd.h>
#include <sys/stat.h>
#include <sys/syscall.h>
#include <sys/wait.h>
#include <time.h>
#include <unistd.h>

#include <cjson/cJSON.h>

#include "engine/clock.h"
#include "engine/exec_child.h"
#include "engine/plan.h"
#include "engine/planstate.h"
#include "engine/stagectx.h"

static const struct { int sig; const char *name; } kSignals[] = {
    {SIGHUP, "SIGHUP"},   {SIGINT, "SIGINT"},   {SIGQUIT, "SIGQUIT"}, {SIGILL, "SIGILL"},
    {SIGTRAP, "SIGTRAP"}, {SIGABRT, "SIGABRT"}, {SIGBUS, "SIGBUS"},   {SIGFPE, "SIGFPE"},
    {SIGKILL, "SIGKILL"}, {SIGUSR1, "SIGUSR1"}, {SIGSEGV, "SIGSEGV"}, {SIGUSR2, "SIGUSR2"},
    {SIGPIPE, "SIGPIPE"}, {SIGALRM, "SIGALRM"}, {SIGTERM, "SIGTERM"}, {SIGXCPU, "SIGXCPU"},
    {SIGXFSZ, "SIGXFSZ"}, {SIGSYS, "SIGSYS"},
};

const char *uf_signal_name(int sig, char *buf, size_t n) {
    for (size_t i = 0; i < sizeof kSignals / sizeof kSignals[0]; i++)
        if (kSignals[i].sig == sig) return kSignals[i].name;
    snprintf(buf, n, "signal %d", sig);
    return buf;
}

/* ---- deciding a stage ---- */

enum { UP_READY, UP_WAIT, UP_FAILED, UP_MAYBE };

/* Collects the input hashes of stage i from its upstream results. */
static int upstream(const uf_workflow *wf, uf_stage_result *res, size_t i, const char **culprit) {
    const uf_wf_stage *st = &wf->stages[i];
    int state = UP_READY;
    for (size_t e = 0; e < st->n_inputs; e++) {
        const uf_wf_input *in = &st->inputs[e];
        const uf_stage_result *u = &res[in->from_index];
        if (u->outcome == UF_OUT_FAILED || u->outcome == UF_OUT_SKIPPED) {
            *culprit = in->from_stage;
            return UP_FAILED;
        }
        if (u->outcome == UF_OUT_WOULD_RUN || u->outcome == UF_OUT_WOULD_MAYBE) {
            *culprit = in->from_stage;
            state = UP_MAYBE;
            continue;
        }
        if (u->outcome != UF_OUT_CACHED && u->outcome != UF_OUT_RAN) {
            if (state == UP_READY) state = UP_WAIT;
            continue;
        }
        long k = uf_port_index(wf->stages[in->from_index].def->outputs, in->from_port);
        if (k >= 0 && u->out_present[k]) res[i].in_hashes[e] = u->out_hashes[k];
        else memset(&res[i].in_hashes[e], 0, sizeof res[i].in_hashes[e]);
    }
    return state;
}

/* Fills a hit's outputs, metrics and timings from its action, taking (detaching) the
 * action's metrics and warnings. */
static void restore_from(const uf_wf_stage *st, uf_stage_result *r, cJSON *src) {
    r->outcome = UF_OUT_CACHED;
    for (size_t k = 0; k < r->n_outputs; k++)
        r->out_present[k] = uf_plan_action_output(src, st->def->outputs[k].name, &r->out_hashes[k]) == 0;
    cJSON_Delete(r->metrics);
    cJSON_Delete(r->warnings);
    r->metrics = cJSON_DetachItemFromObjectCaseSensitive(src, "metrics");
    r->warnings = cJSON_DetachItemFromObjectCaseSensitive(src, "warnings");
    const cJSON *action = src;
    if (!r->metrics) r->metrics = cJSON_CreateObject();
    if (!r->warnings) r->warnings = cJSON_CreateArray();
    const cJSON *s = cJSON_GetObjectItemCaseSensitive(action, "start");
    snprintf(r->start, sizeof r->start, "%s", cJSON_IsString(s) ? s->valuestring : "");
    const cJSON *w = cJSON_GetObjectItemCaseSensitive(action, "wall_s");
    const cJSON *u = cJSON_GetObjectItemCaseSensitive(action, "cpu_s");
    const cJSON *m = cJSON_GetObjectItemCaseSensitive(action, "peak_rss_kb");
    r->wall_s = cJSON_IsNumber(w) ? w->valuedouble : 0;
    r->cpu_s = cJSON_IsNumber(u) ? u->valuedouble : 0;
    r->peak_rss_kb = cJSON_IsNumber(m) ? (long)m->valuedouble : 0;
    const cJSON *ag = cJSON_GetObjectItemCaseSensitive(action, "agent");
    free(r->agent);
    r->agent = cJSON_IsObject(ag) ? cJSON_PrintUnformatted(ag) : NULL;
}

static void restore_hit(const uf_wf_stage *st, uf_stage_result *r, cJSON *action) {
    restore_from(st, r, action);
    cJSON_Delete(action);
}

/* The previous run's entry for this stage id, when it recorded the same key and its outputs
 * are all still in the store: a hit without reading the action (actions load lazily). */
static int state_hit(uf_cache *c, const uf_wf_stage *st, const uf_hash *key, const uf_pstate_entry *pe) {
    uf_hash h;
    if (!pe || !uf_hash_equal(&pe->key, key)) return 0;
    for (size_t k = 0; st->def->outputs && st->def->outputs[k].name; k++) {
        if (uf_pstate_output(pe, st->def->outputs[k].name, &h) != 0) {
            if (st->def->outputs[k].flags & UF_PORT_OPTIONAL) continue;
            return 0;
        }
        if (!uf_cache_has_object(c, &h)) return 0;
    }
    return 1;
}

/* Fills a hit's outputs, metrics and timings from the previous run's plan state entry
 * (metrics and warnings stay text there, see uf_stage_result). */
static void restore_from_state(const uf_wf_stage *st, uf_stage_result *r, const uf_pstate_entry *pe) {
    r->outcome = UF_OUT_CACHED;
    for (size_t k = 0; k < r->n_outputs; k++)
        r->out_present[k] = uf_pstate_output(pe, st->def->outputs[k].name, &r->out_hashes[k]) == 0;
    cJSON_Delete(r->metrics);
    cJSON_Delete(r->warnings);
    r->metrics = r->warnings = NULL;
    r->metrics_json = pe->metrics.p, r->metrics_len = pe->metrics.n;
    r->warnings_json = pe->warnings.p, r->warnings_len = pe->warnings.n;
    size_t ns = pe->start.p ? pe->start.n : 0; /* a copy cut to the field, as snprintf would */
    if (ns > sizeof r->start - 1) ns = sizeof r->start - 1;
    if (ns) memcpy(r->start, pe->start.p, ns);
    r->start[ns] = '\0';
    r->wall_s = pe->wall_s;
    r->cpu_s = pe->cpu_s;
    r->peak_rss_kb = pe->peak_rss_kb;
    free(r->agent);
    r->agent = NULL;
    if (pe->agent.n && (r->agent = malloc(pe->agent.n + 1))) {
        memcpy(r->agent, pe->agent.p, pe->agent.n);
        r->agent[pe->agent.n] = '\0';
    }
}

void uf_exec_say_warnings(const uf_exec_opts *o, const char *id, const uf_stage_result *r) {
    if (!o->progress || o->dry_run) return;
    cJSON *parsed = NULL;
    const cJSON *w = r->warnings;
    if (!w && r->warnings_json && r->warnings_len > 2) /* "[]" on most hits: nothing to parse */
        w = parsed = cJSON_ParseWithLength(r->warnings_json, r->warnings_len);
    for (const cJSON *e = cJSON_IsArray(w) ? w->child : NULL; e; e = e->next)
        if (cJSON_IsString(e)) uf_progress_warning(o->progress, id, e->valuestring);
    cJSON_Delete(parsed);
}

/* ---- the loop ---- */

/* Computes the key and looks it up; returns 1 when decided (hit, or key failure), 0 when
 * the stage must run (reason filled), negative on an engine error. */
static int decide(uf_cache *c, const uf_workflow *wf, uf_stage_result *res, size_t i,
                  const uf_exec_opts *o, uf_error *err) {
    const uf_wf_stage *st = &wf->stages[i];
    uf_stage_result *r = &res[i];
    uf_error ke;
    uf_error_clear(&ke);
    if (uf_plan_key(c, st, r->in_hashes, r->file_hashes, &r->key, &ke) != 0) {
        r->outcome = UF_OUT_FAILED;
        uf_error_one_line(&ke, r->failure, UF_FAILURE_MAX);
        if (o->progress) uf_progress_failed(o->progress, st->id, r->failure);
        return 1;
    }
    r->key_known = 1;
    int missing = 0;
    const uf_pstate_entry *pe = uf_pstate_find(o->prev_state, st->id);
    if (!r->forced && state_hit(c, st, &r->key, pe)) {
        restore_from_state(st, r, pe);
        if (o->progress && !o->dry_run) uf_progress_cached(o->progress, st->id, st->def->name);
        uf_exec_say_warnings(o, st->id, r);
        return 1;
    }
    if (!r->forced) {
        cJSON *a = NULL;
        int hit = uf_plan_lookup(c, st->def, &r->key, &a, &missing, err);
        if (hit < 0) return hit;
        if (hit) {
            restore_hit(st, r, a);
            if (o->progress && !o->dry_run) uf_progress_cached(o->progress, st->id, st->def->name);
            uf_exec_say_warnings(o, st->id, r);
            return 1;
        }
    }
    cJSON *prev = uf_pstate_explain(pe); /* parsed only for a stage that runs */
    uf_plan_reason(st, prev, r->file_hashes, r->in_hashes, r->forced, missing, r->reason, UF_REASON_MAX);
    cJSON_Delete(prev);
    if (o->explain && o->progress) uf_progress_explain(o->progress, st->id, r->reason);
    return 0;
}

static int dry_run(uf_cache *c, const uf_workflow *wf, uf_stage_result *res, const uf_exec_opts *o,
                   uf_error *err) {
    int failed = 0;
    for (size_t k = 0; k < wf->n_stages; k++) {
        size_t i = wf->order[k];
        uf_stage_result *r = &res[i];
        if (!r->needed) continue;
        const char *culprit = NULL;
        int up = upstream(wf, res, i, &culprit);
        if (up == UP_FAILED) {
            r->outcome = UF_OUT_SKIPPED;
            snprintf(r->failure, UF_FAILURE_MAX, "upstream '%s' failed", culprit);
            continue;
        }
        if (up != UP_READY) {
            r->outcome = UF_OUT_WOULD_MAYBE;
            snprintf(r->reason, UF_REASON_MAX,
                     "after '%s' runs (its key needs that stage's outputs; it may then be a hit)",
                     culprit ? culprit : "upstream");
            continue;
        }
        int d = decide(c, wf, res, i, o, err);
        if (d < 0) return d;
        if (d == 0) r->outcome = UF_OUT_WOULD_RUN;
        if (r->outcome == UF_OUT_FAILED) failed = 1;
    }
    return failed ? UF_ESTAGE : 0;
}

/* The scheduler's queues: a stage enters `ready` once every stage it reads from is
 * decided, `runq` when it missed and waits for a free job slot, `lockq` when another
 * process holds its key's lock.  Consumers are kept in CSR form, so each completion costs
 * only its out-degree and a whole run is linear in stages + edges. */
typedef struct sched {
    size_t *waiting;             /* per stage: inputs not yet decided */
    size_t *cons_start, *cons;   /* consumers of stage i: cons[cons_start[i] .. cons_start[i+1]) */
    size_t *ready, r_head, r_tail;
    size_t *runq, q_head, q_tail;
    size_t *lockq, n_lock;
} sched;

static void sched_free(sched *s) {
    free(s->waiting);
    free(s->cons_start);
    free(s->cons);
    free(s->ready);
    free(s->runq);
    free(s->lockq);
}

static int sched_init(sched *s, const uf_workflow *wf, const uf_stage_result *res) {
    size_t n = wf->n_stages, ne = 0;
    memset(s, 0, sizeof *s);
    for (size_t i = 0; i < n; i++) ne += wf->stages[i].n_inputs;
    s->waiting = calloc(n + 1, sizeof *s->waiting);
    s->cons_start = calloc(n + 2, sizeof *s->cons_start);
    s->cons = calloc(ne + 1, sizeof *s->cons);
    s->ready = calloc(n + 1, sizeof *s->ready);
    s->runq = calloc(n + 1, sizeof *s->runq);
    s->lockq = calloc(n + 1, sizeof *s->lockq);
    if (!s->waiting || !s->cons_start || !s->cons || !s->ready || !s->runq || !s->lockq) return UF_ENOMEM;
    for (size_t i = 0; i < n; i++)
        for (size_t e = 0; e < wf->stages[i].n_inputs; e++) s->cons_start[wf->stages[i].inputs[e].from_index + 1]++;
    for (size_t i = 0; i < n; i++) s->cons_start[i + 1] += s->cons_start[i];
    size_t *fill = calloc(n + 1, sizeof *fill);
    if (!fill) return UF_ENOMEM;
    for (size_t i = 0; i < n; i++)
        for (size_t e = 0; e < wf->stages[i].n_inputs; e++) {
            size_t u = (size_t)wf->stages[i].inputs[e].from_index;
            s->cons[s->cons_start[u] + fill[u]++] = i;
        }
    free(fill);
    for (size_t k = 0; k < n; k++) {
        size_t i = wf->order[k];
        s->waiting[i] = wf->stages[i].n_inputs;
        if (res[i].needed && s->waiting[i] == 0) s->ready[s->r_tail++] = i;
    }
    return 0;
}

/* Stage u is decided (hit, ran, failed or skipped): its consumers may become ready. */
static void sched_done(sched *s, const uf_stage_result *res, size_t u) {
    for (size_t k = s->cons_start[u]; k < s->cons_start[u + 1]; k++) {
        size_t j = s->cons[k];
        if (res[j].needed && --s->waiting[j] == 0) s->ready[s->r_tail++] = j;
    }
}

/* Takes the lock of stage i's key and starts it; 1 when started or resolved (a hit found
 * after the lock), 0 when the lock is held elsewhere, negative on error. */
static int launch(uf_cache *c, const uf_workflow *wf, uf_stage_result *res, size_t i, const uf_exec_opts *o,
                  uf_child *slot, int sfd, const sigset_t *mask, sched *s, uf_error *err) {
    uf_stage_result *r = &res[i];
    const uf_wf_stage *st = &wf->stages[i];
    int lfd = -1, got = uf_cache_trylock(c, &r->key, &lfd, err);
    if (got <= 0) return got;
    if (!r->forced) { /* another run may have computed it while we waited */
        cJSON *a = NULL;
        int missing = 0, hit = uf_plan_lookup(c, st->def, &r->key, &a, &missing, err);
        if (hit != 0) {
            uf_cache_unlock(c, lfd);
            if (hit < 0) return hit;
            restore_hit(st, r, a);
            if (o->progress) uf_progress_cached(o->progress, st->id, st->def->name);
            uf_exec_say_warnings(o, st->id, r);
            sched_done(s, res, i);
            return 1;
        }
    }
    slot->lock_fd = lfd;
    if (o->before_fork) o->before_fork(o->before_fork_ctx);
    int rc = uf_child_start(c, wf, res, i, o, slot, sfd, mask, err);
    if (rc) {
        uf_cache_unlock(c, lfd);
        uf_child_free(slot, r->n_outputs);
        return rc;
    }
    return 1;
}

/* One run of the loop: everything it keeps between passes, on uf_exec_run's stack. */
typedef struct exec_loop {
    uf_cache *c;
    const uf_workflow *wf;
    uf_stage_result *res;
    const uf_exec_opts *o;
    uf_error *err;
    int jobs;
    double grace;        /* seconds from SIGTERM to SIGKILL on cancel */
    sigset_t mask, old;  /* the signals read on sfd; the mask to restore */
    int sfd;
    uf_child *kids;      /* jobs slots */
    struct pollfd *pfds; /* sfd and each running child's pipe */
    sched s;
    int rc, failed, cancelling, running;
    int cancel_sig;      /* the signal that cancelled the run */
    double *slot_mem, mem_running; /* memory needs of the running stages (opts.mem_mb), MB */
    size_t *mem_wait;    /* fill_slots' stages waiting for memory */
    double kill_at;      /* when cancelling: SIGKILL for children still running */
} exec_loop;

/* Blocks SIGCHLD and the cancelling signals into a signalfd and allocates the slots and the
 * scheduler; on failure L->rc says why (and exec_cleanup still undoes what was done). */
static int exec_setup(exec_loop *L, uf_cache *c, const uf_workflow *wf, uf_stage_result *res,
                      const uf_exec_opts *o, uf_error *err) {
    memset(L, 0, sizeof *L);
    L->c = c, L->wf = wf, L->res = res, L->o = o, L->err = err;
    L->jobs = o->jobs > 0 ? o->jobs : 1;
    L->grace = o->cancel_grace > 0 ? o->cancel_grace : 2.0;
    sigemptyset(&L->mask);
    sigaddset(&L->mask, SIGCHLD);
    sigaddset(&L->mask, SIGINT);
    sigaddset(&L->mask, SIGTERM);
    sigaddset(&L->mask, SIGHUP);  /* the terminal closed */
    sigaddset(&L->mask, SIGPIPE); /* `run ... 2>&1 | head -1`: the reader left (a blocked SIGPIPE is
                                     queued even when ignored, and the write gets EPIPE) */
    sigprocmask(SIG_BLOCK, &L->mask, &L->old);
    L->sfd = signalfd(-1, &L->mask, SFD_CLOEXEC | SFD_NONBLOCK);
    L->kids = calloc((size_t)L->jobs, sizeof *L->kids);
    L->pfds = calloc((size_t)L->jobs + 1, sizeof *L->pfds);
    L->slot_mem = calloc((size_t)L->jobs, sizeof *L->slot_mem);
    L->mem_wait = calloc(wf->n_stages + 1, sizeof *L->mem_wait);
    L->rc = sched_init(&L->s, wf, res);
    if (L->rc || L->sfd < 0 || !L->kids || !L->pfds || !L->slot_mem || !L->mem_wait)
        return L->rc = UF_ERR(err, L->sfd < 0 ? UF_EIO : UF_ENOMEM, NULL, "cannot set up the executor: %s",
                              strerror(errno));
    for (int j = 0; j < L->jobs; j++) L->kids[j].pipe_fd = L->kids[j].lock_fd = -1;
    return 0;
}

/* Nothing new starts once the run is cancelled or an engine error happened. */
static int stopping(const exec_loop *L) { return L->cancelling || L->rc; }

/* Queues a miss for a slot: at the tail, or with opts.priority before every stage of lower
 * priority (the queue stays sorted, highest first; equal ones keep their order). */
static void runq_push(exec_loop *L, size_t i) {
    sched *s = &L->s;
    size_t at = s->q_tail;
    if (L->o->priority)
        while (at > s->q_head && L->o->priority[s->runq[at - 1]] < L->o->priority[i]) at--;
    memmove(s->runq + at + 1, s->runq + at, (s->q_tail - at) * sizeof *s->runq);
    s->runq[at] = i;
    s->q_tail++;
}

/* Whether stage i's memory need fits beside the running stages' (opts.mem_budget_mb). */
static int mem_fits(const exec_loop *L, size_t i) {
    if (!L->o->mem_mb || L->o->mem_budget_mb <= 0 || L->running == 0) return 1;
    return L->mem_running + L->o->mem_mb[i] <= L->o->mem_budget_mb;
}

/* Decides every ready stage: hits and failures cascade at once, misses queue up. */
static void decide_ready(exec_loop *L) {
    sched *s = &L->s;
    while (!stopping(L) && s->r_head < s->r_tail) {
        size_t i = s->ready[s->r_head++];
        uf_stage_result *r = &L->res[i];
        const char *culprit = NULL;
        if (upstream(L->wf, L->res, i, &culprit) == UP_FAILED) {
            r->outcome = UF_OUT_SKIPPED;
            snprintf(r->failure, UF_FAILURE_MAX, "upstream '%s' failed", culprit);
            if (L->o->progress) uf_progress_skipped(L->o->progress, L->wf->stages[i].id, r->failure);
            sched_done(s, L->res, i);
            continue;
        }
        int d = decide(L->c, L->wf, L->res, i, L->o, L->err);
        if (d < 0) { L->rc = d; break; }
        if (d) {
            L->failed |= r->outcome == UF_OUT_FAILED;
            sched_done(s, L->res, i);
        } else {
            runq_push(L, i);
        }
    }
}

/* Fills free slots: first the stages whose lock was busy, then the queue in order; a
 * stage whose lock is still busy (or that cannot start now) goes back to the lock queue. */
static void fill_slots(exec_loop *L) {
    sched *s = &L->s;
    size_t n_lock = s->n_lock;
    s->n_lock = 0;
    size_t total = n_lock + (s->q_tail - s->q_head), n_mem = 0;
    for (size_t k = 0; k < total; k++) {
        int from_lockq = k < n_lock, full = stopping(L) || L->running >= L->jobs;
        if (!from_lockq && full) break;
        size_t i = from_lockq ? s->lockq[k] : s->runq[s->q_head++];
        if (full) {
            s->lockq[s->n_lock++] = i;
            continue;
        }
        if (!mem_fits(L, i)) { /* waits for memory: back to the queue's head below */
            if (from_lockq) s->lockq[s->n_lock++] = i;
            else L->mem_wait[n_mem++] = i;
            continue;
        }
        int j = 0;
        while (j < L->jobs && L->kids[j].pid != 0) j++;
        uf_child *slot = &L->kids[j];
        int l = launch(L->c, L->wf, L->res, i, L->o, slot, L->sfd, &L->mask, s, L->err);
        if (l < 0) L->rc = l;
        else if (l == 0) s->lockq[s->n_lock++] = i;
        else if (slot->pid > 0) {
            L->running++;
            L->slot_mem[j] = L->o->mem_mb ? L->o->mem_mb[i] : 0;
            L->mem_running += L->slot_mem[j];
        }
    }
    /* the stages that wait for memory go back to the head in their order: each had a
     * priority at least that of every stage still queued, so the queue stays sorted */
    for (size_t m = n_mem; m-- > 0;) s->runq[--s->q_head] = L->mem_wait[m];
}

/* Waits for a signal, a progress tick, a deadline, or the next lock retry; an error of
 * poll(2) other than EINTR ends the run (L->rc). */
static int wait_for_event(exec_loop *L) {
    double now = uf_mono_now(), wake = L->s.n_lock ? now + 0.05 : 0;
    nfds_t np = 0;
    L->pfds[np].fd = L->sfd;
    L->pfds[np++].events = POLLIN;
    for (int j = 0; j < L->jobs; j++) {
        const uf_child *ch = &L->kids[j];
        if (ch->pid <= 0) continue;
        if (ch->deadline > 0 && !ch->timed_out && (wake == 0 || ch->deadline < wake)) wake = ch->deadline;
        if (ch->pipe_fd >= 0) {
            L->pfds[np].fd = ch->pipe_fd;
            L->pfds[np++].events = POLLIN;
        }
    }
    if (L->cancelling && L->kill_at > 0 && (wake == 0 || L->kill_at < wake)) wake = L->kill_at;
    int timeout = wake == 0 ? -1 : (int)ceil(fmax(0.0, wake - now) * 1000.0);
    if (poll(L->pfds, np, timeout) < 0 && errno != EINTR)
        return L->rc = UF_ERR(L->err, UF_EIO, NULL, "poll: %s", strerror(errno));
    return 0;
}

/* Drains the signalfd: the first SIGINT, SIGTERM, SIGHUP or SIGPIPE cancels — SIGTERM to
 * every child now, SIGKILL after the grace period (reap).  SIGCHLD needs nothing: reap polls
 * every child. */
static void take_signals(exec_loop *L) {
    struct signalfd_siginfo si;
    while (read(L->sfd, &si, sizeof si) == (ssize_t)sizeof si) {
        int sig = (int)si.ssi_signo;
        if ((sig == SIGINT || sig == SIGTERM || sig == SIGHUP || sig == SIGPIPE) && !L->cancelling) {
            L->cancelling = 1;
            L->cancel_sig = sig;
            L->kill_at = uf_mono_now() + L->grace;
            for (int j = 0; j < L->jobs; j++)
                if (L->kids[j].pid > 0) kill(L->kids[j].pid, SIGTERM);
        }
    }
}

static void read_progress(exec_loop *L) {
    for (int j = 0; j < L->jobs; j++)
        if (L->kids[j].pid > 0 && L->kids[j].pipe_fd >= 0) uf_child_read_progress(L->wf, &L->kids[j], L->o);
}

/* Kills children past their deadline (or past the cancel grace), and finishes each child
 * that exited: its consumers may become ready. */
static void reap(exec_loop *L) {
    double now = uf_mono_now();
    for (int j = 0; j < L->jobs; j++) {
        uf_child *ch = &L->kids[j];
        if (ch->pid <= 0) continue;
        if (ch->deadline > 0 && !ch->timed_out && now >= ch->deadline) {
            ch->timed_out = 1;
            kill(ch->pid, SIGKILL);
        }
        if (L->cancelling && L->kill_at > 0 && now >= L->kill_at) kill(ch->pid, SIGKILL);
        int status;
        struct rusage ru;
        if (wait4(ch->pid, &status, WNOHANG, &ru) != ch->pid) continue;
        if (ch->pipe_fd >= 0) uf_child_read_progress(L->wf, ch, L->o);
        size_t i = ch->stage;
        int frc = uf_child_finish(L->c, L->wf, L->res, ch, status, &ru, L->cancelling, L->o, L->err);
        L->running--;
        L->mem_running -= L->slot_mem[j];
        L->slot_mem[j] = 0;
        if (frc && !L->rc) L->rc = frc;
        L->failed |= L->res[i].outcome == UF_OUT_FAILED;
        sched_done(&L->s, L->res, i);
    }
}

/* Marks what never started as skipped (after a cancel or an engine error), ends the
 * progress display, restores the signal mask and frees; returns the run's status. */
static int exec_cleanup(exec_loop *L) {
    for (size_t i = 0; i < L->wf->n_stages; i++) {
        uf_stage_result *r = &L->res[i];
        if (r->needed && r->outcome == UF_OUT_PENDING && stopping(L)) {
            r->outcome = UF_OUT_SKIPPED;
            snprintf(r->failure, UF_FAILURE_MAX, "%s", L->cancelling ? "cancelled" : "not run");
        }
    }
    if (L->o->progress) uf_progress_end(L->o->progress);
    if (L->sfd >= 0) {
        struct signalfd_siginfo si; /* a SIGPIPE of the last lines: read, not delivered on unblocking */
        while (read(L->sfd, &si, sizeof si) == (ssize_t)sizeof si) {}
        close(L->sfd);
    }
    sigprocmask(SIG_SETMASK, &L->old, NULL);
    sched_free(&L->s);
    free(L->kids);
    free(L->pfds);
    free(L->slot_mem);
    free(L->mem_wait);
    if (L->rc) return L->rc;
    char sig[32];
    if (L->cancelling)
        return UF_ERR(L->err, UF_ECANCEL, NULL, "cancelled (%s%s)", uf_signal_name(L->cancel_sig, sig, sizeof sig),
                      L->cancel_sig == SIGHUP ? ": the terminal closed" : L->cancel_sig == SIGPIPE ? ": the output closed" : "");
    return L->failed ? UF_ESTAGE : 0;
}

int uf_exec_run(uf_cache *c, const uf_workflow *wf, uf_stage_result *res, const uf_exec_opts *o,
                uf_error *err) {
    if (o->dry_run) return dry_run(c, wf, res, o, err);
    exec_loop L;
    if (exec_setup(&L, c, wf, res, o, err) == 0) {
        for (;;) {
            decide_ready(&L);
            fill_slots(&L);
            if (L.s.r_head < L.s.r_tail && !stopping(&L)) continue; /* hits after a lock */
            if (L.running == 0 && (L.s.n_lock == 0 || stopping(&L))) break;
            if (wait_for_event(&L) != 0) break;
            take_signals(&L);
            read_progress(&L);
            reap(&L);
        }
    }
    return exec_cleanup(&L);
}
