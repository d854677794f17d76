/* viewset_manifest.h — the manifest of a view set (SPEC §7; grammars/viewset.ebnf).
 *
 * A view set is what the fly-through needs of one cloud: pictures from several azimuths
 * around it, one from straight below (and perhaps one from above), and its shadow on the
 * ground, all made by one `cloudrender --views` call. The manifest names each picture
 * (relative to the manifest's folder) with the angles it was taken at and its world size
 * at the cloud's centre, and the shadow picture with its footprint on the ground.
 *
 * Angles: the azimuth is measured about the vertical (y) axis from +z towards +x, of the
 * direction from the cloud's centre to the observer; the elevation is that direction's
 * angle above the ground plane. Degrees. World units are voxel edges.
 */
#ifndef CLOUD_VIEWSET_MANIFEST_H
#define CLOUD_VIEWSET_MANIFEST_H

#include <stdbool.h>
#include <stddef.h>
#include <stdio.h>

#include "diag.h"

typedef struct ViewPicture {
    char *file;            /* as written; owned */
    char *path;            /* relative to the manifest's folder; owned */
    double azimuth_deg;    /* [0, 360) */
    double elevation_deg;  /* [−90, 90] */
    double distance;       /* observer to cloud centre, > 0 */
    double width, height;  /* world size of the picture at the cloud's centre, > 0 */
    double offset[2];      /* where the cloud's centre lies in the picture, from its centre,
                              along its right and up, in world units at the cloud's depth
                              (0, 0 when the camera aims at the centre) */
    char *depth_file;      /* the picture's depth (an EXR: per pixel, how far in front of (−) or
                              behind (+) the plane through the cloud's centre its light was
                              scattered, world units along the view); NULL: none; owned */
    char *depth_path;      /* relative to the manifest's folder; owned */
} ViewPicture;

/* How the views are laid out over the directions a viewer can come from. */
typedef enum ViewSetLayout {
    VIEWSET_LAYOUT_RING = 0,  /* one ring at the observer's elevation, plus below (and above) */
    VIEWSET_LAYOUT_OCTAHEDRAL /* n × n views over the whole sphere by the octahedral map */
} ViewSetLayout;

/* The light a set was baked under (SPEC §10: cloudscene warns when a scene's differs). */
typedef enum ViewSetSky {
    VIEWSET_SKY_NONE = 0,     /* sunlight only */
    VIEWSET_SKY_UNIFORM,
    VIEWSET_SKY_PREETHAM
} ViewSetSky;

typedef struct ViewSetManifest {
    char *cloud_file;          /* the density file the set was made from, as written; owned */
    double position[3];        /* world position of the grid's centre */
    int grid_size[3];          /* voxels */
    double light_vector[3];    /* direction sunlight travels; never zero, points down */
    int has_light;             /* the manifest records the sun colour and sky (older ones do not) */
    double sun_colour[3];      /* RGB factors of the sun's irradiance */
    ViewSetSky sky;
    double sky_radiance[3];    /* uniform */
    double sky_turbidity, sky_scale; /* preetham */
    double sky_below[3];       /* radiance from below the horizon */
    ViewSetLayout layout;      /* a manifest without `layout` (older): the ring */
    int grid;                  /* octahedral: views per side n; view j·n + i is cell (i, j) */
    double axis[3];            /* octahedral: the world direction of the map's +y, unit
                                  ((0, 1, 0), straight up, when the manifest names none) */
    ViewPicture *views;        /* owned; at least one: the ring in azimuth order, or the
                                  octahedral grid row by row */
    size_t view_count;
    ViewPicture below;         /* the ring's; none in an octahedral set */
    int has_above;
    ViewPicture above;
    char *shadow_file, *shadow_path;  /* owned */
    double ground;                    /* height of the ground plane */
    double shadow_x[2], shadow_z[2];  /* the shadow picture covers [x0,x1]×[z0,z1] on the ground;
                                         its first row is at z1, its first column at x0 */
    char *inside_file, *inside_path;  /* the light inside the cloud (an EXR; see below); NULL:
                                         none; owned */
    int inside_cells[3];              /* its cells along x, y, z, over the grid's box */
} ViewSetManifest;

/* The inside field (grammars/viewset.ebnf, Inside): what the eye sees from within the
 * cloud, on cells[0] × cells[1] × cells[2] equal cells over the grid's box (the cloud's
 * position ± size/2). Picture width cells[0], height cells[1]·cells[2]; cell (i, j, k) is
 * pixel (i, k·cells[1] + j), j counted up from the box's bottom. Per cell, RGB: the mean
 * source radiance of the cloud there, albedo · (1/4π)∫L dω (sunlight's first scattering
 * from the sun's transmittance and the light of every further order, the sun's colour
 * and the sky applied), weighted by extinction; A: the mean extinction σ, per world unit.
 * Fog of that extinction and that radiance is what the eye sees around it. */
enum { VIEWSET_INSIDE_MAX_CELLS = 64 };

enum {
    VIEWSET_MAX_RING = 360,     /* views of a ring */
    VIEWSET_MAX_GRID = 32,      /* views per side of an octahedral set */
    VIEWSET_MAX_VIEWS = VIEWSET_MAX_GRID * VIEWSET_MAX_GRID,
    VIEWSET_MAX_FILE_BYTES = 1 << 20
};

/* The octahedral map (full sphere, +y at the square's centre, −y at its corners): the unit
 * direction of point (s, t) ∈ [0,1]², and back. View (i, j) of an n × n set looks from
 * the direction of its cell's centre ((i + ½)/n, (j + ½)/n). */
void viewset_octahedral_direction(double s, double t, double out[3]);
void viewset_octahedral_point(const double direction[3], double *s, double *t);

/* The map turned so that its +y lies along a set's axis. Its cells are 3.4 times smaller
 * in solid angle at the octahedron's six corners than at its faces' centres (in a 16² set
 * about 9° across against 16°), so a set baked with its axis towards the sun has its views
 * closest where a cloud's look changes fastest with the direction: around the sun's
 * forward peak, and on its sunlit side. Rows: the map's x, y, z in world coordinates,
 * right-handed; y = the unit axis, x = y × ẑ normalised (x̂ when the axis is within 0.1°
 * of ẑ), z = x × y: the axis (0, 1, 0) gives the unturned map. */
typedef struct OctahedralFrame {
    double x[3], y[3], z[3];
} OctahedralFrame;

/* false when the axis is zero or not finite */
bool viewset_octahedral_frame(const double axis[3], OctahedralFrame *out);
void viewset_octahedral_direction_in(const OctahedralFrame *frame, double s, double t, double out[3]);
void viewset_octahedral_point_in(const OctahedralFrame *frame, const double direction[3], double *s, double *t);

CloudStatus viewset_manifest_parse(const char *path, const char *text, size_t length,
                                   ViewSetManifest *out, Diagnostic *d);
CloudStatus viewset_manifest_load(const char *path, ViewSetManifest *out, Diagnostic *d);
void viewset_manifest_free(ViewSetManifest *m);

/* Writes the manifest text (names quoted); fails only when the stream does. */
CloudStatus viewset_manifest_write(const ViewSetManifest *m, FILE *stream, const char *shown_path,
                                   Diagnostic *d);

#endif
