/* test_render_params.c — the `.render` parser: thesis files in all their spellings, the
 * extensions with their defaults, file names taken relative to the parameter file, and a
 * table of malformed inputs with the exact message, line and column (grammars/render.ebnf).
 */
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "check.h"
#include "bad_case.h"
#include "render_params.h"

static CloudStatus parse_at(const char *path, const char *text, RenderParams *r, Diagnostic *d)
{
    return render_params_parse(path, text, strlen(text), r, d);
}

static CloudStatus parse(const char *text, RenderParams *r, Diagnostic *d)
{
    return parse_at("t.render", text, r, d);
}

static void check_defaults(const RenderParams *r)
{
    CHECK_NEAR(r->voxel_size_m, 10, 0);
    CHECK_NEAR(r->extinction_per_km, 16.33, 0);
    CHECK_NEAR(r->asymmetry, 0.75, 0);
    CHECK_NEAR(r->mie_weight, 0.95, 0);
    CHECK_NEAR(r->albedo, 1, 0);
    CHECK(r->up_vector[0] == 0 && r->up_vector[1] == 1 && r->up_vector[2] == 0);
    CHECK(r->method == RENDER_METHOD_NISHITA);
    CHECK(r->order == 3);
    CHECK(r->pattern_size == 11);
    CHECK(r->samples_per_pixel == 64);
    CHECK(r->photons == RENDER_DEFAULT_PHOTONS);
    CHECK(r->seed == 1);
    CHECK_NEAR(r->exposure_ev, 0, 0);
    CHECK(r->output == NULL);
    CHECK_NEAR(r->liquid_water_g_m3, 0, 0);
    CHECK_NEAR(r->droplet_radius_um, 0, 0);
    CHECK(r->pixel_samples == 1);
    CHECK(r->background_sky == 0);
    CHECK(r->set == 0);
}

static void check_empty(const RenderParams *r)
{
    CHECK(r->data_file == NULL);
    CHECK(r->data_path == NULL);
    CHECK(r->output == NULL);
    CHECK(r->width == 0 && r->height == 0);
    check_defaults(r);
}

static void test_init(void)
{
    RenderParams r;
    render_params_init(&r);
    check_empty(&r);
    render_params_free(&r);
    render_params_free(NULL);
    CHECK_STR(render_method_name(RENDER_METHOD_NISHITA), "nishita");
    CHECK_STR(render_method_name(RENDER_METHOD_PATHTRACE), "pathtrace");
    CHECK_STR(render_method_name(RENDER_METHOD_FULL), "full");
}

/* The thesis file spelt every way the grammar and the lexer allow. */
static void test_thesis_spellings(void)
{
    static const char *const texts[] = {
        "render parameters\n"
        "cloud cloud.txt <0,0,0>\n"
        "observer <0,0,-100>\n"
        "view direction <0,0,1>\n"
        "light vector <1,-1,0>\n"
        "picture plane distance 1.5\n"
        "pixel distance 0.01\n"
        "resolution 256x128\n",
        /* `256 x 256`, integers for the floats' places, no trailing newline */
        "render parameters cloud cloud.txt <0,0,0> observer <0,0,-100> view direction <0,0,1> "
        "light vector <1,-1,0> picture plane distance 1.5 pixel distance 1e-2 "
        "resolution 256 x 128",
        /* keywords split across lines, comments everywhere, upper and mixed case */
        "# parameters\nRENDER # one\n\n PARAMETERS\nCloud cloud.txt# the data\n<0,0,0>"
        "Observer<0,0,-100>view\n#\nDIRECTION<0,0,1>light   Vector <1,-1,0>picture\tplane "
        "distance 1.5 pixel # x\n distance .01 Resolution 256X128 # end",
        /* CRLF line endings, a quoted name */
        "render parameters\r\ncloud \"cloud.txt\" <0,0,0>\r\nobserver <0,0,-100>\r\n"
        "view direction <0,0,1>\r\nlight vector <1,-1,0>\r\npicture plane distance 1.5\r\n"
        "pixel distance 0.01\r\nresolution 256\r\nx\r\n128\r\n",
        /* signed and decimal triples, the bare name right before the triple */
        "render parameters cloud cloud.txt<+0,-0,0.0> observer <0,0,-1e2> view direction "
        "<0,0,.1e1> light vector <1.0,-1,+0> picture plane distance 15e-1 pixel distance 0.01 "
        "resolution 256x128",
    };
    for (size_t i = 0; i < sizeof texts / sizeof texts[0]; i++) {
        RenderParams r;
        Diagnostic d;
        CloudStatus status = parse(texts[i], &r, &d);
        CHECK(status == CLOUD_OK);
        if (status != CLOUD_OK) {
            fprintf(stderr, "  text %zu: %d:%d: %s\n", i, d.line, d.column, d.message);
            continue;
        }
        CHECK_STR(r.data_file, "cloud.txt");
        CHECK_STR(r.data_path, "cloud.txt");
        CHECK(r.cloud_position[0] == 0 && r.cloud_position[1] == 0 && r.cloud_position[2] == 0);
        CHECK(r.observer[0] == 0 && r.observer[1] == 0 && r.observer[2] == -100);
        CHECK(r.view_direction[0] == 0 && r.view_direction[1] == 0 && r.view_direction[2] == 1);
        CHECK(r.light_vector[0] == 1 && r.light_vector[1] == -1 && r.light_vector[2] == 0);
        CHECK_NEAR(r.picture_plane_distance, 1.5, 0);
        CHECK_NEAR(r.pixel_distance, 0.01, 0);
        CHECK(r.width == 256);
        CHECK(r.height == 128);
        check_defaults(&r);
        render_params_free(&r);
    }
}

#define HEAD                                                                                   \
    "render parameters\ncloud d.txt <0,0,0>\nobserver <0,0,-100>\nview direction <0,0,1>\n"  \
    "light vector <0,-1,0>\npicture plane distance 1\npixel distance 0.01\n"                 \
    "resolution 256x256\n"

static void test_extensions(void)
{
    RenderParams r;
    Diagnostic d;
    CHECK(parse(HEAD "voxel size 25\n"
                     "EXTINCTION 20.5\n"
                     "asymmetry -0.5\n"
                     "mie weight 0.5\n"
                     "albedo 0.99\n"
                     "up vector <1,0,0>\n"
                     "method PathTrace\n"
                     "order 0\n"
                     "pattern size 63\n"
                     "samples 1000\n"
                     "seed 4294967295\n"
                     "exposure -1.5\n"
                     "output \"my image\"\n",
                &r, &d) == CLOUD_OK);
    CHECK_NEAR(r.voxel_size_m, 25, 0);
    CHECK_NEAR(r.extinction_per_km, 20.5, 0);
    CHECK_NEAR(r.asymmetry, -0.5, 0);
    CHECK_NEAR(r.mie_weight, 0.5, 0);
    CHECK_NEAR(r.albedo, 0.99, 0);
    CHECK(r.up_vector[0] == 1 && r.up_vector[1] == 0 && r.up_vector[2] == 0);
    CHECK(r.method == RENDER_METHOD_PATHTRACE);
    CHECK(r.order == 0);
    CHECK(r.pattern_size == 63);
    CHECK(r.samples_per_pixel == 1000);
    CHECK(r.seed == 4294967295u);
    CHECK_NEAR(r.exposure_ev, -1.5, 0);
    CHECK(r.output != NULL);
    if (r.output)
        CHECK_STR(r.output, "my image");
    CHECK(r.set == 0x1fffu);
    render_params_free(&r);

    /* Any order, a few at a time; the others keep their defaults and stay unset. */
    CHECK(parse(HEAD "method full order 1000 pattern size 1 seed 0 samples 1 photons 1000000000000", &r, &d) ==
          CLOUD_OK);
    CHECK(r.photons == 1000000000000LL);
    CHECK(r.method == RENDER_METHOD_FULL);
    CHECK(r.order == 1000);
    CHECK(r.pattern_size == 1);
    CHECK(r.seed == 0);
    CHECK(r.samples_per_pixel == 1);
    CHECK(r.set == (RENDER_SET_METHOD | RENDER_SET_ORDER | RENDER_SET_PATTERN_SIZE |
                    RENDER_SET_SEED | RENDER_SET_SAMPLES | RENDER_SET_PHOTONS));
    CHECK_NEAR(r.voxel_size_m, 10, 0);
    CHECK(r.output == NULL);
    render_params_free(&r);

    CHECK(parse(HEAD "method nishita mie weight 1 albedo 0 extinction 0", &r, &d) == CLOUD_OK);
    CHECK(r.method == RENDER_METHOD_NISHITA);
    CHECK(r.set & RENDER_SET_METHOD);
    CHECK_NEAR(r.mie_weight, 1, 0);
    CHECK_NEAR(r.albedo, 0, 0);
    CHECK_NEAR(r.extinction_per_km, 0, 0);
    render_params_free(&r);

    CHECK(parse(HEAD, &r, &d) == CLOUD_OK);
    check_defaults(&r);
    render_params_free(&r);
}

static void test_paths(void)
{
    static const struct {
        const char *path, *name, *data_file, *data_path;
    } cases[] = {
        {"dir/x.render", "d.txt", "d.txt", "dir/d.txt"},
        {"dir/x.render", "/abs/d.txt", "/abs/d.txt", "/abs/d.txt"},
        {"dir/x.render", "\"my cloud.txt\"", "my cloud.txt", "dir/my cloud.txt"},
        {"dir/x.render", "\"a\\\"b\\\\c\"", "a\"b\\c", "dir/a\"b\\c"},
        {"dir/x.render", "\"caf\xc3\xa9 <1>.txt\"", "caf\xc3\xa9 <1>.txt",
         "dir/caf\xc3\xa9 <1>.txt"},
        {"dir/x.render", "../data/d,1>.txt", "../data/d,1>.txt", "dir/../data/d,1>.txt"},
        {"/a/b/x.render", "d.txt", "d.txt", "/a/b/d.txt"},
        {"x.render", "d.txt", "d.txt", "d.txt"},
        {"-", "sub/d.txt", "sub/d.txt", "sub/d.txt"},
        {"<stdin>", "d.txt", "d.txt", "d.txt"},
    };
    for (size_t i = 0; i < sizeof cases / sizeof cases[0]; i++) {
        char text[512];
        snprintf(text, sizeof text,
                 "render parameters cloud %s<1,2,3> observer <0,0,0> view direction <0,0,1> "
                 "light vector <0,-1,0> picture plane distance 1 pixel distance 1 resolution "
                 "1x1 output %s",
                 cases[i].name, cases[i].name);
        RenderParams r;
        Diagnostic d;
        int plain = strchr(cases[i].data_file, '/') == NULL;
        if (!plain) {
            /* the same file with the output left out */
            char *out = strstr(text, " output ");
            CHECK(parse_at(cases[i].path, text, &r, &d) == CLOUD_ERR_VALUE);
            CHECK_STR(d.message, "the output name must be a plain file name in the parameter "
                                 "file's folder (no '/'); name another place with -o");
            if (out)
                *out = '\0';
        }
        CloudStatus status = parse_at(cases[i].path, text, &r, &d);
        CHECK(status == CLOUD_OK);
        if (status != CLOUD_OK) {
            fprintf(stderr, "  case %zu: %d:%d: %s\n", i, d.line, d.column, d.message);
            continue;
        }
        CHECK_STR(r.data_file, cases[i].data_file);
        CHECK_STR(r.data_path, cases[i].data_path);
        /* An output name with a folder part is refused (only plain names: internals.md);
         * a plain one lies in the parameter file's folder, as the data file does. */
        if (plain) {
            CHECK(r.output != NULL);
            if (r.output)
                CHECK_STR(r.output, cases[i].data_path);
            CHECK(r.set == RENDER_SET_OUTPUT);
        }
        CHECK(r.cloud_position[0] == 1 && r.cloud_position[2] == 3);
        render_params_free(&r);
    }

    /* A comment right after a bare name ends it. */
    RenderParams r;
    Diagnostic d;
    CHECK(parse_at("dir/x.render",
                   "render parameters cloud d.txt# the data\n<1,2,3> observer <0,0,0> view "
                   "direction <0,0,1> light vector <0,-1,0> picture plane distance 1 pixel "
                   "distance 1 resolution 1x1",
                   &r, &d) == CLOUD_OK);
    if (r.data_path)
        CHECK_STR(r.data_path, "dir/d.txt");
    render_params_free(&r);
}


#define R1 "render parameters cloud d.txt <0,0,0>\n"
#define R2 R1 "observer <0,0,-100>\n"
#define R3 R2 "view direction <0,0,1>\n"
#define R4 R3 "light vector <0,-1,0>\n"
#define R5 R4 "picture plane distance 1\n"
#define R6 R5 "pixel distance 0.01\n"
#define SYN CLOUD_ERR_SYNTAX
#define VAL CLOUD_ERR_VALUE

static const BadCase bad_cases[] = {
    /* truncated files, end of file in each place */
    {"", 1, 1, SYN, "not a render parameter file: it must begin with 'render parameters'"},
    {"root:x:0:0:root:/root:/bin/bash\n", 1, 1, SYN,
     "not a render parameter file: it must begin with 'render parameters'"},
    {"render", 1, 7, SYN,
     "expected 'render parameters' at the start of the file, found end of file"},
    {"render parameters", 1, 18, SYN,
     "expected 'cloud' after 'render parameters', found end of file"},
    {"render parameters cloud", 1, 24, SYN,
     "expected the data file name after 'cloud', found end of file"},
    {"render parameters cloud d.txt", 1, 30, SYN,
     "expected '<' after the data file name, found end of file"},
    {"render parameters cloud d.txt <0,0", 1, 35, SYN,
     "expected ',' between the triple's numbers, found end of file"},
    {R1, 2, 1, SYN, "expected 'observer' after the cloud position, found end of file"},
    {R2, 3, 1, SYN, "expected 'view direction' after the observer position, found end of file"},
    {R2 "view", 3, 5, SYN,
     "expected 'view direction' after the observer position, found end of file"},
    {R3, 4, 1, SYN, "expected 'light vector' after the view direction, found end of file"},
    {R4, 5, 1, SYN,
     "expected 'picture plane distance' after the light vector, found end of file"},
    {R4 "picture plane", 5, 14, SYN,
     "expected 'picture plane distance' after the light vector, found end of file"},
    {R4 "picture plane distance", 5, 23, SYN,
     "expected a number for the picture plane distance, found end of file"},
    {R5, 6, 1, SYN,
     "expected 'pixel distance' after the picture plane distance, found end of file"},
    {R5 "pixel distance", 6, 15, SYN,
     "expected a number for the pixel distance, found end of file"},
    {R6, 7, 1, SYN, "expected 'resolution' after the pixel distance, found end of file"},
    {R6 "resolution", 7, 11, SYN,
     "expected an integer for the resolution width, found end of file"},
    {R6 "resolution 256", 7, 15, SYN,
     "expected 'x' between the resolution's width and height, found end of file"},
    {R6 "resolution 256x", 7, 16, SYN,
     "expected an integer for the resolution height, found end of file"},
    {HEAD "output", 9, 7, SYN, "expected the output name after 'output', found end of file"},
    {HEAD "voxel", 9, 6, SYN, "expected 'voxel size', found end of file"},
    {HEAD "up vector <0,1", 9, 15, SYN,
     "expected ',' between the triple's numbers, found end of file"},
    /* the grammar */
    {"render parameter cloud", 1, 8, SYN,
     "expected 'render parameters' at the start of the file, found 'parameter'"},
    {"render parameters cloud <0,0,0>", 1, 25, SYN,
     "expected the data file name after 'cloud', found '<'"},
    {"render parameters cloud d.txt observer", 1, 31, SYN,
     "expected '<' after the data file name, found 'observer'"},
    {R1 "observer 0,0,0", 2, 10, SYN, "expected '<' after 'observer', found '0'"},
    {R1 "observer <0,0,0> light vector", 2, 18, SYN,
     "expected 'view direction' after the observer position, found 'light'"},
    {R2 "view direction <0,0,1\nlight vector", 4, 1, SYN,
     "expected '>' to close the triple opened at line 3, found 'light'"},
    {R4 "picture plane distance one", 5, 24, SYN,
     "expected a number for the picture plane distance, found 'one'"},
    {R6 "resolution 256 by 256", 7, 16, SYN,
     "expected 'x' between the resolution's width and height, found 'by'"},
    {R6 "resolution 256.5x256", 7, 12, SYN,
     "expected an integer for the resolution width, found '256.5'"},
    {R6 "resolution 256x2e2", 7, 16, SYN,
     "expected an integer for the resolution height, found '2e2'"},
    {R6 "resolution 256*256", 7, 15, SYN, "unexpected character '*'"},
    {HEAD "foo 3", 9, 1, SYN, "unknown render parameter 'foo'"},
    {HEAD "5", 9, 1, SYN, "expected a render parameter or end of file, found '5'"},
    {HEAD "voxel sizes 3", 9, 7, SYN, "expected 'voxel size', found 'sizes'"},
    {HEAD "voxel size 1\n\n  voxel size 2", 11, 3, SYN,
     "'voxel size' given twice (first at line 9)"},
    {HEAD "output a.png output b.png", 9, 14, SYN, "'output' given twice (first at line 9)"},
    {HEAD "method slow", 9, 8, SYN,
     "expected 'nishita', 'pathtrace' or 'full' after 'method', found 'slow'"},
    {HEAD "order 2.5", 9, 7, SYN, "expected an integer for the order, found '2.5'"},
    {HEAD "samples many", 9, 9, SYN, "expected an integer for the samples, found 'many'"},
    {HEAD "exposure x", 9, 10, SYN, "expected a number for the exposure, found 'x'"},
    {HEAD "up vector 1", 9, 11, SYN, "expected '<' after 'up vector', found '1'"},
    /* bytes and names */
    {R1 "observer <0,0,\x02>", 2, 15, SYN, "unexpected control byte 0x02"},
    {"render parameters cloud caf\xc3\xa9.txt <0,0,0>", 1, 28, SYN,
     "unexpected non-ASCII byte 0xC3 (allowed only in comments and quoted names)"},
    {"render parameters cloud d\x7f.txt <0,0,0>", 1, 26, SYN, "unexpected control byte 0x7F"},
    {"render parameters cloud \"d.txt <0,0,0>\nobserver", 1, 25, SYN,
     "unfinished quoted name (it must end on its line)"},
    {"render parameters cloud \"d\\x.txt\" <0,0,0>", 1, 27, SYN,
     "unknown escape '\\x' in a quoted name (only \\\" and \\\\)"},
    {"render parameters cloud \"a\tb\x01\" <0,0,0>", 1, 29, SYN, "unexpected control byte 0x01"},
    {"render parameters cloud \"\" <0,0,0>", 1, 25, VAL,
     "the data file name must not be empty"},
    {HEAD "output \"\"", 9, 8, VAL, "the output name must not be empty"},
    {HEAD "output ../../x.png", 9, 8, VAL,
     "the output name must be a plain file name in the parameter file's folder (no '/'); name another place with -o"},
    {HEAD "output /tmp/x.png", 9, 8, VAL,
     "the output name must be a plain file name in the parameter file's folder (no '/'); name another place with -o"},
    {HEAD "output ..", 9, 8, VAL,
     "the output name must be a plain file name in the parameter file's folder (no '/'); name another place with -o"},
    {HEAD "up vector <0, 0, 5>", 9, 11, VAL, "the up vector must not be parallel to the view direction"},
    {HEAD "up vector <0, 0, -1e-300>", 9, 11, VAL, "the up vector must not be parallel to the view direction"},
    /* numbers */
    {HEAD "exposure 1e999", 9, 10, VAL, "number out of range"},
    {R1 "observer <0,-1e400,0>", 2, 13, VAL, "number out of range"},
    {R6 "resolution 99999999999999999999999x1", 7, 12, VAL,
     "resolution width must be between 1 and 16384, not 99999999999999999999999"},
    {R6 "resolution 1x123456789012345678901234567890", 7, 14, VAL,
     "resolution height must be between 1 and 16384, not 123456789012345678901234..."},
    /* semantics */
    {R2 "view direction <0,0,0>", 3, 16, VAL, "the view direction must not be zero"},
    {R3 "light vector <0,-0,0.0>", 4, 14, VAL, "the light vector must not be zero"},
    {R4 "picture plane distance 0", 5, 24, VAL,
     "picture plane distance must be between 1e-9 and 1e9, not 0"},
    {R5 "pixel distance -0.5", 6, 16, VAL, "pixel distance must be between 1e-9 and 1e9, not -0.5"},
    {R5 "pixel distance 1e-320", 6, 16, VAL, "pixel distance must be between 1e-9 and 1e9, not 1e-320"},
    {R5 "pixel distance 1e39", 6, 16, VAL, "pixel distance must be between 1e-9 and 1e9, not 1e39"},
    {R6 "resolution 0x256", 7, 12, VAL, "resolution width must be between 1 and 16384, not 0"},
    {R6 "resolution 256 x 16385", 7, 18, VAL,
     "resolution height must be between 1 and 16384, not 16385"},
    {R6 "resolution -1x5", 7, 12, VAL, "resolution width must be between 1 and 16384, not -1"},
    {HEAD "voxel size 0", 9, 12, VAL, "voxel size must be between 1e-9 and 1e9, not 0"},
    {HEAD "extinction -1", 9, 12, VAL, "extinction must be 0 or more, not -1"},
    {HEAD "asymmetry 1", 9, 11, VAL, "asymmetry must be greater than -1 and less than 1, not 1"},
    {HEAD "asymmetry -1.0", 9, 11, VAL,
     "asymmetry must be greater than -1 and less than 1, not -1.0"},
    {HEAD "mie weight 1.5", 9, 12, VAL, "mie weight must be between 0 and 1, not 1.5"},
    {HEAD "albedo -0.5", 9, 8, VAL, "albedo must be between 0 and 1, not -0.5"},
    {HEAD "up vector <0,0,0>", 9, 11, VAL, "the up vector must not be zero"},
    {HEAD "order 1001", 9, 7, VAL, "order must be between 0 and 1000, not 1001"},
    {HEAD "order -1", 9, 7, VAL, "order must be between 0 and 1000, not -1"},
    {HEAD "pattern size 4", 9, 14, VAL, "pattern size must be odd, not 4"},
    {HEAD "pattern size 65", 9, 14, VAL, "pattern size must be between 1 and 63, not 65"},
    {HEAD "samples 0", 9, 9, VAL, "samples must be between 1 and 2147483647, not 0"},
    {HEAD "photons 0", 9, 9, VAL, "photons must be between 1 and 1000000000000, not 0"},
    {HEAD "photons 1000000000001", 9, 9, VAL, "photons must be between 1 and 1000000000000, not 1000000000001"},
    {HEAD "photons 2e6", 9, 9, SYN, "expected an integer for the photons, found '2e6'"},
    {HEAD "seed 4294967296", 9, 6, VAL, "seed must be between 0 and 4294967295, not 4294967296"},
    {HEAD "seed -1", 9, 6, VAL, "seed must be between 0 and 4294967295, not -1"},
    /* issue 15: liquid water content and droplet radius, the alternative to extinction */
    {HEAD "liquid water content 0.3", 9, 1, SYN, "'liquid water content' needs 'droplet radius' too"},
    {HEAD "albedo 1\ndroplet radius 10", 10, 1, SYN, "'droplet radius' needs 'liquid water content' too"},
    {HEAD "extinction 40\nliquid water content 0.3 droplet radius 10", 10, 1, SYN,
     "'liquid water content' cannot be given with 'extinction' (line 9): the extinction comes "
     "from one or the other"},
    {HEAD "droplet radius 10 liquid water content 0.3\n  extinction 40", 10, 3, SYN,
     "'extinction' cannot be given with 'liquid water content' (line 9): the extinction comes "
     "from one or the other"},
    {HEAD "liquid water content 0.3 droplet radius 10 liquid water content 0.4", 9, 44, SYN,
     "'liquid water content' given twice (first at line 9)"},
    {HEAD "liquid water 0.3", 9, 14, SYN,
     "expected 'liquid water content', found '0.3'"},
    {HEAD "liquid water content 0 droplet radius 10", 9, 22, VAL,
     "liquid water content must be greater than 0 and at most 10, not 0"},
    {HEAD "liquid water content 11 droplet radius 10", 9, 22, VAL,
     "liquid water content must be greater than 0 and at most 10, not 11"},
    {HEAD "liquid water content 0.3 droplet radius 0.5", 9, 41, VAL,
     "droplet radius must be between 1 and 100, not 0.5"},
    {HEAD "liquid water content 0.3 droplet radius 101", 9, 41, VAL,
     "droplet radius must be between 1 and 100, not 101"},
    {HEAD "liquid water content 0.3 droplet radius", 9, 40, SYN,
     "expected a number for the droplet radius, found end of file"},
    /* the picture items of the command line, sayable in the file too (SPEC §5) */
    {HEAD "pixel samples 0", 9, 15, VAL, "pixel samples must be between 1 and 1024, not 0"},
    {HEAD "pixel samples 1025", 9, 15, VAL, "pixel samples must be between 1 and 1024, not 1025"},
    {HEAD "pixel samples 2.5", 9, 15, SYN, "expected an integer for the pixel samples, found '2.5'"},
    {HEAD "pixel distance 0.1", 9, 7, SYN, "expected 'pixel samples', found 'distance'"},
    {HEAD "background blue", 9, 12, SYN, "expected 'black' or 'sky' after 'background', found 'blue'"},
    {HEAD "background", 9, 11, SYN, "expected 'black' or 'sky' after 'background', found end of file"},
    {HEAD "albedo 1\nbackground sky", 10, 1, SYN,
     "'background sky' puts the picture over the sky it was lit by, and the file gives no 'sky' item"},
    {HEAD "background black background sky", 9, 18, SYN, "'background' given twice (first at line 9)"},
};

static void test_bad_table(void)
{
    size_t count = sizeof bad_cases / sizeof bad_cases[0];
    CHECK(count >= 30);
    for (size_t i = 0; i < count; i++) {
        const BadCase *b = &bad_cases[i];
        RenderParams r;
        Diagnostic d;
        CloudStatus status = parse(b->text, &r, &d);
        check_bad_case(i, b, status, &d, "t.render");
        check_empty(&r);
        render_params_free(&r);
    }
}

static void test_bytes(void)
{
    RenderParams r;
    Diagnostic d;
    static const char nul[] = "render parameters cloud d.txt\0 <0,0,0>";
    CHECK(render_params_parse("t.render", nul, sizeof nul - 1, &r, &d) == CLOUD_ERR_SYNTAX);
    CHECK_STR(d.message, "unexpected NUL byte");
    CHECK(d.line == 1 && d.column == 30);
    check_empty(&r);

    /* A name longer than the token limit. */
    size_t n = 5000;
    static const char head[] = "render parameters cloud ";
    char *text = malloc(sizeof head + n);
    if (text) {
        memcpy(text, head, sizeof head - 1);
        memset(text + sizeof head - 1, 'a', n);
        text[sizeof head - 1 + n] = '\0';
        CHECK(parse(text, &r, &d) == CLOUD_ERR_LIMIT);
        CHECK_STR(d.message, "token is too long (limit is 4096 bytes)");
        CHECK(d.line == 1 && d.column == 25);
        check_empty(&r);
        free(text);
    }
}

static void test_load(void)
{
    char path[] = "/tmp/test_render_params_XXXXXX";
    RenderParams r;
    Diagnostic d;
    FILE *f = NULL;
    int fd = mkstemp(path);
    if (fd >= 0)
        f = fdopen(fd, "w");
    CHECK(f != NULL);
    if (f) {
        fputs(HEAD "output a\n", f);
        fclose(f);
        CHECK(render_params_load(path, &r, &d) == CLOUD_OK);
        if (r.data_path)
            CHECK_STR(r.data_path, "/tmp/d.txt");
        if (r.output)
            CHECK_STR(r.output, "/tmp/a");
        render_params_free(&r);
        remove(path);
    }
    CHECK(render_params_load("/nonexistent/dir/x.render", &r, &d) == CLOUD_ERR_IO);
    check_empty(&r);
}

/* The light extensions: sun colour, and a uniform sky with or without its own ground. */
static void test_light_extensions(void)
{
    static const char base[] = "render parameters cloud d.txt <0,0,0> observer <0,0,-9> view direction <0,0,1>\n"
                               "light vector <0,-1,0> picture plane distance 1 pixel distance 0.1 resolution 4x4\n";
    char text[512];
    RenderParams r;
    Diagnostic d;
    CHECK(parse(base, &r, &d) == CLOUD_OK);
    CHECK(r.sky == SKY_NONE && r.sun_colour[0] == 1.0 && r.sun_colour[2] == 1.0 && r.sky_radiance[1] == 0.0);
    render_params_free(&r);
    snprintf(text, sizeof text, "%ssun colour <1, 0.9, 0.8>\nsky uniform <0.1, 0.2, 0.4>\n", base);
    CHECK(parse(text, &r, &d) == CLOUD_OK);
    CHECK(r.sky == SKY_UNIFORM && r.sun_colour[1] == 0.9 && r.sky_radiance[2] == 0.4 && r.ground_radiance[0] == 0.0);
    CHECK((r.set & RENDER_SET_SKY) && (r.set & RENDER_SET_SUN_COLOUR));
    render_params_free(&r);
    snprintf(text, sizeof text, "%sSKY UNIFORM <0.1, 0.2, 0.4> below <0.05, 0.05, 0.05>\n", base);
    CHECK(parse(text, &r, &d) == CLOUD_OK);
    CHECK(r.ground_radiance[1] == 0.05);
    render_params_free(&r);
    snprintf(text, sizeof text, "%ssky uniform <0.1, -0.2, 0.4>\n", base);
    CHECK(parse(text, &r, &d) == CLOUD_ERR_VALUE);
    char line[600];
    diag_format(&d, line, sizeof line);
    CHECK_STR(line, "t.render:3:19: error: the sky radiance must be 0 or more in each component, not -0.2");
    snprintf(text, sizeof text, "%ssky <1,1,1>\n", base);
    CHECK(parse(text, &r, &d) == CLOUD_ERR_SYNTAX);
    diag_format(&d, line, sizeof line);
    CHECK_STR(line, "t.render:3:5: error: expected 'uniform' after 'sky', found '<'");
    snprintf(text, sizeof text, "%ssky preetham turbidity 4.5 scale 0.02 below <0.1,0.1,0.1>\n", base);
    CHECK(parse(text, &r, &d) == CLOUD_OK);
    CHECK(r.sky == SKY_PREETHAM && r.sky_turbidity == 4.5 && r.sky_scale == 0.02 && r.ground_radiance[2] == 0.1);
    render_params_free(&r);
    snprintf(text, sizeof text, "%ssky preetham turbidity 12\n", base);
    CHECK(parse(text, &r, &d) == CLOUD_ERR_VALUE);
    diag_format(&d, line, sizeof line);
    CHECK_STR(line, "t.render:3:24: error: turbidity must be between 1.7 and 10, not 12");
    snprintf(text, sizeof text, "%ssky preetham\n", base);
    CHECK(parse(text, &r, &d) == CLOUD_ERR_SYNTAX);
    snprintf(text, sizeof text, "%ssun colour <1,1,1>\nsun colour <1,1,1>\n", base);
    CHECK(parse(text, &r, &d) == CLOUD_ERR_SYNTAX);
    diag_format(&d, line, sizeof line);
    CHECK_STR(line, "t.render:4:1: error: 'sun colour' given twice (first at line 3)");
}

/* Issue 15: β = 1.5·W/(ρ_w·R) per km, the alternative to `extinction`. */
static void test_optics_from_water(void)
{
    RenderParams r;
    Diagnostic d;
    CHECK(parse(HEAD "liquid water content 0.3\ndroplet radius 10\n", &r, &d) == CLOUD_OK);
    CHECK_NEAR(r.extinction_per_km, 45.0, 1e-12); /* 1.5·0.3/(1e6·1e-5) = 0.045 /m */
    CHECK_NEAR(r.liquid_water_g_m3, 0.3, 0);
    CHECK_NEAR(r.droplet_radius_um, 10, 0);
    CHECK((r.set & RENDER_SET_EXTINCTION) && (r.set & RENDER_SET_LIQUID_WATER) &&
          (r.set & RENDER_SET_DROPLET_RADIUS));
    render_params_free(&r);
    /* Either order, with other items between; the bounds themselves. */
    CHECK(parse(HEAD "DROPLET RADIUS 1 voxel size 5 liquid water content 10\n", &r, &d) == CLOUD_OK);
    CHECK_NEAR(r.extinction_per_km, 15000.0, 1e-9);
    render_params_free(&r);
    CHECK(parse(HEAD "droplet radius 100 liquid water content 1e-3\n", &r, &d) == CLOUD_OK);
    CHECK_NEAR(r.extinction_per_km, 0.015, 1e-15);
    render_params_free(&r);
    /* Without them, the thesis default stays. */
    CHECK(parse(HEAD, &r, &d) == CLOUD_OK);
    CHECK_NEAR(r.extinction_per_km, 16.33, 0);
    CHECK(!(r.set & RENDER_SET_EXTINCTION));
    render_params_free(&r);
}

/* pixel samples and background: the values, either background, a sky after it. */
static void test_picture_items(void)
{
    RenderParams r;
    Diagnostic d;
    CHECK(parse(HEAD "pixel samples 16\nbackground black\n", &r, &d) == CLOUD_OK);
    CHECK(r.pixel_samples == 16 && r.background_sky == 0);
    CHECK((r.set & RENDER_SET_PIXEL_SAMPLES) && (r.set & RENDER_SET_BACKGROUND));
    render_params_free(&r);
    CHECK(parse(HEAD "background sky\nmethod full\nsky uniform <0.1, 0.2, 0.3>\npixel samples 1024\n", &r, &d) ==
          CLOUD_OK);
    CHECK(r.background_sky == 1 && r.pixel_samples == 1024 && r.sky == SKY_UNIFORM);
    render_params_free(&r);
    CHECK(parse(HEAD "Pixel Samples 1 BACKGROUND SKY sky preetham turbidity 3\n", &r, &d) == CLOUD_OK);
    CHECK(r.background_sky == 1 && r.pixel_samples == 1);
    render_params_free(&r);
}

int main(void)
{
    test_picture_items();
    test_optics_from_water();
    test_light_extensions();
    test_init();
    test_thesis_spellings();
    test_extensions();
    test_paths();
    test_bad_table();
    test_bytes();
    test_load();
    CHECK_DONE();
}
