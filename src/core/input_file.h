/* input_file.h — opening a file to read, whatever the path names.
 *
 * The rule (docs/internals.md, "Files we read"): "-" is standard input; a regular file
 * is read with its size known; a FIFO is read without waiting for a writer to appear
 * (none: it reads as empty); a folder, a device or a socket is refused with a message,
 * so /dev/zero cannot feed a reader forever and a FIFO cannot block it.
 */
#ifndef CLOUD_INPUT_FILE_H
#define CLOUD_INPUT_FILE_H

#include <stdio.h>

#include "diag.h"

typedef struct InputFile {
    FILE *stream;          /* read here; stdin for "-" */
    const char *shown;     /* the name for messages: the path, or "<stdin>" */
    long long size;        /* bytes of a regular file, else -1 */
} InputFile;

/* Opens `path` by the rule above. `what` names the kind of file for messages
 * ("density file", "picture", ...). On failure f->stream is NULL. */
CloudStatus input_file_open(InputFile *f, const char *path, const char *what, Diagnostic *d);

/* Closes the stream unless it is standard input; safe on a failed open. */
void input_file_close(InputFile *f);

#endif
