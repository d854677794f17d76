/* test_cloud_desc.c — the `.cloud` parser: thesis files in all their spellings, every
 * extension with its defaults, and a table of malformed inputs with the exact message,
 * line and column each must give (grammars/cloud.ebnf).
 */
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "check.h"
#include "bad_case.h"
#include "cloud_desc.h"

static CloudStatus parse_n(const char *text, size_t length, CloudDesc *c, Diagnostic *d)
{
    return cloud_desc_parse("t.cloud", text, length, c, d);
}

static CloudStatus parse(const char *text, CloudDesc *c, Diagnostic *d)
{
    return parse_n(text, strlen(text), c, d);
}

static void check_empty(const CloudDesc *c)
{
    CHECK(c->ellipsoids == NULL);
    CHECK(c->ellipsoid_count == 0);
}

static void check_defaults(const NoiseSettings *n)
{
    CHECK_NEAR(n->factor_percent, 0.0, 0);
    CHECK(n->seed == 1);
    CHECK(n->octaves == 5);
    CHECK_NEAR(n->scale_voxels, 32.0, 0);
    CHECK(n->interpolation == NOISE_INTERP_COSINE);
    CHECK(n->smoothing == 0);
}

/* The thesis file with everything the thesis grammar allows. */
static void test_thesis_full(void)
{
    const char *text = "cloud\n"
                       "minimal coordinates <0,0,0>\n"
                       "maximal coordinates <99,49,79>\n"
                       "noise factor 10\n"
                       "ellipsoid center <50,25,40> semiaxis <40,20,30>\n"
                       "  center density 0.9 border density 0.1\n"
                       "ellipsoid center <20,10,20> semiaxis <10,5,10>\n"
                       "  border density 0.25\n"
                       "ellipsoid center <70,30,60> semiaxis <5,5,5> center density 1\n";
    CloudDesc c;
    Diagnostic d;
    CHECK(parse(text, &c, &d) == CLOUD_OK);
    CHECK(d.status == CLOUD_OK);
    CHECK(c.min[0] == 0 && c.min[1] == 0 && c.min[2] == 0);
    CHECK(c.max[0] == 99 && c.max[1] == 49 && c.max[2] == 79);
    CHECK_NEAR(c.noise.factor_percent, 10.0, 0);
    CHECK(c.ellipsoid_count == 3);
    if (c.ellipsoid_count == 3) {
        const Ellipsoid *e = c.ellipsoids;
        CHECK_NEAR(e[0].center[0], 50, 0);
        CHECK_NEAR(e[0].center[1], 25, 0);
        CHECK_NEAR(e[0].center[2], 40, 0);
        CHECK_NEAR(e[0].semiaxis[0], 40, 0);
        CHECK_NEAR(e[0].semiaxis[1], 20, 0);
        CHECK_NEAR(e[0].semiaxis[2], 30, 0);
        CHECK_NEAR(e[0].center_density, 0.9, 0);
        CHECK_NEAR(e[0].border_density, 0.1, 0);
        CHECK_NEAR(e[0].noise_factor_percent, 0, 0);
        CHECK(e[0].line == 5);
        CHECK_NEAR(e[1].center_density, 1.0, 0);
        CHECK_NEAR(e[1].border_density, 0.25, 0);
        CHECK(e[1].line == 7);
        CHECK_NEAR(e[2].center_density, 1.0, 0);
        CHECK_NEAR(e[2].border_density, 0.0, 0);
        CHECK_NEAR(e[2].semiaxis[2], 5, 0);
        CHECK(e[2].line == 9);
    }
    cloud_desc_free(&c);
    check_empty(&c);
}

/* The smallest thesis file, and the same one spelt every way the lexer allows. */
static void test_thesis_spellings(void)
{
    static const char *const texts[] = {
        "cloud minimal coordinates <-5,0,2> maximal coordinates <5,10,12> "
        "ellipsoid center <0,5,7> semiaxis <4,4,4>",
        /* keywords split across lines, comments everywhere, no trailing newline */
        "# a cloud\ncloud # the keyword\nminimal\n\n coordinates# two words\n<-5 , 0,\n2>"
        "maximal #\n# more\ncoordinates<5,10,12>ellipsoid\ncenter\t<0,5,7>semiaxis<4,4,4># end",
        /* upper and mixed case */
        "CLOUD Minimal COORDINATES <-5,0,2> MaXiMaL coordinates <5,10,12> "
        "Ellipsoid CENTER <0,5,7> SemiAxis <4,4,4>\n",
        /* CRLF line endings */
        "cloud\r\nminimal coordinates <-5,0,2>\r\nmaximal coordinates <5,10,12>\r\n"
        "ellipsoid\r\ncenter <0,5,7>\r\nsemiaxis <4,4,4>\r\n",
        /* comments may hold any bytes */
        "cloud # caf\xc3\xa9 \x01\x7f\xff\n minimal coordinates <-5,0,2> maximal coordinates "
        "<5,10,12> ellipsoid center <0,5,7> semiaxis <4,4,4>",
        /* signed and redundant forms of the same integers */
        "cloud minimal coordinates <-5,+0,+2> maximal coordinates <5.0,1e1,12.> "
        "ellipsoid center <0,5,7> semiaxis <4,4,4>",
    };
    for (size_t i = 0; i < sizeof texts / sizeof texts[0]; i++) {
        CloudDesc c;
        Diagnostic d;
        CloudStatus status = parse(texts[i], &c, &d);
        CHECK(status == CLOUD_OK);
        if (status != CLOUD_OK) {
            fprintf(stderr, "  text %zu: %d:%d: %s\n", i, d.line, d.column, d.message);
            continue;
        }
        CHECK(c.min[0] == -5 && c.min[1] == 0 && c.min[2] == 2);
        CHECK(c.max[0] == 5 && c.max[1] == 10 && c.max[2] == 12);
        CHECK(c.ellipsoid_count == 1);
        CHECK_NEAR(c.ellipsoids[0].center[2], 7, 0);
        CHECK_NEAR(c.ellipsoids[0].semiaxis[1], 4, 0);
        CHECK_NEAR(c.ellipsoids[0].center_density, 1, 0);
        CHECK_NEAR(c.ellipsoids[0].border_density, 0, 0);
        check_defaults(&c.noise);
        cloud_desc_free(&c);
    }

    /* The NUL byte inside a comment, with an explicit length. */
    static const char with_nul[] = "cloud #\0x\nminimal coordinates <0,0,0> maximal coordinates "
                                   "<1,1,1>";
    CloudDesc c;
    Diagnostic d;
    CHECK(parse_n(with_nul, sizeof with_nul - 1, &c, &d) == CLOUD_OK);
    CHECK(c.max[2] == 1);
    cloud_desc_free(&c);
}

static void test_empty_cloud(void)
{
    CloudDesc c;
    Diagnostic d;
    CHECK(parse("cloud minimal coordinates <0,0,0> maximal coordinates <0,0,0>\n", &c, &d) ==
          CLOUD_OK);
    CHECK(c.ellipsoid_count == 0);
    CHECK(c.ellipsoids == NULL);
    CHECK(c.max[0] == 0);
    check_defaults(&c.noise);
    cloud_desc_free(&c);
    cloud_desc_free(NULL);
}

static void test_decimal_triples(void)
{
    CloudDesc c;
    Diagnostic d;
    CHECK(parse("cloud minimal coordinates <-10,-10,-10> maximal coordinates <10,10,10>\n"
                "ellipsoid center <-1.5,+2,.5e1> semiaxis <2.5,1E1,0.25>",
                &c, &d) == CLOUD_OK);
    CHECK(c.min[1] == -10);
    if (c.ellipsoid_count == 1) {
        CHECK_NEAR(c.ellipsoids[0].center[0], -1.5, 0);
        CHECK_NEAR(c.ellipsoids[0].center[1], 2, 0);
        CHECK_NEAR(c.ellipsoids[0].center[2], 5, 0);
        CHECK_NEAR(c.ellipsoids[0].semiaxis[0], 2.5, 0);
        CHECK_NEAR(c.ellipsoids[0].semiaxis[1], 10, 0);
        CHECK_NEAR(c.ellipsoids[0].semiaxis[2], 0.25, 0);
    }
    cloud_desc_free(&c);
}

static void test_extensions(void)
{
    CloudDesc c;
    Diagnostic d;
    CHECK(parse("cloud minimal coordinates <0,0,0> maximal coordinates <9,9,9>\n"
                "noise scale 12.5\n"
                "noise octaves 7\n"
                "noise interpolation Cubic\n"
                "noise smoothing\n"
                "noise seed 4294967295\n"
                "noise factor 12.5\n"
                "ellipsoid center <1,1,1> semiaxis <2,2,2> center density 0.5 border density 0.2 "
                "noise factor 30\n"
                "ellipsoid center <1,1,1> semiaxis <2,2,2> noise factor 0.5\n"
                "ellipsoid center <1,1,1> semiaxis <2,2,2>\n",
                &c, &d) == CLOUD_OK);
    CHECK_NEAR(c.noise.scale_voxels, 12.5, 0);
    CHECK(c.noise.octaves == 7);
    CHECK(c.noise.interpolation == NOISE_INTERP_CUBIC);
    CHECK(c.noise.smoothing == 1);
    CHECK(c.noise.seed == 4294967295u);
    CHECK_NEAR(c.noise.factor_percent, 12.5, 0);
    CHECK(c.ellipsoid_count == 3);
    if (c.ellipsoid_count == 3) {
        CHECK_NEAR(c.ellipsoids[0].noise_factor_percent, 30, 0);
        CHECK_NEAR(c.ellipsoids[0].center_density, 0.5, 0);
        CHECK_NEAR(c.ellipsoids[0].border_density, 0.2, 0);
        CHECK_NEAR(c.ellipsoids[1].noise_factor_percent, 0.5, 0);
        CHECK_NEAR(c.ellipsoids[2].noise_factor_percent, 0, 0);
    }
    cloud_desc_free(&c);

    /* `seed` alone is `noise seed`; the other interpolations; the bounds themselves. */
    CHECK(parse("cloud minimal coordinates <0,0,0> maximal coordinates <4095,0,0>\n"
                "seed 0 noise interpolation GRADIENT noise octaves 12 noise factor 0",
                &c, &d) == CLOUD_OK);
    CHECK(c.noise.seed == 0);
    CHECK(c.noise.interpolation == NOISE_INTERP_GRADIENT);
    CHECK(c.noise.octaves == 12);
    CHECK(c.max[0] == 4095);
    CHECK(c.noise.smoothing == 0);
    CHECK_NEAR(c.noise.scale_voxels, 32, 0);
    cloud_desc_free(&c);

    CHECK(parse("cloud minimal coordinates <0,0,0> maximal coordinates <1,1,1>\n"
                "noise interpolation cosine noise octaves 1 ellipsoid center <0,0,0> "
                "semiaxis <1e-3,1,1> center density 0 border density 1",
                &c, &d) == CLOUD_OK);
    CHECK(c.noise.interpolation == NOISE_INTERP_COSINE);
    CHECK(c.noise.octaves == 1);
    CHECK(c.noise.seed == 1);
    cloud_desc_free(&c);
}

/* Issue 15: the shape model, its defaults and every item. */
static void test_shape(void)
{
    CloudDesc c;
    Diagnostic d;
    CHECK(parse("cloud minimal coordinates <0,0,0> maximal coordinates <9,9,9>\n"
                "ellipsoid center <1,1,1> semiaxis <2,2,2>\n",
                &c, &d) == CLOUD_OK);
    CHECK(c.shape.kind == CLOUD_SHAPE_ELLIPSOIDS);
    CHECK_NEAR(c.shape.billows, 0.2, 0);
    CHECK_NEAR(c.shape.lobe_size_voxels, 0, 0);
    CHECK_NEAR(c.shape.roughness, 0.6, 0);
    CHECK(c.shape.has_base == 0);
    CHECK_NEAR(c.shape.wisps, 0.1, 0);
    CHECK_NEAR(c.shape.relief, 0, 0);
    CHECK_NEAR(c.shape.cover, 1, 0);
    CHECK_NEAR(c.shape.taper, 1, 0);
    CHECK_NEAR(c.shape.taper_height, 0.4, 0);
    cloud_desc_free(&c);

    /* The second round's items: relief, turrets, taper with and without its height. */
    CHECK(parse("cloud minimal coordinates <0,0,0> maximal coordinates <9,9,9>\n"
                "shape cumulus relief 1.3 turrets 0.625 taper 0.4 over 0.3 roughness 0.65\n"
                "ellipsoid center <1,1,1> semiaxis <2,2,2>\n",
                &c, &d) == CLOUD_OK);
    CHECK_NEAR(c.shape.relief, 1.3, 0);
    CHECK_NEAR(c.shape.cover, 0.625, 0);
    CHECK_NEAR(c.shape.taper, 0.4, 0);
    CHECK_NEAR(c.shape.taper_height, 0.3, 0);
    CHECK_NEAR(c.shape.roughness, 0.65, 0);
    CHECK(c.ellipsoid_count == 1);
    cloud_desc_free(&c);
    CHECK(parse("cloud minimal coordinates <0,0,0> maximal coordinates <9,9,9>\n"
                "shape cumulus taper 0.1 relief 2 turrets 1 wisps 0.2\n",
                &c, &d) == CLOUD_OK);
    CHECK_NEAR(c.shape.taper, 0.1, 0);
    CHECK_NEAR(c.shape.taper_height, 0.4, 0);
    CHECK_NEAR(c.shape.relief, 2, 0);
    CHECK_NEAR(c.shape.cover, 1, 0);
    CHECK_NEAR(c.shape.wisps, 0.2, 0);
    cloud_desc_free(&c);
    /* The other ends of the ranges are accepted too. */
    CHECK(parse("cloud minimal coordinates <0,0,0> maximal coordinates <9,9,9>\n"
                "shape cumulus relief 0.1 turrets 0.1 taper 1 over 0.05\n",
                &c, &d) == CLOUD_OK);
    CHECK_NEAR(c.shape.relief, 0.1, 0);
    CHECK_NEAR(c.shape.cover, 0.1, 0);
    CHECK_NEAR(c.shape.taper, 1, 0);
    CHECK_NEAR(c.shape.taper_height, 0.05, 0);
    cloud_desc_free(&c);
    CHECK(parse("cloud minimal coordinates <0,0,0> maximal coordinates <9,9,9>\n"
                "shape cumulus taper 0.1 over 1\n",
                &c, &d) == CLOUD_OK);
    CHECK_NEAR(c.shape.taper_height, 1, 0);
    cloud_desc_free(&c);

    CHECK(parse("cloud minimal coordinates <0,0,0> maximal coordinates <9,9,9>\n"
                "noise seed 3\n"
                "shape cumulus billows 0.35 lobe size 24 roughness 0.7 base -2.5 wisps 0.15\n"
                "noise octaves 4\n"
                "ellipsoid center <1,1,1> semiaxis <2,2,2>\n",
                &c, &d) == CLOUD_OK);
    CHECK(c.shape.kind == CLOUD_SHAPE_CUMULUS);
    CHECK_NEAR(c.shape.billows, 0.35, 0);
    CHECK_NEAR(c.shape.lobe_size_voxels, 24, 0);
    CHECK_NEAR(c.shape.roughness, 0.7, 0);
    CHECK(c.shape.has_base == 1);
    CHECK_NEAR(c.shape.base_y, -2.5, 0);
    CHECK_NEAR(c.shape.wisps, 0.15, 0);
    CHECK(c.noise.seed == 3 && c.noise.octaves == 4);
    CHECK(c.ellipsoid_count == 1);
    cloud_desc_free(&c);

    /* Items in any order, after other settings too; the bounds themselves; case. */
    CHECK(parse("cloud minimal coordinates <0,0,0> maximal coordinates <9,9,9>\n"
                "SHAPE Cumulus wisps 1 noise factor 5 billows 0 roughness 0.3 lobe size 2\n",
                &c, &d) == CLOUD_OK);
    CHECK(c.shape.kind == CLOUD_SHAPE_CUMULUS);
    CHECK_NEAR(c.shape.wisps, 1, 0);
    CHECK_NEAR(c.shape.billows, 0, 0);
    CHECK_NEAR(c.shape.roughness, 0.3, 0);
    CHECK_NEAR(c.shape.lobe_size_voxels, 2, 0);
    CHECK_NEAR(c.noise.factor_percent, 5, 0);
    CHECK(c.shape.has_base == 0);
    cloud_desc_free(&c);
    CHECK(parse("cloud minimal coordinates <0,0,0> maximal coordinates <9,9,9>\n"
                "shape cumulus billows 0.5 roughness 0.8 lobe size 4096 wisps 0 base 1e9",
                &c, &d) == CLOUD_OK);
    CHECK_NEAR(c.shape.billows, 0.5, 0);
    CHECK_NEAR(c.shape.base_y, 1e9, 0);
    cloud_desc_free(&c);
    CHECK(parse("cloud minimal coordinates <0,0,0> maximal coordinates <9,9,9>\nshape ellipsoids",
                &c, &d) == CLOUD_OK);
    CHECK(c.shape.kind == CLOUD_SHAPE_ELLIPSOIDS);
    cloud_desc_free(&c);
}

#define HEAD "cloud minimal coordinates <0,0,0> maximal coordinates <9,9,9>\n"
#define ELL "ellipsoid center <1,1,1> semiaxis <2,2,2>\n"
#define SYN CLOUD_ERR_SYNTAX
#define VAL CLOUD_ERR_VALUE

static const BadCase bad_cases[] = {
    /* truncated files, end of file in each place */
    {"", 1, 1, SYN, "not a cloud description: it must begin with 'cloud'"},
    {"root:x:0:0:root:/root:/bin/bash\n", 1, 1, SYN, "not a cloud description: it must begin with 'cloud'"},
    {"cloud", 1, 6, SYN, "expected 'minimal coordinates' after 'cloud', found end of file"},
    {"cloud minimal", 1, 14, SYN,
     "expected 'minimal coordinates' after 'cloud', found end of file"},
    {"cloud minimal coordinates\n", 2, 1, SYN,
     "expected '<' after 'minimal coordinates', found end of file"},
    {"cloud minimal coordinates <", 1, 28, SYN,
     "expected a number in the triple, found end of file"},
    {"cloud minimal coordinates <0", 1, 29, SYN,
     "expected ',' between the triple's numbers, found end of file"},
    {"cloud minimal coordinates <0,0,0", 1, 33, SYN,
     "expected '>' to close the triple, found end of file"},
    {"cloud minimal coordinates <0,0,0>", 1, 34, SYN,
     "expected 'maximal coordinates' after the minimal coordinates, found end of file"},
    {HEAD "noise", 2, 6, SYN,
     "expected factor, seed, octaves, scale, interpolation or smoothing after 'noise', "
     "found end of file"},
    {HEAD "noise factor", 2, 13, SYN, "expected a number for the noise factor, found end of file"},
    {HEAD "ellipsoid", 2, 10, SYN, "expected 'center' after 'ellipsoid', found end of file"},
    {HEAD "ellipsoid center <1,1,1>\n", 3, 1, SYN,
     "expected 'semiaxis' after the center triple, found end of file"},
    {HEAD ELL "center", 3, 7, SYN,
     "expected 'center density' after the semiaxis triple, found end of file"},
    {HEAD ELL "border density", 3, 15, SYN,
     "expected a number for the border density, found end of file"},
    {HEAD ELL "noise", 3, 6, SYN, "expected 'noise factor', found end of file"},
    /* the grammar */
    {"clouds", 1, 1, SYN, "not a cloud description: it must begin with 'cloud'"},
    {"cloud minimal coordinate <0,0,0>", 1, 15, SYN,
     "expected 'minimal coordinates' after 'cloud', found 'coordinate'"},
    {"cloud minimal coordinates <0,,0,0>", 1, 30, SYN,
     "expected a number in the triple, found ','"},
    {"cloud minimal coordinates <0,0 0>", 1, 32, SYN,
     "expected ',' between the triple's numbers, found '0'"},
    {"cloud minimal coordinates <0,0,0,0>", 1, 33, SYN,
     "expected '>' to close the triple, found ','"},
    {"cloud minimal coordinates <0,0,0\n\nmaximal coordinates <1,1,1>", 3, 1, SYN,
     "expected '>' to close the triple opened at line 1, found 'maximal'"},
    {"cloud minimal coordinates <0,0,0> ellipsoid", 1, 35, SYN,
     "expected 'maximal coordinates' after the minimal coordinates, found 'ellipsoid'"},
    {HEAD "noise colour 3", 2, 7, SYN,
     "expected factor, seed, octaves, scale, interpolation or smoothing after 'noise', "
     "found 'colour'"},
    {HEAD "noise octaves 2.5", 2, 15, SYN,
     "expected an integer for the noise octaves, found '2.5'"},
    {HEAD "seed 1e3", 2, 6, SYN, "expected an integer for the noise seed, found '1e3'"},
    {HEAD "noise interpolation linear", 2, 21, SYN,
     "expected 'cosine', 'cubic' or 'gradient' after 'noise interpolation', found 'linear'"},
    {HEAD "noise octaves 3\nnoise scale 2\nnoise octaves 4", 4, 1, SYN,
     "'noise octaves' given twice (first at line 2)"},
    {HEAD "seed 3\n  noise seed 4", 3, 3, SYN, "'noise seed' given twice (first at line 2)"},
    {HEAD "noise smoothing noise smoothing", 2, 17, SYN,
     "'noise smoothing' given twice (first at line 2)"},
    {HEAD "noise factor 1 noise factor 2", 2, 16, SYN,
     "'noise factor' given twice (first at line 2)"},
    {HEAD "ellipsoid semiaxis <1,1,1>", 2, 11, SYN,
     "expected 'center' after 'ellipsoid', found 'semiaxis'"},
    {HEAD "ellipsoid center <1,1,1> <2,2,2>", 2, 26, SYN,
     "expected 'semiaxis' after the center triple, found '<'"},
    {HEAD "ellipsoid center \"a\"", 2, 18, SYN, "expected '<' after 'center', found '\"a\"'"},
    {HEAD ELL "center dens 0.5", 3, 8, SYN,
     "expected 'center density' after the semiaxis triple, found 'dens'"},
    {HEAD ELL "center density ellipsoid", 3, 16, SYN,
     "expected a number for the center density, found 'ellipsoid'"},
    {HEAD ELL "border density 0 center density 1", 3, 18, SYN,
     "expected 'ellipsoid' or end of file, found 'center'"},
    {HEAD ELL "noise seed 3", 3, 1, SYN, "'noise seed' must come before the first ellipsoid"},
    {HEAD ELL "noise factor 1 noise factor 2", 3, 16, SYN,
     "expected 'ellipsoid' or end of file, found 'noise'"},
    {HEAD ELL "foo", 3, 1, SYN, "expected 'ellipsoid' or end of file, found 'foo'"},
    {HEAD ELL "ellipsoid center <1,1,1> semiaxis <2,2,2> 5", 3, 43, SYN,
     "expected 'ellipsoid' or end of file, found '5'"},
    {HEAD "foo", 2, 1, SYN, "expected a noise setting, 'ellipsoid' or end of file, found 'foo'"},
    {HEAD "abcdefghijklmnopqrstuvwxyzabc", 2, 1, SYN,
     "expected a noise setting, 'ellipsoid' or end of file, found 'abcdefghijklmnopqrstuvwx...'"},
    /* bytes the lexer refuses */
    {HEAD "ellipsoid @", 2, 11, SYN, "unexpected character '@'"},
    {"cloud minimal coordinates <0,-,0>", 1, 30, SYN, "unexpected character '-'"},
    {"cloud\x01", 1, 6, SYN, "unexpected control byte 0x01"},
    {"cloud\f minimal", 1, 6, SYN, "unexpected control byte 0x0C"},
    {"cloud \xc3\xa9t\xc3\xa9", 1, 7, SYN,
     "unexpected non-ASCII byte 0xC3 (allowed only in comments and quoted names)"},
    {HEAD "ellipsoid \"abc", 2, 11, SYN, "unfinished quoted name (it must end on its line)"},
    {HEAD "ellipsoid \"a\\n\"", 2, 13, SYN,
     "unknown escape '\\n' in a quoted name (only \\\" and \\\\)"},
    /* numbers */
    {"cloud minimal coordinates <0,1e999,0>", 1, 30, VAL, "number out of range"},
    {HEAD "noise scale -1e400", 2, 13, VAL, "number out of range"},
    {"cloud minimal coordinates <99999999999999999999,0,0>", 1, 28, VAL,
     "the minimal x coordinate must be between -1000000000 and 1000000000, not "
     "99999999999999999999"},
    /* semantics */
    {"cloud minimal coordinates <0,1.5,0>", 1, 30, VAL,
     "minimal coordinates must be integers, not 1.5"},
    {"cloud minimal coordinates <0,0,0> maximal coordinates <1,1,2.5>", 1, 60, VAL,
     "maximal coordinates must be integers, not 2.5"},
    {"cloud minimal coordinates <0,10,0>\nmaximal coordinates <9,5,9>", 2, 24, VAL,
     "minimal y coordinate 10 is greater than maximal y coordinate 5"},
    {"cloud minimal coordinates <0,0,3>\nmaximal coordinates <9,9,-3>", 2, 26, VAL,
     "minimal z coordinate 3 is greater than maximal z coordinate -3"},
    {"cloud minimal coordinates <0,0,0>\nmaximal coordinates <4096,1,1>", 2, 22, VAL,
     "the grid is 4097 voxels along x (limit is 4096)"},
    {HEAD "noise factor -5", 2, 14, VAL, "noise factor must be 0 or more, not -5"},
    {HEAD "noise octaves 13", 2, 15, VAL, "noise octaves must be between 1 and 12, not 13"},
    {HEAD "noise octaves 0", 2, 15, VAL, "noise octaves must be between 1 and 12, not 0"},
    {HEAD "noise seed 4294967296", 2, 12, VAL,
     "noise seed must be between 0 and 4294967295, not 4294967296"},
    {HEAD "seed -1", 2, 6, VAL, "noise seed must be between 0 and 4294967295, not -1"},
    {HEAD "noise scale 0", 2, 13, VAL, "noise scale must be positive, not 0"},
    {HEAD "ellipsoid center <1,1,1> semiaxis <1,0,1>", 2, 38, VAL,
     "the y semi-axis must be positive, not 0"},
    {HEAD "ellipsoid center <1,1,1> semiaxis <1,1,-2.5>", 2, 40, VAL,
     "the z semi-axis must be positive, not -2.5"},
    {HEAD ELL "center density 1.5", 3, 16, VAL, "center density must be between 0 and 1, not 1.5"},
    {HEAD ELL "border density -0.1", 3, 16, VAL,
     "border density must be between 0 and 1, not -0.1"},
    {HEAD ELL "noise factor -1", 3, 14, VAL, "noise factor must be 0 or more, not -1"},
    /* issue 15: the shape model */
    {HEAD "shape", 2, 6, SYN, "expected 'ellipsoids' or 'cumulus' after 'shape', found end of file"},
    {HEAD "shape stratus", 2, 7, SYN,
     "expected 'ellipsoids' or 'cumulus' after 'shape', found 'stratus'"},
    {HEAD "shape cumulus\nshape ellipsoids", 3, 1, SYN, "'shape' given twice (first at line 2)"},
    {HEAD "billows 0.3", 2, 1, SYN, "'billows' must follow 'shape cumulus'"},
    {HEAD "shape ellipsoids base 3", 2, 18, SYN, "'base' must follow 'shape cumulus'"},
    {HEAD ELL "shape cumulus", 3, 1, SYN, "'shape' must come before the first ellipsoid"},
    {HEAD "shape cumulus billows", 2, 22, SYN, "expected a number for the billows, found end of file"},
    {HEAD "shape cumulus lobe 3", 2, 20, SYN, "expected 'lobe size', found '3'"},
    {HEAD "shape cumulus billows 0.2\n wisps 0.1 billows 0.3", 3, 12, SYN,
     "'billows' given twice (first at line 2)"},
    {HEAD "shape cumulus billows 0.6", 2, 23, VAL, "billows must be between 0 and 0.5, not 0.6"},
    {HEAD "shape cumulus billows -0.1", 2, 23, VAL, "billows must be between 0 and 0.5, not -0.1"},
    {HEAD "shape cumulus lobe size 1.5", 2, 25, VAL,
     "lobe size must be between 2 and 4096, not 1.5"},
    {HEAD "shape cumulus lobe size 5000", 2, 25, VAL,
     "lobe size must be between 2 and 4096, not 5000"},
    {HEAD "shape cumulus roughness 0.9", 2, 25, VAL,
     "roughness must be between 0.3 and 0.8, not 0.9"},
    {HEAD "shape cumulus roughness 0.2", 2, 25, VAL,
     "roughness must be between 0.3 and 0.8, not 0.2"},
    {HEAD "shape cumulus base 2e9", 2, 20, VAL,
     "base must be between -1000000000 and 1000000000, not 2e9"},
    {HEAD "shape cumulus wisps 1.5", 2, 21, VAL, "wisps must be between 0 and 1, not 1.5"},
    {HEAD "shape cumulus wisps x", 2, 21, SYN, "expected a number for the wisps, found 'x'"},
    {HEAD "shape cumulus relief 2.5", 2, 22, VAL, "relief must be between 0.1 and 2, not 2.5"},
    {HEAD "shape cumulus relief 0", 2, 22, VAL, "relief must be between 0.1 and 2, not 0"},
    {HEAD "shape cumulus turrets 0.05", 2, 23, VAL, "turrets must be between 0.1 and 1, not 0.05"},
    {HEAD "shape cumulus taper 1.5", 2, 21, VAL, "taper must be between 0.1 and 1, not 1.5"},
    {HEAD "shape cumulus taper 0.5 over 2", 2, 30, VAL,
     "taper height must be between 0.05 and 1, not 2"},
    {HEAD "shape cumulus taper 0.5 over", 2, 29, SYN,
     "expected a number for the taper height, found end of file"},
    {HEAD "shape cumulus relief 1 turrets 0.5 relief 1", 2, 36, SYN,
     "'relief' given twice (first at line 2)"},
    {HEAD "turrets 0.5", 2, 1, SYN, "'turrets' must follow 'shape cumulus'"},
    /* The new items' other limits, 'over' out of place, and items out of place. */
    {HEAD "shape cumulus relief 2.0000001", 2, 22, VAL,
     "relief must be between 0.1 and 2, not 2.0000001"},
    {HEAD "shape cumulus relief nan", 2, 22, SYN, "expected a number for the relief, found 'nan'"},
    {HEAD "shape cumulus turrets 1.5", 2, 23, VAL, "turrets must be between 0.1 and 1, not 1.5"},
    {HEAD "shape cumulus taper 0.09", 2, 21, VAL, "taper must be between 0.1 and 1, not 0.09"},
    {HEAD "shape cumulus taper 0.5 over 0.049", 2, 30, VAL,
     "taper height must be between 0.05 and 1, not 0.049"},
    {HEAD "shape cumulus taper 0.5 over\nellipsoid center <1,1,1> semiaxis <1,1,1>", 3, 1, SYN,
     "expected a number for the taper height, found 'ellipsoid'"},
    {HEAD "shape cumulus taper 0.5 over 0.3\n  taper 0.6", 3, 3, SYN,
     "'taper' given twice (first at line 2)"},
    {HEAD "shape cumulus taper 0.5 over 0.3 over 0.3", 2, 34, SYN,
     "expected a noise setting, 'ellipsoid' or end of file, found 'over'"},
    {HEAD "shape cumulus over 0.5", 2, 15, SYN,
     "expected a noise setting, 'ellipsoid' or end of file, found 'over'"},
    {HEAD "relief 1 shape cumulus", 2, 1, SYN, "'relief' must follow 'shape cumulus'"},
    {HEAD "shape ellipsoids taper 0.5", 2, 18, SYN, "'taper' must follow 'shape cumulus'"},
    {HEAD "shape cumulus\nellipsoid center <1,1,1> semiaxis <1,1,1>\nrelief 1", 4, 1, SYN,
     "expected 'ellipsoid' or end of file, found 'relief'"},
    /* CRLF: columns count from the LF */
    {"cloud\r\nminimal coordinates <0,0,0>\r\nmaximal coordinates <1,1\r\n", 4, 1, SYN,
     "expected ',' between the triple's numbers, found end of file"},
};

static void test_bad_table(void)
{
    size_t count = sizeof bad_cases / sizeof bad_cases[0];
    CHECK(count >= 30);
    for (size_t i = 0; i < count; i++) {
        const BadCase *b = &bad_cases[i];
        CloudDesc c;
        Diagnostic d;
        CloudStatus status = parse(b->text, &c, &d);
        check_bad_case(i, b, status, &d, "t.cloud");
        check_empty(&c);
        check_defaults(&c.noise);
        cloud_desc_free(&c);
    }
}

static void test_bytes(void)
{
    CloudDesc c;
    Diagnostic d;
    /* A NUL byte outside a comment. */
    static const char nul[] = "cloud minimal\0 coordinates";
    CHECK(parse_n(nul, sizeof nul - 1, &c, &d) == CLOUD_ERR_SYNTAX);
    CHECK_STR(d.message, "unexpected NUL byte");
    CHECK(d.line == 1 && d.column == 14);
    check_empty(&c);

    /* Text that is not NUL-terminated: only `length` bytes count. */
    static const char cut[] = "cloud minimal coordinates <0,0,0> maximal coordinates <1,1,1>x";
    CHECK(parse_n(cut, sizeof cut - 2, &c, &d) == CLOUD_OK);
    cloud_desc_free(&c);

    /* A token longer than the limit. */
    size_t n = 5000;
    char *text = malloc(n + 7);
    if (text) {
        memcpy(text, "cloud ", 6);
        memset(text + 6, 'a', n);
        text[6 + n] = '\0';
        CHECK(parse(text, &c, &d) == CLOUD_ERR_LIMIT);
        CHECK_STR(d.message, "token is too long (limit is 4096 bytes)");
        CHECK(d.line == 1 && d.column == 7);
        check_empty(&c);
        free(text);
    }
}

static void test_ellipsoid_limit(void)
{
    static const char head[] = HEAD;
    static const char one[] = "ellipsoid center <1,1,1> semiaxis <2,2,2>\n";
    size_t count = CLOUD_DESC_MAX_ELLIPSOIDS + 1;
    size_t length = sizeof head - 1 + count * (sizeof one - 1);
    char *text = malloc(length + 1);
    if (!text)
        return;
    memcpy(text, head, sizeof head - 1);
    for (size_t i = 0; i < count; i++)
        memcpy(text + sizeof head - 1 + i * (sizeof one - 1), one, sizeof one - 1);
    text[length] = '\0';

    CloudDesc c;
    Diagnostic d;
    /* Exactly the limit reads... */
    CHECK(parse_n(text, length - (sizeof one - 1), &c, &d) == CLOUD_OK);
    CHECK(c.ellipsoid_count == CLOUD_DESC_MAX_ELLIPSOIDS);
    if (c.ellipsoid_count == CLOUD_DESC_MAX_ELLIPSOIDS)
        CHECK(c.ellipsoids[CLOUD_DESC_MAX_ELLIPSOIDS - 1].line == CLOUD_DESC_MAX_ELLIPSOIDS + 1);
    cloud_desc_free(&c);
    /* ...one more does not. */
    CHECK(parse_n(text, length, &c, &d) == CLOUD_ERR_LIMIT);
    CHECK_STR(d.message, "too many ellipsoids (limit is 100000)");
    CHECK(d.line == CLOUD_DESC_MAX_ELLIPSOIDS + 2 && d.column == 1);
    check_empty(&c);
    free(text);
}

static void test_load(void)
{
    char path[] = "/tmp/test_cloud_desc_XXXXXX";
    CloudDesc c;
    Diagnostic d;
    FILE *f = NULL;
    int fd = mkstemp(path);
    if (fd >= 0)
        f = fdopen(fd, "w");
    CHECK(f != NULL);
    if (f) {
        fputs("cloud minimal coordinates <0,0,0> maximal coordinates <3,3,3>\n" ELL, f);
        fclose(f);
        CHECK(cloud_desc_load(path, &c, &d) == CLOUD_OK);
        CHECK(c.ellipsoid_count == 1);
        cloud_desc_free(&c);
        remove(path);
    }
    CHECK(cloud_desc_load("/nonexistent/dir/x.cloud", &c, &d) == CLOUD_ERR_IO);
    CHECK_STR(d.path, "/nonexistent/dir/x.cloud");
    check_empty(&c);
}

int main(void)
{
    test_thesis_full();
    test_thesis_spellings();
    test_empty_cloud();
    test_decimal_triples();
    test_extensions();
    test_shape();
    test_bad_table();
    test_bytes();
    test_ellipsoid_limit();
    test_load();
    CHECK_DONE();
}
