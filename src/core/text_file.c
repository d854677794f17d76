/* text_file.c — loading whole files and small path helpers (see text_file.h). */
#include "text_file.h"

#include <errno.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "input_file.h"

static char *duplicate(const char *s)
{
    size_t n = strlen(s) + 1;
    char *copy = malloc(n);
    if (copy)
        memcpy(copy, s, n);
    return copy;
}

CloudStatus text_file_load(const char *path, size_t max_bytes, TextFile *out, Diagnostic *d)
{
    out->path = NULL;
    out->text = NULL;
    out->length = 0;

    InputFile in;
    CloudStatus opened = input_file_open(&in, path, "text file", d);
    if (opened != CLOUD_OK)
        return opened;
    const char *shown = in.shown;
    FILE *stream = in.stream;

    size_t capacity = 4096, length = 0;
    char *text = malloc(capacity);
    CloudStatus status = CLOUD_OK;
    if (!text)
        status = diag_set(d, CLOUD_ERR_NOMEM, shown, 0, 0, "out of memory");
    while (status == CLOUD_OK) {
        if (length > max_bytes) {
            status = diag_set(d, CLOUD_ERR_LIMIT, shown, 0, 0,
                              "file is larger than the limit of %zu bytes", max_bytes);
            break;
        }
        if (length + 1 >= capacity) {
            char *grown = realloc(text, capacity * 2);
            if (!grown) {
                status = diag_set(d, CLOUD_ERR_NOMEM, shown, 0, 0, "out of memory");
                break;
            }
            text = grown;
            capacity *= 2;
        }
        size_t got = fread(text + length, 1, capacity - 1 - length, stream);
        length += got;
        if (got == 0) {
            if (ferror(stream))
                status = diag_set(d, CLOUD_ERR_IO, shown, 0, 0, "read error: %s", strerror(errno));
            break;
        }
    }
    if (status == CLOUD_OK && length > max_bytes)
        status = diag_set(d, CLOUD_ERR_LIMIT, shown, 0, 0,
                          "file is larger than the limit of %zu bytes", max_bytes);
    input_file_close(&in);
    if (status == CLOUD_OK) {
        out->path = duplicate(shown);
        if (!out->path)
            status = diag_set(d, CLOUD_ERR_NOMEM, shown, 0, 0, "out of memory");
    }
    if (status != CLOUD_OK) {
        free(text);
        free(out->path);
        out->path = NULL;
        return status;
    }
    text[length] = '\0';
    out->text = text;
    out->length = length;
    return CLOUD_OK;
}

void text_file_free(TextFile *f)
{
    if (!f)
        return;
    free(f->path);
    free(f->text);
    f->path = NULL;
    f->text = NULL;
    f->length = 0;
}

char *path_dirname(const char *path)
{
    const char *slash = strrchr(path, '/');
    if (!slash)
        return duplicate(".");
    if (slash == path)
        return duplicate("/");
    size_t n = (size_t)(slash - path);
    char *folder = malloc(n + 1);
    if (folder) {
        memcpy(folder, path, n);
        folder[n] = '\0';
    }
    return folder;
}

char *path_names_folder(const char *path)
{
    int no_folder = !path || strcmp(path, "-") == 0 || strcmp(path, "<stdin>") == 0;
    return path_dirname(no_folder ? "." : path);
}

char *path_join(const char *folder, const char *name)
{
    if (name[0] == '/' || strcmp(folder, ".") == 0)
        return duplicate(name);
    size_t a = strlen(folder), b = strlen(name);
    int needs_slash = a > 0 && folder[a - 1] != '/';
    char *joined = malloc(a + (size_t)needs_slash + b + 1);
    if (!joined)
        return NULL;
    memcpy(joined, folder, a);
    if (needs_slash)
        joined[a] = '/';
    memcpy(joined + a + (size_t)needs_slash, name, b + 1);
    return joined;
}
