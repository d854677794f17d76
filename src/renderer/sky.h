/* sky.h — the light of the sky dome, for method pathtrace (SPEC §6, "beyond the thesis").
 *
 * Uniform: one RGB radiance over the upper hemisphere, another from below the horizon.
 * Preetham: the clear-sky model of Preetham, Shirley & Smits, "A practical analytic model
 * for daylight" (SIGGRAPH 1999): Perez's distribution F(θ, γ) = (1 + A e^{B/cos θ})
 * (1 + C e^{Dγ} + E cos²γ) of luminance Y and chromaticity x, y, each scaled by its zenith
 * value (their eqs. for Y_z, x_z, y_z in turbidity T and sun zenith angle θs), converted
 * xyY → XYZ → linear sRGB (D65). θ is the view direction's zenith angle, γ its angle to the
 * sun. Luminance in kcd/m² times `scale` gives radiance in units of the sun's irradiance
 * per steradian (default 1/100: a sun of 100 000 lux). Below the horizon: the ground
 * radiance. The sun's own position in the model follows the light vector.
 */
#ifndef CLOUD_SKY_H
#define CLOUD_SKY_H

#include <cglm/struct.h>

#include "render_params.h"

typedef struct SkyModel {
    SkyKind kind;
    double sky[3], ground[3];    /* uniform sky; ground for both */
    double to_sun[3];            /* Preetham: unit vector towards the sun */
    double sun_zenith;           /* θs, radians, at most π/2 */
    double zenith[3];            /* Y_z (kcd/m²), x_z, y_z */
    double perez[3][5];          /* A..E for Y, x, y */
    double scale;
} SkyModel;

/* to_sun: unit vector towards the sun (−light vector). */
void sky_model_init(SkyModel *sky, const RenderParams *params, vec3s to_sun);

/* The sky's RGB radiance seen in direction `dir` (unit; looking at the sky). */
void sky_radiance(const SkyModel *sky, vec3s dir, double rgb[3]);

#endif
