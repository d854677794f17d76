/* test_flight — the viewer's checks and the command line's cameras, camera paths and key
 * sequences (flight.h): every NaN, infinity and out-of-range value refused with its
 * place, the valid forms read exactly. */
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "check.h"
#include "flight.h"

static void test_camera(void)
{
    Viewer v;
    const char *why = NULL;
    CHECK(viewer_parse_camera("760,400,60,20,-20.5", &v, &why));
    CHECK(v.x == 760 && v.z == 400 && v.eye_height == 60 && v.heading_deg == 20 && v.pitch_deg == -20.5);
    CHECK(viewer_parse_camera("0, 0, 0, -1e9, 89", &v, &why));
    static const char *const bad[] = {
        "nan,0,10,0,0", "0,0,nan,0,0", "0,0,10,0,nan", "0,0,10,inf,0", "-inf,0,10,0,0",
        "1e300,0,10,0,0", "0,0,-1,0,0", "0,0,1e10,0,0", "0,0,10,0,89.5", "0,0,10,2e9,0",
        "0,0,10,0", "0,0,10,0,0,0", "0,0,10,0,0x", "", "a,b,c,d,e", "0;0;10;0;0",
    };
    for (size_t i = 0; i < sizeof bad / sizeof bad[0]; i++) {
        Viewer before = {1, 2, 3, 4, 5}, after = before;
        why = NULL;
        CHECK(!viewer_parse_camera(bad[i], &after, &why));
        CHECK(why != NULL);
        CHECK(memcmp(&before, &after, sizeof before) == 0);
        if (viewer_parse_camera(bad[i], &after, &why))
            fprintf(stderr, "  accepted '%s'\n", bad[i]);
    }
    Viewer nan_eye = {0, 0, NAN, 0, 0}, nan_pitch = {0, 0, 1, 0, NAN}, fine = {5, 5, 1, 720, -89};
    CHECK(viewer_problem(&nan_eye) != NULL);
    CHECK(viewer_problem(&nan_pitch) != NULL);
    CHECK(viewer_problem(&fine) == NULL);
}

static void test_path(void)
{
    static const char good[] = "# a flight\n700 20 90 10 12\n\n  760 400 60 20 20 # comment\r\n450 470 30 0 80";
    Viewer *frames = NULL;
    size_t count = 0;
    Diagnostic d;
    CHECK(flight_path_parse("p.path", good, sizeof good - 1, &frames, &count, &d) == CLOUD_OK);
    CHECK(count == 3);
    if (count == 3) {
        CHECK(frames[0].x == 700 && frames[0].pitch_deg == 12);
        CHECK(frames[1].z == 400 && frames[1].heading_deg == 20);
        CHECK(frames[2].eye_height == 30 && frames[2].pitch_deg == 80);
    }
    free(frames);
    static const struct {
        const char *text;
        int line, column;
        const char *message;
    } bad[] = {
        {"nan 0 10 0 0\n", 1, 1, "expected 'X Z EYE HEADING PITCH': five finite numbers"},
        {"1 2 3 4 5\n700 nan 10 0 0\n", 2, 5, "expected 'X Z EYE HEADING PITCH': five finite numbers"},
        {"1 2 3 4\n", 1, 8, "expected 'X Z EYE HEADING PITCH': five finite numbers"},
        {"1 2 3 4 5 6\n", 1, 11, "unexpected text after 'X Z EYE HEADING PITCH'"},
        {"1 2 -3 4 5\n", 1, 1, "the eye height must be between 0 and 1e9"},
        {"1 2 3 4 90\n", 1, 1, "the pitch must be between -89 and 89 degrees"},
        {"1 2 3 4 1e999\n", 1, 9, "expected 'X Z EYE HEADING PITCH': five finite numbers"},
        {"1e300 2 3 4 5\n", 1, 1, "the position must be finite and within -1e9 and 1e9"},
        {"# nothing\n\n", 0, 0, "the camera path holds no frame"},
    };
    for (size_t i = 0; i < sizeof bad / sizeof bad[0]; i++) {
        diag_clear(&d);
        frames = NULL;
        CHECK(flight_path_parse("p.path", bad[i].text, strlen(bad[i].text), &frames, &count, &d) != CLOUD_OK);
        CHECK(frames == NULL);
        CHECK_STR(d.message, bad[i].message);
        CHECK(d.line == bad[i].line && d.column == bad[i].column);
        if (d.line != bad[i].line || d.column != bad[i].column)
            fprintf(stderr, "  case %zu at %d:%d\n", i, d.line, d.column);
    }
    static const char nul[] = "1 2 3 4 5\n1 2\0 3 4 5\n";
    CHECK(flight_path_parse("p.path", nul, sizeof nul - 1, &frames, &count, &d) == CLOUD_ERR_SYNTAX);
    CHECK_STR(d.message, "unexpected NUL byte");
    CHECK(d.line == 2 && d.column == 4);
}

static void test_keys(void)
{
    KeyStep *steps = NULL;
    size_t count = 0;
    CHECK(flight_keys_parse("up:30,LEFT:10,f1:5,wait", &steps, &count));
    CHECK(count == 4);
    if (count == 4) {
        CHECK(steps[0].key == KEY_FORWARD && steps[0].steps == 30);
        CHECK(steps[1].key == KEY_TURN_LEFT && steps[1].steps == 10);
        CHECK(steps[2].key == KEY_CLOUDS_WEST && steps[2].steps == 5);
        CHECK(steps[3].key == -1 && steps[3].steps == 1);
    }
    free(steps);
    static const char *const bad[] = {"", ",", "up:", "up:0", "up:-1", "up:100001", "up:99999999999999999999",
                                      "up:1x", "jump", "up,,down", "up:nan"};
    for (size_t i = 0; i < sizeof bad / sizeof bad[0]; i++) {
        steps = NULL;
        CHECK(!flight_keys_parse(bad[i], &steps, &count));
    }
    /* 1 000 000 steps in all at most: eleven keys of 100 000 are too many */
    char many[256] = "";
    for (int i = 0; i < 11; i++)
        strcat(many, i ? ",up:100000" : "up:100000");
    CHECK(!flight_keys_parse(many, &steps, &count));
    many[strlen(many) - strlen(",up:100000")] = '\0';
    CHECK(flight_keys_parse(many, &steps, &count));
    free(steps);
}

int main(void)
{
    test_camera();
    test_path();
    test_keys();
    CHECK_DONE();
}
