/* bad_case.h — one malformed input of a parser's table and its exact expected diagnostic,
 * shared by the parse tests. Include after check.h. */
#ifndef CLOUD_TEST_BAD_CASE_H
#define CLOUD_TEST_BAD_CASE_H

#include <stdio.h>
#include <string.h>

#include "diag.h"

typedef struct BadCase {
    const char *text;
    int line;
    int col;
    CloudStatus status;
    const char *message;
} BadCase;

/* Checks that case `i` failed as the table says, in file `path`; says how it did not. */
static void check_bad_case(size_t i, const BadCase *b, CloudStatus got, const Diagnostic *d, const char *path)
{
    int ok = got == b->status && d->status == b->status && d->line == b->line && d->column == b->col &&
             strcmp(d->message, b->message) == 0 && strcmp(d->path, path) == 0;
    CHECK(ok);
    if (!ok)
        fprintf(stderr,
                "  case %zu: got status %d at %d:%d \"%s\"\n"
                "          want status %d at %d:%d \"%s\"\n",
                i, (int)got, d->line, d->column, d->message, (int)b->status, b->line, b->col, b->message);
}

#endif
