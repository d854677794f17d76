/* method.c — the method table and what every method shares (see method.h). */
#include "method.h"

#include <stdio.h>
#include <string.h>
#include <strings.h>

/* One line per method. */
static const CloudMethod *const table[] = {&method_nishita, &method_pathtrace, &method_full};
enum { METHOD_COUNT = sizeof table / sizeof table[0] };

const CloudMethod *cloud_method_at(size_t index)
{
    return index < METHOD_COUNT ? table[index] : NULL;
}

const CloudMethod *cloud_method_find(const char *name)
{
    for (size_t i = 0; i < METHOD_COUNT; i++)
        if (strcasecmp(table[i]->name, name) == 0)
            return table[i];
    return NULL;
}

const CloudMethod *cloud_method_of(RenderMethod id)
{
    for (size_t i = 0; i < METHOD_COUNT; i++)
        if (table[i]->id == id)
            return table[i];
    return NULL;
}

const char *cloud_method_names(void)
{
    static char names[128]; /* written once; the same for every caller */
    if (!names[0])
        for (size_t i = 0; i < METHOD_COUNT; i++) {
            size_t n = strlen(names);
            snprintf(names + n, sizeof names - n, "%s%s", i ? ", " : "", table[i]->name);
        }
    return names;
}

CloudStatus cloud_method_check_order(const CloudMethod *method, const RenderParams *params, Diagnostic *d)
{
    if (params->order < method->order_min || (method->order_max > 0 && params->order > method->order_max) ||
        (method->order_max > 0 && params->order == 0))
        return diag_set(d, CLOUD_ERR_VALUE, NULL, 0, 0, "method %s computes scattering orders %d to %d, not %d",
                        method->name, method->order_min, method->order_max, params->order);
    return CLOUD_OK;
}

CloudStatus cloud_method_setup(const CloudMethod *method, const VoxelGrid *grid, const RenderParams *params,
                               CloudPhysics *physics, Diagnostic *d)
{
    memset(physics, 0, sizeof *physics);
    if (method->order_max == 0 && params->order < 0)
        return diag_set(d, CLOUD_ERR_VALUE, NULL, 0, 0, "the highest order must be 0 (all) or more, not %d", params->order);
    CloudStatus status = cloud_method_check_order(method, params, d);
    if (status != CLOUD_OK)
        return status;
    if ((method->reads & METHOD_READS_PATTERN) &&
        (params->pattern_size < 1 || params->pattern_size % 2 == 0 || params->pattern_size > RENDER_MAX_PATTERN_SIZE))
        return diag_set(d, CLOUD_ERR_VALUE, NULL, 0, 0, "the pattern size must be odd, from 1 to %d, not %d",
                        RENDER_MAX_PATTERN_SIZE, params->pattern_size);
    if ((method->reads & METHOD_READS_SAMPLES) && params->samples_per_pixel < 1)
        return diag_set(d, CLOUD_ERR_VALUE, NULL, 0, 0, "samples per pixel must be at least 1, not %d",
                        params->samples_per_pixel);
    if ((method->reads & METHOD_READS_PHOTONS) && params->photons < 1)
        return diag_set(d, CLOUD_ERR_VALUE, NULL, 0, 0, "method %s needs at least one photon, not %lld", method->name,
                        params->photons);
    if (!(method->reads & METHOD_READS_SKY) && params->sky != SKY_NONE)
        return diag_set(d, CLOUD_ERR_VALUE, NULL, 0, 0,
                        "method %s leaves sky light out, as the thesis did: render a sky with "
                        "method full or pathtrace", method->name);
    return physics_init(physics, grid, params, d);
}

CloudStatus cloud_method_render_one(const CloudMethod *method, const VoxelGrid *grid,
                                    const RenderParams *params, const RenderOptions *options,
                                    MethodOutput *out, RenderStats *stats, Diagnostic *d)
{
    memset(out, 0, sizeof *out);
    CloudPhysics physics;
    CloudStatus status = cloud_method_setup(method, grid, params, &physics, d);
    if (status != CLOUD_OK)
        return status;
    CameraSpec camera = camera_spec_of(params);
    void *scene = NULL;
    status = method->prepare(&physics, &camera, 1, options, &scene, d);
    if (status == CLOUD_OK)
        status = method->render(scene, 0, options, out, stats, d);
    if (scene)
        method->destroy(scene);
    return status;
}

void method_output_free(MethodOutput *out)
{
    if (!out)
        return;
    image_free(&out->image);
    for (int i = 0; i < out->layer_count; i++)
        image_free(&out->layers[i].image);
    out->layer_count = 0;
    out->summary[0] = '\0';
}

double method_output_figure(const MethodOutput *out, const char *name, double otherwise)
{
    for (int i = 0; i < out->figure_count; i++)
        if (strcmp(out->figures[i].name, name) == 0)
            return out->figures[i].value;
    return otherwise;
}
