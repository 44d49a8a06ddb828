/* base/error.h: errors as values, with a location in the user's file.
 *
 * Every fallible function takes a `uf_error *err` as its last argument and returns 0 on
 * success or a negative uf_status (or NULL for constructors).  The first error wins:
 * uf_error_set() on an error that already holds one is a no-op, so a caller can report
 * the innermost, most precise problem.  Messages are lowercase, have no trailing period
 * and quote user values in single quotes ('delta').  Reporting never allocates.
 */
#ifndef UF_BASE_ERROR_H
#define UF_BASE_ERROR_H

#include <stdarg.h>
#include <stddef.h>

typedef enum uf_status {
    UF_OK = 0,
    UF_EINVAL = -1,    /* bad user input: workflow, parameter, file contents */
    UF_EIO = -2,       /* a file could not be read or written (errno in msg) */
    UF_ENOMEM = -3,    /* allocation failed or a size would not fit in memory */
    UF_ENUMERIC = -4,  /* a numerical method failed (not SPD, no convergence, NaN) */
    UF_ENOTBUILT = -5, /* an optional dependency is missing from this build */
    UF_ESTAGE = -6,    /* a stage failed (crash, signal, timeout, error exit) */
    UF_ECANCEL = -7,   /* cancelled by the user */
    UF_ENOSPC = -8,    /* no space left on the device */
    UF_EINTERNAL = -9, /* a broken invariant: a bug in unwrapflow */
    UF_EBADINPUT = -10 /* a stage found an input file unusable as given (not a stack, no
                          foreground, ...): the user changes the file or a parameter; a run
                          whose only failures are these exits 2, as a workflow error */
} uf_status;

/* A position in a user's file; 1-based; line 0 = unknown (then col is ignored). */
typedef struct uf_loc {
    const char *file; /* borrowed; must outlive the error's use (the workflow owns it) */
    int line, col;
} uf_loc;

typedef struct uf_error {
    uf_status code;     /* UF_OK while no error has been set */
    uf_loc where;       /* where in the user's input, or line 0 */
    char file[256];     /* copy of where.file (so `where.file` may dangle safely) */
    char msg[512];      /* "expected a number for 'delta'" */
    char context[256];  /* optional: "while validating stage 'cmcf'" */
    char hint[256];     /* optional: "did you mean 'delta'?" */
    const char *src_file; /* C source location of uf_error_set, for --debug */
    int src_line;
} uf_error;

/* Clears an error to UF_OK. */
void uf_error_clear(uf_error *err);

/* Sets the error if none is set yet; `loc` may be NULL; returns `code` for tail calls:
 *     return UF_ERR(err, UF_EINVAL, NULL, "face %d has index %d out of range", f, i); */
int uf_error_set_(uf_error *err, const char *src_file, int src_line, uf_status code,
                  const uf_loc *loc, const char *fmt, ...)
    __attribute__((format(printf, 6, 7)));
#define UF_ERR(err, code, loc, ...) uf_error_set_((err), __FILE__, __LINE__, (code), (loc), __VA_ARGS__)

/* Adds a "while ..." context if the error has none yet. */
void uf_error_context(uf_error *err, const char *fmt, ...) __attribute__((format(printf, 2, 3)));
/* Adds a hint ("did you mean 'x'?") if the error has none yet. */
void uf_error_hint(uf_error *err, const char *fmt, ...) __attribute__((format(printf, 2, 3)));

/* Formats the error for a terminal into buf (always NUL-terminated):
 *     path:line:col: error: message
 *       <the offending line of the file, when readable>
 *       <caret under col>
 *     note: hint
 * The source line is read from the file on this error path only.  Returns buf. */
char *uf_error_format(const uf_error *err, char *buf, size_t size);

/* Short name of a status ("invalid input", "i/o error", ...). */
const char *uf_status_name(uf_status code);

#endif
