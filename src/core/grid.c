/* grid.c — voxel grid storage and the density text format (see grid.h). */
#include "grid.h"

#include <errno.h>
#include <math.h>
#include <stdint.h>
#include <stdlib.h>
#include <string.h>
#include <sys/stat.h>

#include "atomic_file.h"
#include "big_alloc.h"
#include "input_file.h"
#include "vdb.h"

#ifdef _OPENMP
#include <omp.h>
#endif

static CloudStatus check_dimensions(int nx, int ny, int nz, const char *shown_path, int line,
                                    Diagnostic *d)
{
    if (nx < 1 || ny < 1 || nz < 1)
        return diag_set(d, CLOUD_ERR_VALUE, shown_path, line, 0,
                        "grid dimensions must be at least 1, got %d x %d x %d", nx, ny, nz);
    if (nx > GRID_MAX_DIMENSION || ny > GRID_MAX_DIMENSION || nz > GRID_MAX_DIMENSION)
        return diag_set(d, CLOUD_ERR_LIMIT, shown_path, line, 0,
                        "grid of %d x %d x %d voxels exceeds the limit of %d per axis", nx, ny,
                        nz, GRID_MAX_DIMENSION);
    size_t count = (size_t)nx * (size_t)ny * (size_t)nz;
    if (count > GRID_MAX_VOXELS)
        return diag_set(d, CLOUD_ERR_LIMIT, shown_path, line, 0,
                        "grid of %d x %d x %d voxels exceeds the limit of %zu voxels", nx, ny,
                        nz, GRID_MAX_VOXELS);
    return CLOUD_OK;
}

CloudStatus grid_init(VoxelGrid *grid, int nx, int ny, int nz, Diagnostic *d)
{
    grid->nx = grid->ny = grid->nz = 0;
    grid->density = NULL;
    CloudStatus status = check_dimensions(nx, ny, nz, NULL, 0, d);
    if (status != CLOUD_OK)
        return status;
    size_t count = (size_t)nx * (size_t)ny * (size_t)nz;
    grid->density = big_calloc(count, sizeof *grid->density);
    if (!grid->density)
        return diag_set(d, CLOUD_ERR_NOMEM, NULL, 0, 0,
                        "out of memory for a grid of %d x %d x %d voxels", nx, ny, nz);
    grid->nx = nx;
    grid->ny = ny;
    grid->nz = nz;
    return CLOUD_OK;
}

void grid_free(VoxelGrid *grid)
{
    if (!grid)
        return;
    free(grid->density);
    grid->density = NULL;
    grid->nx = grid->ny = grid->nz = 0;
}

/* ---- writing ---------------------------------------------------------------------- */

enum { WRITE_BLOCK_VALUES = 1 << 15, WRITE_MAX_VALUE_CHARS = 24 };

static size_t format_block(const float *values, size_t count, char *out)
{
    char *p = out;
    for (size_t i = 0; i < count; i++) {
        float v = values[i];
        if (v == 0.0f) {
            *p++ = '0';
        } else if (v == 1.0f) {
            *p++ = '1';
        } else {
            int n = snprintf(p, WRITE_MAX_VALUE_CHARS, "%.9g", (double)v);
            p += n;
        }
        *p++ = '\n';
    }
    return (size_t)(p - out);
}

CloudStatus grid_write_text(const VoxelGrid *grid, FILE *stream, const char *shown_path,
                            Diagnostic *d)
{
    if (fprintf(stream, "%d\n%d\n%d\n", grid->nx, grid->ny, grid->nz) < 0)
        return diag_set(d, CLOUD_ERR_IO, shown_path, 0, 0, "write error: %s", strerror(errno));

    /* Formatting floats dominates; blocks are formatted in parallel and written in
     * order, so the bytes do not depend on the thread count. */
    int threads = 1;
#ifdef _OPENMP
    threads = omp_get_max_threads();
#endif
    size_t total = grid_voxel_count(grid);
    size_t group = (size_t)threads * WRITE_BLOCK_VALUES;
    char *buffers = malloc((size_t)threads * WRITE_BLOCK_VALUES * WRITE_MAX_VALUE_CHARS);
    size_t *lengths = malloc((size_t)threads * sizeof *lengths);
    if (!buffers || !lengths) {
        free(buffers);
        free(lengths);
        return diag_set(d, CLOUD_ERR_NOMEM, shown_path, 0, 0, "out of memory");
    }
    CloudStatus status = CLOUD_OK;
    for (size_t start = 0; start < total && status == CLOUD_OK; start += group) {
        int blocks = (int)((total - start + WRITE_BLOCK_VALUES - 1) / WRITE_BLOCK_VALUES);
        if (blocks > threads)
            blocks = threads;
#pragma omp parallel for schedule(static) num_threads(threads)
        for (int b = 0; b < blocks; b++) {
            size_t first = start + (size_t)b * WRITE_BLOCK_VALUES;
            size_t count = total - first < WRITE_BLOCK_VALUES ? total - first : WRITE_BLOCK_VALUES;
            lengths[b] = format_block(grid->density + first, count,
                                      buffers + (size_t)b * WRITE_BLOCK_VALUES *
                                                    WRITE_MAX_VALUE_CHARS);
        }
        for (int b = 0; b < blocks; b++) {
            const char *block = buffers + (size_t)b * WRITE_BLOCK_VALUES * WRITE_MAX_VALUE_CHARS;
            if (fwrite(block, 1, lengths[b], stream) != lengths[b]) {
                status = diag_set(d, CLOUD_ERR_IO, shown_path, 0, 0, "write error: %s",
                                  strerror(errno));
                break;
            }
        }
    }
    free(buffers);
    free(lengths);
    return status;
}

CloudStatus grid_save_text(const VoxelGrid *grid, const char *path, Diagnostic *d)
{
    AtomicFile file;
    CloudStatus status = atomic_file_open(&file, path, d);
    if (status != CLOUD_OK)
        return status;
    const char *shown = strcmp(path, "-") == 0 ? "<stdout>" : path;
    status = grid_write_text(grid, file.stream, shown, d);
    if (status != CLOUD_OK) {
        atomic_file_abort(&file);
        return status;
    }
    return atomic_file_commit(&file, d);
}

/* ---- reading ---------------------------------------------------------------------- */

enum {
    READ_BUFFER_BYTES = 1 << 16,
    TOKEN_MAX = 64,
    /* What a stream of unknown size may hold, so that an endless one (a FIFO, a pipe)
     * ends in an error: before the header, and per promised value after it. */
    HEADER_BYTES_MAX = 1 << 20,
    BYTES_PER_VALUE_MAX = 64
};

/* A buffered token reader that knows the line and column of each token. */
typedef struct TokenReader {
    FILE *stream;
    const char *shown_path;
    char buffer[READ_BUFFER_BYTES];
    size_t fill, pos;
    int line;
    long long line_start;  /* absolute offset of the current line's first byte */
    long long consumed;    /* absolute offset of buffer[0] */
    int eof, read_error;
    long long byte_limit;  /* bytes the input may hold; -1: any */
    int bad_byte;          /* a byte that has no place in a text file (NUL, control) */
    int over_limit;        /* the input went on past byte_limit */
    int stop_line, stop_column; /* where the bad byte or the limit was met */
    /* the token last read */
    char token[TOKEN_MAX + 1];
    size_t token_length;
    int token_truncated;
    int token_line, token_column;
} TokenReader;

static int reader_peek(TokenReader *r)
{
    if (r->pos == r->fill) {
        if (r->eof)
            return EOF;
        r->consumed += (long long)r->fill;
        r->fill = fread(r->buffer, 1, sizeof r->buffer, r->stream);
        r->pos = 0;
        if (r->fill == 0) {
            r->eof = 1;
            r->read_error = ferror(r->stream);
            return EOF;
        }
    }
    if (r->byte_limit >= 0 && r->consumed + (long long)r->pos >= r->byte_limit) {
        r->over_limit = 1;
        r->eof = 1;
        r->stop_line = r->line;
        r->stop_column = (int)(r->consumed + (long long)r->pos - r->line_start) + 1;
        r->fill = r->pos;
        return EOF;
    }
    unsigned char c = (unsigned char)r->buffer[r->pos];
    if ((c < 0x20 && c != ' ' && c != '\t' && c != '\n' && c != '\r' && c != '\v' && c != '\f') ||
        c == 0x7f) {
        /* Not text: stop here rather than read on (/dev/zero, a binary file). */
        r->bad_byte = 1;
        r->eof = 1;
        r->stop_line = r->line;
        r->stop_column = (int)(r->consumed + (long long)r->pos - r->line_start) + 1;
        r->fill = r->pos;
        return EOF;
    }
    return c;
}

static int is_space(int c)
{
    return c == ' ' || c == '\t' || c == '\n' || c == '\r' || c == '\v' || c == '\f';
}

/* Reads the next whitespace-separated token; returns 0 at end of input. A token longer
 * than TOKEN_MAX ends there, marked truncated: nothing a reader accepts is that long. */
static int reader_next(TokenReader *r)
{
    int c;
    while ((c = reader_peek(r)) != EOF && is_space(c)) {
        r->pos++;
        if (c == '\n') {
            r->line++;
            r->line_start = r->consumed + (long long)r->pos;
        }
    }
    if (c == EOF)
        return 0;
    r->token_line = r->line;
    r->token_column = (int)(r->consumed + (long long)r->pos - r->line_start) + 1;
    r->token_length = 0;
    r->token_truncated = 0;
    while ((c = reader_peek(r)) != EOF && !is_space(c)) {
        if (r->token_length == TOKEN_MAX) {
            r->token_truncated = 1;
            break;
        }
        r->token[r->token_length++] = (char)c;
        r->pos++;
    }
    r->token[r->token_length] = '\0';
    return 1;
}

static CloudStatus token_error(const TokenReader *r, CloudStatus status, Diagnostic *d,
                               const char *what)
{
    char shown[32];
    size_t n = r->token_length > 24 ? 24 : r->token_length;
    for (size_t i = 0; i < n; i++) {
        unsigned char c = (unsigned char)r->token[i];
        shown[i] = (char)(c < 0x20 || c >= 0x7f ? '?' : c);
    }
    shown[n] = '\0';
    return diag_set(d, status, r->shown_path, r->token_line, r->token_column,
                    "%s, found '%s%s'", what, shown,
                    (r->token_truncated || r->token_length > n) ? "..." : "");
}

/* Accepts [+-]digits[.digits][(e|E)[+-]digits] and .digits forms: what strtof reads,
 * minus hexadecimal, infinities and NaN, which have no place in a density file. */
static int is_decimal_number(const char *s)
{
    size_t i = 0, digits = 0;
    if (s[i] == '+' || s[i] == '-')
        i++;
    while (s[i] >= '0' && s[i] <= '9') {
        i++;
        digits++;
    }
    if (s[i] == '.') {
        i++;
        while (s[i] >= '0' && s[i] <= '9') {
            i++;
            digits++;
        }
    }
    if (digits == 0)
        return 0;
    if (s[i] == 'e' || s[i] == 'E') {
        i++;
        if (s[i] == '+' || s[i] == '-')
            i++;
        if (!(s[i] >= '0' && s[i] <= '9'))
            return 0;
        while (s[i] >= '0' && s[i] <= '9')
            i++;
    }
    return s[i] == '\0';
}

/* The reader stopped early: a byte that is not text, or more input than can be a
 * density file. CLOUD_OK when neither. */
static CloudStatus stream_error(const TokenReader *r, Diagnostic *d)
{
    if (r->bad_byte)
        return diag_set(d, CLOUD_ERR_SYNTAX, r->shown_path, r->stop_line, r->stop_column,
                        "not a density file: a byte that is not text (NUL or a control byte)");
    if (r->over_limit)
        return diag_set(d, CLOUD_ERR_LIMIT, r->shown_path, r->stop_line, r->stop_column,
                        "the input goes on past the %lld bytes a density file of its header "
                        "can hold",
                        r->byte_limit);
    return CLOUD_OK;
}

static CloudStatus read_dimension(TokenReader *r, const char *axis, int *out, Diagnostic *d)
{
    char what[64];
    snprintf(what, sizeof what, "expected the grid dimension %s", axis);
    if (!reader_next(r)) {
        CloudStatus status = stream_error(r, d);
        return status != CLOUD_OK ? status
                                  : diag_set(d, CLOUD_ERR_SYNTAX, r->shown_path, r->line, 0,
                                             "%s, found end of file", what);
    }
    const char *s = r->token;
    size_t i = s[0] == '+' ? 1 : 0;
    if (r->token_truncated || s[i] == '\0' || strspn(s + i, "0123456789") != strlen(s + i)) {
        /* A file that does not even begin like a density file is not echoed: it may be
         * anything the parameter file pointed at (docs/internals.md, "Files we read"). */
        if (strcmp(axis, "nx") == 0)
            return diag_set(d, CLOUD_ERR_SYNTAX, r->shown_path, r->token_line, r->token_column,
                            "not a density file: it must begin with the grid dimension nx");
        return token_error(r, CLOUD_ERR_SYNTAX, d, what);
    }
    errno = 0;
    unsigned long long v = strtoull(s + i, NULL, 10);
    if (errno || v < 1 || v > GRID_MAX_DIMENSION) {
        char message[96];
        snprintf(message, sizeof message, "grid dimension %s must be between 1 and %d", axis,
                 GRID_MAX_DIMENSION);
        return token_error(r, v < 1 && !errno ? CLOUD_ERR_VALUE : CLOUD_ERR_LIMIT, d, message);
    }
    *out = (int)v;
    return CLOUD_OK;
}

CloudStatus grid_read_text(FILE *stream, const char *shown_path, long long size_hint,
                           VoxelGrid *out, Diagnostic *d)
{
    out->nx = out->ny = out->nz = 0;
    out->density = NULL;
    TokenReader *r = calloc(1, sizeof *r);
    if (!r)
        return diag_set(d, CLOUD_ERR_NOMEM, shown_path, 0, 0, "out of memory");
    r->stream = stream;
    r->shown_path = shown_path;
    r->line = 1;
    r->byte_limit = size_hint >= 0 ? -1 : HEADER_BYTES_MAX;

    int dims[3];
    CloudStatus status = read_dimension(r, "nx", &dims[0], d);
    if (status == CLOUD_OK)
        status = read_dimension(r, "ny", &dims[1], d);
    if (status == CLOUD_OK)
        status = read_dimension(r, "nz", &dims[2], d);
    if (status == CLOUD_OK)
        status = check_dimensions(dims[0], dims[1], dims[2], shown_path, r->token_line, d);
    if (status != CLOUD_OK) {
        free(r);
        return status;
    }
    size_t total = (size_t)dims[0] * (size_t)dims[1] * (size_t)dims[2];

    /* Each value takes at least two bytes ("0\n", the last one may lack its newline). */
    long long header_bytes = r->consumed + (long long)r->pos;
    if (size_hint >= 0 && (long long)total * 2 - 1 > size_hint - header_bytes) {
        diag_set(d, CLOUD_ERR_VALUE, shown_path, r->token_line, 0,
                 "header promises %d x %d x %d = %zu values, more than the %lld bytes after it "
                 "can hold",
                 dims[0], dims[1], dims[2], total, size_hint - header_bytes);
        free(r);
        return CLOUD_ERR_VALUE;
    }
    if (size_hint < 0)
        r->byte_limit = header_bytes + (long long)total * BYTES_PER_VALUE_MAX;
    /* Without a size, grow as values arrive, so a lying header costs no memory. */
    size_t capacity = size_hint >= 0 ? total : (total < ((size_t)1 << 20) ? total : (size_t)1 << 20);
    float *values = malloc(capacity * sizeof *values);
    if (!values) {
        free(r);
        return diag_set(d, CLOUD_ERR_NOMEM, shown_path, 0, 0,
                        "out of memory for a grid of %d x %d x %d voxels", dims[0], dims[1],
                        dims[2]);
    }

    size_t count = 0;
    while (status == CLOUD_OK) {
        if (!reader_next(r))
            break;
        if (count == total) {
            status = token_error(r, CLOUD_ERR_VALUE, d, "expected end of file after the last value");
            break;
        }
        float v;
        if (r->token[0] == '0' && r->token[1] == '\0') {
            v = 0.0f;
        } else {
            if (r->token_truncated || !is_decimal_number(r->token)) {
                status = token_error(r, CLOUD_ERR_SYNTAX, d, "expected a density value");
                break;
            }
            errno = 0;
            v = strtof(r->token, NULL);
            if (errno == ERANGE && fabsf(v) > 1.0f) {
                status = token_error(r, CLOUD_ERR_VALUE, d, "density out of range");
                break;
            }
            if (!(v >= 0.0f && v <= 1.0f)) {
                status = token_error(r, CLOUD_ERR_VALUE, d, "density must lie in [0,1]");
                break;
            }
            v += 0.0f; /* -0 reads as 0 */
        }
        if (count == capacity) {
            size_t grown = capacity * 2 < total ? capacity * 2 : total;
            float *bigger = realloc(values, grown * sizeof *values);
            if (!bigger) {
                status = diag_set(d, CLOUD_ERR_NOMEM, shown_path, 0, 0, "out of memory");
                break;
            }
            values = bigger;
            capacity = grown;
        }
        values[count++] = v;
    }
    if (status == CLOUD_OK)
        status = stream_error(r, d);
    if (status == CLOUD_OK && r->read_error)
        status = diag_set(d, CLOUD_ERR_IO, shown_path, 0, 0, "read error: %s", strerror(errno));
    if (status == CLOUD_OK && count < total)
        status = diag_set(d, CLOUD_ERR_VALUE, shown_path, r->token_line, 0,
                          "file ends after %zu of the %d x %d x %d = %zu values", count, dims[0],
                          dims[1], dims[2], total);
    free(r);
    if (status != CLOUD_OK) {
        free(values);
        return status;
    }
    out->nx = dims[0];
    out->ny = dims[1];
    out->nz = dims[2];
    out->density = values;
    return CLOUD_OK;
}

CloudStatus grid_load_text(const char *path, VoxelGrid *out, Diagnostic *d)
{
    out->nx = out->ny = out->nz = 0;
    out->density = NULL;
    InputFile in;
    CloudStatus status = input_file_open(&in, path, "density file", d);
    if (status != CLOUD_OK)
        return status;
    status = grid_read_text(in.stream, in.shown, in.size, out, d);
    input_file_close(&in);
    return status;
}

CloudStatus grid_load(const char *path, VoxelGrid *out, Diagnostic *d)
{
    out->nx = out->ny = out->nz = 0;
    out->density = NULL;
    InputFile in;
    CloudStatus status = input_file_open(&in, path, "density file", d);
    if (status != CLOUD_OK)
        return status;
    unsigned char magic[4] = {0};
    size_t got = 0;
    if (in.size >= 0) { /* a regular file: look at its first bytes, then start over */
        got = fread(magic, 1, sizeof magic, in.stream);
        rewind(in.stream);
    }
    if (vdb_has_magic(magic, got)) {
        input_file_close(&in);
        VdbPlacement placement;
        return vdb_load_density(path, out, &placement, d);
    }
    status = grid_read_text(in.stream, in.shown, in.size, out, d);
    input_file_close(&in);
    return status;
}

GridSummary grid_summarize(const VoxelGrid *grid)
{
    GridSummary s;
    memset(&s, 0, sizeof s);
    s.voxel_count = grid_voxel_count(grid);
    s.min_density = s.voxel_count ? grid->density[0] : 0.0f;
    s.max_density = s.min_density;
    for (int a = 0; a < 3; a++) {
        s.occupied_min[a] = -1;
        s.occupied_max[a] = -1;
    }
    for (int k = 0; k < grid->nz; k++)
        for (int j = 0; j < grid->ny; j++)
            for (int i = 0; i < grid->nx; i++) {
                float v = grid->density[grid_index(grid, i, j, k)];
                if (v < s.min_density)
                    s.min_density = v;
                if (v > s.max_density)
                    s.max_density = v;
                s.total_density += v;
                if (v > 0.0f) {
                    int ijk[3] = {i, j, k};
                    for (int a = 0; a < 3; a++) {
                        if (s.occupied_count == 0 || ijk[a] < s.occupied_min[a])
                            s.occupied_min[a] = ijk[a];
                        if (s.occupied_count == 0 || ijk[a] > s.occupied_max[a])
                            s.occupied_max[a] = ijk[a];
                    }
                    s.occupied_count++;
                }
            }
    if (s.voxel_count)
        s.mean_density = s.total_density / (double)s.voxel_count;
    if (s.occupied_count)
        s.mean_occupied = s.total_density / (double)s.occupied_count;
    return s;
}
