/* scene.h — the fly-through: its state, its motion and its drawing (SPEC §8, thesis 5.1.5).
 *
 * One Scene holds the scene file, the terrain, each cloud's view set (pictures as GL
 * textures, its place) and the viewer. Drawing goes through a GLApi table, so the same
 * code draws into a GLFW window and into an OSMesa buffer; nothing here creates a context.
 *
 * Drawing, OpenGL 1.x fixed function (multitexture of 1.3):
 *  - the sky: a vertical gradient (the scene's horizon to zenith colour) as a texture on
 *    the inside of a box around the viewer;
 *  - the terrain: Gouraud shaded, lit by the scene's sun, with the combined shadow texture
 *    of all clouds modulated onto it (texture coordinates generated from x and z);
 *  - each cloud, back to front, as one quad at its place facing the viewer in azimuth and
 *    elevation, sized by the pictures' world size. It shows an exact weighted average of
 *    the pictures (premultiplied, through texture combiners): the two views whose
 *    azimuths bracket the viewer's, weighted linearly by the azimuth differences, and the
 *    view from below (or above), weighted by how far the viewer's elevation has moved
 *    from the views' towards −90° (or +90°). Every weight is continuous in the viewer's
 *    position, so turning around a cloud never shows a jump; right under it the view from
 *    below has all the weight. Pictures larger than the GL texture limit are tiled.
 *  - shadows: S = 1 − Σ(1 − T) of every cloud's shadow picture (T its transmittance), each
 *    projected along the light vector from the terrain point onto the cloud's shadow plane,
 *    in one ground texture that modulates the terrain by 0.4 + 0.6·S: a shadow takes the
 *    sun's light, the sky's (40 % of the ground's light here) stays.
 *
 * One world (SPEC §10; the scene's `sky preetham` or `sky uniform`): every pixel is the
 * tone-mapped radiance of the world, drawn in linear light into a float framebuffer object
 * and tone-mapped once at the end (world.h):
 *  - the sky: a cube map of the sky model's radiance (sky_model.h, as cloudrender's),
 *    each face a 2D texture on its face of a box round the eye, looked up per pixel by
 *    the direction (the cube map's coordinates of the corners' directions from the eye,
 *    linear on a face); below the horizon the `below` radiance;
 *  - the terrain: Lambertian, A/π·(E_sun·max(0,n·s)·T + E_sky(n)) per vertex, the sun's
 *    part as the primary colour modulated by the shadow texture T (the clouds'
 *    transmittances multiplied), the sky's as the secondary colour added after it;
 *  - the clouds: the view sets' linear pictures (EXR, premultiplied) as float textures,
 *    blended L_cloud + T·L_behind;
 *  - the tone map: the frame read back as half floats, mapped by image_tonemap_byte's
 *    table, drawn into the window's framebuffer; headless (frame_in_memory), kept in
 *    memory for scene_frame_pixels instead, the same bytes without the draw.
 *
 * Keys: ↑/↓ move along/against the view direction (the eye keeps its height above the
 * ground), ←/→ turn, Page Up/Down look up/down, Home/End rotate the viewer about the
 * terrain's centre, F1/F2 move all clouds along −x/+x and F3/F4 along −z/+z (their shadows
 * with them). Motion is per second of simulated time, so independent of the frame rate.
 */
#ifndef CLOUD_SCENE_H
#define CLOUD_SCENE_H

#include <stddef.h>

#include "diag.h"
#include "gl_api.h"
#include "scene_file.h"
#include "terrain.h"
#include "viewset_manifest.h"

typedef enum SceneKey {
    KEY_FORWARD = 0,
    KEY_BACKWARD,
    KEY_TURN_LEFT,
    KEY_TURN_RIGHT,
    KEY_LOOK_UP,
    KEY_LOOK_DOWN,
    KEY_ORBIT_LEFT,   /* Home */
    KEY_ORBIT_RIGHT,  /* End */
    KEY_CLOUDS_WEST,  /* F1: −x */
    KEY_CLOUDS_EAST,  /* F2: +x */
    KEY_CLOUDS_SOUTH, /* F3: −z */
    KEY_CLOUDS_NORTH, /* F4: +z */
    KEY_COUNT
} SceneKey;

/* Speeds, per second. */
#define SCENE_MOVE_PER_S 120.0   /* world units */
#define SCENE_TURN_DEG_PER_S 60.0
#define SCENE_PITCH_DEG_PER_S 45.0
#define SCENE_ORBIT_DEG_PER_S 30.0
#define SCENE_CLOUD_MOVE_PER_S 60.0

typedef struct Viewer {
    double x, z;           /* on the terrain */
    double eye_height;     /* above the ground */
    double heading_deg;    /* 0 along +z, positive towards +x */
    double pitch_deg;
} Viewer;

typedef struct SceneCloudState SceneCloudState;
typedef struct SceneWorld SceneWorld;

typedef struct Scene {
    SceneDesc desc;
    Terrain terrain;
    SceneCloudState *clouds;
    size_t cloud_count;
    Viewer viewer;
    double cloud_offset[2];   /* F1–F4 motion of all clouds, x and z */
    int max_texture;          /* tile size limit; 0: the GL limit */
    /* GL objects, made by scene_gl_init */
    const GLApi *gl;
    unsigned sky_texture, shadow_texture;
    int shadow_size;
    float *shadow;            /* the combined shadow on the ground, shadow_size² values */
    int shadow_dirty;
    unsigned *terrain_index;  /* triangle list, block after block (TerrainBlock) */
    struct TerrainBlock *terrain_blocks; /* square pieces of the terrain, culled per frame */
    struct BlockOrder *terrain_block_order; /* this frame's visible blocks */
    size_t terrain_block_count;
    float *terrain_fog;       /* per terrain point, the optical depth of the fog this frame */
    SceneWorld *world;        /* one world (a physical sky, SPEC §10); NULL: the thesis look */
    int frame_in_memory;      /* one world: keep the tone-mapped frame for scene_frame_pixels
                                 rather than draw it into the default framebuffer, where
                                 nobody would see it (headless); the bytes are the same */
    int cloud_layer;          /* one world: where the clouds are drawn (SceneCloudLayer) */
    char *warnings;           /* what scene_load found doubtful, one message a line; owned or NULL */
} Scene;

/* One world draws its clouds either into the frame itself (full, the default) or into a
 * layer of half its width and height (half), composited over the frame's sky and terrain
 * before the tone map (world_composite_tonemap): a quarter of the clouds' fragments, for
 * the price of copying the depth into the layer and of the composite (docs/internals.md:
 * it pays where clouds fill the screen). */
typedef enum SceneCloudLayer { SCENE_LAYER_FULL, SCENE_LAYER_HALF } SceneCloudLayer;

/* Reads the scene file, its terrain and every cloud's manifest and pictures. */
CloudStatus scene_load(Scene *scene, const char *path, Diagnostic *d);
void scene_free(Scene *scene);

/* Makes the GL textures; call with the context current. max_texture 0: the GL limit. */
CloudStatus scene_gl_init(Scene *scene, const GLApi *gl, int max_texture, Diagnostic *d);

/* Advances the viewer and the clouds by dt seconds with the given keys held. */
void scene_update(Scene *scene, const int held[KEY_COUNT], double dt);

/* Draws one frame of width × height pixels. */
void scene_draw(Scene *scene, int width, int height);

/* The last frame scene_draw tone-mapped and kept (one world with frame_in_memory):
 * width × height RGBA bytes, rows bottom-up as GL reads them, alpha 255; NULL when the
 * frame is in the default framebuffer instead (read it with glReadPixels). */
const unsigned char *scene_frame_pixels(const Scene *scene, int *width, int *height);

/* The eye's world position (on the ground + eye height). */
void scene_eye(const Scene *scene, float eye[3]);

/* A cloud's current world position (its scene position + the F1–F4 offset). */
void scene_cloud_position(const Scene *scene, size_t cloud, double out[3]);


/* The weights a cloud's pictures get for the current viewer (exposed for tests):
 * views k0, k1 with weights w0, w1 (w0 + w1 = 1 − vertical), and the vertical picture
 * (below when *vertical_is_below) with weight `vertical`. */
void scene_cloud_weights(const Scene *scene, size_t cloud, int *k0, int *k1, double *w0, double *w1,
                         double *vertical, int *vertical_is_below);

/* An octahedral view's coarse depth picture (side × side cells, row after row) with its
 * empty cells filled from the covered ones (known[cell] nonzero): an empty cell has no
 * depth, yet the billboard's vertices there carry the texture coordinates of the
 * silhouette's texels beside it, and with the plane through the cloud's centre (0) the
 * silhouette's parallax was pulled towards that plane and its edge came out doubled from
 * close (bench/impostor_fidelity.sh's worst viewpoint on the mediocris 0.116 → 0.097).
 * Pass after pass, each empty cell next to (of its 8 neighbours) cells known before the
 * pass takes their mean, until none is empty; with no known cell nothing changes. known
 * ends nonzero everywhere then. */
void scene_depth_fill_empty(float *depth, unsigned char *known, int side);

/* The light correction of an octahedral set's billboard in one world (scene.c,
 * light_correction): a pixel's light comes from the four views around the direction of
 * the cloud's centre, but the radiance along the eye's ray is that along the same line,
 * which the views whose cameras lie nearest the line see. scene_line_on_sphere gives in
 * dir the unit direction from centre to where the line from point (inside the sphere of
 * the cameras, radius radius about centre) towards eye meets that sphere, beyond the
 * eye where the eye is inside it; 0 when there is no such point (point outside, or on
 * the eye). For an eye on the sphere that is the eye's direction, for a far eye the
 * direction of the parallel line through point. */
int scene_line_on_sphere(const double centre[3], double radius, const double point[3], const double eye[3],
                         double dir[3]);

/* A vertex's factor, per channel: the line's views' light over the central views', both
 * at the depth cells' resolution and above a floor, held within [1/2, 2]. The floor:
 * at the silhouette the views' edges do not meet exactly, and the factor of two faint
 * lights would be their misregistration (0.1, a third of a sunlit side's radiance:
 * 0.02 made the valley's congestus from beside worse, 0.3 undid most of the gain from
 * below). */
#define SCENE_LIGHT_FLOOR 0.1
double scene_light_factor(double line, double central);

/* For an octahedral set: the four views blended for the current viewer and their
 * weights (bilinear in the octahedral map; they sum to 1). */
void scene_cloud_octahedral_weights(const Scene *scene, size_t cloud, int k[4], double w[4]);

#endif
