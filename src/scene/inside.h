/* inside.h — what the fly-through's eye sees from within a cloud (issue 16).
 *
 * A view set may carry its cloud's inside field (viewset_manifest.h, grammars/viewset.ebnf
 * Inside): on coarse cells over the grid's box, the mean extinction σ and the mean source
 * radiance S there. Inside a medium of extinction σ and source S, what is seen through a
 * path of optical depth τ is
 *
 *     L = e^{−τ}·L_behind + (1 − e^{−τ})·S,
 *
 * which OpenGL's exponential fog computes per fragment (f = e^{−fog coordinate}, the fog
 * colour S). So as the eye nears a cloud its billboard fades out (inside_billboard_weight)
 * and the frame behind is fogged by the optical depth of the cloud's own cells between
 * the eye and each vertex, the fog colour the source along the eye's line of sight
 * weighted by its transmittance — continuous in and out, and deep inside the cloud's own
 * light. This file is the arithmetic on the field, without GL; scene.c draws with it.
 */
#ifndef CLOUD_SCENE_INSIDE_H
#define CLOUD_SCENE_INSIDE_H

#include "diag.h"

typedef struct InsideField {
    int cells[3];
    double size[3];   /* the box's edges, world units (the grid's size in voxels) */
    float *rgba;      /* per cell: S (RGB, radiance) and σ (per world unit), x fastest, then y, z */
} InsideField;

/* Reads the field's EXR (cells[0] wide, cells[1]·cells[2] high, as the manifest says) for
 * a box of size[3] world units; every value must be finite and ≥ 0. */
CloudStatus inside_load(const char *path, const int cells[3], const double size[3], InsideField *out,
                        Diagnostic *d);
void inside_free(InsideField *field);

/* σ and S at point p (relative to the box's centre), trilinear between cell centres;
 * 0 outside the box. */
void inside_sample(const InsideField *field, const double p[3], double rgb[3], double *sigma);

/* The billboard's weight for an eye at p: 1 from SCENE_FADE_OUTER times the box's half
 * diagonal R away from its centre, falling smoothly to 0 at SCENE_FADE_INNER·R. The fade
 * begins outside the box because the billboard fails there first: within the bounding
 * sphere its quad can no longer frame the cloud (it is clamped), and the fog of the
 * cells, walked from wherever the eye is, shows the cloud in its place. */
double inside_billboard_weight(const InsideField *field, const double p[3]);
#define SCENE_FADE_OUTER 1.25
#define SCENE_FADE_INNER 0.4

/* Optical depth of the field along the segment a → b (relative to the box's centre);
 * the walk stops once it passes INSIDE_TAU_MAX, beyond which nothing shows through
 * (e^{−16} of the light behind: under half a code of the brightest sky). */
#define INSIDE_TAU_MAX 16.0
double inside_optical_depth(const InsideField *field, const double a[3], const double b[3]);

/* The fog colour for an eye at p looking along unit direction dir: the source along that
 * ray weighted by σ·e^{−τ}, ∫S σ e^{−τ} ds / ∫σ e^{−τ} ds; S at p where the ray sees no
 * cloud. Also the ray's optical depth to the box's exit into *tau when tau is not NULL. */
void inside_fog_colour(const InsideField *field, const double p[3], const double dir[3], double rgb[3],
                       double *tau);

#endif
