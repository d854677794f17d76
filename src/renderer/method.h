/* method.h — the method table: every way of rendering a cloud behind one interface.
 *
 * A method prepares once for a set of cameras (what no camera changes: phase table,
 * sunlight, method full's traced light) and then renders one camera at a time into an
 * output with named layers. cloudrender, view sets and the bench loop over cameras for
 * any method through this table, so a new method is one file that defines its
 * CloudMethod plus one line in method.c's table (docs/internals.md, "Adding a method").
 *
 * A render is set up in two steps: cloud_method_setup turns the parameters into the
 * physics (physics.h), checking there every rule that ties a parameter to the method;
 * prepare then takes the physics and the cameras (values, camera.h). Both must outlive
 * the prepared scene.
 */
#ifndef CLOUD_METHOD_H
#define CLOUD_METHOD_H

#include "diag.h"
#include "grid.h"
#include "image.h"
#include "render.h"
#include "camera.h"
#include "physics.h"
#include "render_params.h"

/* Which optional parameters a method reads (the others it ignores or refuses). */
enum {
    METHOD_READS_PATTERN = 1u << 0, /* pattern size */
    METHOD_READS_SAMPLES = 1u << 1, /* samples per pixel */
    METHOD_READS_SEED = 1u << 2,
    METHOD_READS_PHOTONS = 1u << 3,
    METHOD_READS_SKY = 1u << 4      /* renders the sky's light (else a sky is refused) */
};

enum { METHOD_MAX_LAYERS = 8, METHOD_MAX_FIGURES = 4 };

/* A number a method measured while rendering ("paths_per_second", ...). */
typedef struct MethodFigure {
    const char *name; /* static */
    double value;
} MethodFigure;

typedef struct MethodLayer {
    const char *name; /* static: "order1", "standard_error", ... */
    Image image;
} MethodLayer;

/* What rendering one camera gives: the picture (radiance and alpha), any further layers,
 * figures it measured, and a line a program may print about it ("" when the method has
 * nothing to say). */
typedef struct MethodOutput {
    Image image;
    MethodLayer layers[METHOD_MAX_LAYERS];
    int layer_count;
    MethodFigure figures[METHOD_MAX_FIGURES];
    int figure_count;
    char summary[256];
} MethodOutput;

/* The figure of that name, or `otherwise` when the method gave none. */
double method_output_figure(const MethodOutput *out, const char *name, double otherwise);

typedef struct CloudMethod {
    const char *name;         /* as the parameter file and --method say it */
    RenderMethod id;
    int order_min, order_max; /* the scattering orders it computes; order_max 0: any */
    int default_order;        /* when neither the file nor the command line says */
    unsigned reads;           /* METHOD_READS_* */
    /* Everything that no camera changes, for `count` cameras. */
    CloudStatus (*prepare)(const CloudPhysics *physics, const CameraSpec *cameras, int count,
                           const RenderOptions *options, void **scene, Diagnostic *d);
    /* Camera number `camera` of those given to prepare; stats may be NULL. */
    CloudStatus (*render)(void *scene, int camera, const RenderOptions *options, MethodOutput *out,
                          RenderStats *stats, Diagnostic *d);
    void (*destroy)(void *scene);
    /* Optional (NULL: the method knows no light inside the cloud, pathtrace): per voxel, RGB,
     * the direction mean (1/4π)∫L dω of the light of orders ≥ 2 of sunlight, the sun's
     * colour applied, plus every order of sky light: in the ray caster's units, so that
     * albedo · (sun colour · T_sun/4π + this) is the cloud's mean source radiance there
     * (raycast.h: `multiple` times the colour, plus `multiple_rgb`). Into *out_rgb, a new
     * three-channel field (voxel_field_free); zero where nothing beyond order 1 is traced.
     * A view set's inside field (viewset.h). */
    CloudStatus (*mean_light)(void *scene, const RenderOptions *options, VoxelField *out_rgb, Diagnostic *d);
    /* Nonzero when render may run for different cameras on several threads at once (it
     * only reads the scene): a view set then renders its views side by side, one a
     * thread, rather than one after another each over the threads. */
    int render_concurrent;
} CloudMethod;

/* The methods, by name ("nishita", "pathtrace", "full"; any letter case) or by id; NULL
 * when there is none. */
const CloudMethod *cloud_method_find(const char *name);
const CloudMethod *cloud_method_of(RenderMethod id);

/* The table in order, for listing: NULL past the end. */
const CloudMethod *cloud_method_at(size_t index);

/* "nishita, pathtrace, full": for messages. */
const char *cloud_method_names(void);

/* Whether params->order lies within what the method computes (a value error otherwise). */
CloudStatus cloud_method_check_order(const CloudMethod *method, const RenderParams *params, Diagnostic *d);

/* The physics of params for this method (physics_init), after the rules that tie the
 * parameters to it: the order within its range, an odd pattern size within
 * RENDER_MAX_PATTERN_SIZE, at least one sample per pixel and one photon where it reads
 * them, no sky for a method that leaves sky light out. */
CloudStatus cloud_method_setup(const CloudMethod *method, const VoxelGrid *grid, const RenderParams *params,
                               CloudPhysics *physics, Diagnostic *d);

/* One picture of params' own camera: prepare, render, destroy. */
CloudStatus cloud_method_render_one(const CloudMethod *method, const VoxelGrid *grid,
                                    const RenderParams *params, const RenderOptions *options,
                                    MethodOutput *out, RenderStats *stats, Diagnostic *d);

/* Frees the picture and the layers; out may be empty. */
void method_output_free(MethodOutput *out);

/* The methods' own entries (render.c, pathtrace.c, full.c). */
extern const CloudMethod method_nishita, method_pathtrace, method_full;

#endif
