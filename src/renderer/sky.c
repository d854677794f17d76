/* sky.c — the render parameters' sky over the shared model (see sky.h, sky_model.h). */
#include "sky.h"

_Static_assert((int)SKY_NONE == (int)SKY_DOME_NONE && (int)SKY_UNIFORM == (int)SKY_DOME_UNIFORM &&
                   (int)SKY_PREETHAM == (int)SKY_DOME_PREETHAM,
               "SkyKind and SkyDomeKind name the same skies");

void sky_model_init(SkyModel *s, const RenderParams *p, vec3s to_sun)
{
    double sun[3] = {to_sun.raw[0], to_sun.raw[1], to_sun.raw[2]};
    sky_dome_init(s, (SkyDomeKind)p->sky, p->sky_radiance, p->ground_radiance, p->sky_turbidity, p->sky_scale, sun);
}

void sky_radiance(const SkyModel *s, vec3s dir, double rgb[3])
{
    double d[3] = {dir.raw[0], dir.raw[1], dir.raw[2]};
    sky_dome_radiance(s, d, rgb);
}
