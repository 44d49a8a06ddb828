/* engine/slurm_cmd.c: running Slurm's commands (sbatch, squeue, sacct, scontrol, scancel)
 * with their output captured. */
#define _GNU_SOURCE /* pipe2 */
#include "engine/slurm.h"

#include <errno.h>
#include <fcntl.h>
#include <poll.h>
#include <signal.h>
#include <stdlib.h>
#include <string.h>
#include <sys/stat.h>
#include <sys/wait.h>
#include <unistd.h>

int uf_slurm_have(const char *name) {
    const char *path = getenv("PATH");
    if (!path || strchr(name, '/')) return access(name, X_OK) == 0;
    char buf[4096];
    for (const char *p = path; *p;) {
        const char *c = strchr(p, ':');
        size_t n = c ? (size_t)(c - p) : strlen(p);
        if (n && n + strlen(name) + 2 < sizeof buf) {
            memcpy(buf, p, n);
            buf[n] = '/';
            strcpy(buf + n + 1, name);
            struct stat sb;
            if (stat(buf, &sb) == 0 && S_ISREG(sb.st_mode) && access(buf, X_OK) == 0) return 1;
        }
        p += n + (c ? 1 : 0);
        if (!c) break;
    }
    return 0;
}

typedef struct sink {
    char *buf;
    size_t n, cap;
} sink;

static void take(int fd, sink *s, int *open_) {
    char tmp[4096];
    ssize_t k = read(fd, tmp, sizeof tmp);
    if (k <= 0) {
        if (k == 0 || (errno != EINTR && errno != EAGAIN)) *open_ = 0;
        return;
    }
    if (s->n + (size_t)k + 1 > s->cap) {
        size_t nc = (s->n + (size_t)k + 1) * 2;
        char *b = realloc(s->buf, nc);
        if (!b) return;
        s->buf = b, s->cap = nc;
    }
    memcpy(s->buf + s->n, tmp, (size_t)k);
    s->n += (size_t)k;
    s->buf[s->n] = '\0';
}

int uf_slurm_cmd(const char *const *argv, char **out, char **errout) {
    int po[2], pe[2];
    if (out) *out = NULL;
    if (errout) *errout = NULL;
    if (pipe2(po, O_CLOEXEC) != 0) return -1;
    if (pipe2(pe, O_CLOEXEC) != 0) { close(po[0]), close(po[1]); return -1; }
    pid_t pid = fork();
    if (pid < 0) { close(po[0]), close(po[1]), close(pe[0]), close(pe[1]); return -1; }
    if (pid == 0) {
        sigset_t all;
        sigemptyset(&all);
        sigprocmask(SIG_SETMASK, &all, NULL);
        signal(SIGPIPE, SIG_DFL);
        int dn = open("/dev/null", O_RDONLY);
        if (dn >= 0) dup2(dn, 0);
        dup2(po[1], 1);
        dup2(pe[1], 2);
        execvp(argv[0], (char *const *)argv);
        _exit(127);
    }
    close(po[1]), close(pe[1]);
    sink so = {0}, se = {0};
    int oo = 1, eo = 1;
    while (oo || eo) {
        struct pollfd fds[2] = {{oo ? po[0] : -1, POLLIN, 0}, {eo ? pe[0] : -1, POLLIN, 0}};
        if (poll(fds, 2, -1) < 0 && errno != EINTR) break;
        if (oo && (fds[0].revents & (POLLIN | POLLHUP | POLLERR))) take(po[0], &so, &oo);
        if (eo && (fds[1].revents & (POLLIN | POLLHUP | POLLERR))) take(pe[0], &se, &eo);
    }
    close(po[0]), close(pe[0]);
    int status = 0;
    while (waitpid(pid, &status, 0) < 0 && errno == EINTR) {}
    if (out) *out = so.buf ? so.buf : strdup("");
    else free(so.buf);
    if (errout) *errout = se.buf ? se.buf : strdup("");
    else free(se.buf);
    return WIFEXITED(status) ? WEXITSTATUS(status) : WIFSIGNALED(status) ? 128 + WTERMSIG(status) : -1;
}
