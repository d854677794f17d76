/* render_params.c — recursive-descent parser of the render parameters (`.render`, SPEC §5).
 *
 * One function per production of grammars/render.ebnf, each opening with it. The thesis
 * items (appendix B.2) come first, in the thesis order, and read unchanged; then any of
 * the optional extensions, in any order, each at most once. Values are checked where they
 * are read, so the first error in the file is the one reported, at the offending token.
 * File names are taken relative to the parameter file's folder. No globals, no printing.
 */
#include "render_params.h"

#include <limits.h>
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "cloud_limits.h"
#include "lexer.h"
#include "text_file.h"

enum {
    ORDER_MAX = 1000,
    EXTENSION_COUNT = 20 /* the RENDER_SET_* bits */
};

#define MAX_PIXELS ((double)CLOUD_IMAGE_MAX_PIXELS)
/* Lengths in world units (cloud_limits.h): positive, and small and large enough that
 * the renderer's float geometry stays finite. */
#define LENGTH_RULE "between 1e-9 and 1e9"

typedef struct Parser {
    Lexer lx;
    RenderParams params;
    char *folder;                     /* the parameter file's folder; owned */
    Triple up_vector;                 /* as written, for the cross-field check */
    int set_line[EXTENSION_COUNT];    /* where each extension was given */
    size_t set_offset[EXTENSION_COUNT];
} Parser;

/* The extensions, by their RENDER_SET_* bit index. */
static const char *const extension_keyword[EXTENSION_COUNT] = {
    "voxel size", "extinction",   "asymmetry", "mie weight", "albedo",   "up vector", "method",
    "order",      "pattern size", "samples",   "seed",       "exposure", "output",
    "sky",        "sun colour", "photons",  "liquid water content", "droplet radius",
    "pixel samples", "background"};

enum { SET_EXTINCTION = 1, SET_SKY = 13, SET_LIQUID_WATER = 16, SET_DROPLET_RADIUS = 17, SET_BACKGROUND = 19 }; /* bit indices */

/* Liquid water content and droplet radius are the alternative to `extinction`: a file
 * gives one or the other; refused at whichever of them comes second. */
static CloudStatus check_optics_conflict(Parser *p, int which, const Token *first)
{
    int other = which == SET_EXTINCTION
                    ? (p->set_line[SET_LIQUID_WATER] ? SET_LIQUID_WATER
                                                     : p->set_line[SET_DROPLET_RADIUS] ? SET_DROPLET_RADIUS : -1)
                    : (p->set_line[SET_EXTINCTION] ? SET_EXTINCTION : -1);
    if (other < 0)
        return CLOUD_OK;
    return lexer_error_at(&p->lx, CLOUD_ERR_SYNTAX, first->offset,
                          "'%s' cannot be given with '%s' (line %d): the extinction comes from "
                          "one or the other",
                          extension_keyword[which], extension_keyword[other], p->set_line[other]);
}

/* β = 1.5·W / (ρ_w·R), ρ_w = 10^6 g/m³, R in metres, in per km: 1500·W/R with R in µm. */
static CloudStatus optics_from_water(Parser *p)
{
    int lwc = p->set_line[SET_LIQUID_WATER] != 0, radius = p->set_line[SET_DROPLET_RADIUS] != 0;
    if (!lwc && !radius)
        return CLOUD_OK;
    if (lwc != radius) {
        int given = lwc ? SET_LIQUID_WATER : SET_DROPLET_RADIUS;
        return lexer_error_at(&p->lx, CLOUD_ERR_SYNTAX, p->set_offset[given],
                              "'%s' needs '%s' too", extension_keyword[given],
                              extension_keyword[lwc ? SET_DROPLET_RADIUS : SET_LIQUID_WATER]);
    }
    RenderParams *r = &p->params;
    r->extinction_per_km = 1500.0 * r->liquid_water_g_m3 / r->droplet_radius_um;
    r->set |= RENDER_SET_EXTINCTION;
    return CLOUD_OK;
}

/* `background sky` puts the picture over the sky it was lit by: without a sky there is
 * none, refused at the item. */
static CloudStatus check_background(Parser *p)
{
    if (!p->params.background_sky || p->set_line[SET_SKY])
        return CLOUD_OK;
    return lexer_error_at(&p->lx, CLOUD_ERR_SYNTAX, p->set_offset[SET_BACKGROUND],
                          "'background sky' puts the picture over the sky it was lit by, and the file "
                          "gives no 'sky' item");
}

/* An integer in lo..hi for `what`. */
static CloudStatus integer_in(Parser *p, const char *what, double lo, double hi, double *out)
{
    Token tok;
    char expected[64], rule[64];
    snprintf(expected, sizeof expected, "the %s", what);
    CloudStatus status = lexer_expect_integer(&p->lx, expected, &tok);
    if (status != CLOUD_OK)
        return status;
    if (!(tok.number >= lo && tok.number <= hi)) {
        snprintf(rule, sizeof rule, "between %.0f and %.0f", lo, hi);
        return lexer_bad_value(&p->lx, &tok, what, rule);
    }
    *out = tok.number;
    return CLOUD_OK;
}

/* A number with a rule: > lo (open) or ≥ lo, and < hi or ≤ hi. */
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

/* A name token (quoted or bare) for `what`, taken relative to the parameter file's folder:
 * the name as written into *written (may be NULL), the joined path into *path. */
static CloudStatus file_name(Parser *p, const char *what, const char *context, char **written,
                             char **path)
{
    Token tok;
    CloudStatus status = lexer_peek_name(&p->lx, &tok);
    if (status != CLOUD_OK)
        return status;
    if (tok.kind != TOKEN_STRING && tok.kind != TOKEN_NAME)
        return lexer_error_found(&p->lx, &tok, "expected %s %s", what, context);
    lexer_consume(&p->lx);
    if (tok.kind == TOKEN_STRING && tok.length == 2)
        return lexer_error_at(&p->lx, CLOUD_ERR_VALUE, tok.offset, "%s must not be empty", what);
    char *name = NULL;
    status = token_name_value(&p->lx, &tok, &name);
    if (status != CLOUD_OK)
        return status;
    char *joined = path_join(p->folder, name);
    if (!joined) {
        free(name);
        return diag_set(p->lx.diag, CLOUD_ERR_NOMEM, p->lx.path, 0, 0, "out of memory");
    }
    if (written)
        *written = name;
    else
        free(name);
    *path = joined;
    return CLOUD_OK;
}

/* An output name: a plain name in the parameter file's folder — no folder part, not "."
 * or "..". A file from someone else cannot write elsewhere; the command line can
 * (docs/internals.md, "Files we write"). */
static CloudStatus output_name(Parser *p, char **path)
{
    Token tok;
    CloudStatus status = lexer_peek_name(&p->lx, &tok);
    if (status != CLOUD_OK)
        return status;
    status = file_name(p, "the output name", "after 'output'", NULL, path);
    if (status != CLOUD_OK)
        return status;
    char *written = NULL;
    status = token_name_value(&p->lx, &tok, &written);
    if (status != CLOUD_OK)
        return status;
    int plain = strchr(written, '/') == NULL && strcmp(written, ".") != 0 && strcmp(written, "..") != 0;
    free(written);
    if (!plain) {
        free(*path);
        *path = NULL;
        return lexer_error_at(&p->lx, CLOUD_ERR_VALUE, tok.offset,
                              "the output name must be a plain file name in the parameter file's "
                              "folder (no '/'); name another place with -o");
    }
    return CLOUD_OK;
}

/* Colour = Tripple — three components, none negative. */
static CloudStatus colour(Parser *p, const char *context, const char *what, double out[3])
{
    Triple t;
    CloudStatus status = lexer_expect_triple(&p->lx, context, &t);
    if (status != CLOUD_OK)
        return status;
    for (int a = 0; a < 3; a++)
        if (!(t.v[a] >= 0.0))
            return lexer_bad_value(&p->lx, &t.part[a], what, "0 or more in each component");
    memcpy(out, t.v, sizeof t.v);
    return CLOUD_OK;
}

/* A triple that must not be zero (any finite size: directions are normalised in double).
 * The triple as written goes to *written when not NULL. */
static CloudStatus direction(Parser *p, const char *context, const char *what, double out[3],
                             Triple *written)
{
    Triple t;
    CloudStatus status = lexer_expect_triple(&p->lx, context, &t);
    if (status == CLOUD_OK && written)
        *written = t;
    if (status != CLOUD_OK)
        return status;
    if (triple_is_zero(&t))
        return lexer_error_at(&p->lx, CLOUD_ERR_VALUE, t.open.offset, "%s must not be zero", what);
    memcpy(out, t.v, 3 * sizeof out[0]);
    return CLOUD_OK;
}

/* Cloud = "cloud" DataFile Position .
 * DataFile = name .
 * Position = Tripple . */
static CloudStatus cloud(Parser *p)
{
    Triple t;
    CloudStatus status =
        lexer_expect_keyword(&p->lx, "cloud", "after 'render parameters'", NULL);
    if (status == CLOUD_OK)
        status = file_name(p, "the data file name", "after 'cloud'", &p->params.data_file,
                           &p->params.data_path);
    if (status == CLOUD_OK)
        status = lexer_expect_triple(&p->lx, "after the data file name", &t);
    if (status == CLOUD_OK)
        status = lexer_check_world_triple(&p->lx, &t, "the cloud position");
    if (status == CLOUD_OK)
        memcpy(p->params.cloud_position, t.v, sizeof t.v);
    return status;
}

/* ObserverPos = "observer" Tripple . */
static CloudStatus observer(Parser *p)
{
    Triple t;
    CloudStatus status =
        lexer_expect_keyword(&p->lx, "observer", "after the cloud position", NULL);
    if (status == CLOUD_OK)
        status = lexer_expect_triple(&p->lx, "after 'observer'", &t);
    if (status == CLOUD_OK)
        status = lexer_check_world_triple(&p->lx, &t, "the observer position");
    if (status == CLOUD_OK)
        memcpy(p->params.observer, t.v, sizeof t.v);
    return status;
}

/* ViewDir = "view direction" Tripple . */
static CloudStatus view_direction(Parser *p)
{
    CloudStatus status =
        lexer_expect_keyword(&p->lx, "view direction", "after the observer position", NULL);
    if (status == CLOUD_OK)
        status = direction(p, "after 'view direction'", "the view direction",
                           p->params.view_direction, NULL);
    return status;
}

/* LightVector = "light vector" Tripple . */
static CloudStatus light_vector(Parser *p)
{
    CloudStatus status =
        lexer_expect_keyword(&p->lx, "light vector", "after the view direction", NULL);
    if (status == CLOUD_OK)
        status =
            direction(p, "after 'light vector'", "the light vector", p->params.light_vector, NULL);
    return status;
}

/* PicPlaneDist = "picture plane distance" float .   (float: any number) */
static CloudStatus picture_plane_distance(Parser *p)
{
    CloudStatus status =
        lexer_expect_keyword(&p->lx, "picture plane distance", "after the light vector", NULL);
    if (status == CLOUD_OK)
        status = number_in(p, "picture plane distance", BOUND_CLOSED, CLOUD_LENGTH_MIN,
                           BOUND_CLOSED, CLOUD_WORLD_MAX, LENGTH_RULE,
                           &p->params.picture_plane_distance);
    return status;
}

/* PixelDist = "pixel distance" float . */
static CloudStatus pixel_distance(Parser *p)
{
    CloudStatus status = lexer_expect_keyword(&p->lx, "pixel distance",
                                              "after the picture plane distance", NULL);
    if (status == CLOUD_OK)
        status = number_in(p, "pixel distance", BOUND_CLOSED, CLOUD_LENGTH_MIN, BOUND_CLOSED,
                           CLOUD_WORLD_MAX, LENGTH_RULE, &p->params.pixel_distance);
    return status;
}

/* Resolution = "resolution" integer "x" integer . */
static CloudStatus resolution(Parser *p)
{
    Token first, x;
    double width = 0, height = 0;
    CloudStatus status =
        lexer_expect_keyword(&p->lx, "resolution", "after the pixel distance", NULL);
    if (status == CLOUD_OK)
        status = lexer_peek(&p->lx, &first);
    if (status == CLOUD_OK)
        status = integer_in(p, "resolution width", 1, RENDER_MAX_RESOLUTION, &width);
    if (status == CLOUD_OK)
        status = lexer_peek(&p->lx, &x);
    if (status != CLOUD_OK)
        return status;
    if (!token_is_word(&p->lx, &x, "x"))
        return lexer_error_found(&p->lx, &x,
                                 "expected 'x' between the resolution's width and height");
    lexer_consume(&p->lx);
    status = integer_in(p, "resolution height", 1, RENDER_MAX_RESOLUTION, &height);
    if (status != CLOUD_OK)
        return status;
    if (width * height > MAX_PIXELS)
        return lexer_error_at(&p->lx, CLOUD_ERR_VALUE, first.offset,
                              "resolution %.0fx%.0f has more than %.0f pixels", width, height,
                              MAX_PIXELS);
    p->params.width = (int)width;
    p->params.height = (int)height;
    return CLOUD_OK;
}

/* Method = "nishita" | "pathtrace" | "full" . */
static CloudStatus method(Parser *p)
{
    Token tok;
    CloudStatus status = lexer_peek(&p->lx, &tok);
    if (status != CLOUD_OK)
        return status;
    for (int m = RENDER_METHOD_NISHITA; m <= RENDER_METHOD_FULL; m++) {
        if (token_is_word(&p->lx, &tok, render_method_name((RenderMethod)m))) {
            lexer_consume(&p->lx);
            p->params.method = (RenderMethod)m;
            return CLOUD_OK;
        }
    }
    return lexer_error_found(&p->lx, &tok,
                             "expected 'nishita', 'pathtrace' or 'full' after 'method'");
}

/* Extension = "voxel size" number | "extinction" number | "asymmetry" number
 *           | "mie weight" number | "albedo" number | "up vector" Tripple
 *           | "method" Method | "order" integer | "pattern size" integer
 *           | "samples" integer | "seed" integer | "exposure" number | "output" name
 *           | "sky" ("uniform" Colour | "preetham" "turbidity" number ["scale" number])
 *             ["below" Colour] | "sun colour" Colour | "photons" integer
 *           | "liquid water content" number | "droplet radius" number
 *           | "pixel samples" integer | "background" ("black" | "sky") .
 * (all extensions; each at most once) */
static CloudStatus extension(Parser *p, const Token *first)
{
    int which = -1;
    char word[16];
    for (int i = 0; i < EXTENSION_COUNT && which < 0; i++) {
        size_t n = strcspn(extension_keyword[i], " ");
        memcpy(word, extension_keyword[i], n);
        word[n] = '\0';
        if (token_is_word(&p->lx, first, word))
            which = i;
    }
    if (which < 0) {
        char text[LEXER_FOUND_MAX + 4];
        token_text(&p->lx, first, text, sizeof text);
        return lexer_error_at(&p->lx, CLOUD_ERR_SYNTAX, first->offset,
                              "unknown render parameter '%s'", text);
    }
    const char *keyword = extension_keyword[which];
    CloudStatus status = lexer_expect_keyword(&p->lx, keyword, "", NULL);
    if (status != CLOUD_OK)
        return status;
    if (p->set_line[which])
        return lexer_error_at(&p->lx, CLOUD_ERR_SYNTAX, first->offset,
                              "'%s' given twice (first at line %d)", keyword, p->set_line[which]);
    p->set_line[which] = first->line;
    p->set_offset[which] = first->offset;
    if (which == SET_EXTINCTION || which == SET_LIQUID_WATER || which == SET_DROPLET_RADIUS) {
        status = check_optics_conflict(p, which, first);
        if (status != CLOUD_OK)
            return status;
    }

    RenderParams *r = &p->params;
    double v = 0;
    unsigned bit = 1u << which;
    switch (bit) {
    case RENDER_SET_VOXEL_SIZE:
        status = number_in(p, keyword, BOUND_CLOSED, CLOUD_LENGTH_MIN, BOUND_CLOSED, CLOUD_WORLD_MAX,
                           LENGTH_RULE, &r->voxel_size_m);
        break;
    case RENDER_SET_EXTINCTION:
        status = number_in(p, keyword, BOUND_CLOSED, 0, BOUND_NONE, 0, "0 or more",
                           &r->extinction_per_km);
        break;
    case RENDER_SET_ASYMMETRY:
        status = number_in(p, keyword, BOUND_OPEN, -1, BOUND_OPEN, 1,
                           "greater than -1 and less than 1", &r->asymmetry);
        break;
    case RENDER_SET_MIE_WEIGHT:
        status = number_in(p, keyword, BOUND_CLOSED, 0, BOUND_CLOSED, 1, "between 0 and 1",
                           &r->mie_weight);
        break;
    case RENDER_SET_ALBEDO:
        status = number_in(p, keyword, BOUND_CLOSED, 0, BOUND_CLOSED, 1, "between 0 and 1",
                           &r->albedo);
        break;
    case RENDER_SET_UP_VECTOR:
        status = direction(p, "after 'up vector'", "the up vector", r->up_vector, &p->up_vector);
        break;
    case RENDER_SET_METHOD:
        status = method(p);
        break;
    case RENDER_SET_ORDER:
        status = integer_in(p, keyword, 0, ORDER_MAX, &v);
        r->order = (int)v;
        break;
    case RENDER_SET_PATTERN_SIZE: {
        Token tok;
        status = lexer_peek(&p->lx, &tok);
        if (status == CLOUD_OK)
            status = integer_in(p, keyword, 1, RENDER_MAX_PATTERN_SIZE, &v);
        if (status == CLOUD_OK && (long)v % 2 == 0)
            status = lexer_bad_value(&p->lx, &tok, keyword, "odd");
        r->pattern_size = (int)v;
        break;
    }
    case RENDER_SET_SAMPLES:
        status = integer_in(p, keyword, 1, INT_MAX, &v);
        r->samples_per_pixel = (int)v;
        break;
    case RENDER_SET_SEED:
        status = integer_in(p, keyword, 0, 4294967295.0, &v);
        r->seed = (uint32_t)v;
        break;
    case RENDER_SET_EXPOSURE:
        status = number_in(p, keyword, BOUND_NONE, 0, BOUND_NONE, 0, "", &r->exposure_ev);
        break;
    case RENDER_SET_OUTPUT:
        status = output_name(p, &r->output);
        break;
    case RENDER_SET_SKY: {
        int preetham = 0;
        status = lexer_accept_word(&p->lx, "preetham", &preetham);
        if (status == CLOUD_OK && preetham) {
            /* Sky = "sky" "preetham" "turbidity" number ["scale" number] ["below" Colour] */
            status = lexer_expect_keyword(&p->lx, "turbidity", "after 'sky preetham'", NULL);
            if (status == CLOUD_OK)
                status = number_in(p, "turbidity", BOUND_CLOSED, 1.7, BOUND_CLOSED, 10.0,
                                   "between 1.7 and 10", &r->sky_turbidity);
            int scaled = 0;
            if (status == CLOUD_OK)
                status = lexer_accept_word(&p->lx, "scale", &scaled);
            if (status == CLOUD_OK && scaled)
                status = number_in(p, "sky scale", BOUND_CLOSED, 0, BOUND_NONE, 0, "0 or more", &r->sky_scale);
            r->sky = SKY_PREETHAM;
        } else if (status == CLOUD_OK) {
            status = lexer_expect_keyword(&p->lx, "uniform", "after 'sky'", NULL);
            if (status == CLOUD_OK)
                status = colour(p, "after 'sky uniform'", "the sky radiance", r->sky_radiance);
            r->sky = SKY_UNIFORM;
        }
        int below = 0;
        if (status == CLOUD_OK)
            status = lexer_accept_word(&p->lx, "below", &below);
        if (status == CLOUD_OK && below)
            status = colour(p, "after 'below'", "the radiance from below", r->ground_radiance);
        break;
    }
    case RENDER_SET_SUN_COLOUR:
        status = colour(p, "after 'sun colour'", "the sun colour", r->sun_colour);
        break;
    case RENDER_SET_PHOTONS:
        status = integer_in(p, keyword, 1, (double)RENDER_MAX_PHOTONS, &v);
        r->photons = (long long)v;
        break;
    case RENDER_SET_LIQUID_WATER:
        status = number_in(p, keyword, BOUND_OPEN, 0, BOUND_CLOSED, 10,
                           "greater than 0 and at most 10", &r->liquid_water_g_m3);
        break;
    case RENDER_SET_DROPLET_RADIUS:
        status = number_in(p, keyword, BOUND_CLOSED, 1, BOUND_CLOSED, 100,
                           "between 1 and 100", &r->droplet_radius_um);
        break;
    case RENDER_SET_PIXEL_SAMPLES:
        status = integer_in(p, keyword, 1, RENDER_MAX_PIXEL_SAMPLES, &v);
        r->pixel_samples = (int)v;
        break;
    case RENDER_SET_BACKGROUND: {
        /* Background = "background" ("black" | "sky") */
        int sky = 0, black = 0;
        status = lexer_accept_word(&p->lx, "sky", &sky);
        if (status == CLOUD_OK && !sky)
            status = lexer_accept_word(&p->lx, "black", &black);
        if (status == CLOUD_OK && !sky && !black) {
            Token tok;
            status = lexer_peek(&p->lx, &tok);
            if (status == CLOUD_OK)
                status = lexer_error_found(&p->lx, &tok, "expected 'black' or 'sky' after 'background'");
        }
        r->background_sky = sky;
        break;
    }
    default:
        break;
    }
    if (status == CLOUD_OK)
        r->set |= bit;
    return status;
}

/* An up vector along the view direction leaves the picture's roll undefined (the thesis'
 * fallback is for the default up only): refused where it was written. */
static CloudStatus check_up_vector(Parser *p)
{
    const double *v = p->params.view_direction, *u = p->params.up_vector;
    double sv = fmax(fabs(v[0]), fmax(fabs(v[1]), fabs(v[2])));
    double su = fmax(fabs(u[0]), fmax(fabs(u[1]), fabs(u[2])));
    double a[3], b[3];
    for (int i = 0; i < 3; i++) {
        a[i] = v[i] / sv;
        b[i] = u[i] / su;
    }
    double c[3] = {a[1] * b[2] - a[2] * b[1], a[2] * b[0] - a[0] * b[2], a[0] * b[1] - a[1] * b[0]};
    double sine = sqrt(c[0] * c[0] + c[1] * c[1] + c[2] * c[2]) /
                  (sqrt(a[0] * a[0] + a[1] * a[1] + a[2] * a[2]) * sqrt(b[0] * b[0] + b[1] * b[1] + b[2] * b[2]));
    if (!(sine > 1e-6))
        return lexer_error_at(&p->lx, CLOUD_ERR_VALUE, p->up_vector.open.offset,
                              "the up vector must not be parallel to the view direction");
    return CLOUD_OK;
}

/* RenderParams = "render parameters" Cloud ObserverPos ViewDir LightVector
 *                PicPlaneDist PixelDist Resolution {Extension} . */
static CloudStatus render_parameters(Parser *p)
{
    CloudStatus status =
        lexer_expect_opening(&p->lx, "render parameters", "render parameter file");
    if (status == CLOUD_OK)
        status = cloud(p);
    if (status == CLOUD_OK)
        status = observer(p);
    if (status == CLOUD_OK)
        status = view_direction(p);
    if (status == CLOUD_OK)
        status = light_vector(p);
    if (status == CLOUD_OK)
        status = picture_plane_distance(p);
    if (status == CLOUD_OK)
        status = pixel_distance(p);
    if (status == CLOUD_OK)
        status = resolution(p);
    while (status == CLOUD_OK) {
        Token tok;
        status = lexer_peek(&p->lx, &tok);
        if (status != CLOUD_OK || tok.kind == TOKEN_EOF)
            break;
        if (tok.kind != TOKEN_WORD)
            return lexer_error_found(&p->lx, &tok, "expected a render parameter or end of file");
        status = extension(p, &tok);
    }
    if (status == CLOUD_OK && (p->params.set & RENDER_SET_UP_VECTOR))
        status = check_up_vector(p);
    if (status == CLOUD_OK)
        status = optics_from_water(p);
    if (status == CLOUD_OK)
        status = check_background(p);
    return status;
}

void render_params_init(RenderParams *params)
{
    memset(params, 0, sizeof *params);
    params->data_file = NULL;
    params->data_path = NULL;
    params->voxel_size_m = 10.0;
    params->extinction_per_km = 16.33;
    params->asymmetry = 0.75;
    params->mie_weight = 0.95;
    params->albedo = 1.0;
    params->up_vector[0] = 0.0;
    params->up_vector[1] = 1.0;
    params->up_vector[2] = 0.0;
    params->method = RENDER_METHOD_NISHITA;
    params->order = 3;
    params->pattern_size = 11;
    params->samples_per_pixel = 64;
    params->pixel_samples = 1;
    params->seed = 1;
    params->photons = RENDER_DEFAULT_PHOTONS;
    params->exposure_ev = 0.0;
    for (int a = 0; a < 3; a++) {
        params->sun_colour[a] = 1.0;
        params->sky_radiance[a] = 0.0;
        params->ground_radiance[a] = 0.0;
    }
    params->sky = SKY_NONE;
    params->sky_turbidity = 3.0;
    params->sky_scale = 0.01;
    params->output = NULL;
    params->set = 0;
}

CloudStatus render_params_parse(const char *path, const char *text, size_t length,
                                RenderParams *out, Diagnostic *d)
{
    diag_clear(d);
    render_params_init(out);
    if (length > (size_t)RENDER_PARAMS_MAX_FILE_BYTES)
        return diag_set(d, CLOUD_ERR_LIMIT, path, 0, 0,
                        "parameter file is larger than the limit of %d bytes",
                        RENDER_PARAMS_MAX_FILE_BYTES);
    if (!text) {
        text = "";
        length = 0;
    }

    Parser p;
    memset(&p, 0, sizeof p);
    lexer_init(&p.lx, path, text, length, d);
    render_params_init(&p.params);
    p.folder = path_names_folder(path);
    if (!p.folder)
        return diag_set(d, CLOUD_ERR_NOMEM, path, 0, 0, "out of memory");

    CloudStatus status = render_parameters(&p);
    free(p.folder);
    if (status != CLOUD_OK) {
        render_params_free(&p.params);
        return status;
    }
    *out = p.params;
    return CLOUD_OK;
}

CloudStatus render_params_load(const char *path, RenderParams *out, Diagnostic *d)
{
    TextFile file;
    render_params_init(out);
    CloudStatus status = text_file_load(path, RENDER_PARAMS_MAX_FILE_BYTES, &file, d);
    if (status != CLOUD_OK)
        return status;
    status = render_params_parse(file.path, file.text, file.length, out, d);
    text_file_free(&file);
    return status;
}

void render_params_free(RenderParams *params)
{
    if (!params)
        return;
    free(params->data_file);
    free(params->data_path);
    free(params->output);
    params->data_file = NULL;
    params->data_path = NULL;
    params->output = NULL;
}

const char *render_method_name(RenderMethod method)
{
    switch (method) {
    case RENDER_METHOD_NISHITA: return "nishita";
    case RENDER_METHOD_PATHTRACE: return "pathtrace";
    case RENDER_METHOD_FULL: return "full";
    }
    return "unknown";
}
