/* atomic_file.h — output that appears whole or not at all.
 *
 * A program writes into a temporary file beside the final name and renames it into
 * place only when everything went well, so a failed run never leaves a partial file
 * under the name the user asked for. "-" means standard output, written directly.
 * What the name already is decides the rest (docs/internals.md, "Files we write"):
 *  - nothing, or a regular file: the temporary and the rename (the mode of a file
 *    being replaced is kept);
 *  - a symbolic link: its final target is what gets written, atomically beside it;
 *    the link stays;
 *  - a FIFO or a character or block device: written to directly, never replaced (a
 *    FIFO that nobody reads is an error, not a wait);
 *  - a folder or a socket: refused.
 * The temporary is registered with cleanup.h, so a signal does not leave it behind.
 */
#ifndef CLOUD_ATOMIC_FILE_H
#define CLOUD_ATOMIC_FILE_H

#include <stdio.h>

#include "diag.h"

typedef struct AtomicFile {
    FILE *stream;     /* write here */
    char *final_path; /* owned; NULL for standard output */
    char *temp_path;  /* owned; NULL for standard output and special files */
    int direct;       /* writing straight into a FIFO or a device */
    int cleanup;      /* cleanup.h handle of the temporary, or 0 */
} AtomicFile;

/* Opens a temporary file in the folder of `path` (or standard output for "-"). */
CloudStatus atomic_file_open(AtomicFile *f, const char *path, Diagnostic *d);

/* Flushes, closes and renames into place; on any failure removes the temporary file.
 * Either way f is finished afterwards. */
CloudStatus atomic_file_commit(AtomicFile *f, Diagnostic *d);

/* Discards everything written; safe on a finished or zeroed AtomicFile. */
void atomic_file_abort(AtomicFile *f);

#endif
