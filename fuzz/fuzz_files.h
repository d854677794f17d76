/* fuzz_files.h — the per-process temporary files of the fuzz targets whose readers take
 * a path (fuzz_image_png.c, fuzz_image_exr.c, fuzz_scene_load.c). Header only, so the
 * targets stay one .c file each (fuzz/CMakeLists.txt builds fuzz_<name>.c).
 *
 * Everything lives under $TMPDIR (or /tmp), is made once per process and removed by an
 * atexit handler; libFuzzer's normal end (-max_total_time, -runs) runs it, a crash
 * leaves the files behind, which the next run does not need. */
#ifndef CLOUD_FUZZ_FILES_H
#define CLOUD_FUZZ_FILES_H

#include <errno.h>
#include <fcntl.h>
#include <stddef.h>
#include <stdint.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <sys/stat.h>
#include <unistd.h>

static inline const char *fuzz_tmp_root(void)
{
    const char *t = getenv("TMPDIR");
    return t && t[0] ? t : "/tmp";
}

/* Writes all of data at offset 0 and cuts the file there. Aborts on failure: a target
 * that cannot set up its input would otherwise test nothing, silently. */
static inline void fuzz_rewrite_fd(int fd, const uint8_t *data, size_t size)
{
    size_t done = 0;
    while (done < size) {
        ssize_t n = pwrite(fd, data + done, size - done, (off_t)done);
        if (n < 0 && errno == EINTR)
            continue;
        if (n <= 0) {
            perror("fuzz: pwrite");
            abort();
        }
        done += (size_t)n;
    }
    if (ftruncate(fd, (off_t)size) != 0) {
        perror("fuzz: ftruncate");
        abort();
    }
}

/* ---- PNG checksums ----------------------------------------------------------------- */

/* A mutation inside a PNG chunk almost always breaks its CRC, and libpng refuses a
 * critical chunk with a wrong one before looking at it: without help the fuzzer never
 * gets past the checksums. fuzz_png_fix_crcs makes every complete chunk's CRC right
 * (after the 8-byte signature, whatever the signature is) and returns how many it
 * changed; the targets read an input as it is and, where that changed anything, once
 * more fixed, so both the checksum errors and what lies behind them are tested. */
static inline uint32_t fuzz_crc32(const uint8_t *p, size_t n)
{
    static uint32_t table[256];
    if (!table[1])
        for (uint32_t i = 0; i < 256; i++) {
            uint32_t c = i;
            for (int k = 0; k < 8; k++)
                c = c & 1u ? 0xEDB88320u ^ (c >> 1) : c >> 1;
            table[i] = c;
        }
    uint32_t c = 0xFFFFFFFFu;
    for (size_t i = 0; i < n; i++)
        c = table[(c ^ p[i]) & 0xFFu] ^ (c >> 8);
    return c ^ 0xFFFFFFFFu;
}

static inline size_t fuzz_png_fix_crcs(uint8_t *data, size_t size)
{
    size_t at = 8, changed = 0;
    while (at + 12 <= size) {
        uint32_t length = (uint32_t)data[at] << 24 | (uint32_t)data[at + 1] << 16 |
                          (uint32_t)data[at + 2] << 8 | (uint32_t)data[at + 3];
        if (length > size - at - 12)
            break;
        uint8_t *crc = data + at + 8 + length;
        uint32_t want = fuzz_crc32(data + at + 4, 4 + (size_t)length);
        uint8_t bytes[4] = {(uint8_t)(want >> 24), (uint8_t)(want >> 16), (uint8_t)(want >> 8),
                            (uint8_t)want};
        if (memcmp(crc, bytes, 4) != 0) {
            memcpy(crc, bytes, 4);
            changed++;
        }
        at += 12 + (size_t)length;
    }
    return changed;
}

/* ---- one temporary file (the image targets) ---------------------------------------- */

static char fuzz_file_path[4096];
static int fuzz_file_fd = -1;

static inline void fuzz_file_remove(void)
{
    if (fuzz_file_fd >= 0) {
        close(fuzz_file_fd);
        fuzz_file_fd = -1;
    }
    if (fuzz_file_path[0])
        unlink(fuzz_file_path);
    fuzz_file_path[0] = '\0';
}

/* The path of a file holding exactly data[0..size), made on the first call. */
static inline const char *fuzz_file_with(const char *tag, const uint8_t *data, size_t size)
{
    if (fuzz_file_fd < 0) {
        if (snprintf(fuzz_file_path, sizeof fuzz_file_path, "%s/%s.XXXXXX", fuzz_tmp_root(), tag) <
            (int)sizeof fuzz_file_path)
            fuzz_file_fd = mkstemp(fuzz_file_path);
        if (fuzz_file_fd < 0) {
            perror("fuzz: mkstemp");
            abort();
        }
        atexit(fuzz_file_remove);
    }
    fuzz_rewrite_fd(fuzz_file_fd, data, size);
    return fuzz_file_path;
}

#endif
