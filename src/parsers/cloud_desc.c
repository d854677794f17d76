/* cloud_desc.c — recursive-descent parser of the cloud description (`.cloud`, SPEC §3).
 *
 * One function per production of grammars/cloud.ebnf, each opening with it. Every file
 * the thesis grammar (appendix B.1) accepts reads unchanged; the extensions are all
 * optional and all marked in the grammar file. A value is checked where it is read, so the
 * first error in the file is the one reported, positioned at the offending token.
 * All state lives in a Parser on the stack: no globals, no printing.
 */
#include "cloud_desc.h"

#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "grid.h"
#include "lexer.h"
#include "text_file.h"

enum {
    COORD_LIMIT = 1000000000, /* |minimal/maximal coordinate|, so extents fit an int */
    OCTAVES_MIN = 1,
    OCTAVES_MAX = 12
};

/* The cloud-wide noise settings, for "given twice" messages. */
typedef enum NoiseItem {
    ITEM_FACTOR,
    ITEM_SEED,
    ITEM_OCTAVES,
    ITEM_SCALE,
    ITEM_INTERPOLATION,
    ITEM_SMOOTHING,
    ITEM_COUNT
} NoiseItem;

static const char *const item_word[ITEM_COUNT] = {"factor", "seed", "octaves",
                                                  "scale", "interpolation", "smoothing"};

/* The items of `shape cumulus`, for "given twice" messages. */
typedef enum CumulusItem {
    CUMULUS_BILLOWS,
    CUMULUS_LOBE_SIZE,
    CUMULUS_ROUGHNESS,
    CUMULUS_BASE,
    CUMULUS_WISPS,
    CUMULUS_RELIEF,
    CUMULUS_TURRETS,
    CUMULUS_TAPER,
    CUMULUS_COUNT
} CumulusItem;

static const char *const cumulus_keyword[CUMULUS_COUNT] = {"billows", "lobe size", "roughness",
                                                           "base", "wisps", "relief",
                                                           "turrets", "taper"};

typedef struct Parser {
    Lexer lx;
    CloudDesc desc;
    size_t capacity;            /* of desc.ellipsoids */
    int item_line[ITEM_COUNT];  /* where each noise setting was first given; 0: not yet */
    int shape_line;             /* where `shape` was given; 0: not yet */
    int cumulus_line[CUMULUS_COUNT];
} Parser;

/* The cumulus item a word starts, or CUMULUS_COUNT. */
static CumulusItem cumulus_item(const Parser *p, const Token *tok)
{
    for (int i = 0; i < CUMULUS_COUNT; i++) {
        char word[16];
        size_t n = strcspn(cumulus_keyword[i], " ");
        memcpy(word, cumulus_keyword[i], n);
        word[n] = '\0';
        if (token_is_word(&p->lx, tok, word))
            return (CumulusItem)i;
    }
    return CUMULUS_COUNT;
}

static const char axis_name[3] = {'x', 'y', 'z'};

/* The integer corner of the grid: min or max, with the thesis' integer rule. */
static CloudStatus grid_corner(Parser *p, const Triple *t, const char *which, int corner[3])
{
    for (int i = 0; i < 3; i++) {
        double v = t->v[i];
        if (v != floor(v)) {
            char subject[64];
            snprintf(subject, sizeof subject, "%s coordinates", which);
            return lexer_bad_value(&p->lx, &t->part[i], subject, "integers");
        }
        if (fabs(v) > COORD_LIMIT) {
            char subject[64];
            snprintf(subject, sizeof subject, "the %s %c coordinate", which, axis_name[i]);
            return lexer_bad_value(&p->lx, &t->part[i], subject, "between -1000000000 and 1000000000");
        }
        corner[i] = (int)v;
    }
    return CLOUD_OK;
}

/* Minimal = "minimal coordinates" Tripple . */
static CloudStatus minimal(Parser *p)
{
    Triple t;
    CloudStatus status = lexer_expect_keyword(&p->lx, "minimal coordinates", "after 'cloud'", NULL);
    if (status == CLOUD_OK)
        status = lexer_expect_triple(&p->lx, "after 'minimal coordinates'", &t);
    if (status == CLOUD_OK)
        status = grid_corner(p, &t, "minimal", p->desc.min);
    return status;
}

/* Maximal = "maximal coordinates" Tripple . */
static CloudStatus maximal(Parser *p)
{
    Triple t;
    CloudStatus status =
        lexer_expect_keyword(&p->lx, "maximal coordinates", "after the minimal coordinates", NULL);
    if (status == CLOUD_OK)
        status = lexer_expect_triple(&p->lx, "after 'maximal coordinates'", &t);
    if (status == CLOUD_OK)
        status = grid_corner(p, &t, "maximal", p->desc.max);
    if (status != CLOUD_OK)
        return status;
    for (int i = 0; i < 3; i++) {
        long long lo = p->desc.min[i], hi = p->desc.max[i];
        if (lo > hi)
            return lexer_error_at(&p->lx, CLOUD_ERR_VALUE, t.part[i].offset,
                                  "minimal %c coordinate %lld is greater than maximal %c "
                                  "coordinate %lld",
                                  axis_name[i], lo, axis_name[i], hi);
        if (hi - lo + 1 > CLOUD_DESC_MAX_EXTENT)
            return lexer_error_at(&p->lx, CLOUD_ERR_VALUE, t.part[i].offset,
                                  "the grid is %lld voxels along %c (limit is %d)", hi - lo + 1,
                                  axis_name[i], CLOUD_DESC_MAX_EXTENT);
    }
    double voxels = 1.0;
    for (int i = 0; i < 3; i++)
        voxels *= (double)(p->desc.max[i] - p->desc.min[i] + 1);
    if (voxels > (double)GRID_MAX_VOXELS)
        return lexer_error_at(&p->lx, CLOUD_ERR_LIMIT, t.open.offset,
                              "the grid would hold %.0f voxels, more than the limit of %zu",
                              voxels, (size_t)GRID_MAX_VOXELS);
    return CLOUD_OK;
}

/* Interpolation = "cosine" | "cubic" | "gradient" . */
static CloudStatus interpolation(Parser *p)
{
    static const char *const names[] = {"cosine", "cubic", "gradient"};
    static const NoiseInterpolation values[] = {NOISE_INTERP_COSINE, NOISE_INTERP_CUBIC,
                                                NOISE_INTERP_GRADIENT};
    Token tok;
    CloudStatus status = lexer_peek(&p->lx, &tok);
    if (status != CLOUD_OK)
        return status;
    for (size_t i = 0; i < sizeof names / sizeof names[0]; i++) {
        if (token_is_word(&p->lx, &tok, names[i])) {
            lexer_consume(&p->lx);
            p->desc.noise.interpolation = values[i];
            return CLOUD_OK;
        }
    }
    return lexer_error_found(
        &p->lx, &tok, "expected 'cosine', 'cubic' or 'gradient' after 'noise interpolation'");
}

/* NoiseSetting = "noise" ( "factor" number | "seed" integer | "octaves" integer
 *                        | "scale" number | "interpolation" Interpolation | "smoothing" )
 *              | "seed" integer .
 * (extension but for the thesis' Noise = "noise factor" integer) */
static CloudStatus noise_setting(Parser *p)
{
    Token first, word;
    CloudStatus status = lexer_peek(&p->lx, &first);
    if (status != CLOUD_OK)
        return status;
    lexer_consume(&p->lx);
    NoiseItem item = ITEM_SEED; /* plain `seed`, an alias of `noise seed` */
    if (token_is_word(&p->lx, &first, "noise")) {
        status = lexer_peek(&p->lx, &word);
        if (status != CLOUD_OK)
            return status;
        item = ITEM_COUNT;
        for (int i = 0; i < ITEM_COUNT; i++)
            if (token_is_word(&p->lx, &word, item_word[i]))
                item = (NoiseItem)i;
        if (item == ITEM_COUNT)
            return lexer_error_found(&p->lx, &word,
                                     "expected factor, seed, octaves, scale, interpolation or "
                                     "smoothing after 'noise'");
        lexer_consume(&p->lx);
    }
    if (p->item_line[item])
        return lexer_error_at(&p->lx, CLOUD_ERR_SYNTAX, first.offset,
                              "'noise %s' given twice (first at line %d)", item_word[item],
                              p->item_line[item]);
    p->item_line[item] = first.line;

    NoiseSettings *noise = &p->desc.noise;
    Token tok;
    switch (item) {
    case ITEM_FACTOR:
        status = lexer_expect_number(&p->lx, "the noise factor", &tok);
        if (status == CLOUD_OK && !(tok.number >= 0))
            status = lexer_bad_value(&p->lx, &tok, "noise factor", "0 or more");
        if (status == CLOUD_OK)
            noise->factor_percent = tok.number;
        break;
    case ITEM_SEED:
        status = lexer_expect_integer(&p->lx, "the noise seed", &tok);
        if (status == CLOUD_OK && !(tok.number >= 0 && tok.number <= 4294967295.0))
            status = lexer_bad_value(&p->lx, &tok, "noise seed", "between 0 and 4294967295");
        if (status == CLOUD_OK)
            noise->seed = (uint32_t)tok.number;
        break;
    case ITEM_OCTAVES:
        status = lexer_expect_integer(&p->lx, "the noise octaves", &tok);
        if (status == CLOUD_OK && !(tok.number >= OCTAVES_MIN && tok.number <= OCTAVES_MAX))
            status = lexer_bad_value(&p->lx, &tok, "noise octaves", "between 1 and 12");
        if (status == CLOUD_OK)
            noise->octaves = (int)tok.number;
        break;
    case ITEM_SCALE:
        status = lexer_expect_number(&p->lx, "the noise scale", &tok);
        if (status == CLOUD_OK && !(tok.number > 0))
            status = lexer_bad_value(&p->lx, &tok, "noise scale", "positive");
        if (status == CLOUD_OK)
            noise->scale_voxels = tok.number;
        break;
    case ITEM_INTERPOLATION:
        status = interpolation(p);
        break;
    case ITEM_SMOOTHING:
        noise->smoothing = 1;
        break;
    case ITEM_COUNT:
        break;
    }
    return status;
}

/* A number for `what` within [lo, hi], "must be <rule>" otherwise. */
static CloudStatus number_between(Parser *p, const char *what, double lo, double hi,
                                  const char *rule, double *out)
{
    Token tok;
    char expected[48];
    snprintf(expected, sizeof expected, "the %s", what);
    CloudStatus status = lexer_expect_number(&p->lx, expected, &tok);
    if (status == CLOUD_OK && !(tok.number >= lo && tok.number <= hi))
        status = lexer_bad_value(&p->lx, &tok, what, rule);
    if (status == CLOUD_OK)
        *out = tok.number;
    return status;
}

/* CumulusItem = "billows" number | "lobe" "size" number | "roughness" number
 *             | "base" number | "wisps" number | "relief" number | "turrets" number
 *             | "taper" number ["over" number] .   (extension) */
static CloudStatus cumulus_setting(Parser *p, CumulusItem item, const Token *first)
{
    const char *keyword = cumulus_keyword[item];
    CloudStatus status = lexer_expect_keyword(&p->lx, keyword, "", NULL);
    if (status != CLOUD_OK)
        return status;
    if (p->cumulus_line[item])
        return lexer_error_at(&p->lx, CLOUD_ERR_SYNTAX, first->offset,
                              "'%s' given twice (first at line %d)", keyword,
                              p->cumulus_line[item]);
    p->cumulus_line[item] = first->line;
    ShapeSettings *shape = &p->desc.shape;
    switch (item) {
    case CUMULUS_BILLOWS:
        return number_between(p, "billows", 0.0, 0.5, "between 0 and 0.5", &shape->billows);
    case CUMULUS_LOBE_SIZE:
        return number_between(p, "lobe size", 2.0, CLOUD_DESC_MAX_EXTENT, "between 2 and 4096",
                              &shape->lobe_size_voxels);
    case CUMULUS_ROUGHNESS:
        return number_between(p, "roughness", 0.3, 0.8, "between 0.3 and 0.8",
                              &shape->roughness);
    case CUMULUS_BASE:
        shape->has_base = 1;
        return number_between(p, "base", -COORD_LIMIT, COORD_LIMIT,
                              "between -1000000000 and 1000000000", &shape->base_y);
    case CUMULUS_WISPS:
        return number_between(p, "wisps", 0.0, 1.0, "between 0 and 1", &shape->wisps);
    case CUMULUS_RELIEF:
        return number_between(p, "relief", 0.1, 2.0, "between 0.1 and 2", &shape->relief);
    case CUMULUS_TURRETS:
        return number_between(p, "turrets", 0.1, 1.0, "between 0.1 and 1", &shape->cover);
    case CUMULUS_TAPER: {
        CloudStatus status_taper =
            number_between(p, "taper", 0.1, 1.0, "between 0.1 and 1", &shape->taper);
        Token next;
        if (status_taper == CLOUD_OK)
            status_taper = lexer_peek(&p->lx, &next);
        if (status_taper != CLOUD_OK || !token_is_word(&p->lx, &next, "over"))
            return status_taper;
        lexer_consume(&p->lx);
        return number_between(p, "taper height", 0.05, 1.0, "between 0.05 and 1",
                              &shape->taper_height);
    }
    case CUMULUS_COUNT:
        break;
    }
    return CLOUD_OK;
}

/* Shape = "shape" ( "ellipsoids" | "cumulus" {CumulusItem} ) .   (extension) */
static CloudStatus shape(Parser *p)
{
    Token first, word;
    CloudStatus status = lexer_peek(&p->lx, &first);
    if (status != CLOUD_OK)
        return status;
    lexer_consume(&p->lx); /* "shape" */
    if (p->shape_line)
        return lexer_error_at(&p->lx, CLOUD_ERR_SYNTAX, first.offset,
                              "'shape' given twice (first at line %d)", p->shape_line);
    p->shape_line = first.line;
    status = lexer_peek(&p->lx, &word);
    if (status != CLOUD_OK)
        return status;
    if (token_is_word(&p->lx, &word, "ellipsoids")) {
        lexer_consume(&p->lx);
        p->desc.shape.kind = CLOUD_SHAPE_ELLIPSOIDS;
        return CLOUD_OK;
    }
    if (!token_is_word(&p->lx, &word, "cumulus"))
        return lexer_error_found(&p->lx, &word, "expected 'ellipsoids' or 'cumulus' after 'shape'");
    lexer_consume(&p->lx);
    p->desc.shape.kind = CLOUD_SHAPE_CUMULUS;
    for (;;) {
        Token tok;
        status = lexer_peek(&p->lx, &tok);
        if (status != CLOUD_OK)
            return status;
        CumulusItem item = cumulus_item(p, &tok);
        if (item == CUMULUS_COUNT)
            return CLOUD_OK;
        status = cumulus_setting(p, item, &tok);
        if (status != CLOUD_OK)
            return status;
    }
}

/* Center = "center" Tripple . */
static CloudStatus center(Parser *p, Ellipsoid *e)
{
    Triple t;
    CloudStatus status = lexer_expect_keyword(&p->lx, "center", "after 'ellipsoid'", NULL);
    if (status == CLOUD_OK)
        status = lexer_expect_triple(&p->lx, "after 'center'", &t);
    if (status == CLOUD_OK)
        memcpy(e->center, t.v, sizeof e->center);
    return status;
}

/* Semiaxis = "semiaxis" Tripple . */
static CloudStatus semiaxis(Parser *p, Ellipsoid *e)
{
    Triple t;
    CloudStatus status =
        lexer_expect_keyword(&p->lx, "semiaxis", "after the center triple", NULL);
    if (status == CLOUD_OK)
        status = lexer_expect_triple(&p->lx, "after 'semiaxis'", &t);
    if (status != CLOUD_OK)
        return status;
    for (int i = 0; i < 3; i++) {
        if (!(t.v[i] > 0)) {
            char subject[32];
            snprintf(subject, sizeof subject, "the %c semi-axis", axis_name[i]);
            return lexer_bad_value(&p->lx, &t.part[i], subject, "positive");
        }
        e->semiaxis[i] = t.v[i];
    }
    return CLOUD_OK;
}

/* CenterDensity = "center density" float .
 * BorderDensity = "border density" float .
 * (float: any number, integers too) */
static CloudStatus density(Parser *p, const char *keyword, const char *context, double *out)
{
    Token tok;
    CloudStatus status = lexer_expect_keyword(&p->lx, keyword, context, NULL);
    if (status == CLOUD_OK)
        status = lexer_expect_number(&p->lx, keyword[0] == 'c' ? "the center density"
                                                               : "the border density",
                                     &tok);
    if (status == CLOUD_OK && !(tok.number >= 0 && tok.number <= 1))
        status = lexer_bad_value(&p->lx, &tok, keyword, "between 0 and 1");
    if (status == CLOUD_OK)
        *out = tok.number;
    return status;
}

/* EllipsoidNoise = "noise factor" number .   (extension) */
static CloudStatus ellipsoid_noise(Parser *p, Ellipsoid *e)
{
    Token first, word, tok;
    CloudStatus status = lexer_peek(&p->lx, &first);
    if (status != CLOUD_OK)
        return status;
    lexer_consume(&p->lx); /* "noise" */
    status = lexer_peek(&p->lx, &word);
    if (status != CLOUD_OK)
        return status;
    if (!token_is_word(&p->lx, &word, "factor")) {
        for (int i = 1; i < ITEM_COUNT; i++)
            if (token_is_word(&p->lx, &word, item_word[i]))
                return lexer_error_at(&p->lx, CLOUD_ERR_SYNTAX, first.offset,
                                      "'noise %s' must come before the first ellipsoid",
                                      item_word[i]);
        return lexer_error_found(&p->lx, &word, "expected 'noise factor'");
    }
    lexer_consume(&p->lx);
    status = lexer_expect_number(&p->lx, "the noise factor", &tok);
    if (status == CLOUD_OK && !(tok.number >= 0))
        status = lexer_bad_value(&p->lx, &tok, "noise factor", "0 or more");
    if (status == CLOUD_OK)
        e->noise_factor_percent = tok.number;
    return status;
}

/* Ellipsoid = "ellipsoid" Center Semiaxis [CenterDensity] [BorderDensity]
 *             [EllipsoidNoise] . */
static CloudStatus ellipsoid(Parser *p)
{
    Token first, tok;
    CloudStatus status = lexer_peek(&p->lx, &first);
    if (status != CLOUD_OK)
        return status;
    if (p->desc.ellipsoid_count >= CLOUD_DESC_MAX_ELLIPSOIDS)
        return lexer_error_at(&p->lx, CLOUD_ERR_LIMIT, first.offset,
                              "too many ellipsoids (limit is %d)", CLOUD_DESC_MAX_ELLIPSOIDS);
    lexer_consume(&p->lx);

    Ellipsoid e = {.center_density = 1.0, .border_density = 0.0, .line = first.line};
    status = center(p, &e);
    if (status == CLOUD_OK)
        status = semiaxis(p, &e);
    if (status == CLOUD_OK)
        status = lexer_peek(&p->lx, &tok);
    if (status == CLOUD_OK && token_is_word(&p->lx, &tok, "center")) {
        status = density(p, "center density", "after the semiaxis triple", &e.center_density);
        if (status == CLOUD_OK)
            status = lexer_peek(&p->lx, &tok);
    }
    if (status == CLOUD_OK && token_is_word(&p->lx, &tok, "border")) {
        status = density(p, "border density", "", &e.border_density);
        if (status == CLOUD_OK)
            status = lexer_peek(&p->lx, &tok);
    }
    if (status == CLOUD_OK && token_is_word(&p->lx, &tok, "noise"))
        status = ellipsoid_noise(p, &e);
    if (status != CLOUD_OK)
        return status;

    if (p->desc.ellipsoid_count == p->capacity) {
        size_t grown = p->capacity ? p->capacity * 2 : 16;
        if (grown > CLOUD_DESC_MAX_ELLIPSOIDS)
            grown = CLOUD_DESC_MAX_ELLIPSOIDS;
        Ellipsoid *list = realloc(p->desc.ellipsoids, grown * sizeof *list);
        if (!list)
            return diag_set(p->lx.diag, CLOUD_ERR_NOMEM, p->lx.path, 0, 0, "out of memory");
        p->desc.ellipsoids = list;
        p->capacity = grown;
    }
    p->desc.ellipsoids[p->desc.ellipsoid_count++] = e;
    return CLOUD_OK;
}

/* Cloud = "cloud" Minimal Maximal {NoiseSetting | Shape} {Ellipsoid} .
 * (thesis: [Noise] instead of {NoiseSetting}; Shape is an extension) */
static CloudStatus cloud(Parser *p)
{
    Token tok;
    CloudStatus status =
        lexer_expect_opening(&p->lx, "cloud", "cloud description");
    if (status == CLOUD_OK)
        status = minimal(p);
    if (status == CLOUD_OK)
        status = maximal(p);
    while (status == CLOUD_OK) {
        status = lexer_peek(&p->lx, &tok);
        if (status != CLOUD_OK)
            break;
        if (token_is_word(&p->lx, &tok, "shape")) {
            status = shape(p);
            continue;
        }
        CumulusItem item = cumulus_item(p, &tok);
        if (item != CUMULUS_COUNT && p->desc.shape.kind == CLOUD_SHAPE_CUMULUS) {
            status = cumulus_setting(p, item, &tok);
            continue;
        }
        if (item != CUMULUS_COUNT) {
            char text[LEXER_FOUND_MAX + 4];
            token_text(&p->lx, &tok, text, sizeof text);
            return lexer_error_at(&p->lx, CLOUD_ERR_SYNTAX, tok.offset,
                                  "'%s' must follow 'shape cumulus'", text);
        }
        if (!(token_is_word(&p->lx, &tok, "noise") || token_is_word(&p->lx, &tok, "seed")))
            break;
        status = noise_setting(p);
    }
    while (status == CLOUD_OK) {
        status = lexer_peek(&p->lx, &tok);
        if (status != CLOUD_OK || !token_is_word(&p->lx, &tok, "ellipsoid"))
            break;
        status = ellipsoid(p);
    }
    if (status != CLOUD_OK)
        return status;
    if (tok.kind != TOKEN_EOF && p->desc.ellipsoid_count > 0 && token_is_word(&p->lx, &tok, "shape"))
        return lexer_error_at(&p->lx, CLOUD_ERR_SYNTAX, tok.offset,
                              "'shape' must come before the first ellipsoid");
    if (tok.kind != TOKEN_EOF)
        return lexer_error_found(&p->lx, &tok,
                                 p->desc.ellipsoid_count == 0
                                     ? "expected a noise setting, 'ellipsoid' or end of file"
                                     : "expected 'ellipsoid' or end of file");
    return CLOUD_OK;
}

void cloud_desc_init(CloudDesc *desc)
{
    memset(desc, 0, sizeof *desc);
    desc->noise.factor_percent = 0.0;
    desc->noise.seed = 1;
    desc->noise.octaves = 5;
    desc->noise.scale_voxels = 32.0;
    desc->noise.interpolation = NOISE_INTERP_COSINE;
    desc->noise.smoothing = 0;
    desc->shape.kind = CLOUD_SHAPE_ELLIPSOIDS;
    desc->shape.billows = 0.2;
    desc->shape.lobe_size_voxels = 0.0;
    desc->shape.roughness = 0.6;
    desc->shape.has_base = 0;
    desc->shape.base_y = 0.0;
    desc->shape.wisps = 0.1;
    desc->shape.relief = 0.0;
    desc->shape.cover = 1.0;
    desc->shape.taper = 1.0;
    desc->shape.taper_height = 0.4;
    desc->ellipsoids = NULL;
    desc->ellipsoid_count = 0;
}

CloudStatus cloud_desc_parse(const char *path, const char *text, size_t length, CloudDesc *out,
                             Diagnostic *d)
{
    diag_clear(d);
    cloud_desc_init(out);
    if (length > (size_t)CLOUD_DESC_MAX_FILE_BYTES)
        return diag_set(d, CLOUD_ERR_LIMIT, path, 0, 0,
                        "description is larger than the limit of %d bytes",
                        CLOUD_DESC_MAX_FILE_BYTES);
    if (!text) {
        text = "";
        length = 0;
    }

    Parser p;
    memset(&p, 0, sizeof p);
    lexer_init(&p.lx, path, text, length, d);
    cloud_desc_init(&p.desc);
    CloudStatus status = cloud(&p);
    if (status != CLOUD_OK) {
        free(p.desc.ellipsoids);
        return status;
    }
    *out = p.desc;
    return CLOUD_OK;
}

CloudStatus cloud_desc_load(const char *path, CloudDesc *out, Diagnostic *d)
{
    TextFile file;
    cloud_desc_init(out);
    CloudStatus status = text_file_load(path, CLOUD_DESC_MAX_FILE_BYTES, &file, d);
    if (status != CLOUD_OK)
        return status;
    status = cloud_desc_parse(file.path, file.text, file.length, out, d);
    text_file_free(&file);
    return status;
}

void cloud_desc_free(CloudDesc *desc)
{
    if (!desc)
        return;
    free(desc->ellipsoids);
    desc->ellipsoids = NULL;
    desc->ellipsoid_count = 0;
}
