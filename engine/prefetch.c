/* engine/prefetch.c: the look-ahead thread of a run (see prefetch.h).
 *
 * Every question has a slot with an atomic state: FREE (nobody has it), BUSY (the thread is
 * asking the file system), YES/NO (answered), ASKER (the main thread claimed it and asked
 * itself).  The thread and the asker both claim a FREE slot by compare-and-swap, so each
 * question is put to the file system at most once by the thread; on a BUSY slot the asker
 * asks too rather than wait (answer).  The tables are built before `ready` is set and are
 * read-only afterwards except for those states and the answers written before them
 * (release) and read after them (acquire).
 */
#include "engine/prefetch.h"

#include <errno.h>
#include <fcntl.h>
#include <pthread.h>
#include <signal.h>
#include <stdatomic.h>
#include <stdint.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <sys/stat.h>
#include <unistd.h>

enum { ST_FREE, ST_BUSY, ST_YES, ST_NO, ST_ASKER };

typedef struct pf_obj {
    uf_hash h;
    atomic_int st;
    int used; /* slot holds a hash */
} pf_obj;

/* the fields of a stat that publish.c compares (stamp) */
typedef struct pf_file {
    atomic_int st;
    mode_t mode;
    dev_t dev;
    ino_t ino;
    off_t size;
    struct timespec mtim;
} pf_file;

struct uf_prefetch {
    pthread_t thread;
    int running; /* started and not yet joined */
    pthread_mutex_t mu;
    pthread_cond_t cv;
    int ready;         /* under mu: the state is read and the tables built */
    char *results_dir; /* under mu: set by the main thread */
    atomic_int stop;
    char *cache_dir, *name;
    uf_pstate *state;
    int lock_fd; /* locks/cache.lock, shared, held until stop (-1: none, objects not probed) */
    pf_obj *obj;   /* open addressing, cap a power of two ≥ 2 n_obj */
    size_t cap, n_obj;
    size_t *order; /* slots in plan-state order: the order the run will ask in */
    pf_file *file; /* by the plan state's published index */
    size_t n_file;
};

static size_t slot_of(const uf_hash *h, size_t cap) {
    uint64_t v;
    memcpy(&v, h->b, sizeof v); /* a SHA-256: its bytes are already uniform */
    return (size_t)v & (cap - 1);
}

static pf_obj *find(const uf_prefetch *p, const uf_hash *h) {
    if (!p->cap) return NULL;
    for (size_t i = slot_of(h, p->cap);; i = (i + 1) & (p->cap - 1)) {
        if (!p->obj[i].used) return NULL;
        if (uf_hash_equal(&p->obj[i].h, h)) return &p->obj[i];
    }
}

/* Indexes every output hash of the state's entries; 0, or -1 when out of memory. */
static int build(uf_prefetch *p) {
    size_t n = 0, ne = uf_pstate_count(p->state);
    uf_hash hs[64];
    for (size_t i = 0; i < ne; i++) { /* at most this many: each "port=<64 hex>" takes ≥ 66 bytes */
        size_t len = uf_pstate_at(p->state, i)->outputs.n;
        n += len ? len / 66 + 1 : 0;
    }
    p->n_file = uf_pstate_n_published(p->state);
    if (p->n_file && !(p->file = calloc(p->n_file, sizeof *p->file))) return -1;
    if (!n) return 0;
    size_t cap = 16;
    while (cap < 2 * n) cap *= 2;
    if (!(p->obj = calloc(cap, sizeof *p->obj)) || !(p->order = malloc(n * sizeof *p->order))) return -1;
    p->cap = cap;
    for (size_t i = 0; i < ne; i++) {
        size_t k = uf_pstate_output_hashes(uf_pstate_at(p->state, i), hs, 64);
        for (size_t j = 0; j < k; j++) {
            size_t s = slot_of(&hs[j], cap);
            while (p->obj[s].used && !uf_hash_equal(&p->obj[s].h, &hs[j])) s = (s + 1) & (cap - 1);
            if (p->obj[s].used) continue; /* one object, several stages */
            p->obj[s].used = 1, p->obj[s].h = hs[j];
            p->order[p->n_obj++] = s;
        }
    }
    return 0;
}

static int claim(atomic_int *st) {
    int z = ST_FREE;
    return atomic_compare_exchange_strong(st, &z, ST_BUSY);
}

static void probe_objects(uf_prefetch *p) {
    char path[4200];
    /* without waiting: while gc holds the cache exclusively, nothing is probed */
    if (!p->n_obj || (p->lock_fd = uf_cache_share_lock(p->cache_dir)) < 0) return;
    if ((size_t)snprintf(path, sizeof path, "%s/objects/sha256", p->cache_dir) >= sizeof path) return;
    int dfd = open(path, O_RDONLY | O_DIRECTORY | O_CLOEXEC);
    if (dfd < 0) return;
    for (size_t k = p->n_obj; k-- > 0 && !atomic_load(&p->stop);) { /* from the end: see answer */
        pf_obj *o = &p->obj[p->order[k]];
        if (!claim(&o->st)) continue;
        char hex[66];
        uf_hash_hex(&o->h, hex);
        memmove(hex + 3, hex + 2, 63); /* "ab/cdef...", as the store names it */
        hex[2] = '/';
        int yes = faccessat(dfd, hex, F_OK, 0) == 0;
        atomic_store_explicit(&o->st, yes ? ST_YES : ST_NO, memory_order_release);
    }
    close(dfd);
}

static void probe_files(uf_prefetch *p, const char *results_dir) {
    int rfd = open(results_dir, O_RDONLY | O_DIRECTORY | O_CLOEXEC);
    if (rfd < 0) return;
    for (size_t i = p->n_file; i-- > 0 && !atomic_load(&p->stop);) { /* likewise */
        pf_file *f = &p->file[i];
        if (!claim(&f->st)) continue;
        struct stat sb;
        int yes = fstatat(rfd, uf_pstate_published_rel(p->state, i), &sb, AT_SYMLINK_NOFOLLOW) == 0;
        if (yes) f->mode = sb.st_mode, f->dev = sb.st_dev, f->ino = sb.st_ino, f->size = sb.st_size, f->mtim = sb.st_mtim;
        atomic_store_explicit(&f->st, yes ? ST_YES : ST_NO, memory_order_release);
    }
    close(rfd);
}

static void *run_thread(void *arg) {
    uf_prefetch *p = arg;
    uf_error e;
    uf_error_clear(&e);
    uf_pstate *s = uf_pstate_load(p->cache_dir, p->name, &e);
    pthread_mutex_lock(&p->mu);
    p->state = s;
    if (s && build(p) != 0) p->n_obj = p->n_file = 0; /* out of memory: answer nothing */
    p->ready = 1;
    pthread_cond_broadcast(&p->cv);
    pthread_mutex_unlock(&p->mu);
    if (!s) return NULL;
    probe_objects(p);
    pthread_mutex_lock(&p->mu);
    while (!p->results_dir && !atomic_load(&p->stop)) pthread_cond_wait(&p->cv, &p->mu);
    const char *dir = p->results_dir; /* not freed before the join */
    pthread_mutex_unlock(&p->mu);
    if (dir && p->n_file) probe_files(p, dir);
    return NULL;
}

int uf_prefetch_worth(const char *cache_dir, const char *state_name) {
    char path[4200];
    struct stat sb;
    return (size_t)snprintf(path, sizeof path, "%s/state/%s", cache_dir, state_name) < sizeof path &&
           stat(path, &sb) == 0 && sb.st_size >= (64 << 10);
}

uf_prefetch *uf_prefetch_start(const char *cache_dir, const char *state_name) {
    uf_prefetch *p = calloc(1, sizeof *p);
    if (!p) return NULL;
    p->lock_fd = -1;
    if (!(p->cache_dir = strdup(cache_dir)) || !(p->name = strdup(state_name))) goto fail;
    if (pthread_mutex_init(&p->mu, NULL) != 0) goto fail;
    if (pthread_cond_init(&p->cv, NULL) != 0) {
        pthread_mutex_destroy(&p->mu);
        goto fail;
    }
    pthread_attr_t at;
    sigset_t all, old;
    sigfillset(&all);
    int ok = pthread_attr_init(&at) == 0;
    if (ok) {
        (void)pthread_attr_setstacksize(&at, 256 << 10); /* its frames are small; the default is 8 MiB */
        pthread_sigmask(SIG_SETMASK, &all, &old); /* the thread starts with every signal blocked */
        ok = pthread_create(&p->thread, &at, run_thread, p) == 0;
        pthread_sigmask(SIG_SETMASK, &old, NULL);
        pthread_attr_destroy(&at);
    }
    if (ok) {
        p->running = 1;
        return p;
    }
    pthread_cond_destroy(&p->cv);
    pthread_mutex_destroy(&p->mu);
fail:
    free(p->cache_dir);
    free(p->name);
    free(p);
    return NULL;
}

const uf_pstate *uf_prefetch_state(uf_prefetch *p) {
    if (!p) return NULL;
    pthread_mutex_lock(&p->mu);
    while (!p->ready) pthread_cond_wait(&p->cv, &p->mu);
    pthread_mutex_unlock(&p->mu);
    return p->state;
}

void uf_prefetch_results_dir(uf_prefetch *p, const char *results_dir) {
    if (!p || !results_dir) return;
    char *d = strdup(results_dir);
    pthread_mutex_lock(&p->mu);
    if (!p->results_dir && p->running) p->results_dir = d, d = NULL;
    pthread_cond_broadcast(&p->cv);
    pthread_mutex_unlock(&p->mu);
    free(d);
}

/* The asker's side of a slot: ST_YES/ST_NO when answered, or ST_ASKER when the asker is to
 * ask itself: it claimed the slot now or before, or the thread is asking that very question
 * (BUSY).  The asker never waits: the same question twice costs one system call, while a
 * wait on a thread that the hypervisor or the scheduler has just descheduled costs
 * milliseconds (a spin with sched_yield here made up to 22 000 calls in a 5000-stage
 * rerun).  The asker goes through the questions in about the plan state's order and the
 * thread from the end, so the two meet once, in the middle, instead of racing for the
 * same questions the whole way once the asker has caught up (the asker, answered, is
 * the faster of the two). */
static int answer(atomic_int *st) {
    int s = atomic_load_explicit(st, memory_order_acquire);
    if (s == ST_FREE && atomic_compare_exchange_strong(st, &s, ST_ASKER)) return ST_ASKER;
    return s == ST_BUSY ? ST_ASKER : s;
}

int uf_prefetch_known(void *ctx, const uf_hash *h) {
    uf_prefetch *p = ctx;
    pf_obj *o = p ? find(p, h) : NULL; /* YES only ever comes from a look under the lock */
    return o && answer(&o->st) == ST_YES;
}

int uf_prefetch_stat(uf_prefetch *p, const char *rel, struct stat *sb) {
    long i = p && p->state ? uf_pstate_published_index(p->state, rel) : -1;
    if (i < 0 || (size_t)i >= p->n_file) return 0;
    pf_file *f = &p->file[i];
    int s = answer(&f->st);
    if (s == ST_ASKER) return 0;
    if (s == ST_NO) return -1;
    memset(sb, 0, sizeof *sb);
    sb->st_mode = f->mode, sb->st_dev = f->dev, sb->st_ino = f->ino, sb->st_size = f->size, sb->st_mtim = f->mtim;
    return 1;
}

void uf_prefetch_finish(uf_prefetch *p) {
    if (!p || !p->running) return;
    pthread_join(p->thread, NULL);
    p->running = 0;
}

void uf_prefetch_quiesce(uf_prefetch *p) {
    if (!p || !p->running) return;
    atomic_store(&p->stop, 1);
    pthread_mutex_lock(&p->mu);
    pthread_cond_broadcast(&p->cv);
    pthread_mutex_unlock(&p->mu);
    pthread_join(p->thread, NULL);
    p->running = 0;
}

void uf_prefetch_stop(uf_prefetch *p) {
    if (!p) return;
    uf_prefetch_quiesce(p);
    if (p->lock_fd >= 0) close(p->lock_fd);
    uf_pstate_free(p->state);
    pthread_cond_destroy(&p->cv);
    pthread_mutex_destroy(&p->mu);
    free(p->obj);
    free(p->order);
    free(p->file);
    free(p->results_dir);
    free(p->cache_dir);
    free(p->name);
    free(p);
}
