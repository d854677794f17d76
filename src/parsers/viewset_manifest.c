/* viewset_manifest.c — recursive-descent parser and writer of view-set manifests
 * (grammars/viewset.ebnf), on the shared lexer. One function per production. */
#include "viewset_manifest.h"

#include <errno.h>
#include <math.h>
#include <stdlib.h>
#include <string.h>

#include "cloud_limits.h"
#include "lexer.h"

#define LENGTH_RULE "between 1e-9 and 1e9"
#define COORDINATE_RULE "between -1e9 and 1e9"
#include "text_file.h"

typedef struct Parser {
    Lexer lx;
    ViewSetManifest m;
    char *folder;
    size_t *view_offset; /* where each `view` stands, for messages about its place in the set */
} Parser;

/* keyword number, with lo < v (or ≤ when closed) and v < hi (or ≤). */
static CloudStatus keyword_number(Parser *p, const char *keyword, const char *context, double lo,
                                  int lo_closed, double hi, int hi_closed, const char *rule, double *out)
{
    CloudStatus status = lexer_expect_keyword(&p->lx, keyword, context, NULL);
    if (status != CLOUD_OK)
        return status;
    Token tok;
    char what[64];
    snprintf(what, sizeof what, "the %s", keyword);
    status = lexer_expect_number(&p->lx, what, &tok);
    if (status != CLOUD_OK)
        return status;
    double v = tok.number;
    if (!((lo_closed ? v >= lo : v > lo) && (hi_closed ? v <= hi : v < hi)))
        return lexer_bad_value(&p->lx, &tok, keyword, rule);
    *out = v;
    return CLOUD_OK;
}

/* name — a picture or data file, quoted or bare, taken relative to the manifest's folder. */
static CloudStatus picture_name(Parser *p, const char *context, char **file, char **path)
{
    Token tok;
    CloudStatus status = lexer_peek_name(&p->lx, &tok);
    if (status != CLOUD_OK)
        return status;
    if (tok.kind != TOKEN_STRING && tok.kind != TOKEN_NAME)
        return lexer_error_found(&p->lx, &tok, "expected a file name %s", context);
    lexer_consume(&p->lx);
    if (tok.kind == TOKEN_STRING && tok.length == 2)
        return lexer_error_at(&p->lx, CLOUD_ERR_VALUE, tok.offset, "the file name must not be empty");
    status = token_name_value(&p->lx, &tok, file);
    if (status != CLOUD_OK)
        return status;
    /* Pictures lie beside their manifest: a manifest from someone else cannot make the
     * fly-through read files elsewhere (docs/internals.md, "Files we read"). */
    if (path && (strchr(*file, '/') || strcmp(*file, ".") == 0 || strcmp(*file, "..") == 0))
        return lexer_error_at(&p->lx, CLOUD_ERR_VALUE, tok.offset,
                              "a picture's name must be a plain file name in the manifest's folder (no '/')");
    if (path) {
        *path = path_join(p->folder, *file);
        if (!*path)
            return diag_set(p->lx.diag, CLOUD_ERR_NOMEM, p->lx.path, 0, 0, "out of memory");
    }
    return CLOUD_OK;
}

/* Placement = "azimuth" number "elevation" number "distance" number
 *             "width" number "height" number ["offset" number number] . */
static CloudStatus placement(Parser *p, ViewPicture *v, const char *what)
{
    char context[64];
    snprintf(context, sizeof context, "after the %s picture's name", what);
    CloudStatus status = keyword_number(p, "azimuth", context, 0.0, 1, 360.0, 0, "in [0, 360)", &v->azimuth_deg);
    if (status == CLOUD_OK)
        status = keyword_number(p, "elevation", "after the azimuth", -90.0, 1, 90.0, 1, "in [-90, 90]", &v->elevation_deg);
    if (status == CLOUD_OK)
        status = keyword_number(p, "distance", "after the elevation", CLOUD_LENGTH_MIN, 1, CLOUD_WORLD_MAX, 1,
                                LENGTH_RULE, &v->distance);
    if (status == CLOUD_OK)
        status = keyword_number(p, "width", "after the distance", CLOUD_LENGTH_MIN, 1, CLOUD_WORLD_MAX, 1,
                                LENGTH_RULE, &v->width);
    if (status == CLOUD_OK)
        status = keyword_number(p, "height", "after the width", CLOUD_LENGTH_MIN, 1, CLOUD_WORLD_MAX, 1,
                                LENGTH_RULE, &v->height);
    int has_offset = 0;
    if (status == CLOUD_OK)
        status = lexer_accept_word(&p->lx, "offset", &has_offset);
    for (int a = 0; a < 2 && has_offset && status == CLOUD_OK; a++) {
        Token tok;
        status = lexer_expect_number(&p->lx, a == 0 ? "the offset along the picture's right" : "the offset along the picture's up", &tok);
        if (status == CLOUD_OK && !(fabs(tok.number) <= CLOUD_WORLD_MAX))
            return lexer_bad_value(&p->lx, &tok, "the offset", COORDINATE_RULE);
        v->offset[a] = tok.number;
    }
    int has_depth = 0;
    if (status == CLOUD_OK)
        status = lexer_accept_word(&p->lx, "depth", &has_depth);
    if (status == CLOUD_OK && has_depth)
        status = picture_name(p, "after 'depth'", &v->depth_file, &v->depth_path);
    return status;
}

/* Cloud = "cloud" name "position" Triple "size" Triple . */
static CloudStatus cloud(Parser *p)
{
    CloudStatus status = lexer_expect_keyword(&p->lx, "cloud", "after 'view set'", NULL);
    if (status == CLOUD_OK)
        status = picture_name(p, "after 'cloud'", &p->m.cloud_file, NULL);
    if (status == CLOUD_OK)
        status = lexer_expect_keyword(&p->lx, "position", "after the cloud's file name", NULL);
    Triple t;
    if (status == CLOUD_OK)
        status = lexer_expect_triple(&p->lx, "after 'position'", &t);
    if (status == CLOUD_OK)
        status = lexer_check_world_triple(&p->lx, &t, "the cloud position");
    if (status != CLOUD_OK)
        return status;
    memcpy(p->m.position, t.v, sizeof t.v);
    status = lexer_expect_keyword(&p->lx, "size", "after the cloud's position", NULL);
    if (status == CLOUD_OK)
        status = lexer_expect_triple(&p->lx, "after 'size'", &t);
    if (status != CLOUD_OK)
        return status;
    for (int a = 0; a < 3; a++) {
        if (!(t.v[a] >= 1 && t.v[a] <= 65536 && t.v[a] == floor(t.v[a])))
            return lexer_bad_value(&p->lx, &t.part[a], "the grid size", "a whole number of voxels from 1 to 65536");
        p->m.grid_size[a] = (int)t.v[a];
    }
    return CLOUD_OK;
}

/* Light = "light vector" Triple .   (pointing down: the set has a shadow on the ground) */
static CloudStatus light(Parser *p)
{
    CloudStatus status = lexer_expect_keyword(&p->lx, "light vector", "after the cloud's size", NULL);
    Triple t;
    if (status == CLOUD_OK)
        status = lexer_expect_triple(&p->lx, "after 'light vector'", &t);
    if (status != CLOUD_OK)
        return status;
    if (!(t.v[1] < 0.0))
        return lexer_error_at(&p->lx, CLOUD_ERR_VALUE, t.open.offset,
                              "the light vector must point down (negative y) for a shadow on the ground");
    memcpy(p->m.light_vector, t.v, sizeof t.v);
    return CLOUD_OK;
}

/* Baked = "sun colour" Triple "sky" ( "none" | "uniform" Triple
 *                                   | "preetham" "turbidity" number "scale" number )
 *         "below" Triple .   (optional as a whole: older manifests lack it) */
static CloudStatus baked(Parser *p)
{
    Token tok;
    CloudStatus status = lexer_peek(&p->lx, &tok);
    if (status != CLOUD_OK || !token_is_word(&p->lx, &tok, "sun"))
        return status;
    ViewSetManifest *m = &p->m;
    m->has_light = 1;
    status = lexer_expect_keyword(&p->lx, "sun colour", "after the light vector", NULL);
    if (status == CLOUD_OK)
        status = lexer_expect_radiance(&p->lx, "after 'sun colour'", "the sun colour", m->sun_colour);
    if (status == CLOUD_OK)
        status = lexer_expect_keyword(&p->lx, "sky", "after the sun colour", NULL);
    int matched = 0;
    if (status == CLOUD_OK)
        status = lexer_accept_word(&p->lx, "preetham", &matched);
    if (status == CLOUD_OK && matched) {
        m->sky = VIEWSET_SKY_PREETHAM;
        status = keyword_number(p, "turbidity", "after 'sky preetham'", 1.7, 1, 10.0, 1, "between 1.7 and 10",
                                &m->sky_turbidity);
        if (status == CLOUD_OK)
            status = keyword_number(p, "scale", "after the turbidity", 0.0, 1, CLOUD_WORLD_MAX, 1,
                                    "between 0 and 1e9", &m->sky_scale);
    } else if (status == CLOUD_OK && (status = lexer_accept_word(&p->lx, "uniform", &matched)) == CLOUD_OK &&
               matched) {
        m->sky = VIEWSET_SKY_UNIFORM;
        status = lexer_expect_radiance(&p->lx, "after 'sky uniform'", "the sky radiance", m->sky_radiance);
    } else if (status == CLOUD_OK) {
        status = lexer_expect_keyword(&p->lx, "none", "after 'sky' (or 'uniform', 'preetham')", NULL);
        m->sky = VIEWSET_SKY_NONE;
    }
    if (status == CLOUD_OK)
        status = lexer_expect_keyword(&p->lx, "below", "after the sky", NULL);
    if (status == CLOUD_OK)
        status = lexer_expect_radiance(&p->lx, "after 'below'", "the radiance from below", m->sky_below);
    return status;
}

/* Layout = "layout" ( "ring" | "octahedral" integer [ "axis" Triple ] ) .  (optional: older
 * manifests are rings; an octahedral set without an axis has its map's +y straight up) */
static CloudStatus layout(Parser *p)
{
    int matched = 0;
    CloudStatus status = lexer_accept_word(&p->lx, "layout", &matched);
    if (status != CLOUD_OK || !matched)
        return status;
    status = lexer_accept_word(&p->lx, "ring", &matched);
    if (status != CLOUD_OK || matched)
        return status;
    status = lexer_expect_keyword(&p->lx, "octahedral", "after 'layout' (or 'ring')", NULL);
    Token tok;
    if (status == CLOUD_OK)
        status = lexer_expect_number(&p->lx, "the views per side", &tok);
    if (status != CLOUD_OK)
        return status;
    if (!(tok.number >= 2 && tok.number <= VIEWSET_MAX_GRID && tok.number == floor(tok.number)))
        return lexer_bad_value(&p->lx, &tok, "the views per side", "a whole number from 2 to 32");
    p->m.layout = VIEWSET_LAYOUT_OCTAHEDRAL;
    p->m.grid = (int)tok.number;
    int has_axis = 0;
    status = lexer_accept_word(&p->lx, "axis", &has_axis);
    if (status != CLOUD_OK || !has_axis)
        return status;
    Triple t;
    status = lexer_expect_triple(&p->lx, "after 'axis'", &t);
    if (status != CLOUD_OK)
        return status;
    OctahedralFrame frame;
    if (!viewset_octahedral_frame(t.v, &frame))
        return lexer_error_at(&p->lx, CLOUD_ERR_VALUE, t.open.offset, "the octahedral map's axis must not be zero");
    memcpy(p->m.axis, t.v, sizeof t.v); /* as written: the frame normalises it */
    return CLOUD_OK;
}

/* Shadow = "shadow" name "ground" number "x" number "to" number "z" number "to" number . */
static CloudStatus shadow(Parser *p)
{
    CloudStatus status = picture_name(p, "after 'shadow'", &p->m.shadow_file, &p->m.shadow_path);
    if (status == CLOUD_OK)
        status = keyword_number(p, "ground", "after the shadow picture's name", -CLOUD_WORLD_MAX, 1,
                                CLOUD_WORLD_MAX, 1, COORDINATE_RULE, &p->m.ground);
    const char *axes[2] = {"x", "z"};
    double *ranges[2] = {p->m.shadow_x, p->m.shadow_z};
    for (int a = 0; a < 2 && status == CLOUD_OK; a++) {
        char context[48];
        snprintf(context, sizeof context, "after the %s", a == 0 ? "ground height" : "x range");
        status = keyword_number(p, axes[a], context, -CLOUD_WORLD_MAX, 1, CLOUD_WORLD_MAX, 1, COORDINATE_RULE,
                                &ranges[a][0]);
        if (status != CLOUD_OK)
            break;
        status = lexer_expect_keyword(&p->lx, "to", "between the two ends of the range", NULL);
        Token tok;
        if (status == CLOUD_OK)
            status = lexer_expect_number(&p->lx, "the end of the range", &tok);
        if (status != CLOUD_OK)
            break;
        if (!(tok.number - ranges[a][0] >= CLOUD_LENGTH_MIN && tok.number <= CLOUD_WORLD_MAX))
            return lexer_bad_value(&p->lx, &tok, "the end of the range", "greater than its start, and at most 1e9");
        ranges[a][1] = tok.number;
    }
    return status;
}

/* Inside = "inside" name "cells" integer integer integer . */
static CloudStatus inside(Parser *p)
{
    CloudStatus status = picture_name(p, "after 'inside'", &p->m.inside_file, &p->m.inside_path);
    if (status == CLOUD_OK)
        status = lexer_expect_keyword(&p->lx, "cells", "after the inside picture's name", NULL);
    static const char *const axis[3] = {"the cells along x", "the cells along y", "the cells along z"};
    for (int a = 0; a < 3 && status == CLOUD_OK; a++) {
        Token tok;
        status = lexer_expect_number(&p->lx, axis[a], &tok);
        if (status != CLOUD_OK)
            break;
        if (!(tok.number >= 1 && tok.number <= VIEWSET_INSIDE_MAX_CELLS && tok.number == floor(tok.number)))
            return lexer_bad_value(&p->lx, &tok, axis[a], "a whole number from 1 to 64");
        p->m.inside_cells[a] = (int)tok.number;
    }
    return status;
}

static CloudStatus shadow_to_end(Parser *p, const char *context)
{
    Token tok;
    CloudStatus status = lexer_expect_keyword(&p->lx, "shadow", context, NULL);
    if (status == CLOUD_OK)
        status = shadow(p);
    int has_inside = 0;
    if (status == CLOUD_OK)
        status = lexer_accept_word(&p->lx, "inside", &has_inside);
    if (status == CLOUD_OK && has_inside)
        status = inside(p);
    if (status == CLOUD_OK)
        status = lexer_peek(&p->lx, &tok);
    if (status == CLOUD_OK && tok.kind != TOKEN_EOF)
        status = lexer_error_found(&p->lx, &tok, has_inside ? "expected end of file after the inside picture's cells"
                                                            : "expected 'inside' or end of file after the shadow picture");
    return status;
}

/* An octahedral set: n² views, row by row, each from (within 0.01° of) its cell's centre
 * direction, then the shadow (no picture from below or above: the grid covers them). */
static CloudStatus octahedral_rest(Parser *p, size_t expected)
{
    if (p->m.view_count != expected)
        return lexer_error_at(&p->lx, CLOUD_ERR_VALUE, p->lx.pos,
                              "an octahedral set of %d per side has %zu views, not %zu", p->m.grid, expected,
                              p->m.view_count);
    int n = p->m.grid;
    OctahedralFrame frame;
    viewset_octahedral_frame(p->m.axis, &frame);
    for (size_t k = 0; k < p->m.view_count; k++) {
        const ViewPicture *v = &p->m.views[k];
        double want[3], got[3], az = v->azimuth_deg * 3.14159265358979323846 / 180.0,
                                el = v->elevation_deg * 3.14159265358979323846 / 180.0;
        viewset_octahedral_direction_in(&frame, ((double)(k % (size_t)n) + 0.5) / n,
                                        ((double)(k / (size_t)n) + 0.5) / n, want);
        got[0] = cos(el) * sin(az);
        got[1] = sin(el);
        got[2] = cos(el) * cos(az);
        double dot = want[0] * got[0] + want[1] * got[1] + want[2] * got[2];
        if (!(dot > cos(0.01 * 3.14159265358979323846 / 180.0)))
            return lexer_error_at(&p->lx, CLOUD_ERR_VALUE, p->view_offset[k],
                                  "view %zu of an octahedral set must look from its cell's direction "
                                  "(azimuth and elevation of the octahedral map's cell %zu, %zu)",
                                  k, k % (size_t)n, k / (size_t)n);
    }
    return shadow_to_end(p, "after the last view of an octahedral set");
}

/* ViewSet = "view set" Cloud Light [Baked] [Layout] View {View} ( Below [Above] | ) Shadow EOF .
 * View = "view" name Placement .  Below = "below" name Placement .  Above = "above" … */
static CloudStatus view_set(Parser *p)
{
    CloudStatus status = lexer_expect_opening(&p->lx, "view set", "view-set manifest");
    if (status == CLOUD_OK)
        status = cloud(p);
    if (status == CLOUD_OK)
        status = light(p);
    if (status == CLOUD_OK)
        status = baked(p);
    if (status == CLOUD_OK)
        status = layout(p);
    int octahedral = p->m.layout == VIEWSET_LAYOUT_OCTAHEDRAL;
    size_t limit = octahedral ? (size_t)p->m.grid * (size_t)p->m.grid : VIEWSET_MAX_RING;
    size_t capacity = 0;
    for (;;) {
        if (status != CLOUD_OK)
            return status;
        int matched;
        status = lexer_accept_word(&p->lx, "view", &matched);
        if (status != CLOUD_OK)
            return status;
        if (!matched)
            break;
        if (p->m.view_count == limit)
            return lexer_error_at(&p->lx, CLOUD_ERR_LIMIT, p->lx.pos,
                                  octahedral ? "too many views (an octahedral set of %zu per side has %zu)"
                                             : "too many views (limit is %zu)",
                                  octahedral ? (size_t)p->m.grid : limit, limit);
        if (p->m.view_count == capacity) {
            capacity = capacity ? 2 * capacity : 8;
            ViewPicture *grown = realloc(p->m.views, capacity * sizeof *grown);
            if (grown)
                p->m.views = grown;
            size_t *offsets = grown ? realloc(p->view_offset, capacity * sizeof *offsets) : NULL;
            if (!offsets)
                return diag_set(p->lx.diag, CLOUD_ERR_NOMEM, p->lx.path, 0, 0, "out of memory");
            p->view_offset = offsets;
        }
        p->view_offset[p->m.view_count] = p->lx.pos;
        ViewPicture *v = &p->m.views[p->m.view_count];
        memset(v, 0, sizeof *v);
        p->m.view_count++;
        status = picture_name(p, "after 'view'", &v->file, &v->path);
        if (status == CLOUD_OK)
            status = placement(p, v, "view");
    }
    Token tok;
    if (octahedral)
        return octahedral_rest(p, limit);
    /* The viewer blends neighbours in list order: the views must go round once, in
     * increasing azimuth, at one elevation. */
    for (size_t i = 1; i < p->m.view_count; i++)
        if (fabs(p->m.views[i].elevation_deg - p->m.views[0].elevation_deg) > 1e-6)
            return lexer_error_at(&p->lx, CLOUD_ERR_VALUE, p->view_offset[i],
                                  "the views must share one elevation: this one is at %g, the first at %g",
                                  p->m.views[i].elevation_deg, p->m.views[0].elevation_deg);
    if (p->m.view_count > 1) {
        double turned = 0.0;
        for (size_t i = 0; i < p->m.view_count; i++) {
            size_t next = (i + 1) % p->m.view_count;
            double step = fmod(p->m.views[next].azimuth_deg - p->m.views[i].azimuth_deg + 360.0, 360.0);
            if (step == 0.0)
                return lexer_error_at(&p->lx, CLOUD_ERR_VALUE, p->view_offset[next],
                                      "this view repeats the azimuth %g of the one before",
                                      p->m.views[i].azimuth_deg);
            turned += step;
        }
        if (fabs(turned - 360.0) > 1e-6)
            return lexer_error_at(&p->lx, CLOUD_ERR_VALUE, p->view_offset[0],
                                  "the views must go round once in increasing azimuth (in this order they "
                                  "turn %g degrees)",
                                  turned);
    }
    if (p->m.view_count == 0) {
        status = lexer_peek(&p->lx, &tok);
        return status != CLOUD_OK ? status : lexer_error_found(&p->lx, &tok, "expected 'view' after the light vector");
    }
    status = lexer_expect_keyword(&p->lx, "below", "after the last view", NULL);
    if (status == CLOUD_OK)
        status = picture_name(p, "after 'below'", &p->m.below.file, &p->m.below.path);
    if (status == CLOUD_OK)
        status = placement(p, &p->m.below, "below");
    int matched = 0;
    if (status == CLOUD_OK)
        status = lexer_accept_word(&p->lx, "above", &matched);
    if (status == CLOUD_OK && matched) {
        p->m.has_above = 1;
        status = picture_name(p, "after 'above'", &p->m.above.file, &p->m.above.path);
        if (status == CLOUD_OK)
            status = placement(p, &p->m.above, "above");
    }
    if (status == CLOUD_OK)
        status = shadow_to_end(p, p->m.has_above ? "after the picture from above" : "after the picture from below");
    return status;
}

static void free_picture(ViewPicture *v)
{
    free(v->file);
    free(v->path);
    free(v->depth_file);
    free(v->depth_path);
    v->file = v->path = v->depth_file = v->depth_path = NULL;
}

static double sign_of(double x)
{
    return x < 0.0 ? -1.0 : 1.0;
}

void viewset_octahedral_direction(double s, double t, double out[3])
{
    double x = 2.0 * s - 1.0, z = 2.0 * t - 1.0, y = 1.0 - fabs(x) - fabs(z);
    if (y < 0.0) { /* the lower half, folded out into the corners */
        double fx = (1.0 - fabs(z)) * sign_of(x), fz = (1.0 - fabs(x)) * sign_of(z);
        x = fx;
        z = fz;
    }
    double n = sqrt(x * x + y * y + z * z);
    out[0] = x / n;
    out[1] = y / n;
    out[2] = z / n;
}

void viewset_octahedral_point(const double d[3], double *s, double *t)
{
    double l1 = fabs(d[0]) + fabs(d[1]) + fabs(d[2]);
    double x = l1 > 0.0 ? d[0] / l1 : 0.0, z = l1 > 0.0 ? d[2] / l1 : 0.0;
    if (d[1] < 0.0) {
        double fx = (1.0 - fabs(z)) * sign_of(x), fz = (1.0 - fabs(x)) * sign_of(z);
        x = fx;
        z = fz;
    }
    *s = 0.5 * (x + 1.0);
    *t = 0.5 * (z + 1.0);
}

bool viewset_octahedral_frame(const double axis[3], OctahedralFrame *out)
{
    if (!isfinite(axis[0]) || !isfinite(axis[1]) || !isfinite(axis[2]))
        return false;
    double big = fmax(fabs(axis[0]), fmax(fabs(axis[1]), fabs(axis[2]))); /* scaled first: no overflow */
    if (!(big > 0.0))
        return false;
    double v[3] = {axis[0] / big, axis[1] / big, axis[2] / big};
    double n = sqrt(v[0] * v[0] + v[1] * v[1] + v[2] * v[2]);
    for (int a = 0; a < 3; a++)
        out->y[a] = v[a] / n;
    const double *y = out->y;
    /* x = y × ẑ; when y is within 0.1° of ±ẑ, x̂ made normal to y */
    double x[3] = {y[1], -y[0], 0.0};
    double len = sqrt(x[0] * x[0] + x[1] * x[1]);
    if (len < sin(0.1 * 3.14159265358979323846 / 180.0)) {
        x[0] = 1.0 - y[0] * y[0];
        x[1] = -y[0] * y[1];
        x[2] = -y[0] * y[2];
        len = sqrt(x[0] * x[0] + x[1] * x[1] + x[2] * x[2]);
    }
    for (int a = 0; a < 3; a++)
        out->x[a] = x[a] / len;
    x[0] = out->x[0], x[1] = out->x[1], x[2] = out->x[2];
    out->z[0] = x[1] * y[2] - x[2] * y[1];
    out->z[1] = x[2] * y[0] - x[0] * y[2];
    out->z[2] = x[0] * y[1] - x[1] * y[0];
    return true;
}

void viewset_octahedral_direction_in(const OctahedralFrame *frame, double s, double t, double out[3])
{
    double d[3];
    viewset_octahedral_direction(s, t, d);
    for (int a = 0; a < 3; a++)
        out[a] = d[0] * frame->x[a] + d[1] * frame->y[a] + d[2] * frame->z[a];
}

void viewset_octahedral_point_in(const OctahedralFrame *frame, const double direction[3], double *s, double *t)
{
    const double *d = direction;
    double local[3] = {d[0] * frame->x[0] + d[1] * frame->x[1] + d[2] * frame->x[2],
                       d[0] * frame->y[0] + d[1] * frame->y[1] + d[2] * frame->y[2],
                       d[0] * frame->z[0] + d[1] * frame->z[1] + d[2] * frame->z[2]};
    viewset_octahedral_point(local, s, t);
}

void viewset_manifest_free(ViewSetManifest *m)
{
    if (!m)
        return;
    for (size_t i = 0; i < m->view_count; i++)
        free_picture(&m->views[i]);
    free(m->views);
    free_picture(&m->below);
    free_picture(&m->above);
    free(m->cloud_file);
    free(m->shadow_file);
    free(m->shadow_path);
    free(m->inside_file);
    free(m->inside_path);
    memset(m, 0, sizeof *m);
}

CloudStatus viewset_manifest_parse(const char *path, const char *text, size_t length,
                                   ViewSetManifest *out, Diagnostic *d)
{
    Parser p;
    memset(&p, 0, sizeof p);
    memset(out, 0, sizeof *out);
    const char *shown = path ? path : "<manifest>";
    p.folder = path_names_folder(path);
    if (!p.folder)
        return diag_set(d, CLOUD_ERR_NOMEM, shown, 0, 0, "out of memory");
    p.m.axis[1] = 1.0; /* an octahedral map's +y straight up unless the manifest says */
    lexer_init(&p.lx, shown, text, length, d);
    CloudStatus status = view_set(&p);
    free(p.folder);
    free(p.view_offset);
    if (status != CLOUD_OK) {
        viewset_manifest_free(&p.m);
        return status;
    }
    *out = p.m;
    return CLOUD_OK;
}

CloudStatus viewset_manifest_load(const char *path, ViewSetManifest *out, Diagnostic *d)
{
    memset(out, 0, sizeof *out);
    TextFile file;
    CloudStatus status = text_file_load(path, VIEWSET_MAX_FILE_BYTES, &file, d);
    if (status != CLOUD_OK)
        return status;
    status = viewset_manifest_parse(file.path, file.text, file.length, out, d);
    text_file_free(&file);
    return status;
}

/* A quoted name with \" and \\ escaped. */
static void write_name(FILE *f, const char *name)
{
    fputc('"', f);
    for (const char *c = name; *c; c++) {
        if (*c == '"' || *c == '\\')
            fputc('\\', f);
        fputc(*c, f);
    }
    fputc('"', f);
}

static void write_placement(FILE *f, const char *keyword, const ViewPicture *v)
{
    fprintf(f, "%s ", keyword);
    write_name(f, v->file);
    fprintf(f, " azimuth %.17g elevation %.17g distance %.17g width %.17g height %.17g",
            v->azimuth_deg, v->elevation_deg, v->distance, v->width, v->height);
    if (v->offset[0] != 0.0 || v->offset[1] != 0.0)
        fprintf(f, " offset %.17g %.17g", v->offset[0], v->offset[1]);
    if (v->depth_file) {
        fputs(" depth ", f);
        write_name(f, v->depth_file);
    }
    fputc('\n', f);
}

CloudStatus viewset_manifest_write(const ViewSetManifest *m, FILE *f, const char *shown_path, Diagnostic *d)
{
    fputs("# view set made by cloudrender --views (grammars/viewset.ebnf)\nview set\ncloud ", f);
    write_name(f, m->cloud_file);
    fprintf(f, " position <%.17g, %.17g, %.17g> size <%d, %d, %d>\n", m->position[0], m->position[1],
            m->position[2], m->grid_size[0], m->grid_size[1], m->grid_size[2]);
    fprintf(f, "light vector <%.17g, %.17g, %.17g>\n", m->light_vector[0], m->light_vector[1], m->light_vector[2]);
    if (m->has_light) {
        fprintf(f, "sun colour <%.17g, %.17g, %.17g>\nsky ", m->sun_colour[0], m->sun_colour[1], m->sun_colour[2]);
        if (m->sky == VIEWSET_SKY_PREETHAM)
            fprintf(f, "preetham turbidity %.17g scale %.17g", m->sky_turbidity, m->sky_scale);
        else if (m->sky == VIEWSET_SKY_UNIFORM)
            fprintf(f, "uniform <%.17g, %.17g, %.17g>", m->sky_radiance[0], m->sky_radiance[1], m->sky_radiance[2]);
        else
            fputs("none", f);
        fprintf(f, " below <%.17g, %.17g, %.17g>\n", m->sky_below[0], m->sky_below[1], m->sky_below[2]);
    }
    if (m->layout == VIEWSET_LAYOUT_OCTAHEDRAL) {
        fprintf(f, "layout octahedral %d", m->grid);
        if (m->axis[0] != 0.0 || m->axis[1] != 1.0 || m->axis[2] != 0.0)
            fprintf(f, " axis <%.17g, %.17g, %.17g>", m->axis[0], m->axis[1], m->axis[2]);
        fprintf(f, "\n");
    }
    for (size_t i = 0; i < m->view_count; i++)
        write_placement(f, "view", &m->views[i]);
    if (m->layout != VIEWSET_LAYOUT_OCTAHEDRAL) {
        write_placement(f, "below", &m->below);
        if (m->has_above)
            write_placement(f, "above", &m->above);
    }
    fputs("shadow ", f);
    write_name(f, m->shadow_file);
    fprintf(f, " ground %.17g x %.17g to %.17g z %.17g to %.17g\n", m->ground, m->shadow_x[0],
            m->shadow_x[1], m->shadow_z[0], m->shadow_z[1]);
    if (m->inside_file) {
        fputs("inside ", f);
        write_name(f, m->inside_file);
        fprintf(f, " cells %d %d %d\n", m->inside_cells[0], m->inside_cells[1], m->inside_cells[2]);
    }
    if (ferror(f))
        return diag_set(d, CLOUD_ERR_IO, shown_path, 0, 0, "write error: %s", strerror(errno));
    return CLOUD_OK;
}
