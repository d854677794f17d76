/* test_grid — the density text format: exact round trip, and every rejection the
 * reader promises, with its line and column. */
#include <stdint.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <unistd.h>

#include "check.h"
#include "grid.h"

static CloudStatus read_string(const char *text, long long hint, VoxelGrid *g, Diagnostic *d)
{
    FILE *f = fmemopen((void *)(uintptr_t)text, strlen(text), "rb");
    CloudStatus s = grid_read_text(f, "t.txt", hint, g, d);
    fclose(f);
    return s;
}

/* NUL bytes (/dev/zero, "0.5\0GARBAGE") end the read at once, with their position. */
static void test_not_text(void)
{
    static const struct {
        const char *text;
        size_t length;
        int line, column;
    } cases[] = {
        {"\0\0\0\0", 4, 1, 1},
        {"1\n1\n1\n0.5\0GARBAGE\n", 20, 4, 4},
        {"1\n1\n2\n0.5\n\0", 13, 5, 1},
    };
    for (size_t c = 0; c < sizeof cases / sizeof cases[0]; c++)
        for (int hinted = 0; hinted < 2; hinted++) {
            FILE *f = fmemopen((void *)(uintptr_t)cases[c].text, cases[c].length, "rb");
            VoxelGrid g;
            Diagnostic d;
            diag_clear(&d);
            CHECK(grid_read_text(f, "t.txt", hinted ? (long long)cases[c].length : -1, &g, &d) ==
                  CLOUD_ERR_SYNTAX);
            fclose(f);
            CHECK(g.density == NULL);
            CHECK_STR(d.message, "not a density file: a byte that is not text (NUL or a control byte)");
            CHECK(d.line == cases[c].line && d.column == cases[c].column);
        }
}

static void test_round_trip(void)
{
    VoxelGrid g;
    Diagnostic d;
    CHECK(grid_init(&g, 7, 5, 3, &d) == CLOUD_OK);
    /* Awkward floats: subnormals, values next to 0 and 1, thirds. */
    uint32_t state = 12345;
    size_t n = grid_voxel_count(&g);
    for (size_t i = 0; i < n; i++) {
        state = state * 1664525u + 1013904223u;
        g.density[i] = (float)((double)state / 4294967296.0);
    }
    g.density[0] = 0.0f;
    g.density[1] = 1.0f;
    g.density[2] = 1e-40f;                  /* subnormal */
    g.density[3] = 0.99999994f;             /* the float below 1 */
    g.density[4] = 1.0f / 3.0f;
    g.density[5] = 1.17549435e-38f;         /* FLT_MIN */

    char path[] = "/tmp/test_grid_XXXXXX";
    int fd = mkstemp(path);
    close(fd);
    CHECK(grid_save_text(&g, path, &d) == CLOUD_OK);
    VoxelGrid back;
    CHECK(grid_load_text(path, &back, &d) == CLOUD_OK);
    CHECK(back.nx == 7 && back.ny == 5 && back.nz == 3);
    CHECK(memcmp(back.density, g.density, n * sizeof(float)) == 0);
    grid_free(&back);

    /* The first lines are the dimensions, then x fastest. */
    FILE *f = fopen(path, "r");
    int nx = 0, ny = 0, nz = 0;
    CHECK(fscanf(f, "%d %d %d", &nx, &ny, &nz) == 3);
    CHECK(nx == 7 && ny == 5 && nz == 3);
    char first[32], second[32];
    CHECK(fscanf(f, "%31s %31s", first, second) == 2);
    CHECK_STR(first, "0");
    CHECK_STR(second, "1");
    fclose(f);
    unlink(path);
    grid_free(&g);
}

static void test_index_order(void)
{
    VoxelGrid g;
    CHECK(read_string("2\n2\n2\n0\n0.125\n0.25\n0.375\n0.5\n0.625\n0.75\n0.875\n", -1, &g, NULL) == CLOUD_OK);
    CHECK(g.density[grid_index(&g, 1, 0, 0)] == 0.125f);
    CHECK(g.density[grid_index(&g, 0, 1, 0)] == 0.25f);
    CHECK(g.density[grid_index(&g, 0, 0, 1)] == 0.5f);
    CHECK(g.density[grid_index(&g, 1, 1, 1)] == 0.875f);
    grid_free(&g);
    /* CRLF, blanks, no final newline, exponent forms, "-0". */
    CHECK(read_string("1 \r\n1\r\n3\r\n  1e-1\r\n-0\r\n.5", -1, &g, NULL) == CLOUD_OK);
    CHECK(g.density[0] == 0.1f && g.density[1] == 0.0f && g.density[2] == 0.5f);
    grid_free(&g);
}

typedef struct BadCase {
    const char *text;
    int line, column;
    const char *message;
} BadCase;

static void test_rejections(void)
{
    static const BadCase cases[] = {
        {"", 1, 0, "t.txt:1: error: expected the grid dimension nx, found end of file"},
        {"2\n2\n", 3, 0, "t.txt:3: error: expected the grid dimension nz, found end of file"},
        /* a file that does not begin like a density file is not echoed (internals.md) */
        {"x\n", 1, 1, "t.txt:1:1: error: not a density file: it must begin with the grid dimension nx"},
        {"root:x:0:0:root:/root:/bin/bash\n", 1, 1,
         "t.txt:1:1: error: not a density file: it must begin with the grid dimension nx"},
        {"2\nx\n", 2, 1, "t.txt:2:1: error: expected the grid dimension ny, found 'x'"},
        /* a control byte ends the read at once (binary files); NUL bytes: test_not_text */
        {"1\n1\n1\n0.5\x01", 4, 4, "t.txt:4:4: error: not a density file: a byte that is not text (NUL or a control byte)"},
        /* a stream of unknown size may not go on past what its header can need: 5 bytes
         * of header and 64 for its one value */
        {"1\n1\n1\n                                                                                 0\n",
         4, 64, "t.txt:4:64: error: the input goes on past the 69 bytes a density file of its header can hold"},
        {"2\n-2\n1\n", 2, 1, "t.txt:2:1: error: expected the grid dimension ny, found '-2'"},
        {"2\n0\n1\n", 2, 1, "t.txt:2:1: error: grid dimension ny must be between 1 and 65536, found '0'"},
        {"2\n2.5\n1\n", 2, 1, "t.txt:2:1: error: expected the grid dimension ny, found '2.5'"},
        {"99999999999999999999\n1\n1\n", 1, 1,
         "t.txt:1:1: error: grid dimension nx must be between 1 and 65536, found '99999999999999999999'"},
        {"65536\n65536\n65536\n", 3, 0,
         "t.txt:3: error: grid of 65536 x 65536 x 65536 voxels exceeds the limit of 2147483648 voxels"},
        {"1\n1\n2\n0.5\n", 4, 0, "t.txt:4: error: file ends after 1 of the 1 x 1 x 2 = 2 values"},
        {"1\n1\n1\n0.5\n0.5\n", 5, 1, "t.txt:5:1: error: expected end of file after the last value, found '0.5'"},
        {"1\n1\n1\n1.5\n", 4, 1, "t.txt:4:1: error: density must lie in [0,1], found '1.5'"},
        {"1\n1\n1\n-0.25\n", 4, 1, "t.txt:4:1: error: density must lie in [0,1], found '-0.25'"},
        {"1\n1\n1\nnan\n", 4, 1, "t.txt:4:1: error: expected a density value, found 'nan'"},
        {"1\n1\n1\ninf\n", 4, 1, "t.txt:4:1: error: expected a density value, found 'inf'"},
        {"1\n1\n1\n0x1p-2\n", 4, 1, "t.txt:4:1: error: expected a density value, found '0x1p-2'"},
        {"1\n1\n1\n  0.5abc\n", 4, 3, "t.txt:4:3: error: expected a density value, found '0.5abc'"},
        {"1\n1\n1\n1e999\n", 4, 1, "t.txt:4:1: error: density out of range, found '1e999'"},
        {"1\n1\n2\n0\n1,0\n", 5, 1, "t.txt:5:1: error: expected a density value, found '1,0'"},
    };
    for (size_t c = 0; c < sizeof cases / sizeof cases[0]; c++) {
        VoxelGrid g;
        Diagnostic d;
        diag_clear(&d);
        CloudStatus s = read_string(cases[c].text, -1, &g, &d);
        CHECK(s != CLOUD_OK);
        CHECK(g.density == NULL && g.nx == 0);
        char line[1024];
        diag_format(&d, line, sizeof line);
        CHECK_STR(line, cases[c].message);
        CHECK(d.line == cases[c].line);
        CHECK(d.column == cases[c].column);
    }
}

static void test_lying_header_with_size(void)
{
    /* A regular file of 20 bytes cannot hold a million values: refused before allocating. */
    VoxelGrid g;
    Diagnostic d;
    CHECK(read_string("100\n100\n100\n0\n0\n", 20, &g, &d) == CLOUD_ERR_VALUE);
    CHECK(strstr(d.message, "1000000 values") != NULL);
    /* The same without a size hint reads and then reports the short count. */
    CHECK(read_string("100\n100\n100\n0\n0\n", -1, &g, &d) == CLOUD_ERR_VALUE);
    CHECK(strstr(d.message, "file ends after 2 of") != NULL);
}

static void test_missing_file(void)
{
    VoxelGrid g;
    Diagnostic d;
    CHECK(grid_load_text("/nonexistent/density.txt", &g, &d) == CLOUD_ERR_IO);
    CHECK(strstr(d.message, "cannot open") != NULL);
    CHECK(grid_load_text("/tmp", &g, &d) == CLOUD_ERR_IO);
}

static void test_failed_save_leaves_nothing(void)
{
    VoxelGrid g;
    Diagnostic d;
    CHECK(grid_init(&g, 2, 2, 2, &d) == CLOUD_OK);
    CHECK(grid_save_text(&g, "/nonexistent-folder/out.txt", &d) == CLOUD_ERR_IO);
    CHECK(strstr(d.message, "cannot create") != NULL);
    grid_free(&g);
}

static void test_summary(void)
{
    VoxelGrid g;
    CHECK(read_string("3\n1\n1\n0\n0.5\n0.25\n", -1, &g, NULL) == CLOUD_OK);
    GridSummary s = grid_summarize(&g);
    CHECK(s.voxel_count == 3 && s.occupied_count == 2);
    CHECK_NEAR(s.total_density, 0.75, 1e-12);
    CHECK_NEAR(s.mean_occupied, 0.375, 1e-12);
    CHECK(s.occupied_min[0] == 1 && s.occupied_max[0] == 2);
    CHECK(s.max_density == 0.5f && s.min_density == 0.0f);
    grid_free(&g);
}

/* A message or path that quotes a file's bytes reaches the terminal without its control
 * bytes: an escape sequence becomes '?' and the rest stays (UTF-8 too). */
static void test_message_control_bytes(void)
{
    Diagnostic d;
    diag_clear(&d);
    CHECK(diag_set(&d, CLOUD_ERR_VALUE, "a\tb\033.vdb", 0, 0, "grid '%s' has no active voxel",
                   "\033[31mred\x7f\xc3\xbc\n") == CLOUD_ERR_VALUE);
    CHECK(strcmp(d.message, "grid '?[31mred?\xc3\xbc?' has no active voxel") == 0);
    CHECK(strcmp(d.path, "a?b?.vdb") == 0);
    char line[DIAG_PATH_MAX + DIAG_MESSAGE_MAX + 64];
    diag_format(&d, line, sizeof line);
    CHECK(strchr(line, '\033') == NULL && strchr(line, '\n') == NULL);
}

int main(void)
{
    test_message_control_bytes();
    test_not_text();
    test_round_trip();
    test_index_order();
    test_rejections();
    test_lying_header_with_size();
    test_missing_file();
    test_failed_save_leaves_nothing();
    test_summary();
    CHECK_DONE();
}
