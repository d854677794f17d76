/* Fuzz target: the scene file parser, as fuzz_cloud_desc.c. */
#include <stddef.h>
#include <stdint.h>
#include <stdlib.h>

#include "scene_file.h"

int LLVMFuzzerTestOneInput(const uint8_t *data, size_t size);

int LLVMFuzzerTestOneInput(const uint8_t *data, size_t size)
{
    SceneDesc scene;
    Diagnostic diag;
    if (scene_desc_parse("dir/fuzz.scene", (const char *)data, size, &scene, &diag) == CLOUD_OK)
        scene_desc_free(&scene);
    else if (scene.clouds != NULL || diag.message[0] == '\0')
        abort();
    return 0;
}
