/* atomic_file.h — output that appears whole or not at all.
 *
 * A program writes into a temporary file beside the final name and renames it into
 * place only when everything went well, so a failed run never leaves a partial file
 * under the name the user asked for. "-" means standard output, written directly.
 */
#ifndef CLOUD_ATOMIC_FILE_H
#define CLOUD_ATOMIC_FILE_H

#include <stdio.h>

#include "diag.h"

typedef struct AtomicFile {
    FILE *stream;     /* write here */
    char *final_path; /* owned; NULL for standard output */
    char *temp_path;  /* owned; NULL for standard output */
} AtomicFile;

/* Opens a temporary file in the folder of `path` (or standard output for "-"). */
CloudStatus atomic_file_open(AtomicFile *f, const char *path, Diagnostic *d);

/* Flushes, closes and renames into place; on any failure removes the temporary file.
 * Either way f is finished afterwards. */
CloudStatus atomic_file_commit(AtomicFile *f, Diagnostic *d);

/* Discards everything written; safe on a finished or zeroed AtomicFile. */
void atomic_file_abort(AtomicFile *f);

#endif
