/* sky_model.h — the sky's radiance: one implementation for cloudrender's methods and for
 * cloudscene's sky and terrain (SPEC §6 "beyond the thesis", §10 "one world").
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
 *
 * Plain values in, no parameter structures of any program: the renderer's sky.h and the
 * scene both build one from their own files. y is up.
 */
#ifndef CLOUD_SKY_MODEL_H
#define CLOUD_SKY_MODEL_H

/* The values match the renderer's SkyKind (render_params.h). */
typedef enum SkyDomeKind {
    SKY_DOME_NONE = 0,   /* black all round */
    SKY_DOME_UNIFORM,
    SKY_DOME_PREETHAM
} SkyDomeKind;

/* The renderer's SkyModel is this structure (sky.h), so its members keep this order. */
typedef struct SkyDome {
    int kind;                    /* SKY_DOME_*: an int, so the renderer's SkyKind compares with it */
    double sky[3], ground[3];    /* uniform sky; ground (below the horizon) for both */
    double to_sun[3];            /* unit vector towards the sun */
    double sun_zenith;           /* θs, radians, at most π/2 */
    double zenith[3];            /* Y_z (kcd/m²), x_z, y_z */
    double perez[3][5];          /* A..E for Y, x, y */
    double scale;
} SkyDome;

/* sky: the uniform sky's radiance (ignored by Preetham); ground: the radiance from below
 * the horizon; turbidity and scale: Preetham's (ignored by the others); to_sun: unit
 * vector towards the sun (−light vector). */
void sky_dome_init(SkyDome *dome, SkyDomeKind kind, const double sky[3], const double ground[3],
                   double turbidity, double scale, const double to_sun[3]);

/* The RGB radiance seen in direction dir (unit; looking at the sky): dir[1] < 0 sees the
 * ground radiance. */
void sky_dome_radiance(const SkyDome *dome, const double dir[3], double rgb[3]);

/* E_sky(n): the irradiance on a surface of unit normal n from the sky above the horizon
 * (directions with y > 0 and n·d > 0; the ground radiance below is not counted: the
 * terrain hides it), ∫ L(d) max(0, n·d) dω, by a midpoint rule of `rings` × 4·rings cells
 * in (cos θ, φ) of the upper hemisphere (rings ≥ 1; 64 is well within 1e-3 of the
 * integral for the Preetham sky). A uniform sky S gives π·S·(1 + n_y)/2. */
void sky_dome_irradiance(const SkyDome *dome, const double n[3], int rings, double rgb[3]);

#endif
