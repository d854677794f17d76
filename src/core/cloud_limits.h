/* cloud_limits.h — the resource policy: every cap a user can meet, in one place.
 *
 * Inputs are checked against these before anything large is allocated, and the
 * programs print them in --help and their man pages. A value beyond a cap is a
 * CLOUD_ERR_LIMIT with the file and position (or the option) that asked for it.
 */
#ifndef CLOUD_LIMITS_H
#define CLOUD_LIMITS_H

/* Pictures read or written: per side, and in all (64 Mpx: 256 MB as 8-bit RGBA,
 * 1 GB as float RGBA). The renderer's resolution obeys the same caps. */
#define CLOUD_IMAGE_MAX_SIDE 16384
#define CLOUD_IMAGE_MAX_PIXELS 67108864L

/* All pictures of one fly-through together, as 8-bit RGBA texels (2 GiB). */
#define CLOUD_SCENE_MAX_TEXEL_BYTES 2147483648.0

/* World coordinates (positions) and lengths, in world units: |v| <= 1e9, and a length
 * that must be positive is at least 1e-9. Geometry is computed in float, whose squares
 * overflow near 1.8e19: the margin keeps every product finite. */
#define CLOUD_WORLD_MAX 1e9
#define CLOUD_LENGTH_MIN 1e-9

#endif
