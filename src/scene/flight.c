/* flight.c — cameras, camera paths and key sequences, checked (see flight.h). */
#include "flight.h"

#include <errno.h>
#include <math.h>
#include <stdlib.h>
#include <string.h>
#include <strings.h>

#include "cloud_limits.h"
#include "text_file.h"

const char *viewer_problem(const Viewer *v)
{
    if (!(fabs(v->x) <= CLOUD_WORLD_MAX) || !(fabs(v->z) <= CLOUD_WORLD_MAX))
        return "the position must be finite and within -1e9 and 1e9";
    if (!(v->eye_height >= 0.0 && v->eye_height <= CLOUD_WORLD_MAX))
        return "the eye height must be between 0 and 1e9";
    if (!(fabs(v->heading_deg) <= CLOUD_WORLD_MAX))
        return "the heading must be finite and within -1e9 and 1e9 degrees";
    if (!(fabs(v->pitch_deg) <= FLIGHT_PITCH_MAX))
        return "the pitch must be between -89 and 89 degrees";
    return NULL;
}

/* One number at *p (after blanks), finite: strtod, minus NaN and the infinities. */
static int read_number(const char **p, double *out)
{
    const char *s = *p;
    while (*s == ' ' || *s == '\t')
        s++;
    char *end;
    errno = 0;
    double v = strtod(s, &end);
    if (end == s || !isfinite(v))
        return 0;
    *out = v;
    *p = end;
    return 1;
}

static void viewer_from(const double v[5], Viewer *out)
{
    out->x = v[0];
    out->z = v[1];
    out->eye_height = v[2];
    out->heading_deg = v[3];
    out->pitch_deg = v[4];
}

int viewer_parse_camera(const char *text, Viewer *out, const char **why)
{
    double v[5];
    const char *p = text;
    for (int i = 0; i < 5; i++) {
        if (i > 0) {
            if (*p != ',') {
                *why = "expected five numbers separated by commas";
                return 0;
            }
            p++;
        }
        if (!read_number(&p, &v[i])) {
            *why = "expected five finite numbers";
            return 0;
        }
    }
    if (*p != '\0') {
        *why = "unexpected text after the five numbers";
        return 0;
    }
    Viewer candidate;
    viewer_from(v, &candidate);
    const char *problem = viewer_problem(&candidate);
    if (problem) {
        *why = problem;
        return 0;
    }
    *out = candidate;
    return 1;
}

CloudStatus flight_path_parse(const char *path, const char *text, size_t length, Viewer **frames,
                              size_t *count, Diagnostic *d)
{
    *frames = NULL;
    *count = 0;
    size_t capacity = 0;
    Viewer *list = NULL;
    size_t at = 0;
    int line = 0;
    while (at < length) {
        line++;
        size_t end = at;
        while (end < length && text[end] != '\n')
            end++;
        /* the line, without its comment and a trailing \r, as a C string */
        size_t stop = at;
        while (stop < end && text[stop] != '#')
            stop++;
        if (stop > at && text[stop - 1] == '\r')
            stop--;
        char buffer[512];
        size_t n = stop - at;
        if (memchr(text + at, '\0', end - at)) {
            free(list);
            return diag_set_at(d, CLOUD_ERR_SYNTAX, path, text, length,
                               (size_t)((const char *)memchr(text + at, '\0', end - at) - text),
                               "unexpected NUL byte");
        }
        if (n >= sizeof buffer) {
            free(list);
            return diag_set_at(d, CLOUD_ERR_LIMIT, path, text, length, at,
                               "line longer than %zu bytes", sizeof buffer - 1);
        }
        memcpy(buffer, text + at, n);
        buffer[n] = '\0';
        const char *p = buffer;
        while (*p == ' ' || *p == '\t' || *p == '\r')
            p++;
        if (*p != '\0') {
            double v[5];
            for (int i = 0; i < 5; i++) {
                const char *before = p;
                if (!read_number(&p, &v[i])) {
                    while (*before == ' ' || *before == '\t')
                        before++;
                    free(list);
                    return diag_set_at(d, CLOUD_ERR_SYNTAX, path, text, length,
                                       at + (size_t)(before - buffer),
                                       "expected 'X Z EYE HEADING PITCH': five finite numbers");
                }
            }
            while (*p == ' ' || *p == '\t' || *p == '\r')
                p++;
            if (*p != '\0') {
                free(list);
                return diag_set_at(d, CLOUD_ERR_SYNTAX, path, text, length, at + (size_t)(p - buffer),
                                   "unexpected text after 'X Z EYE HEADING PITCH'");
            }
            Viewer frame;
            viewer_from(v, &frame);
            const char *problem = viewer_problem(&frame);
            if (problem) {
                free(list);
                return diag_set_at(d, CLOUD_ERR_VALUE, path, text, length, at, "%s", problem);
            }
            if (*count == FLIGHT_PATH_MAX_FRAMES) {
                free(list);
                return diag_set_at(d, CLOUD_ERR_LIMIT, path, text, length, at,
                                   "more than %d frames in one path", FLIGHT_PATH_MAX_FRAMES);
            }
            if (*count == capacity) {
                capacity = capacity ? 2 * capacity : 16;
                Viewer *grown = realloc(list, capacity * sizeof *grown);
                if (!grown) {
                    free(list);
                    return diag_set(d, CLOUD_ERR_NOMEM, path, 0, 0, "out of memory");
                }
                list = grown;
            }
            list[(*count)++] = frame;
        }
        at = end + 1;
    }
    if (*count == 0) {
        free(list);
        return diag_set(d, CLOUD_ERR_VALUE, path, 0, 0, "the camera path holds no frame");
    }
    *frames = list;
    return CLOUD_OK;
}

CloudStatus flight_path_load(const char *path, Viewer **frames, size_t *count, Diagnostic *d)
{
    TextFile file;
    *frames = NULL;
    *count = 0;
    CloudStatus status = text_file_load(path, FLIGHT_PATH_MAX_BYTES, &file, d);
    if (status != CLOUD_OK)
        return status;
    status = flight_path_parse(file.path, file.text, file.length, frames, count, d);
    text_file_free(&file);
    return status;
}

int flight_keys_parse(const char *text, KeyStep **out, size_t *count)
{
    static const char *names[KEY_COUNT] = {"up",   "down", "left", "right", "pageup", "pagedown",
                                           "home", "end",  "f1",   "f2",    "f3",     "f4"};
    size_t capacity = 8, n = 0;
    long total = 0;
    KeyStep *steps = malloc(capacity * sizeof *steps);
    const char *p = text;
    while (steps && *p) {
        const char *end = p + strcspn(p, ",");
        char token[32];
        size_t len = (size_t)(end - p);
        if (len == 0 || len >= sizeof token) {
            free(steps);
            return 0;
        }
        memcpy(token, p, len);
        token[len] = '\0';
        char *colon = strchr(token, ':');
        int repeat = 1;
        if (colon) {
            *colon = '\0';
            char *stop;
            errno = 0;
            long v = strtol(colon + 1, &stop, 10);
            if (colon[1] == '\0' || *stop || errno || v < 1 || v > FLIGHT_KEYS_MAX_STEPS) {
                free(steps);
                return 0;
            }
            repeat = (int)v;
        }
        total += repeat;
        if (total > FLIGHT_KEYS_MAX_TOTAL) {
            free(steps);
            return 0;
        }
        int key = -2;
        if (strcasecmp(token, "wait") == 0)
            key = -1;
        for (int k = 0; k < KEY_COUNT; k++)
            if (strcasecmp(token, names[k]) == 0)
                key = k;
        if (key == -2) {
            free(steps);
            return 0;
        }
        if (n == capacity) {
            capacity *= 2;
            KeyStep *grown = realloc(steps, capacity * sizeof *grown);
            if (!grown) {
                free(steps);
                return 0;
            }
            steps = grown;
        }
        steps[n].key = key;
        steps[n].steps = repeat;
        n++;
        p = *end ? end + 1 : end;
    }
    if (!steps || n == 0) {
        free(steps);
        return 0;
    }
    *out = steps;
    *count = n;
    return 1;
}
