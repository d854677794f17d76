/* Fuzz target: the cloud description parser must accept or reject any bytes without
 * crashing, leaking or reading out of bounds; on rejection the output stays empty. */
#include <stddef.h>
#include <stdint.h>
#include <stdlib.h>

#include "cloud_desc.h"

int LLVMFuzzerTestOneInput(const uint8_t *data, size_t size);

int LLVMFuzzerTestOneInput(const uint8_t *data, size_t size)
{
    CloudDesc desc;
    Diagnostic diag;
    if (cloud_desc_parse("fuzz.cloud", (const char *)data, size, &desc, &diag) == CLOUD_OK)
        cloud_desc_free(&desc);
    else if (desc.ellipsoids != NULL || diag.message[0] == '\0')
        abort(); /* a failure must say why and leave nothing behind */
    return 0;
}
