/* image_exr.c — OpenEXR files of RGBA float images (see image.h).
 *
 * OpenEXR goes through the library's C API (OpenEXRCore 3.1). Two of its habits shape
 * this file (see shared/ECOSYSTEM.md):
 *   - with its own file handling, a failed write deletes the output path, so writes go
 *     through a custom write function into our AtomicFile (temporary file + rename), and
 *     reads through a custom read function on our own descriptor;
 *   - channels are stored sorted by name (A, B, G, R) and decoding interleaved RGBA once
 *     swapped G and B, so every channel is coded through its own planar buffer and mapped
 *     by name.
 * The library reports errors through a callback; ours keeps the first message for the
 * Diagnostic instead of letting the library print.
 */
#include "image.h"

#include <errno.h>
#include <math.h>
#include <stdint.h>
#include <stdlib.h>
#include <string.h>
#include <sys/stat.h>
#include <sys/types.h>
#include <unistd.h>

#include <openexr.h>

#include "atomic_file.h"
#include "cloud_limits.h"
#include "image_private.h"

/* What the OpenEXR callbacks share: our file and the first error message. */
typedef struct ExrStream {
    FILE *file;         /* writing: the AtomicFile's stream */
    int fd;             /* reading: our descriptor */
    int64_t size;       /* reading: the file's size */
    uint64_t position;  /* writing: where the stream is, to seek only when needed */
    char message[256];  /* first error the library reported, or "" */
} ExrStream;

static void exr_keep_error(exr_const_context_t ctxt, exr_result_t code, const char *msg)
{
    void *userdata = NULL;
    if (exr_get_user_data(ctxt, &userdata) != EXR_ERR_SUCCESS || !userdata)
        return;
    ExrStream *s = userdata;
    if (s->message[0])
        return;
    snprintf(s->message, sizeof s->message, "%s", msg && msg[0] ? msg : exr_get_default_error_message(code));
}

static int64_t exr_write_to_stream(exr_const_context_t ctxt, void *userdata, const void *buffer,
                                   uint64_t size, uint64_t offset,
                                   exr_stream_error_func_ptr_t error_cb)
{
    ExrStream *s = userdata;
    if (offset > (uint64_t)INT64_MAX || size > (uint64_t)INT64_MAX - offset) {
        error_cb(ctxt, EXR_ERR_WRITE_IO, "write beyond the largest file offset");
        return -1;
    }
    if (offset != s->position && fseeko(s->file, (off_t)offset, SEEK_SET) != 0) {
        error_cb(ctxt, EXR_ERR_WRITE_IO, "cannot seek: %s", strerror(errno));
        return -1;
    }
    s->position = offset;
    if (fwrite(buffer, 1, (size_t)size, s->file) != (size_t)size) {
        error_cb(ctxt, EXR_ERR_WRITE_IO, "%s", strerror(errno));
        s->position = UINT64_MAX; /* unknown: seek next time */
        return -1;
    }
    s->position = offset + size;
    return (int64_t)size;
}

static int64_t exr_read_from_fd(exr_const_context_t ctxt, void *userdata, void *buffer,
                                uint64_t size, uint64_t offset, exr_stream_error_func_ptr_t error_cb)
{
    ExrStream *s = userdata;
    unsigned char *out = buffer;
    uint64_t done = 0;
    if (offset > (uint64_t)INT64_MAX || size > (uint64_t)INT64_MAX - offset) {
        error_cb(ctxt, EXR_ERR_READ_IO, "read beyond the largest file offset");
        return -1;
    }
    while (done < size) {
        uint64_t want = size - done;
        if (want > (uint64_t)1 << 30)
            want = (uint64_t)1 << 30;
        ssize_t got = pread(s->fd, out + done, (size_t)want, (off_t)(offset + done));
        if (got < 0) {
            if (errno == EINTR)
                continue;
            error_cb(ctxt, EXR_ERR_READ_IO, "%s", strerror(errno));
            return -1;
        }
        if (got == 0)
            break; /* end of file: the library reports the short read */
        done += (uint64_t)got;
    }
    return (int64_t)done;
}

static int64_t exr_query_size(exr_const_context_t ctxt, void *userdata)
{
    (void)ctxt;
    return ((ExrStream *)userdata)->size;
}

static CloudStatus exr_failure(Diagnostic *d, CloudStatus status, const char *path, const char *what,
                               const ExrStream *s, exr_result_t rv)
{
    return diag_set(d, status, path, 0, 0, "%s: %s", what,
                    s->message[0] ? s->message : exr_get_default_error_message(rv));
}

static int channel_slot(const char *name)
{
    static const char names[4][2] = {"R", "G", "B", "A"};
    for (int i = 0; i < 4; i++)
        if (strcmp(name, names[i]) == 0)
            return i;
    return -1;
}

/* Writes rows [y0, y0 + rows) as one chunk, each channel from its own plane. */
static exr_result_t write_exr_chunk(exr_context_t ctxt, int part, const Image *image, int y0,
                                    int rows, float *planes[4])
{
    size_t width = (size_t)image->width;
    for (int r = 0; r < rows; r++) {
        const float *src = image_pixel(image, 0, y0 + r);
        for (size_t x = 0; x < width; x++)
            for (int c = 0; c < 4; c++)
                planes[c][(size_t)r * width + x] = src[4 * x + (size_t)c];
    }
    exr_chunk_info_t cinfo;
    exr_encode_pipeline_t encoder = EXR_ENCODE_PIPELINE_INITIALIZER;
    exr_result_t rv = exr_write_scanline_chunk_info(ctxt, part, y0, &cinfo);
    if (rv != EXR_ERR_SUCCESS)
        return rv;
    rv = exr_encoding_initialize(ctxt, part, &cinfo, &encoder);
    if (rv != EXR_ERR_SUCCESS)
        return rv;
    for (int i = 0; i < encoder.channel_count; i++) {
        exr_coding_channel_info_t *ch = &encoder.channels[i];
        int slot = channel_slot(ch->channel_name);
        if (slot < 0) {
            rv = EXR_ERR_INVALID_ARGUMENT;
            break;
        }
        ch->encode_from_ptr = (const uint8_t *)planes[slot];
        ch->user_pixel_stride = (int32_t)sizeof(float);
        ch->user_line_stride = (int32_t)(sizeof(float) * width);
        ch->user_data_type = EXR_PIXEL_FLOAT;
        ch->user_bytes_per_element = (int16_t)sizeof(float);
    }
    if (rv == EXR_ERR_SUCCESS)
        rv = exr_encoding_choose_default_routines(ctxt, part, &encoder);
    if (rv == EXR_ERR_SUCCESS)
        rv = exr_encoding_run(ctxt, part, &encoder);
    exr_result_t destroyed = exr_encoding_destroy(ctxt, &encoder);
    return rv != EXR_ERR_SUCCESS ? rv : destroyed;
}

CloudStatus image_write_exr(const Image *image, const char *path, Diagnostic *d)
{
    CloudStatus status = image_check_for_writing(image, path, d);
    if (status != CLOUD_OK)
        return status;
    AtomicFile file;
    status = image_open_output(&file, path, d);
    if (status != CLOUD_OK)
        return status;

    ExrStream stream = {.file = file.stream, .fd = -1};
    exr_context_initializer_t init = EXR_DEFAULT_CONTEXT_INITIALIZER;
    init.error_handler_fn = exr_keep_error;
    init.user_data = &stream;
    init.write_fn = exr_write_to_stream;

    exr_context_t ctxt = NULL;
    int part = 0, lines_per_chunk = 0;
    float *planes[4] = {NULL, NULL, NULL, NULL};
    const char *what = "cannot write OpenEXR";
    exr_result_t rv = exr_start_write(&ctxt, path, EXR_WRITE_FILE_DIRECTLY, &init);
    if (rv == EXR_ERR_SUCCESS)
        rv = exr_add_part(ctxt, "rgba", EXR_STORAGE_SCANLINE, &part);
    if (rv == EXR_ERR_SUCCESS)
        rv = exr_initialize_required_attr_simple(ctxt, part, image->width, image->height,
                                                 EXR_COMPRESSION_ZIP);
    /* Added in any order; the library stores them sorted by name. */
    static const char *const names[4] = {"R", "G", "B", "A"};
    for (int c = 0; c < 4 && rv == EXR_ERR_SUCCESS; c++)
        rv = exr_add_channel(ctxt, part, names[c], EXR_PIXEL_FLOAT, EXR_PERCEPTUALLY_LOGARITHMIC, 1, 1);
    if (rv == EXR_ERR_SUCCESS)
        rv = exr_write_header(ctxt);
    if (rv == EXR_ERR_SUCCESS)
        rv = exr_get_scanlines_per_chunk(ctxt, part, &lines_per_chunk);
    if (rv == EXR_ERR_SUCCESS && lines_per_chunk < 1)
        rv = EXR_ERR_INVALID_ATTR;
    if (rv == EXR_ERR_SUCCESS) {
        size_t plane_size = (size_t)image->width * (size_t)lines_per_chunk;
        for (int c = 0; c < 4; c++) {
            planes[c] = malloc(plane_size * sizeof(float));
            if (!planes[c])
                rv = EXR_ERR_OUT_OF_MEMORY;
        }
    }
    for (int y = 0; y < image->height && rv == EXR_ERR_SUCCESS; y += lines_per_chunk) {
        int rows = image->height - y < lines_per_chunk ? image->height - y : lines_per_chunk;
        rv = write_exr_chunk(ctxt, part, image, y, rows, planes);
    }
    for (int c = 0; c < 4; c++)
        free(planes[c]);
    /* exr_finish writes the chunk offset table, so its result matters too. */
    if (ctxt) {
        exr_result_t finished = exr_finish(&ctxt);
        if (rv == EXR_ERR_SUCCESS)
            rv = finished;
    }
    if (rv != EXR_ERR_SUCCESS) {
        atomic_file_abort(&file);
        return exr_failure(d, rv == EXR_ERR_OUT_OF_MEMORY ? CLOUD_ERR_NOMEM : CLOUD_ERR_IO, path,
                           what, &stream, rv);
    }
    return atomic_file_commit(&file, d);
}

/* ---------------------------------------------------------------------------------- */
/* Reading */

typedef struct ExrLayout {
    exr_attr_box2i_t data, display;
    int present[4]; /* 1 when R, G, B, A are in the file */
} ExrLayout;

/* R, G, B, A, and the scratch plane that channels we do not read are decoded into. */
enum { EXR_SCRATCH_PLANE = 4, EXR_PLANES = 5 };

/* Decodes one chunk whose pixels start at (x0, y0) in file coordinates and copies the
 * part inside the display window into the image. */
static exr_result_t read_exr_chunk(exr_const_context_t ctxt, const exr_chunk_info_t *cinfo, int x0,
                                   int y0, const ExrLayout *layout, Image *image, float **planes,
                                   size_t *plane_capacity)
{
    if (cinfo->width < 1 || cinfo->height < 1)
        return EXR_ERR_SUCCESS;
    size_t count = (size_t)cinfo->width * (size_t)cinfo->height;
    if (count > SIZE_MAX / sizeof(float))
        return EXR_ERR_OUT_OF_MEMORY;
    if (count > *plane_capacity) {
        for (int c = 0; c < EXR_PLANES; c++) {
            float *grown = realloc(planes[c], count * sizeof(float));
            if (!grown)
                return EXR_ERR_OUT_OF_MEMORY;
            planes[c] = grown;
        }
        *plane_capacity = count;
    }
    exr_decode_pipeline_t decoder = EXR_DECODE_PIPELINE_INITIALIZER;
    exr_result_t rv = exr_decoding_initialize(ctxt, 0, cinfo, &decoder);
    if (rv != EXR_ERR_SUCCESS)
        return rv;
    for (int i = 0; i < decoder.channel_count; i++) {
        exr_coding_channel_info_t *ch = &decoder.channels[i];
        int slot = channel_slot(ch->channel_name);
        /* A channel we do not use is decoded into a scratch plane, never skipped with a
         * NULL target: OpenEXR 3.1's fast unpackers for 3 or 4 half channels write through
         * every channel's pointer unchecked (a half RGB + float Z file crashed; fixed
         * upstream in 3.4, Debian 12 has 3.1.5). */
        ch->decode_to_ptr = (uint8_t *)planes[slot < 0 ? EXR_SCRATCH_PLANE : slot];
        ch->user_pixel_stride = (int32_t)sizeof(float);
        ch->user_line_stride = (int32_t)(sizeof(float) * (size_t)cinfo->width);
        ch->user_data_type = EXR_PIXEL_FLOAT;
        ch->user_bytes_per_element = (int16_t)sizeof(float);
    }
    rv = exr_decoding_choose_default_routines(ctxt, 0, &decoder);
    if (rv == EXR_ERR_SUCCESS)
        rv = exr_decoding_run(ctxt, 0, &decoder);
    exr_result_t destroyed = exr_decoding_destroy(ctxt, &decoder);
    if (rv != EXR_ERR_SUCCESS)
        return rv;
    if (destroyed != EXR_ERR_SUCCESS)
        return destroyed;

    const int *present = layout->present;
    for (int j = 0; j < cinfo->height; j++) {
        int64_t iy = (int64_t)y0 + j - layout->display.min.y;
        if (iy < 0 || iy >= image->height)
            continue;
        for (int i = 0; i < cinfo->width; i++) {
            int64_t ix = (int64_t)x0 + i - layout->display.min.x;
            if (ix < 0 || ix >= image->width)
                continue;
            size_t k = (size_t)j * (size_t)cinfo->width + (size_t)i;
            float *p = image_pixel(image, (int)ix, (int)iy);
            float r = planes[0][k];
            p[0] = r;
            p[1] = present[1] ? planes[1][k] : r;
            p[2] = present[2] ? planes[2][k] : r;
            p[3] = present[3] ? planes[3][k] : 1.0f;
        }
    }
    return EXR_ERR_SUCCESS;
}

CloudStatus image_read_exr(const char *path, int fd, long long size, Image *image, Diagnostic *d)
{
    ExrStream stream = {.fd = fd, .size = size};
    exr_context_initializer_t init = EXR_DEFAULT_CONTEXT_INITIALIZER;
    init.error_handler_fn = exr_keep_error;
    init.user_data = &stream;
    init.read_fn = exr_read_from_fd;
    init.size_fn = exr_query_size;
    init.max_image_width = IMAGE_MAX_SIZE;
    init.max_image_height = IMAGE_MAX_SIZE;
    init.max_tile_width = IMAGE_MAX_SIZE;
    init.max_tile_height = IMAGE_MAX_SIZE;
    /* A truncated file is an error, not a picture with holes. */
    init.flags = EXR_CONTEXT_FLAG_DISABLE_CHUNK_RECONSTRUCTION;

    exr_context_t ctxt = NULL;
    exr_result_t rv = exr_start_read(&ctxt, path, &init);
    if (rv != EXR_ERR_SUCCESS) {
        if (ctxt)
            exr_finish(&ctxt);
        return exr_failure(d, CLOUD_ERR_IO, path, "not a readable OpenEXR file", &stream, rv);
    }

    CloudStatus status = CLOUD_OK;
    ExrLayout layout;
    memset(&layout, 0, sizeof layout);
    exr_storage_t storage = EXR_STORAGE_LAST_TYPE;
    const exr_attr_chlist_t *channels = NULL;
    float *planes[EXR_PLANES] = {NULL, NULL, NULL, NULL, NULL};
    size_t plane_capacity = 0;
    const char *what = "cannot read OpenEXR";

    if ((rv = exr_get_storage(ctxt, 0, &storage)) != EXR_ERR_SUCCESS ||
        (rv = exr_get_data_window(ctxt, 0, &layout.data)) != EXR_ERR_SUCCESS ||
        (rv = exr_get_display_window(ctxt, 0, &layout.display)) != EXR_ERR_SUCCESS ||
        (rv = exr_get_channels(ctxt, 0, &channels)) != EXR_ERR_SUCCESS)
        goto exr_error;
    if (storage != EXR_STORAGE_SCANLINE && storage != EXR_STORAGE_TILED) {
        status = diag_set(d, CLOUD_ERR_VALUE, path, 0, 0,
                          "deep OpenEXR images are not supported (only flat scanline or tiled ones)");
        goto done;
    }
    for (int i = 0; i < channels->num_channels; i++) {
        const exr_attr_chlist_entry_t *e = &channels->entries[i];
        int slot = channel_slot(e->name.str);
        if (slot < 0)
            continue;
        if (e->x_sampling != 1 || e->y_sampling != 1) {
            status = diag_set(d, CLOUD_ERR_VALUE, path, 0, 0,
                              "channel %s is subsampled (%d x %d); only full-resolution channels are supported",
                              e->name.str, e->x_sampling, e->y_sampling);
            goto done;
        }
        layout.present[slot] = 1;
    }
    if (!layout.present[0]) {
        status = diag_set(d, CLOUD_ERR_VALUE, path, 0, 0, "the image has no channel named R");
        goto done;
    }
    int64_t width = (int64_t)layout.display.max.x - layout.display.min.x + 1;
    int64_t height = (int64_t)layout.display.max.y - layout.display.min.y + 1;
    if (width < 1 || height < 1 || width > IMAGE_MAX_SIZE || height > IMAGE_MAX_SIZE ||
        width * height > CLOUD_IMAGE_MAX_PIXELS) {
        status = diag_set(d, CLOUD_ERR_LIMIT, path, 0, 0,
                          "display window of %lld x %lld pixels (the limit is 1 to %d per side "
                          "and %ld pixels)",
                          (long long)width, (long long)height, IMAGE_MAX_SIZE, CLOUD_IMAGE_MAX_PIXELS);
        goto done;
    }
    status = image_create(image, (int)width, (int)height, d);
    if (status != CLOUD_OK) {
        if (d)
            snprintf(d->path, sizeof d->path, "%s", path);
        goto done;
    }

    if (storage == EXR_STORAGE_SCANLINE) {
        int lines = 0;
        if ((rv = exr_get_scanlines_per_chunk(ctxt, 0, &lines)) != EXR_ERR_SUCCESS)
            goto exr_error;
        if (lines < 1) {
            rv = EXR_ERR_INVALID_ATTR;
            goto exr_error;
        }
        for (int64_t y = layout.data.min.y; y <= layout.data.max.y; y += lines) {
            exr_chunk_info_t cinfo;
            if ((rv = exr_read_scanline_chunk_info(ctxt, 0, (int)y, &cinfo)) != EXR_ERR_SUCCESS ||
                (rv = read_exr_chunk(ctxt, &cinfo, layout.data.min.x, cinfo.start_y, &layout, image,
                                     planes, &plane_capacity)) != EXR_ERR_SUCCESS)
                goto exr_error;
        }
    } else {
        /* Tiled: the full-resolution level only. */
        int32_t tile_w = 0, tile_h = 0, level_w = 0, level_h = 0;
        if ((rv = exr_get_tile_sizes(ctxt, 0, 0, 0, &tile_w, &tile_h)) != EXR_ERR_SUCCESS ||
            (rv = exr_get_level_sizes(ctxt, 0, 0, 0, &level_w, &level_h)) != EXR_ERR_SUCCESS)
            goto exr_error;
        if (tile_w < 1 || tile_h < 1 || level_w < 1 || level_h < 1) {
            rv = EXR_ERR_INVALID_ATTR;
            goto exr_error;
        }
        int64_t tiles_x = ((int64_t)level_w + tile_w - 1) / tile_w;
        int64_t tiles_y = ((int64_t)level_h + tile_h - 1) / tile_h;
        for (int64_t ty = 0; ty < tiles_y; ty++) {
            for (int64_t tx = 0; tx < tiles_x; tx++) {
                exr_chunk_info_t cinfo;
                int x0 = (int)(layout.data.min.x + tx * tile_w);
                int y0 = (int)(layout.data.min.y + ty * tile_h);
                if ((rv = exr_read_tile_chunk_info(ctxt, 0, (int)tx, (int)ty, 0, 0, &cinfo)) !=
                        EXR_ERR_SUCCESS ||
                    (rv = read_exr_chunk(ctxt, &cinfo, x0, y0, &layout, image, planes,
                                         &plane_capacity)) != EXR_ERR_SUCCESS)
                    goto exr_error;
            }
        }
    }
    goto done;

exr_error:
    status = exr_failure(d, rv == EXR_ERR_OUT_OF_MEMORY ? CLOUD_ERR_NOMEM : CLOUD_ERR_IO, path, what,
                         &stream, rv);
done:
    if (status != CLOUD_OK)
        image_free(image);
    for (int c = 0; c < EXR_PLANES; c++)
        free(planes[c]);
    exr_finish(&ctxt);
    return status;
}

