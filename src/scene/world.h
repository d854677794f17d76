/* world.h — the light of one physical world (SPEC §10), what cloudscene computes of it
 * without GL: the sky model of the scene (the one cloudrender uses, sky_model.h), the
 * terrain's radiance per vertex, the sky's texels, and the tone map of a linear frame.
 *
 * Terrain (Lambertian, albedo A, unit normal n, s the unit vector towards the sun):
 *     L = A/π · (E_sun · max(0, n·s) · T_clouds + E_sky(n)),
 * split into the part the clouds' shadows scale (sun) and the part they leave (sky), so
 * that the drawing multiplies the first by the shadow texture and adds the second.
 * E_sky(n) is sky_dome_irradiance, tabulated over the hemisphere of normals (WORLD_TABLE_*
 * steps in zenith angle and azimuth) and interpolated bilinearly.
 *
 * Tone map: a frame of linear radiance becomes 8-bit sRGB through a table of
 * image_tonemap_byte (the one tone map of cloudrender's PNGs) indexed by a float's
 * exponent and its 11 leading mantissa bits: a relative step of 2^-11, so a pixel is its
 * exact tone map to within one code and almost always equal to it.
 */
#ifndef CLOUD_SCENE_WORLD_H
#define CLOUD_SCENE_WORLD_H

#include <stddef.h>
#include <stdint.h>

#include "scene_file.h"
#include "sky_model.h"
#include "terrain.h"

enum {
    WORLD_TABLE_ZENITH = 25,      /* normals' zenith angles 0..90° */
    WORLD_TABLE_AZIMUTH = 96,     /* normals' azimuths */
    WORLD_IRRADIANCE_RINGS = 48,  /* sky_dome_irradiance's quadrature */
    WORLD_TONE_MANTISSA_BITS = 11,
    WORLD_TONE_OCTAVES = 40,      /* exponents covered; below: code 0, above: 255 */
    WORLD_TONE_TABLE = WORLD_TONE_OCTAVES << WORLD_TONE_MANTISSA_BITS
};

/* The scene's sky as the shared model: kind, radiances, turbidity, scale, and the sun
 * from the scene's light vector. The scene's sky must be physical. */
void world_sky(const SceneDesc *desc, SkyDome *sky);

/* Unit vector towards the sun: −light vector, normalised. */
void world_to_sun(const SceneDesc *desc, double to_sun[3]);

/* The terrain's light per triangle, for drawing it flat-shaded: the surface the path tracer
 * of the same world sees is the triangles themselves, each with its own normal n (terrain.h).
 * RGB, sun[3·v] = A/π · E_sun · max(0, n·s) · V (V its share in sunlight, the terrain's own
 * shadows: world_terrain_sunlit) and sky[3·v] = A/π · E_sky(n) + A · L̄ · (1 − n_y)/2,
 * the second term the ground's own light (below a tilted face's horizon lies the ground, on
 * average as bright as the terrain's mean light L̄, every bounce; not in SPEC §10's formula,
 * see docs/internals.md), for 2·size² vertices: the terrain's points twice, point
 * k = j·size + i as vertex k carrying the light of cell (i, j)'s first triangle, and as
 * vertex size² + k the light of the second triangle of the cell whose far corner it is, cell
 * (i − 1, j − 1). So that each triangle has a vertex of its own to carry its light (its
 * provoking vertex, the last one GL_TRIANGLES lists); the vertices no triangle of theirs has
 * (the last row and column of the first copy, the first of the second) are 0. 0, or −1 when
 * out of memory. */
int world_terrain_light(const SceneDesc *desc, const SkyDome *sky, const Terrain *terrain, float *sun,
                        float *sky_part);

/* Where the terrain shades itself: per face f (terrain_face_normals' order), the share of it
 * in sunlight, the mean over WORLD_SUN_SAMPLES points of the triangle of whether the ray
 * towards the sun from there (lifted a hundredth of the spacing along the face's normal,
 * `normals` as terrain_face_normals gives them)
 * leaves the terrain without passing below its surface. The points: the centroids of the
 * triangle cut into 3 × 3, at p0 + u·(p1 − p0) + v·(p2 − p0) with (u, v) of
 * world_sun_sample, p0 p1 p2 the triangle's corners in terrain_face_normals' order. The ray
 * is walked over the grid's cells, each cell's two triangles tested exactly, until it is
 * above the highest point or off the grid. A sun at or below the horizon lights nothing;
 * one straight overhead lights every face. */
enum { WORLD_SUN_SAMPLES = 9 };
extern const float world_sun_sample[WORLD_SUN_SAMPLES][2];
void world_terrain_sunlit(const Terrain *terrain, const float *normals, const double to_sun[3], float *share);

/* E_sky(n) by the table (see above); `table` from world_irradiance_table. */
typedef struct IrradianceTable {
    float rgb[WORLD_TABLE_ZENITH][WORLD_TABLE_AZIMUTH][3];
} IrradianceTable;
void world_irradiance_table(const SkyDome *sky, IrradianceTable *table);
void world_irradiance(const IrradianceTable *table, const float n[3], float rgb[3]);

/* The six faces of a cube map of the sky's radiance, face_size² RGB texels each, in GL's
 * order (+x, −x, +y, −y, +z, −z) and orientation; rgb holds 6·face_size²·3 floats. */
void world_sky_cube(const SkyDome *sky, int face_size, float *rgb);

/* The direction a cube map texel stands for (GL's face orientation), unit length. */
void world_cube_direction(int face, double s, double t, double dir[3]);

/* Its inverse on one face: where direction dir (any length, in that face's half-space
 * along its axis) falls in face `face`'s texture, s and t in [0, 1] on the face. */
void world_cube_coords(int face, const double dir[3], double *s, double *t);

/* The tone map's table for `exposure_ev` (WORLD_TONE_TABLE codes), and its use on a
 * bottom-up frame of RGBA floats into RGBA bytes (alpha 255). */
typedef struct ToneTable {
    int low_exponent;  /* the biased exponent of the table's first octave */
    unsigned char code[WORLD_TONE_TABLE];
    /* The code of every half-float value (IEEE binary16 bits): the frame is a half-float
     * buffer, so this is the exact tone map of what it holds, one load per channel. */
    unsigned char half_code[1 << 16];
    float half_value[1 << 16]; /* and every half-float value as a float */
} ToneTable;
void world_tone_table(double exposure_ev, ToneTable *table);
void world_tonemap(const ToneTable *table, const float *rgba, size_t pixels, unsigned char *out);
unsigned char world_tone_lookup(const ToneTable *table, float radiance);

/* The same for a frame of RGBA half floats; from WORLD_TONE_THREAD_PIXELS pixels on, in
 * two threads (the caller's and one made for the call). */
enum { WORLD_TONE_THREAD_PIXELS = 1 << 16 };
void world_tonemap_half(const ToneTable *table, const uint16_t *rgba, size_t pixels, unsigned char *out);

/* The clouds drawn apart, in a layer of layer_width × layer_height RGBA floats (radiance
 * premultiplied, alpha 1 − their transmittance, both summed by the "over" blend from a
 * clear of zero), composited over the half-float frame of width × height and tone-mapped
 * into RGBA bytes: each pixel L_clouds + (1 − alpha)·L_frame, the layer read bilinearly
 * at the pixel's centre (clamped at its edges). A pixel whose four texels have alpha 0
 * gets the frame's own code, as world_tonemap_half gives it. Two threads as there. */
void world_composite_tonemap(const ToneTable *table, const uint16_t *frame, int width, int height,
                             const float *layer, int layer_width, int layer_height, unsigned char *out);

/* A binary16 value as a float (exact). */
float world_half_to_float(uint16_t half);

#endif
