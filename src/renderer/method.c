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

CloudStatus cloud_method_render_one(const CloudMethod *method, const VoxelGrid *grid,
                                    const RenderParams *params, const RenderOptions *options,
                                    MethodOutput *out, RenderStats *stats, Diagnostic *d)
{
    memset(out, 0, sizeof *out);
    void *scene = NULL;
    CloudStatus status = method->prepare(grid, params, params, 1, options, &scene, d);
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

void method_take_camera(RenderParams *into, const RenderParams *camera)
{
    memcpy(into->observer, camera->observer, sizeof into->observer);
    memcpy(into->view_direction, camera->view_direction, sizeof into->view_direction);
    memcpy(into->up_vector, camera->up_vector, sizeof into->up_vector);
    into->picture_plane_distance = camera->picture_plane_distance;
    into->pixel_distance = camera->pixel_distance;
    into->width = camera->width;
    into->height = camera->height;
}
