/* Fuzz target: the view-set manifest parser, and its writer on every manifest it accepts
 * (what it writes must parse back). */
#include <stddef.h>
#include <stdint.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "viewset_manifest.h"

int LLVMFuzzerTestOneInput(const uint8_t *data, size_t size);

int LLVMFuzzerTestOneInput(const uint8_t *data, size_t size)
{
    ViewSetManifest m;
    Diagnostic diag;
    if (viewset_manifest_parse("dir/fuzz.views", (const char *)data, size, &m, &diag) != CLOUD_OK) {
        if (m.views != NULL || diag.message[0] == '\0')
            abort();
        return 0;
    }
    char *text = NULL;
    size_t length = 0;
    FILE *f = open_memstream(&text, &length);
    if (f) {
        if (viewset_manifest_write(&m, f, "mem", &diag) != CLOUD_OK)
            abort();
        fclose(f);
        ViewSetManifest again;
        if (viewset_manifest_parse("dir/fuzz.views", text, length, &again, &diag) != CLOUD_OK ||
            again.view_count != m.view_count)
            abort();
        viewset_manifest_free(&again);
        free(text);
    }
    viewset_manifest_free(&m);
    return 0;
}
