/* sky.h — the light of the sky dome for the renderer's methods (SPEC §6, "beyond the
 * thesis"): a thin adapter over the one sky model both programs share,
 * src/core/sky_model.h (uniform, and Preetham, Shirley & Smits 1999; see there), built
 * from the render parameters.
 */
#ifndef CLOUD_SKY_H
#define CLOUD_SKY_H

#include <cglm/struct.h>

#include "render_params.h"
#include "sky_model.h"

/* The model itself: kind (a SkyKind), ground, … as sky_model.h describes them. */
typedef SkyDome SkyModel;

/* to_sun: unit vector towards the sun (−light vector). */
void sky_model_init(SkyModel *sky, const RenderParams *params, vec3s to_sun);

/* The sky's RGB radiance seen in direction `dir` (unit; looking at the sky). */
void sky_radiance(const SkyModel *sky, vec3s dir, double rgb[3]);

/* The picture over the sky it was lit by, as an eye would see them together (SPEC §10's
 * composite, L_cloud + T·L_behind): each pixel's radiance gains (1 − α)·L_sky in the
 * direction of its centre's ray — `below` under the horizon — and α becomes 1. The image
 * is `params`' camera's picture. CLOUD_ERR_VALUE (nothing changed) when params give no
 * sky, or the image is not the camera's size. */
struct Image;
CloudStatus sky_composite_picture(const RenderParams *params, struct Image *image, Diagnostic *d);

#endif
