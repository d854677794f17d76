/* Fuzz target: the render parameter parser, as fuzz_cloud_desc.c. */
#include <stddef.h>
#include <stdint.h>
#include <stdlib.h>

#include "render_params.h"

int LLVMFuzzerTestOneInput(const uint8_t *data, size_t size);

int LLVMFuzzerTestOneInput(const uint8_t *data, size_t size)
{
    RenderParams params;
    Diagnostic diag;
    if (render_params_parse("dir/fuzz.render", (const char *)data, size, &params, &diag) == CLOUD_OK)
        render_params_free(&params);
    else if (params.data_file != NULL || params.data_path != NULL || diag.message[0] == '\0')
        abort();
    return 0;
}
