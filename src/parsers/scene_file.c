/* scene_file.c — recursive-descent parser of the fly-through's scene file (`.scene`,
 * SPEC §8).
 *
 * One function per production of grammars/scene.ebnf, each opening with it. The terrain
 * and the sun come first, then the options in any order (each at most once), then the
 * clouds. Values are checked where they are read, so the first error in the file is the
 * one reported, at the offending token. Manifest names are taken relative to the scene
 * file's folder. No globals, no printing.
 */
#include "scene_file.h"

#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "cloud_limits.h"
#include "lexer.h"
#include "text_file.h"

enum {
    OPTION_WINDOW = 0,
    OPTION_OBSERVER,
    OPTION_SKY,
    OPTION_SUN_COLOUR,
    OPTION_GROUND,
    OPTION_EXPOSURE,
    OPTION_COUNT,
    TERRAIN_MIN_SIZE = 2,
    TERRAIN_MAX_SIZE = 1025,
    WINDOW_MIN = 16,
    WINDOW_MAX = 16384
};

#define PITCH_MAX 89.0

#define EXPOSURE_MAX 64.0

/* Each option's first word ("sun" after the light vector is `sun colour`). */
static const char *const option_keyword[OPTION_COUNT] = {"window", "observer", "sky", "sun", "ground",
                                                         "exposure"};
static const char *const option_name[OPTION_COUNT] = {"window", "observer", "sky", "sun colour",
                                                      "ground albedo", "exposure"};

typedef struct Parser {
    Lexer lx;
    SceneDesc scene;
    size_t capacity;             /* of scene.clouds */
    char *folder;                /* the scene file's folder; owned */
    int option_line[OPTION_COUNT]; /* where each option was given; 0 = not yet */
    size_t option_offset[OPTION_COUNT];
} Parser;

/* An integer in lo..hi for `what`: anything but a number is a syntax error; a number
 * written with a fraction or an exponent, or out of range, is a value error. */
static CloudStatus integer_in(Parser *p, const char *what, double lo, double hi, double *out)
{
    Token tok;
    char rule[64];
    CloudStatus status = lexer_peek(&p->lx, &tok);
    if (status != CLOUD_OK)
        return status;
    if (tok.kind != TOKEN_NUMBER)
        return lexer_error_found(&p->lx, &tok, "expected an integer for the %s", what);
    lexer_consume(&p->lx);
    if (!tok.is_integer || !(tok.number >= lo && tok.number <= hi)) {
        snprintf(rule, sizeof rule, "an integer between %.0f and %.0f", lo, hi);
        return lexer_bad_value(&p->lx, &tok, what, rule);
    }
    *out = tok.number;
    return CLOUD_OK;
}

/* A number for `what`, with v > lo (open) or v >= lo (closed) and likewise for hi. */
typedef enum Bound { BOUND_NONE, BOUND_OPEN, BOUND_CLOSED } Bound;

static CloudStatus number_in(Parser *p, const char *what, Bound lo_kind, double lo, Bound hi_kind,
                             double hi, const char *rule, double *out)
{
    Token tok;
    char expected[64];
    snprintf(expected, sizeof expected, "the %s", what);
    CloudStatus status = lexer_expect_number(&p->lx, expected, &tok);
    if (status != CLOUD_OK)
        return status;
    double v = tok.number;
    int ok = (lo_kind == BOUND_NONE || (lo_kind == BOUND_OPEN ? v > lo : v >= lo)) &&
             (hi_kind == BOUND_NONE || (hi_kind == BOUND_OPEN ? v < hi : v <= hi));
    if (!ok)
        return lexer_bad_value(&p->lx, &tok, what, rule);
    *out = v;
    return CLOUD_OK;
}

/* A colour: a triple whose components are all in [0, 1]. */
static CloudStatus colour(Parser *p, const char *context, const char *what, double out[3])
{
    Triple t;
    CloudStatus status = lexer_expect_triple(&p->lx, context, &t);
    if (status != CLOUD_OK)
        return status;
    for (int a = 0; a < 3; a++)
        if (!(t.v[a] >= 0.0 && t.v[a] <= 1.0))
            return lexer_bad_value(&p->lx, &t.part[a], what, "between 0 and 1");
    memcpy(out, t.v, sizeof t.v);
    return CLOUD_OK;
}

/* Terrain = "terrain" "size" integer "spacing" number ["height" number] ["seed" integer] . */
static CloudStatus terrain(Parser *p)
{
    SceneDesc *s = &p->scene;
    double v = 0;
    int matched = 0;
    CloudStatus status = lexer_expect_keyword(&p->lx, "terrain", "after 'scene'", NULL);
    if (status == CLOUD_OK)
        status = lexer_expect_keyword(&p->lx, "size", "after 'terrain'", NULL);
    if (status == CLOUD_OK)
        status = integer_in(p, "terrain size", TERRAIN_MIN_SIZE, TERRAIN_MAX_SIZE, &v);
    if (status != CLOUD_OK)
        return status;
    s->terrain_size = (int)v;
    status = lexer_expect_keyword(&p->lx, "spacing", "after the terrain size", NULL);
    Token spacing;
    if (status == CLOUD_OK)
        status = lexer_peek(&p->lx, &spacing);
    if (status == CLOUD_OK)
        status = number_in(p, "terrain spacing", BOUND_CLOSED, CLOUD_LENGTH_MIN, BOUND_CLOSED,
                           CLOUD_WORLD_MAX, "between 1e-9 and 1e9", &s->terrain_spacing);
    if (status == CLOUD_OK && (s->terrain_size - 1) * s->terrain_spacing > CLOUD_WORLD_MAX)
        return lexer_error_at(&p->lx, CLOUD_ERR_VALUE, spacing.offset,
                              "the terrain would span %g world units, more than the limit of %g",
                              (s->terrain_size - 1) * s->terrain_spacing, CLOUD_WORLD_MAX);
    if (status == CLOUD_OK)
        status = lexer_accept_word(&p->lx, "height", &matched);
    if (status == CLOUD_OK && matched)
        status = number_in(p, "terrain height", BOUND_CLOSED, 0, BOUND_CLOSED, CLOUD_WORLD_MAX,
                           "between 0 and 1e9", &s->height_scale);
    if (status == CLOUD_OK)
        status = lexer_accept_word(&p->lx, "seed", &matched);
    if (status == CLOUD_OK && matched) {
        status = integer_in(p, "terrain seed", 0, 4294967295.0, &v);
        if (status == CLOUD_OK)
            s->terrain_seed = (unsigned)v;
    }
    return status;
}

/* Sun = "sun" Triple .   (the light vector: the direction sunlight travels, y < 0) */
static CloudStatus sun(Parser *p)
{
    Triple t;
    CloudStatus status = lexer_expect_keyword(&p->lx, "sun", "after the terrain", NULL);
    if (status == CLOUD_OK)
        status = lexer_expect_triple(&p->lx, "after 'sun'", &t);
    if (status != CLOUD_OK)
        return status;
    if (!(t.v[1] < 0.0))
        return lexer_error_at(&p->lx, CLOUD_ERR_VALUE, t.part[1].offset,
                              "the sun must shine downwards: its y must be negative");
    memcpy(p->scene.light_vector, t.v, sizeof t.v);
    return CLOUD_OK;
}

/* Window = "window" integer "x" integer .   ("1280x720" and "1280 x 720" both read) */
static CloudStatus window(Parser *p)
{
    Token x;
    double width = 0, height = 0;
    CloudStatus status = integer_in(p, "window width", WINDOW_MIN, WINDOW_MAX, &width);
    if (status == CLOUD_OK)
        status = lexer_peek(&p->lx, &x);
    if (status != CLOUD_OK)
        return status;
    if (!token_is_word(&p->lx, &x, "x"))
        return lexer_error_found(&p->lx, &x, "expected 'x' between the window's width and height");
    lexer_consume(&p->lx);
    status = integer_in(p, "window height", WINDOW_MIN, WINDOW_MAX, &height);
    if (status != CLOUD_OK)
        return status;
    if (width * height > (double)CLOUD_IMAGE_MAX_PIXELS)
        return lexer_error_at(&p->lx, CLOUD_ERR_LIMIT, x.offset,
                              "a window of %.0f x %.0f pixels is more than the limit of %ld", width, height,
                              CLOUD_IMAGE_MAX_PIXELS);
    p->scene.window_width = (int)width;
    p->scene.window_height = (int)height;
    return CLOUD_OK;
}

/* Observer = "observer" Triple ["heading" number] ["pitch" number] .
 * (x and z on the terrain, y the eye height above it, >= 0; pitch in [-89, 89]) */
static CloudStatus observer(Parser *p)
{
    SceneDesc *s = &p->scene;
    Triple t;
    int matched = 0;
    CloudStatus status = lexer_expect_triple(&p->lx, "after 'observer'", &t);
    if (status == CLOUD_OK)
        status = lexer_check_world_triple(&p->lx, &t, "the observer");
    if (status != CLOUD_OK)
        return status;
    if (!(t.v[1] >= 0.0))
        return lexer_bad_value(&p->lx, &t.part[1], "the observer's eye height", "0 or more");
    memcpy(s->observer, t.v, sizeof t.v);
    status = lexer_accept_word(&p->lx, "heading", &matched);
    if (status == CLOUD_OK && matched)
        status = number_in(p, "heading", BOUND_CLOSED, -CLOUD_WORLD_MAX, BOUND_CLOSED, CLOUD_WORLD_MAX,
                           "between -1e9 and 1e9 degrees", &s->heading_deg);
    if (status == CLOUD_OK)
        status = lexer_accept_word(&p->lx, "pitch", &matched);
    if (status == CLOUD_OK && matched)
        status = number_in(p, "pitch", BOUND_CLOSED, -PITCH_MAX, BOUND_CLOSED, PITCH_MAX,
                           "between -89 and 89", &s->pitch_deg);
    return status;
}

/* Sky = "sky" ( "horizon" Triple "zenith" Triple
 *             | "preetham" "turbidity" number ["scale" number] ["below" Triple]
 *             | "uniform" Triple ["below" Triple] ) .
 * The gradient's colours have components in [0, 1]; the physical skies' radiances (per
 * steradian, in units of the sun's irradiance) 0 or more. */
static CloudStatus sky(Parser *p)
{
    SceneDesc *s = &p->scene;
    int matched = 0;
    CloudStatus status = lexer_accept_word(&p->lx, "preetham", &matched);
    if (status == CLOUD_OK && matched) {
        s->sky_kind = SCENE_SKY_PREETHAM;
        status = lexer_expect_keyword(&p->lx, "turbidity", "after 'sky preetham'", NULL);
        if (status == CLOUD_OK)
            status = number_in(p, "turbidity", BOUND_CLOSED, 1.7, BOUND_CLOSED, 10.0, "between 1.7 and 10",
                               &s->sky_turbidity);
        if (status == CLOUD_OK)
            status = lexer_accept_word(&p->lx, "scale", &matched);
        if (status == CLOUD_OK && matched)
            status = number_in(p, "sky scale", BOUND_CLOSED, 0.0, BOUND_CLOSED, CLOUD_WORLD_MAX,
                               "between 0 and 1e9", &s->sky_scale);
    } else if (status == CLOUD_OK && (status = lexer_accept_word(&p->lx, "uniform", &matched)) == CLOUD_OK &&
               matched) {
        s->sky_kind = SCENE_SKY_UNIFORM;
        status = lexer_expect_radiance(&p->lx, "after 'sky uniform'", "the sky radiance", s->sky_radiance);
    } else if (status == CLOUD_OK) {
        Token tok;
        status = lexer_peek(&p->lx, &tok);
        if (status != CLOUD_OK)
            return status;
        if (!token_is_word(&p->lx, &tok, "horizon"))
            return lexer_error_found(&p->lx, &tok, "expected 'horizon', 'preetham' or 'uniform' after 'sky'");
        lexer_consume(&p->lx);
        status = colour(p, "after 'horizon'", "the horizon colour's components", s->sky_horizon);
        if (status == CLOUD_OK)
            status = lexer_expect_keyword(&p->lx, "zenith", "after the horizon colour", NULL);
        if (status == CLOUD_OK)
            status = colour(p, "after 'zenith'", "the zenith colour's components", s->sky_zenith);
        return status;
    }
    if (status == CLOUD_OK)
        status = lexer_accept_word(&p->lx, "below", &matched);
    if (status == CLOUD_OK && matched)
        status = lexer_expect_radiance(&p->lx, "after 'below'", "the radiance from below", s->sky_below);
    return status;
}

/* SunColour = "sun" "colour" Triple .   (RGB factors of the sun's irradiance, 0 or more) */
static CloudStatus sun_colour(Parser *p)
{
    CloudStatus status = lexer_expect_keyword(&p->lx, "colour", "after 'sun' (the light vector is given)", NULL);
    if (status == CLOUD_OK)
        status = lexer_expect_radiance(&p->lx, "after 'sun colour'", "the sun colour", p->scene.sun_colour);
    return status;
}

/* Ground = "ground" "albedo" Triple .   (Lambertian reflectance, components in [0, 1]) */
static CloudStatus ground(Parser *p)
{
    CloudStatus status = lexer_expect_keyword(&p->lx, "albedo", "after 'ground'", NULL);
    if (status == CLOUD_OK)
        status = colour(p, "after 'ground albedo'", "the ground albedo's components", p->scene.ground_albedo);
    return status;
}

/* Exposure = "exposure" number .   (stops, -64..64) */
static CloudStatus exposure(Parser *p)
{
    return number_in(p, "exposure", BOUND_CLOSED, -EXPOSURE_MAX, BOUND_CLOSED, EXPOSURE_MAX, "between -64 and 64",
                     &p->scene.exposure_ev);
}

/* Option = Window | Observer | Sky | SunColour | Ground | Exposure .
 * (each at most once, in any order)
 * `first` is the option's keyword, already peeked; `which` its OPTION_* index. */
static CloudStatus option(Parser *p, const Token *first, int which)
{
    lexer_consume(&p->lx);
    if (p->option_line[which])
        return lexer_error_at(&p->lx, CLOUD_ERR_SYNTAX, first->offset,
                              "'%s' given twice (first at line %d)", option_name[which],
                              p->option_line[which]);
    p->option_line[which] = first->line;
    p->option_offset[which] = first->offset;
    switch (which) {
    case OPTION_WINDOW: return window(p);
    case OPTION_OBSERVER: return observer(p);
    case OPTION_SKY: return sky(p);
    case OPTION_SUN_COLOUR: return sun_colour(p);
    case OPTION_GROUND: return ground(p);
    default: return exposure(p);
    }
}

/* Cloud = "cloud" name "position" Triple .   (name: a view-set manifest)
 * `first` is the `cloud` keyword, already peeked. */
static CloudStatus cloud(Parser *p, const Token *first)
{
    SceneDesc *s = &p->scene;
    if (s->cloud_count >= (size_t)SCENE_MAX_CLOUDS)
        return lexer_error_at(&p->lx, CLOUD_ERR_LIMIT, first->offset,
                              "more than %d clouds in one scene", SCENE_MAX_CLOUDS);
    lexer_consume(&p->lx);

    Token tok;
    CloudStatus status = lexer_peek_name(&p->lx, &tok);
    if (status != CLOUD_OK)
        return status;
    if (tok.kind != TOKEN_STRING && tok.kind != TOKEN_NAME)
        return lexer_error_found(&p->lx, &tok, "expected the manifest name after 'cloud'");
    lexer_consume(&p->lx);
    if (tok.kind == TOKEN_STRING && tok.length == 2)
        return lexer_error_at(&p->lx, CLOUD_ERR_VALUE, tok.offset,
                              "the manifest name must not be empty");

    if (s->cloud_count == p->capacity) {
        size_t capacity = p->capacity ? 2 * p->capacity : 8;
        SceneCloud *grown = realloc(s->clouds, capacity * sizeof *grown);
        if (!grown)
            return diag_set(p->lx.diag, CLOUD_ERR_NOMEM, p->lx.path, 0, 0, "out of memory");
        s->clouds = grown;
        p->capacity = capacity;
    }
    /* Counted at once, so that scene_desc_free frees the names even if the rest fails. */
    SceneCloud *c = &s->clouds[s->cloud_count++];
    memset(c, 0, sizeof *c);
    c->line = first->line;
    status = token_name_value(&p->lx, &tok, &c->manifest);
    if (status != CLOUD_OK)
        return status;
    c->manifest_path = path_join(p->folder, c->manifest);
    if (!c->manifest_path)
        return diag_set(p->lx.diag, CLOUD_ERR_NOMEM, p->lx.path, 0, 0, "out of memory");

    Triple t;
    status = lexer_expect_keyword(&p->lx, "position", "after the manifest name", NULL);
    if (status == CLOUD_OK)
        status = lexer_expect_triple(&p->lx, "after 'position'", &t);
    if (status == CLOUD_OK)
        status = lexer_check_world_triple(&p->lx, &t, "the cloud position");
    if (status == CLOUD_OK)
        memcpy(c->position, t.v, sizeof t.v);
    return status;
}

/* Scene = "scene" Terrain Sun {Option} {Cloud} EOF . */
static CloudStatus scene(Parser *p)
{
    CloudStatus status = lexer_expect_opening(&p->lx, "scene", "scene file");
    if (status == CLOUD_OK)
        status = terrain(p);
    if (status == CLOUD_OK)
        status = sun(p);
    int first_cloud_line = 0;
    while (status == CLOUD_OK) {
        Token tok;
        status = lexer_peek(&p->lx, &tok);
        if (status != CLOUD_OK || tok.kind == TOKEN_EOF)
            break;
        if (token_is_word(&p->lx, &tok, "cloud")) {
            if (!first_cloud_line)
                first_cloud_line = tok.line;
            status = cloud(p, &tok);
            continue;
        }
        int which = -1;
        for (int i = 0; i < OPTION_COUNT && which < 0; i++)
            if (token_is_word(&p->lx, &tok, option_keyword[i]))
                which = i;
        if (which >= 0 && first_cloud_line)
            return lexer_error_at(&p->lx, CLOUD_ERR_SYNTAX, tok.offset,
                                  "'%s' must come before the clouds (the first at line %d)",
                                  option_name[which], first_cloud_line);
        if (which >= 0)
            status = option(p, &tok, which);
        else if (first_cloud_line)
            return lexer_error_found(&p->lx, &tok, "expected 'cloud' or end of file");
        else
            return lexer_error_found(
                &p->lx, &tok,
                "expected 'window', 'observer', 'sky', 'sun colour', 'ground albedo', 'exposure', 'cloud' or end of file");
    }
    /* The items of one world (SPEC §10) mean nothing under the thesis' painted gradient. */
    for (int i = OPTION_SUN_COLOUR; status == CLOUD_OK && i <= OPTION_EXPOSURE; i++)
        if (p->option_line[i] && p->scene.sky_kind == SCENE_SKY_GRADIENT)
            return lexer_error_at(&p->lx, CLOUD_ERR_VALUE, p->option_offset[i],
                                  "'%s' describes one physical world: it needs 'sky preetham ...' or 'sky "
                                  "uniform ...' (the thesis' 'sky horizon ... zenith ...' is painted)",
                                  option_name[i]);
    return status;
}

void scene_desc_init(SceneDesc *s)
{
    memset(s, 0, sizeof *s);
    s->clouds = NULL;
    s->terrain_size = 0;
    s->terrain_spacing = 0.0;
    s->height_scale = 40.0;
    s->terrain_seed = 1;
    s->window_width = 1280;
    s->window_height = 720;
    s->heading_deg = 0.0;
    s->pitch_deg = 0.0;
    s->sky_horizon[0] = 0.75;
    s->sky_horizon[1] = 0.85;
    s->sky_horizon[2] = 0.95;
    s->sky_zenith[0] = 0.25;
    s->sky_zenith[1] = 0.45;
    s->sky_zenith[2] = 0.8;
    s->sky_kind = SCENE_SKY_GRADIENT;
    s->sky_turbidity = 3.0;
    s->sky_scale = 0.01;
    for (int c = 0; c < 3; c++) {
        s->sky_radiance[c] = 0.0;
        s->sky_below[c] = 0.0;
        s->sun_colour[c] = 1.0;
    }
    s->ground_albedo[0] = 0.2;
    s->ground_albedo[1] = 0.3;
    s->ground_albedo[2] = 0.12;
    s->exposure_ev = 0.0;
    s->cloud_count = 0;
}

CloudStatus scene_desc_parse(const char *path, const char *text, size_t length, SceneDesc *out,
                             Diagnostic *d)
{
    diag_clear(d);
    scene_desc_init(out);
    if (length > (size_t)SCENE_MAX_FILE_BYTES)
        return diag_set(d, CLOUD_ERR_LIMIT, path, 0, 0,
                        "scene file is larger than the limit of %d bytes", SCENE_MAX_FILE_BYTES);
    if (!text) {
        text = "";
        length = 0;
    }

    Parser p;
    memset(&p, 0, sizeof p);
    lexer_init(&p.lx, path, text, length, d);
    scene_desc_init(&p.scene);
    p.folder = path_names_folder(path);
    if (!p.folder)
        return diag_set(d, CLOUD_ERR_NOMEM, path, 0, 0, "out of memory");

    CloudStatus status = scene(&p);
    free(p.folder);
    if (status != CLOUD_OK) {
        scene_desc_free(&p.scene);
        return status;
    }
    *out = p.scene;
    return CLOUD_OK;
}

CloudStatus scene_desc_load(const char *path, SceneDesc *out, Diagnostic *d)
{
    TextFile file;
    scene_desc_init(out);
    CloudStatus status = text_file_load(path, SCENE_MAX_FILE_BYTES, &file, d);
    if (status != CLOUD_OK)
        return status;
    status = scene_desc_parse(file.path, file.text, file.length, out, d);
    text_file_free(&file);
    return status;
}

void scene_desc_free(SceneDesc *s)
{
    if (!s)
        return;
    for (size_t i = 0; i < s->cloud_count; i++) {
        free(s->clouds[i].manifest);
        free(s->clouds[i].manifest_path);
    }
    free(s->clouds);
    scene_desc_init(s);
}
