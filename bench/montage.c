/* montage — pictures side by side in one PNG, for the README's pictures
 * (bench/readme_pictures.sh).
 *
 * Usage: montage OUT.png PICTURE... (EXR or PNG, all of the same height)
 *
 * The pictures are put left to right, as read (linear radiance, premultiplied), made
 * opaque over black (a page shows a transparent PNG over its own colour), and written with
 * the one tone map of the project at exposure 0 (image.h): an EXR gets the colours
 * cloudrender's own PNG would.
 */
#include <stdio.h>
#include <string.h>

#include "diag.h"
#include "image.h"

int main(int argc, char **argv)
{
    if (argc < 3) {
        fprintf(stderr, "usage: montage OUT.png PICTURE...\n");
        return 2;
    }
    int count = argc - 2, width = 0, height = 0;
    Image parts[16];
    if (count > 16) {
        fprintf(stderr, "montage: at most 16 pictures\n");
        return 2;
    }
    Diagnostic d;
    int status = 0, read = 0;
    for (; read < count; read++) {
        if (image_read(argv[2 + read], &parts[read], &d) != CLOUD_OK) {
            diag_write(stderr, &d);
            status = 1;
            break;
        }
        if (read > 0 && parts[read].height != height) {
            fprintf(stderr, "montage: %s is %d high, the first picture %d\n", argv[2 + read], parts[read].height,
                    height);
            image_free(&parts[read]);
            status = 1;
            break;
        }
        height = parts[read].height;
        width += parts[read].width;
    }
    Image out = {0, 0, NULL};
    if (status == 0 && image_create(&out, width, height, &d) != CLOUD_OK) {
        diag_write(stderr, &d);
        status = 1;
    }
    for (int i = 0, x0 = 0; status == 0 && i < count; x0 += parts[i].width, i++)
        for (int y = 0; y < height; y++)
            memcpy(image_pixel(&out, x0, y), image_pixel(&parts[i], 0, y), sizeof(float) * 4 * (size_t)parts[i].width);
    for (size_t i = 0; status == 0 && i < (size_t)width * (size_t)height; i++)
        out.rgba[4 * i + 3] = 1.0f; /* premultiplied: over black the colour stays as it is */
    if (status == 0 && image_write_png(&out, argv[1], 0.0, &d) != CLOUD_OK) {
        diag_write(stderr, &d);
        status = 1;
    }
    image_free(&out);
    for (int i = 0; i < read; i++)
        image_free(&parts[i]);
    return status;
}
