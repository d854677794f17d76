/* test_scene_file.c — the `.scene` parser (grammars/scene.ebnf): valid files in several
 * spellings with every value checked, the defaults, manifest names taken relative to the
 * scene file, the cloud limit, a table of malformed inputs with the exact message, line and
 * column, and that a failure leaves the output empty. argv[1], when given, is the bundled
 * examples/valley.scene, which must load.
 */
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "check.h"
#include "bad_case.h"
#include "scene_file.h"

static CloudStatus parse_at(const char *path, const char *text, SceneDesc *s, Diagnostic *d)
{
    return scene_desc_parse(path, text, strlen(text), s, d);
}

static CloudStatus parse(const char *text, SceneDesc *s, Diagnostic *d)
{
    return parse_at("t.scene", text, s, d);
}

static int triple_is(const double v[3], double x, double y, double z)
{
    return v[0] == x && v[1] == y && v[2] == z;
}

/* The defaults of the optional items. */
static void check_option_defaults(const SceneDesc *s)
{
    CHECK(s->window_width == 1280 && s->window_height == 720);
    CHECK(triple_is(s->observer, 0, 0, 0));
    CHECK_NEAR(s->heading_deg, 0, 0);
    CHECK_NEAR(s->pitch_deg, 0, 0);
    CHECK(triple_is(s->sky_horizon, 0.75, 0.85, 0.95));
    CHECK(triple_is(s->sky_zenith, 0.25, 0.45, 0.8));
}

/* What scene_desc_init leaves, and what a failed parse must leave. */
static void check_empty(const SceneDesc *s)
{
    CHECK(s->terrain_size == 0);
    CHECK_NEAR(s->terrain_spacing, 0, 0);
    CHECK_NEAR(s->height_scale, 40, 0);
    CHECK(s->terrain_seed == 1);
    CHECK(triple_is(s->light_vector, 0, 0, 0));
    CHECK(s->clouds == NULL);
    CHECK(s->cloud_count == 0);
    check_option_defaults(s);
}

static void test_init(void)
{
    SceneDesc s;
    scene_desc_init(&s);
    check_empty(&s);
    scene_desc_free(&s);
    check_empty(&s);
    scene_desc_free(NULL);
}

/* Only the required items: everything else keeps its default, no clouds. */
static void test_minimal(void)
{
    SceneDesc s;
    Diagnostic d;
    CHECK(parse("scene terrain size 2 spacing 0.5 sun <0,-1,0>", &s, &d) == CLOUD_OK);
    CHECK(d.status == CLOUD_OK);
    CHECK(s.terrain_size == 2);
    CHECK_NEAR(s.terrain_spacing, 0.5, 0);
    CHECK_NEAR(s.height_scale, 40, 0);
    CHECK(s.terrain_seed == 1);
    CHECK(triple_is(s.light_vector, 0, -1, 0));
    CHECK(s.cloud_count == 0);
    CHECK(s.clouds == NULL);
    check_option_defaults(&s);
    scene_desc_free(&s);
    check_empty(&s);

    /* The limits themselves are allowed. */
    CHECK(parse("scene terrain size 1025 spacing 1e-3 height 0 seed 4294967295 sun <0,-1e-9,0>\n"
                "window 16x16384 observer <-5,0,1e6> heading -720 pitch -89",
                &s, &d) == CLOUD_OK);
    CHECK(s.terrain_size == 1025);
    CHECK_NEAR(s.terrain_spacing, 1e-3, 0);
    CHECK_NEAR(s.height_scale, 0, 0);
    CHECK(s.terrain_seed == 4294967295u);
    CHECK(s.window_width == 16 && s.window_height == 16384);
    CHECK(triple_is(s.observer, -5, 0, 1e6));
    CHECK_NEAR(s.heading_deg, -720, 0);
    CHECK_NEAR(s.pitch_deg, -89, 0);
    scene_desc_free(&s);

    CHECK(parse("scene terrain size 3 spacing 1 seed 0 sun <0,-1,0> window 16384 x 16 "
                "observer <0,0,0> pitch 89 sky horizon <0,0,0> zenith <1,1,1>",
                &s, &d) == CLOUD_OK);
    CHECK(s.terrain_seed == 0);
    CHECK_NEAR(s.height_scale, 40, 0);
    CHECK(s.window_width == 16384 && s.window_height == 16);
    CHECK_NEAR(s.heading_deg, 0, 0);
    CHECK_NEAR(s.pitch_deg, 89, 0);
    CHECK(triple_is(s.sky_horizon, 0, 0, 0));
    CHECK(triple_is(s.sky_zenith, 1, 1, 1));
    scene_desc_free(&s);
}

/* One scene spelt every way the grammar and the lexer allow. */
static void test_spellings(void)
{
    static const char *const texts[] = {
        "# a scene\n"
        "scene\n"
        "terrain size 96 spacing 16 height 60 seed 7\n"
        "sun <1, -2, 1>\n"
        "window 1024x768\n"
        "observer <760, 4, 0> heading 30 pitch 10.5\n"
        "sky horizon <0.7, 0.8, 0.9> zenith <0.2, 0.4, 0.75>\n"
        "cloud a/a.views position <100, 300, 200>\n"
        "cloud \"b c/b.views\" position <-1.5, 250, 1e3>\n",
        /* one line, options in another order, `1024 x 768`, no trailing newline */
        "scene terrain size 96 spacing 16 height 60 seed 7 sun <1,-2,1> "
        "sky horizon <0.7,0.8,0.9> zenith <0.2,0.4,0.75> observer <760,4,0> heading 30 "
        "pitch 10.5 window 1024 x 768 cloud a/a.views position <100,300,200> "
        "cloud \"b c/b.views\" position <-1.5,250,1e3>",
        /* upper and mixed case, comments and newlines everywhere, CRLF */
        "SCENE # the scene\r\nTerrain\r\n  SIZE\t96 # points\r\nSpacing 16.0 Height 6e1 SEED 7\r\n"
        "Sun<+1,-2,1.>\r\nObserver<760,4,0>Pitch 10.5   # no heading: 0\r\n"
        "Window 1024X768 SKY\r\nHORIZON <.7,.8,.9>\r\n#\r\nZenith<0.2,0.4,0.75>\r\n"
        "Cloud a/a.views# bare name ends at a comment\r\nPosition<100,300,200>\r\n"
        "CLOUD \"b c/b.views\"POSITION<-1.5,250,1000>",
    };
    for (size_t i = 0; i < sizeof texts / sizeof texts[0]; i++) {
        SceneDesc s;
        Diagnostic d;
        CloudStatus status = parse(texts[i], &s, &d);
        CHECK(status == CLOUD_OK);
        if (status != CLOUD_OK) {
            fprintf(stderr, "  text %zu: %d:%d: %s\n", i, d.line, d.column, d.message);
            continue;
        }
        CHECK(s.terrain_size == 96);
        CHECK_NEAR(s.terrain_spacing, 16, 0);
        CHECK_NEAR(s.height_scale, 60, 0);
        CHECK(s.terrain_seed == 7);
        CHECK(triple_is(s.light_vector, 1, -2, 1));
        CHECK(s.window_width == 1024 && s.window_height == 768);
        CHECK(triple_is(s.observer, 760, 4, 0));
        CHECK_NEAR(s.heading_deg, i == 2 ? 0 : 30, 0);
        CHECK_NEAR(s.pitch_deg, 10.5, 0);
        CHECK(triple_is(s.sky_horizon, 0.7, 0.8, 0.9));
        CHECK(triple_is(s.sky_zenith, 0.2, 0.4, 0.75));
        CHECK(s.cloud_count == 2);
        if (s.cloud_count == 2) {
            CHECK_STR(s.clouds[0].manifest, "a/a.views");
            CHECK_STR(s.clouds[0].manifest_path, "a/a.views");
            CHECK(triple_is(s.clouds[0].position, 100, 300, 200));
            CHECK(s.clouds[0].line == (i == 0 ? 8 : i == 1 ? 1 : 11));
            CHECK_STR(s.clouds[1].manifest, "b c/b.views");
            CHECK_STR(s.clouds[1].manifest_path, "b c/b.views");
            CHECK(triple_is(s.clouds[1].position, -1.5, 250, 1000));
            CHECK(s.clouds[1].line == (i == 0 ? 9 : i == 1 ? 1 : 13));
        }
        scene_desc_free(&s);
        check_empty(&s);
    }
}

/* Each option alone, the others at their defaults. */
static void test_options_alone(void)
{
    SceneDesc s;
    Diagnostic d;
#define BASE "scene terrain size 10 spacing 2 sun <0,-1,0>\n"
    CHECK(parse(BASE "window 640x480", &s, &d) == CLOUD_OK);
    CHECK(s.window_width == 640 && s.window_height == 480);
    CHECK(triple_is(s.observer, 0, 0, 0));
    CHECK(triple_is(s.sky_zenith, 0.25, 0.45, 0.8));
    scene_desc_free(&s);

    CHECK(parse(BASE "observer <1,2,3> heading 90", &s, &d) == CLOUD_OK);
    CHECK(triple_is(s.observer, 1, 2, 3));
    CHECK_NEAR(s.heading_deg, 90, 0);
    CHECK_NEAR(s.pitch_deg, 0, 0);
    CHECK(s.window_width == 1280 && s.window_height == 720);
    scene_desc_free(&s);

    CHECK(parse(BASE "sky horizon <1,0.5,0> zenith <0,0.5,1> cloud x.views position <0,0,0>", &s,
                &d) == CLOUD_OK);
    CHECK(triple_is(s.sky_horizon, 1, 0.5, 0));
    CHECK(triple_is(s.sky_zenith, 0, 0.5, 1));
    CHECK(triple_is(s.observer, 0, 0, 0));
    CHECK(s.cloud_count == 1);
    scene_desc_free(&s);

    /* A keyword-like manifest name is a name where the grammar wants one. */
    CHECK(parse(BASE "cloud cloud position <1,2,3> cloud position position <4,5,6>", &s, &d) ==
          CLOUD_OK);
    CHECK(s.cloud_count == 2);
    if (s.cloud_count == 2) {
        CHECK_STR(s.clouds[0].manifest, "cloud");
        CHECK_STR(s.clouds[1].manifest, "position");
        CHECK(triple_is(s.clouds[1].position, 4, 5, 6));
    }
    scene_desc_free(&s);
#undef BASE
}

static void test_paths(void)
{
    static const struct {
        const char *path, *name, *manifest, *manifest_path;
    } cases[] = {
        {"examples/valley.scene", "cumulus-views/cumulus.views", "cumulus-views/cumulus.views",
         "examples/cumulus-views/cumulus.views"},
        {"dir/x.scene", "/abs/c.views", "/abs/c.views", "/abs/c.views"},
        {"dir/x.scene", "\"my sets/c.views\"", "my sets/c.views", "dir/my sets/c.views"},
        {"dir/x.scene", "\"a\\\"b\\\\c\"", "a\"b\\c", "dir/a\"b\\c"},
        {"dir/x.scene", "\"caf\xc3\xa9 <1>.views\"", "caf\xc3\xa9 <1>.views",
         "dir/caf\xc3\xa9 <1>.views"},
        {"dir/x.scene", "../sets/c,1>.views", "../sets/c,1>.views", "dir/../sets/c,1>.views"},
        {"/a/b/x.scene", "c.views", "c.views", "/a/b/c.views"},
        {"x.scene", "c.views", "c.views", "c.views"},
        {"-", "sub/c.views", "sub/c.views", "sub/c.views"},
        {"<stdin>", "c.views", "c.views", "c.views"},
    };
    for (size_t i = 0; i < sizeof cases / sizeof cases[0]; i++) {
        char text[512];
        snprintf(text, sizeof text,
                 "scene terrain size 4 spacing 1 sun <0,-1,0> cloud %s position <1,2,3>",
                 cases[i].name);
        SceneDesc s;
        Diagnostic d;
        CloudStatus status = parse_at(cases[i].path, text, &s, &d);
        CHECK(status == CLOUD_OK);
        if (status != CLOUD_OK) {
            fprintf(stderr, "  case %zu: %d:%d: %s\n", i, d.line, d.column, d.message);
            continue;
        }
        CHECK(s.cloud_count == 1);
        if (s.cloud_count == 1) {
            CHECK_STR(s.clouds[0].manifest, cases[i].manifest);
            CHECK_STR(s.clouds[0].manifest_path, cases[i].manifest_path);
            CHECK(triple_is(s.clouds[0].position, 1, 2, 3));
        }
        scene_desc_free(&s);
    }
}

/* SCENE_MAX_CLOUDS clouds read; one more is refused at its `cloud`, and the output is empty. */
static void test_cloud_limit(void)
{
    const char *head = "scene terrain size 4 spacing 1 sun <0,-1,0>\n";
    const char *line = "cloud c.views position <0,300,0>\n";
    size_t size = strlen(head) + (SCENE_MAX_CLOUDS + 1) * strlen(line) + 1;
    char *text = malloc(size);
    CHECK(text != NULL);
    if (!text)
        return;
    strcpy(text, head);
    size_t at = strlen(head);
    for (int i = 0; i < SCENE_MAX_CLOUDS; i++) {
        memcpy(text + at, line, strlen(line));
        at += strlen(line);
    }
    text[at] = '\0';

    SceneDesc s;
    Diagnostic d;
    CHECK(parse(text, &s, &d) == CLOUD_OK);
    CHECK(s.cloud_count == SCENE_MAX_CLOUDS);
    if (s.cloud_count == SCENE_MAX_CLOUDS) {
        CHECK(s.clouds[SCENE_MAX_CLOUDS - 1].line == SCENE_MAX_CLOUDS + 1);
        CHECK_STR(s.clouds[SCENE_MAX_CLOUDS - 1].manifest, "c.views");
    }
    scene_desc_free(&s);

    memcpy(text + at, line, strlen(line) + 1);
    CHECK(parse(text, &s, &d) == CLOUD_ERR_LIMIT);
    CHECK(d.status == CLOUD_ERR_LIMIT);
    CHECK(d.line == SCENE_MAX_CLOUDS + 2 && d.column == 1);
    CHECK_STR(d.message, "more than 1000 clouds in one scene");
    check_empty(&s);
    scene_desc_free(&s);
    free(text);
}


#define S1 "scene terrain size 8 spacing 4\n"
#define S2 S1 "sun <1,-2,1>\n"
#define CL "cloud a.views position <0,300,0>\n"
#define SYN CLOUD_ERR_SYNTAX
#define VAL CLOUD_ERR_VALUE

static const BadCase bad_cases[] = {
    /* truncated files, end of file in each place */
    {"", 1, 1, SYN, "not a scene file: it must begin with 'scene'"},
    {"scene", 1, 6, SYN, "expected 'terrain' after 'scene', found end of file"},
    {"scene terrain", 1, 14, SYN, "expected 'size' after 'terrain', found end of file"},
    {"scene terrain size", 1, 19, SYN,
     "expected an integer for the terrain size, found end of file"},
    {"scene terrain size 8", 1, 21, SYN,
     "expected 'spacing' after the terrain size, found end of file"},
    {"scene terrain size 8 spacing", 1, 29, SYN,
     "expected a number for the terrain spacing, found end of file"},
    {S1, 2, 1, SYN, "expected 'sun' after the terrain, found end of file"},
    {S1 "height", 2, 7, SYN, "expected a number for the terrain height, found end of file"},
    {S1 "seed", 2, 5, SYN, "expected an integer for the terrain seed, found end of file"},
    {S1 "sun", 2, 4, SYN, "expected '<' after 'sun', found end of file"},
    {S1 "sun <1,-2", 2, 10, SYN, "expected ',' between the triple's numbers, found end of file"},
    {S2 "window", 3, 7, SYN, "expected an integer for the window width, found end of file"},
    {S2 "window 800", 3, 11, SYN,
     "expected 'x' between the window's width and height, found end of file"},
    {S2 "window 800x", 3, 12, SYN, "expected an integer for the window height, found end of file"},
    {S2 "observer", 3, 9, SYN, "expected '<' after 'observer', found end of file"},
    {S2 "observer <0,0,0> heading", 3, 25, SYN,
     "expected a number for the heading, found end of file"},
    {S2 "observer <0,0,0> pitch", 3, 23, SYN, "expected a number for the pitch, found end of file"},
    {S2 "sky", 3, 4, SYN, "expected 'horizon', 'preetham' or 'uniform' after 'sky', found end of file"},
    {S2 "sky horizon <0,0,0>", 3, 20, SYN,
     "expected 'zenith' after the horizon colour, found end of file"},
    {S2 "sky horizon <0,0,0> zenith", 3, 27, SYN, "expected '<' after 'zenith', found end of file"},
    {S2 "cloud", 3, 6, SYN, "expected the manifest name after 'cloud', found end of file"},
    {S2 "cloud a.views", 3, 14, SYN,
     "expected 'position' after the manifest name, found end of file"},
    {S2 "cloud a.views position", 3, 23, SYN, "expected '<' after 'position', found end of file"},
    /* the grammar */
    {"scenery", 1, 1, SYN, "not a scene file: it must begin with 'scene'"},
    {"scene size 8", 1, 7, SYN, "expected 'terrain' after 'scene', found 'size'"},
    {"scene terrain 8", 1, 15, SYN, "expected 'size' after 'terrain', found '8'"},
    {"scene terrain size eight", 1, 20, SYN,
     "expected an integer for the terrain size, found 'eight'"},
    {"scene terrain size 8 height 2 spacing 4", 1, 22, SYN,
     "expected 'spacing' after the terrain size, found 'height'"},
    {S1 "seed 3 height 2 sun <0,-1,0>", 2, 8, SYN,
     "expected 'sun' after the terrain, found 'height'"},
    {S1 "seed x", 2, 6, SYN, "expected an integer for the terrain seed, found 'x'"},
    {S1 "height -", 2, 8, SYN, "unexpected character '-'"},
    {S1 "sun 1,-2,1", 2, 5, SYN, "expected '<' after 'sun', found '1'"},
    {S1 "sun <1,-2,1\nwindow", 3, 1, SYN,
     "expected '>' to close the triple opened at line 2, found 'window'"},
    {S1 "window 800x600", 2, 1, SYN, "expected 'sun' after the terrain, found 'window'"},
    {S2 "window 800 by 600", 3, 12, SYN,
     "expected 'x' between the window's width and height, found 'by'"},
    {S2 "window 800*600", 3, 11, SYN, "unexpected character '*'"},
    {S2 "observer 1,2,3", 3, 10, SYN, "expected '<' after 'observer', found '1'"},
    {S2 "observer <0,0,0> heading north", 3, 26, SYN,
     "expected a number for the heading, found 'north'"},
    {S2 "sky <0,0,0>", 3, 5, SYN, "expected 'horizon', 'preetham' or 'uniform' after 'sky', found '<'"},
    {S2 "sky zenith <0,0,0> horizon <1,1,1>", 3, 5, SYN,
     "expected 'horizon', 'preetham' or 'uniform' after 'sky', found 'zenith'"},
    {S2 "sky horizon <0,0,0> <1,1,1>", 3, 21, SYN,
     "expected 'zenith' after the horizon colour, found '<'"},
    {S2 "cloud <0,0,0>", 3, 7, SYN, "expected the manifest name after 'cloud', found '<'"},
    {S2 "cloud a.views <0,0,0>", 3, 15, SYN,
     "expected 'position' after the manifest name, found '<'"},
    {S2 "cloud a.views position 1", 3, 24, SYN, "expected '<' after 'position', found '1'"},
    {S2 "fog 3", 3, 1, SYN,
     "expected 'window', 'observer', 'sky', 'sun colour', 'ground albedo', 'exposure', 'cloud' or end of "
     "file, found 'fog'"},
    {S2 "5", 3, 1, SYN, "expected 'window', 'observer', 'sky', 'sun colour', 'ground albedo', 'exposure', 'cloud' or end of "
     "file, found '5'"},
    {S2 CL "window 800x600", 4, 1, SYN,
     "'window' must come before the clouds (the first at line 3)"},
    {S2 CL "\n  sky horizon <0,0,0> zenith <1,1,1>", 5, 3, SYN,
     "'sky' must come before the clouds (the first at line 3)"},
    {S2 CL "fog", 4, 1, SYN, "expected 'cloud' or end of file, found 'fog'"},
    {S2 "window 800x600\n\nwindow 640x480", 5, 1, SYN, "'window' given twice (first at line 3)"},
    {S2 "observer <0,0,0> OBSERVER <1,1,1>", 3, 18, SYN,
     "'observer' given twice (first at line 3)"},
    {S2 "sky horizon <0,0,0> zenith <1,1,1>\nobserver <0,0,0>\nsky", 5, 1, SYN,
     "'sky' given twice (first at line 3)"},
    /* bytes and names */
    {S2 "cloud caf\xc3\xa9.views position <0,0,0>", 3, 10, SYN,
     "unexpected non-ASCII byte 0xC3 (allowed only in comments and quoted names)"},
    {S2 "cloud \"a.views position <0,0,0>\n", 3, 7, SYN,
     "unfinished quoted name (it must end on its line)"},
    {S2 "cloud \"\" position <0,0,0>", 3, 7, VAL, "the manifest name must not be empty"},
    {S2 "observer <0,\x01,0>", 3, 13, SYN, "unexpected control byte 0x01"},
    /* numbers and values */
    {"scene terrain size 1 spacing 4", 1, 20, VAL,
     "terrain size must be an integer between 2 and 1025, not 1"},
    {"scene terrain size 1026 spacing 4", 1, 20, VAL,
     "terrain size must be an integer between 2 and 1025, not 1026"},
    {"scene terrain size -8 spacing 4", 1, 20, VAL,
     "terrain size must be an integer between 2 and 1025, not -8"},
    {"scene terrain size 96.5 spacing 4", 1, 20, VAL,
     "terrain size must be an integer between 2 and 1025, not 96.5"},
    {"scene terrain size 1e2 spacing 4", 1, 20, VAL,
     "terrain size must be an integer between 2 and 1025, not 1e2"},
    {"scene terrain size 8 spacing 0", 1, 30, VAL, "terrain spacing must be between 1e-9 and 1e9, not 0"},
    {"scene terrain size 8 spacing -1.5", 1, 30, VAL, "terrain spacing must be between 1e-9 and 1e9, not -1.5"},
    {"scene terrain size 16 spacing 1e39", 1, 31, VAL, "terrain spacing must be between 1e-9 and 1e9, not 1e39"},
    {"scene terrain size 1025 spacing 1e9", 1, 33, VAL,
     "the terrain would span 1.024e+12 world units, more than the limit of 1e+09"},
    {"scene terrain size 8 spacing 1e999", 1, 30, VAL, "number out of range"},
    {S1 "height -1", 2, 8, VAL, "terrain height must be between 0 and 1e9, not -1"},
    {S1 "seed -1", 2, 6, VAL, "terrain seed must be an integer between 0 and 4294967295, not -1"},
    {S1 "seed 4294967296", 2, 6, VAL,
     "terrain seed must be an integer between 0 and 4294967295, not 4294967296"},
    {S1 "seed 1.5", 2, 6, VAL, "terrain seed must be an integer between 0 and 4294967295, not 1.5"},
    {S1 "sun <1,0,1>", 2, 8, VAL, "the sun must shine downwards: its y must be negative"},
    {S1 "sun <0,2,0>", 2, 8, VAL, "the sun must shine downwards: its y must be negative"},
    {S1 "sun <0,-0,0>", 2, 8, VAL, "the sun must shine downwards: its y must be negative"},
    {S2 "window 15x600", 3, 8, VAL, "window width must be an integer between 16 and 16384, not 15"},
    {S2 "window 800 x 16385", 3, 14, VAL,
     "window height must be an integer between 16 and 16384, not 16385"},
    {S2 "window 800.5x600", 3, 8, VAL,
     "window width must be an integer between 16 and 16384, not 800.5"},
    {S2 "observer <0,-1,0>", 3, 13, VAL, "the observer's eye height must be 0 or more, not -1"},
    {S2 "observer <1e10,1,0>", 3, 11, VAL, "the observer must lie within -1e+09 and 1e+09 in each component"},
    {S2 "observer <0,1,0> heading 1e300", 3, 26, VAL, "heading must be between -1e9 and 1e9 degrees, not 1e300"},
    {S2 "observer <0,0,0> pitch 90", 3, 24, VAL, "pitch must be between -89 and 89, not 90"},
    {S2 "observer <0,0,0> heading 10 pitch -89.5", 3, 35, VAL,
     "pitch must be between -89 and 89, not -89.5"},
    {S2 "sky horizon <0,1.5,0> zenith <1,1,1>", 3, 16, VAL,
     "the horizon colour's components must be between 0 and 1, not 1.5"},
    {S2 "sky horizon <0,0,0> zenith <1,1,-0.1>", 3, 33, VAL,
     "the zenith colour's components must be between 0 and 1, not -0.1"},
    {S2 CL CL "cloud b.views position <0,1e400,0>", 5, 27, VAL, "number out of range"},
    /* one world (SPEC §10) */
    {S2 "sky preetham 3", 3, 14, SYN, "expected 'turbidity' after 'sky preetham', found '3'"},
    {S2 "sky preetham turbidity 1.5", 3, 24, VAL, "turbidity must be between 1.7 and 10, not 1.5"},
    {S2 "sky preetham turbidity 11", 3, 24, VAL, "turbidity must be between 1.7 and 10, not 11"},
    {S2 "sky preetham turbidity 3 scale -1", 3, 32, VAL, "sky scale must be between 0 and 1e9, not -1"},
    {S2 "sky preetham turbidity 3 below <0,-1,0>", 3, 35, VAL,
     "the radiance from below must be between 0 and 1e9, not -1"},
    {S2 "sky uniform 0.1", 3, 13, SYN, "expected '<' after 'sky uniform', found '0.1'"},
    {S2 "sky uniform <0.1,0.2,-0.3>", 3, 22, VAL, "the sky radiance must be between 0 and 1e9, not -0.3"},
    {S2 "sky uniform <1,1,1> zenith <1,1,1>", 3, 21, SYN,
     "expected 'window', 'observer', 'sky', 'sun colour', 'ground albedo', 'exposure', 'cloud' or end of "
     "file, found 'zenith'"},
    {S2 "sky uniform <1,1,1>\nsky preetham turbidity 3", 4, 1, SYN, "'sky' given twice (first at line 3)"},
    {S2 "sky uniform <1,1,1> sun <1,1,1>", 3, 25, SYN,
     "expected 'colour' after 'sun' (the light vector is given), found '<'"},
    {S2 "sky uniform <1,1,1> sun colour <1,-1,1>", 3, 35, VAL, "the sun colour must be between 0 and 1e9, not -1"},
    {S2 "sky uniform <1,1,1> sun colour <1,1,1>\nsun colour <1,1,1>", 4, 1, SYN,
     "'sun colour' given twice (first at line 3)"},
    {S2 "sky uniform <1,1,1> ground <0.2,0.2,0.2>", 3, 28, SYN, "expected 'albedo' after 'ground', found '<'"},
    {S2 "sky uniform <1,1,1> ground albedo <0.2,1.2,0.2>", 3, 40, VAL,
     "the ground albedo's components must be between 0 and 1, not 1.2"},
    {S2 "sky uniform <1,1,1> exposure 65", 3, 30, VAL, "exposure must be between -64 and 64, not 65"},
    {S2 "sky uniform <1,1,1> exposure two", 3, 30, SYN, "expected a number for the exposure, found 'two'"},
    {S2 "sky uniform <1,1,1> exposure 1 exposure 2", 3, 32, SYN, "'exposure' given twice (first at line 3)"},
    {S2 "ground albedo <0.2,0.3,0.1>", 3, 1, VAL,
     "'ground albedo' describes one physical world: it needs 'sky preetham ...' or 'sky uniform ...' (the "
     "thesis' 'sky horizon ... zenith ...' is painted)"},
    {S2 "exposure 1\nsky horizon <0,0,0> zenith <1,1,1>", 3, 1, VAL,
     "'exposure' describes one physical world: it needs 'sky preetham ...' or 'sky uniform ...' (the "
     "thesis' 'sky horizon ... zenith ...' is painted)"},
    {S2 "sky uniform <1,1,1>\n" CL "exposure 1", 5, 1, SYN,
     "'exposure' must come before the clouds (the first at line 4)"},
};

static void test_bad_table(void)
{
    size_t count = sizeof bad_cases / sizeof bad_cases[0];
    CHECK(count >= 25);
    for (size_t i = 0; i < count; i++) {
        const BadCase *b = &bad_cases[i];
        SceneDesc s;
        Diagnostic d;
        CloudStatus status = parse(b->text, &s, &d);
        check_bad_case(i, b, status, &d, "t.scene");
        check_empty(&s);
        scene_desc_free(&s);
    }
}

/* Failures after clouds were read, and an output that held a scene before. */
static void test_failure_empties(void)
{
    SceneDesc s;
    Diagnostic d;
    CHECK(parse(S2 CL CL, &s, &d) == CLOUD_OK);
    CHECK(s.cloud_count == 2);
    /* The output is overwritten, not freed: the caller frees the first scene itself. */
    SceneDesc keep = s;
    CHECK(parse(S2 "window 800x600 " CL CL CL "cloud b.views position <0,0", &s, &d) == SYN);
    check_empty(&s);
    scene_desc_free(&keep);

    CHECK(parse(S2 CL "cloud \"\" position <0,0,0>", &s, &d) == VAL);
    check_empty(&s);
    CHECK(parse(S2 CL "cloud \"b\\q\" position <0,0,0>", &s, &d) == SYN);
    check_empty(&s);

    /* Too large a file, and a NULL text. */
    CHECK(scene_desc_parse("t.scene", "scene", (size_t)SCENE_MAX_FILE_BYTES + 1, &s, &d) ==
          CLOUD_ERR_LIMIT);
    CHECK_STR(d.message, "scene file is larger than the limit of 1048576 bytes");
    check_empty(&s);
    CHECK(scene_desc_parse("t.scene", NULL, 0, &s, &d) == SYN);
    CHECK(d.line == 1 && d.column == 1);
    check_empty(&s);
}

static void test_load(const char *example)
{
    SceneDesc s;
    Diagnostic d;
    CHECK(scene_desc_load("/nonexistent/dir/x.scene", &s, &d) == CLOUD_ERR_IO);
    check_empty(&s);
    if (!example)
        return;
    CloudStatus status = scene_desc_load(example, &s, &d);
    CHECK(status == CLOUD_OK);
    if (status != CLOUD_OK) {
        fprintf(stderr, "  %s:%d:%d: %s\n", example, d.line, d.column, d.message);
        return;
    }
    CHECK(s.terrain_size == 96);
    CHECK_NEAR(s.terrain_spacing, 16, 0);
    CHECK_NEAR(s.height_scale, 25, 0);
    CHECK(triple_is(s.light_vector, 0.35, -0.866, 0.35));
    CHECK(s.window_width == 1280 && s.window_height == 720);
    double extent = (s.terrain_size - 1) * s.terrain_spacing;
    CHECK(s.observer[0] >= 0 && s.observer[0] <= extent);
    CHECK(s.observer[2] >= 0 && s.observer[2] <= extent);
    static const char *const stems[4] = {"cumulus_mediocris", "cumulus_congestus", "cumulus_humilis",
                                         "stratocumulus"};
    CHECK(s.cloud_count == 4);
    for (size_t i = 0; i < s.cloud_count && i < 4; i++) {
        char want[64];
        snprintf(want, sizeof want, "%s-views/%s.views", stems[i], stems[i]);
        CHECK_STR(s.clouds[i].manifest, want);
        size_t n = strlen(s.clouds[i].manifest_path), m = strlen(want);
        CHECK(n > m && strcmp(s.clouds[i].manifest_path + n - m, want) == 0 &&
              s.clouds[i].manifest_path[n - m - 1] == '/');
        const double *p = s.clouds[i].position;
        CHECK(p[0] > 0 && p[0] < extent && p[2] > 0 && p[2] < extent);
        CHECK(p[1] >= 150 && p[1] <= 500); /* above the terrain (within ±25), below 2.5 km */
    }
    scene_desc_free(&s);
}

/* The items of one world (SPEC §10), their defaults and spellings. */
static void test_world(void)
{
    SceneDesc s;
    Diagnostic d;
    CHECK(parse(S2, &s, &d) == CLOUD_OK);
    CHECK(s.sky_kind == SCENE_SKY_GRADIENT);
    CHECK(triple_is(s.sun_colour, 1, 1, 1));
    CHECK(triple_is(s.ground_albedo, 0.2, 0.3, 0.12));
    CHECK(triple_is(s.sky_below, 0, 0, 0));
    CHECK_NEAR(s.sky_turbidity, 3, 0);
    CHECK_NEAR(s.sky_scale, 0.01, 0);
    CHECK_NEAR(s.exposure_ev, 0, 0);
    scene_desc_free(&s);
    CHECK(parse(S2 "SKY Preetham turbidity 4.5 scale 0.02 below <0.01, 0.02, 0.03>\n"
                   "sun colour <1, 0.9, 0.8> ground albedo <0.1, 0.2, 0.3> exposure -1.5\n" CL,
                &s, &d) == CLOUD_OK);
    CHECK(s.sky_kind == SCENE_SKY_PREETHAM);
    CHECK_NEAR(s.sky_turbidity, 4.5, 0);
    CHECK_NEAR(s.sky_scale, 0.02, 0);
    CHECK(triple_is(s.sky_below, 0.01, 0.02, 0.03));
    CHECK(triple_is(s.sun_colour, 1, 0.9, 0.8));
    CHECK(triple_is(s.ground_albedo, 0.1, 0.2, 0.3));
    CHECK_NEAR(s.exposure_ev, -1.5, 0);
    CHECK(s.cloud_count == 1);
    check_option_defaults(&s); /* the gradient's colours stay as they were */
    scene_desc_free(&s);
    CHECK(parse(S2 "exposure 2 sky uniform <0.5, 0.6, 2> ground albedo <1,1,1>", &s, &d) == CLOUD_OK);
    CHECK(s.sky_kind == SCENE_SKY_UNIFORM);
    CHECK(triple_is(s.sky_radiance, 0.5, 0.6, 2));
    CHECK(triple_is(s.sky_below, 0, 0, 0));
    CHECK_NEAR(s.sky_scale, 0.01, 0);
    CHECK_NEAR(s.exposure_ev, 2, 0);
    scene_desc_free(&s);
    CHECK(parse(S2 "sky preetham turbidity 2", &s, &d) == CLOUD_OK);
    CHECK(s.sky_kind == SCENE_SKY_PREETHAM && s.sky_turbidity == 2.0 && s.sky_scale == 0.01);
    scene_desc_free(&s);
}

int main(int argc, char **argv)
{
    test_world();
    test_init();
    test_minimal();
    test_spellings();
    test_options_alone();
    test_paths();
    test_cloud_limit();
    test_bad_table();
    test_failure_empties();
    test_load(argc > 1 ? argv[1] : NULL);
    CHECK_DONE();
}
