/* text_file.h — a whole text file in memory, for the parsers.
 *
 * The description and parameter files are small; holding them whole lets the lexer
 * point into the text and lets diagnostics quote the offending line.
 */
#ifndef CLOUD_TEXT_FILE_H
#define CLOUD_TEXT_FILE_H

#include <stddef.h>

#include "diag.h"

typedef struct TextFile {
    char *path;    /* the name to show in messages ("<stdin>" for "-"); owned */
    char *text;    /* the bytes, with a terminating NUL after `length`; owned */
    size_t length; /* bytes, not counting the terminator */
} TextFile;

/* Reads all of `path` ("-" for standard input) into *out. Files larger than
 * max_bytes are refused with CLOUD_ERR_LIMIT. On failure *out is left empty. */
CloudStatus text_file_load(const char *path, size_t max_bytes, TextFile *out, Diagnostic *d);

/* Frees what text_file_load allocated; f may be NULL or already freed. */
void text_file_free(TextFile *f);

/* The folder part of a path ("." when it has none), newly allocated; NULL when out of memory. */
char *path_dirname(const char *path);

/* The folder that names written in the file at `path` are relative to: its own folder, or
 * "." for standard input ("-" or "<stdin>") and for NULL. Newly allocated; NULL when out
 * of memory. */
char *path_names_folder(const char *path);

/* `name` taken relative to `folder` unless it is absolute or folder is ".";
 * newly allocated, NULL when out of memory. */
char *path_join(const char *folder, const char *name);

#endif
