/* diag.h — status codes and the diagnostics record every library call fills.
 *
 * Library code never prints and never exits: a function that can fail returns a
 * CloudStatus and, on failure, fills a caller-owned Diagnostic with what went wrong
 * and where. Programs decide how to show it (diag_write prints it the GNU way:
 * `path:line:col: error: message`, then the source line and a caret).
 */
#ifndef CLOUD_DIAG_H
#define CLOUD_DIAG_H

#include <stdarg.h>
#include <stddef.h>
#include <stdio.h>

typedef enum CloudStatus {
    CLOUD_OK = 0,
    CLOUD_ERR_SYNTAX,  /* the text does not follow the grammar */
    CLOUD_ERR_VALUE,   /* well-formed, but a value makes no sense (min > max, ...) */
    CLOUD_ERR_IO,      /* a file could not be opened, read or written */
    CLOUD_ERR_NOMEM,   /* an allocation failed */
    CLOUD_ERR_LIMIT    /* input beyond a stated limit (size, nesting, dimensions) */
} CloudStatus;

enum {
    DIAG_PATH_MAX = 512,
    DIAG_MESSAGE_MAX = 512,
    DIAG_SOURCE_LINE_MAX = 256
};

typedef struct Diagnostic {
    CloudStatus status;
    char path[DIAG_PATH_MAX];               /* file the error is in; may be empty */
    int line;                               /* 1-based; 0 when there is no position */
    int column;                             /* 1-based, in bytes; 0 when unknown */
    char message[DIAG_MESSAGE_MAX];         /* without "error:" and without a newline */
    char source_line[DIAG_SOURCE_LINE_MAX]; /* the offending line for the caret, or "" */
} Diagnostic;

/* Resets d to CLOUD_OK with no message. d may be NULL. */
void diag_clear(Diagnostic *d);

/* Fills d (when not NULL) and returns status, so callers can write
 * `return diag_set(d, CLOUD_ERR_IO, path, 0, 0, "cannot open: %s", strerror(errno));`.
 * path may be NULL. */
CloudStatus diag_set(Diagnostic *d, CloudStatus status, const char *path, int line, int column,
                     const char *format, ...)
#if defined(__GNUC__)
    __attribute__((format(printf, 6, 7)))
#endif
    ;

CloudStatus diag_vset(Diagnostic *d, CloudStatus status, const char *path, int line, int column,
                      const char *format, va_list args)
#if defined(__GNUC__)
    __attribute__((format(printf, 6, 0)))
#endif
    ;

/* Like diag_set, for a position given as a byte offset into a text held in memory:
 * computes line and column and copies the source line for the caret. */
CloudStatus diag_set_at(Diagnostic *d, CloudStatus status, const char *path, const char *text,
                        size_t text_length, size_t offset, const char *format, ...)
#if defined(__GNUC__)
    __attribute__((format(printf, 7, 8)))
#endif
    ;

/* Writes "path:line:col: error: message\n" and, when the source line is known,
 * " <line>\n  ^\n" under it. For programs, not for library code. */
void diag_write(FILE *stream, const Diagnostic *d);

/* The one-line form "path:line:col: error: message" into buf (always terminated).
 * Returns the length it would have had, as snprintf does. */
int diag_format(const Diagnostic *d, char *buf, size_t size);

/* A short English name for a status ("syntax error", ...). */
const char *cloud_status_name(CloudStatus status);

#endif
