/* diag.c — filling and formatting diagnostics (see diag.h). */
#include "diag.h"

#include <string.h>

void diag_clear(Diagnostic *d)
{
    if (!d)
        return;
    memset(d, 0, sizeof *d);
}

/* Control bytes in place of themselves would reach the terminal: a message can quote what
 * a file holds (an OpenVDB grid's name, its library's exception text), and an escape
 * sequence in it would recolour or retitle the user's terminal. They become '?', as in a
 * quoted source line. */
static void replace_control_bytes(char *text)
{
    for (; *text; text++) {
        unsigned char c = (unsigned char)*text;
        if (c < 0x20 || c == 0x7f)
            *text = '?';
    }
}

static void copy_truncated(char *dst, size_t size, const char *src)
{
    if (!src)
        src = "";
    size_t n = strlen(src);
    if (n >= size)
        n = size - 1;
    memcpy(dst, src, n);
    dst[n] = '\0';
}

CloudStatus diag_vset(Diagnostic *d, CloudStatus status, const char *path, int line, int column,
                      const char *format, va_list args)
{
    if (!d)
        return status;
    /* The path may alias d->path when a caller re-reports an earlier diagnostic. */
    char path_copy[DIAG_PATH_MAX];
    copy_truncated(path_copy, sizeof path_copy, path);
    diag_clear(d);
    d->status = status;
    memcpy(d->path, path_copy, sizeof d->path);
    d->line = line;
    d->column = column;
    vsnprintf(d->message, sizeof d->message, format, args);
    replace_control_bytes(d->path);
    replace_control_bytes(d->message);
    return status;
}

CloudStatus diag_set(Diagnostic *d, CloudStatus status, const char *path, int line, int column,
                     const char *format, ...)
{
    va_list args;
    va_start(args, format);
    diag_vset(d, status, path, line, column, format, args);
    va_end(args);
    return status;
}

CloudStatus diag_set_at(Diagnostic *d, CloudStatus status, const char *path, const char *text,
                        size_t text_length, size_t offset, const char *format, ...)
{
    if (!d)
        return status;
    if (offset > text_length)
        offset = text_length;
    int line = 1;
    size_t line_start = 0;
    for (size_t i = 0; i < offset; i++) {
        if (text[i] == '\n') {
            line++;
            line_start = i + 1;
        }
    }
    size_t line_end = line_start;
    while (line_end < text_length && text[line_end] != '\n' && text[line_end] != '\r')
        line_end++;

    va_list args;
    va_start(args, format);
    diag_vset(d, status, path, line, (int)(offset - line_start) + 1, format, args);
    va_end(args);

    size_t n = line_end - line_start;
    if (n >= sizeof d->source_line)
        n = sizeof d->source_line - 1;
    for (size_t i = 0; i < n; i++) {
        unsigned char c = (unsigned char)text[line_start + i];
        /* Control bytes would garble the caret line; tabs stay so the caret lines up. */
        d->source_line[i] = (char)((c < 0x20 && c != '\t') || c == 0x7f ? '?' : c);
    }
    d->source_line[n] = '\0';
    return status;
}

int diag_format(const Diagnostic *d, char *buf, size_t size)
{
    if (d->path[0] && d->line > 0 && d->column > 0)
        return snprintf(buf, size, "%s:%d:%d: error: %s", d->path, d->line, d->column, d->message);
    if (d->path[0] && d->line > 0)
        return snprintf(buf, size, "%s:%d: error: %s", d->path, d->line, d->message);
    if (d->path[0])
        return snprintf(buf, size, "%s: error: %s", d->path, d->message);
    return snprintf(buf, size, "error: %s", d->message);
}

void diag_write(FILE *stream, const Diagnostic *d)
{
    char line[DIAG_PATH_MAX + DIAG_MESSAGE_MAX + 64];
    diag_format(d, line, sizeof line);
    fprintf(stream, "%s\n", line);
    if (d->source_line[0] && d->column > 0) {
        fprintf(stream, " %s\n ", d->source_line);
        size_t width = strlen(d->source_line);
        for (int i = 1; i < d->column && (size_t)(i - 1) < width; i++)
            fputc(d->source_line[i - 1] == '\t' ? '\t' : ' ', stream);
        fputs("^\n", stream);
    }
}

const char *cloud_status_name(CloudStatus status)
{
    switch (status) {
    case CLOUD_OK: return "success";
    case CLOUD_ERR_SYNTAX: return "syntax error";
    case CLOUD_ERR_VALUE: return "invalid value";
    case CLOUD_ERR_IO: return "input/output error";
    case CLOUD_ERR_NOMEM: return "out of memory";
    case CLOUD_ERR_LIMIT: return "limit exceeded";
    }
    return "unknown error";
}
