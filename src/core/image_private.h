/* image_private.h — what image.c, image_exr.c, image_png.c and image_compare.c share;
 * not part of image.h's interface. */
#ifndef CLOUD_IMAGE_PRIVATE_H
#define CLOUD_IMAGE_PRIVATE_H

#include <stddef.h>
#include <stdio.h>

#include "atomic_file.h"
#include "cloud_limits.h"
#include "diag.h"
#include "image.h"

enum { IMAGE_MAX_SIZE = CLOUD_IMAGE_MAX_SIDE };

size_t image_pixel_count(const Image *image);

/* A value error unless the image has pixels and a size within the limits. */
CloudStatus image_check_for_writing(const Image *image, const char *path, Diagnostic *d);

/* The sRGB transfer curve, linear → encoded, and its inverse. */
double image_srgb_encode(double v);
double image_srgb_decode(double s);

/* v in [0,1] → the nearest 8-bit code. */
unsigned char image_quantize(double v);

/* The radiance that image_tonemap at exposure 0 maps to the 8-bit code c. */
double image_radiance_from_code(int c);

/* Whether path ends in ext, in any letter case. */
int image_has_extension(const char *path, const char *ext);

/* Pictures are files: "-" is refused, with a message. */
CloudStatus image_refuse_stdout(const char *path, Diagnostic *d);

/* atomic_file_open, without its "-" for standard output. */
CloudStatus image_open_output(AtomicFile *f, const char *path, Diagnostic *d);

/* A picture is read from a regular file (EXR needs to seek; a FIFO or a device is not
 * a picture): input_file.h's checks, then that one. */
CloudStatus image_open_picture(const char *path, FILE **out, long long *size, Diagnostic *d);

/* The readers behind image_read, on an open file whose magic was recognised. */
CloudStatus image_read_exr(const char *path, int fd, long long size, Image *image, Diagnostic *d);
CloudStatus image_read_png(const char *path, FILE *f, Image *image, Diagnostic *d);

#endif
