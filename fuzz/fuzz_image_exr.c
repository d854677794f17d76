/* Fuzz target: reading OpenEXR pictures (image_read, which recognises the format by its
 * first bytes; the corpus starts from EXR files). The input goes to a per-process
 * temporary file (fuzz_files.h).
 *
 * The contract checked: on CLOUD_OK a picture of 1..FUZZ_IMAGE_MAX_SIDE pixels per side
 * with its pixels allocated (its first and last value are read, so a short buffer is an
 * ASan report); on failure an empty image and a message. Everything is freed, so a leak
 * is a finding. */
#include <stddef.h>
#include <stdint.h>
#include <stdlib.h>
#include <string.h>

#include "fuzz_files.h"
#include "image.h"

/* The per-side cap a reader may return (CLOUD_IMAGE_MAX_SIDE of the resource policy). */
#ifndef FUZZ_IMAGE_MAX_SIDE
#define FUZZ_IMAGE_MAX_SIDE 16384
#endif

int LLVMFuzzerTestOneInput(const uint8_t *data, size_t size);

int LLVMFuzzerTestOneInput(const uint8_t *data, size_t size)
{
    const char *path = fuzz_file_with("fuzz_image_exr", data, size);
    Image image;
    Diagnostic diag;
    memset(&image, 0xA5, sizeof image); /* the reader must set every field */
    if (image_read(path, &image, &diag) == CLOUD_OK) {
        if (image.width < 1 || image.width > FUZZ_IMAGE_MAX_SIDE || image.height < 1 ||
            image.height > FUZZ_IMAGE_MAX_SIDE || !image.rgba)
            abort();
        /* touch the first and the last value: a short allocation is an ASan report */
        volatile float sum = 0.0f;
        size_t n = (size_t)image.width * (size_t)image.height * 4;
        sum += image.rgba[0];
        sum += image.rgba[n - 1];
        (void)sum;
        image_free(&image);
    } else if (image.rgba != NULL || image.width != 0 || image.height != 0 ||
               diag.message[0] == '\0') {
        abort();
    }
    return 0;
}
