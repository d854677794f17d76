/* cloudscene — the fly-through over a terrain with billboard clouds (SPEC §8), in a window
 * or headless. A thin front: arguments in, library calls, exit code out (0 success, 1 input
 * or runtime error, 2 usage error).
 */
#include <errno.h>
#include <getopt.h>
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <strings.h>
#include <time.h>

#include "cleanup.h"
#include "cloud_limits.h"
#include "clock.h"
#include "context.h"
#include "flight.h"
#include "image.h"
#include "scene.h"
#include "version.h"

static void print_usage(FILE *stream)
{
    fputs("Usage: cloudscene [OPTION]... SCENE.scene\n"
          "Fly over a terrain under clouds: each cloud a billboard that cross-fades the\n"
          "pictures of its view set (cloudrender --views), its shadow on the ground.\n"
          "Keys: Up/Down move along/against the view, Left/Right turn, Page Up/Down look\n"
          "up/down, Home/End rotate the viewer about the terrain's centre, F1/F2 move the\n"
          "clouds along -x/+x and F3/F4 along -z/+z, F12 writes --screenshot, Esc quits.\n"
          "\n"
          "Options:\n"
          "      --headless          no window: draw with OSMesa and write PNG frames\n"
          "  -o, --output=FILE       headless frames: FILE, or a pattern with one %d\n"
          "                          (e.g. frame%04d.png) for several (default frame.png)\n"
          "      --size=WxH          frame or window size (default: the scene's window)\n"
          "      --camera=X,Z,EYE,HEADING,PITCH\n"
          "                          the viewer: position on the terrain, eye height above\n"
          "                          it, heading and pitch in degrees (default: the\n"
          "                          scene's)\n"
          "      --path=FILE         headless: one frame per line 'X Z EYE HEADING PITCH'\n"
          "      --keys=SEQUENCE     headless: key presses replayed at a fixed time step,\n"
          "                          e.g. 'up:30,left:10,f1:5,wait:3' (key:steps); keys are\n"
          "                          up down left right pageup pagedown home end f1-f4\n"
          "                          wait; one frame after each step with a %d pattern,\n"
          "                          else the last\n"
          "      --step=SECONDS      the time step of --keys (default 1/30)\n"
          "      --benchmark=N       headless: draw N frames, print frames per second\n"
          "      --screenshot=FILE   window: F12 writes the window's picture to FILE\n"
          "      --max-texture=N     tile pictures larger than N x N (default: the GL\n"
          "                          limit)\n"
          "      --cloud-layer=L     one world: draw the clouds into the frame (L =\n"
          "                          full, the default) or into a layer of half its\n"
          "                          width and height, composited over sky and\n"
          "                          terrain (half: faster where clouds fill the\n"
          "                          screen, their edges a little softer)\n"
          "  -h, --help              show this help and exit\n"
          "  -V, --version           show the version and exit\n"
          "\n"
          "The scene file (grammars/scene.ebnf): terrain, sun, window, observer, clouds\n"
          "with their view sets, and either the thesis' painted sky ('sky horizon <r,g,b>\n"
          "zenith <r,g,b>', the default look) or one world (SPEC 10), where every pixel is\n"
          "the tone-mapped radiance of the same sun and sky the view sets were baked under:\n"
          "  sky preetham turbidity T [scale S] [below <r,g,b>]   the sky of cloudrender\n"
          "  sky uniform <r,g,b> [below <r,g,b>]\n"
          "  sun colour <r,g,b>      the sun's RGB irradiance (default <1,1,1>)\n"
          "  ground albedo <r,g,b>   the Lambertian terrain (default <0.2,0.3,0.12>)\n"
          "  exposure EV             the tone map's stops (default 0)\n"
          "One world draws in linear light (a half-float framebuffer object) and warns when\n"
          "a view set was baked under another sun or sky than the scene's.\n"
          "\n",
          stream);
    fprintf(stream,
            "Limits: a view set's pictures of at most %d pixels per side and %ld in\n"
            "all, each of the first one's size (checked on its header before decoding),\n"
            "all of a scene's together at most %.0f MiB of texels; a scene of %d clouds;\n"
            "a --path of %d MiB and %d frames; --keys of %d steps in all;\n"
            "positions within %g world units.\n"
            "Pictures lie beside their manifest (plain names only); a file that is not of\n"
            "the expected format is reported without echoing its content.\n"
            "\n"
            "Exit status: 0 on success, 1 on bad input or a failed write, 2 on a usage error.\n",
            CLOUD_IMAGE_MAX_SIDE, CLOUD_IMAGE_MAX_PIXELS, CLOUD_SCENE_MAX_TEXEL_BYTES / 1048576.0,
            SCENE_MAX_CLOUDS, FLIGHT_PATH_MAX_BYTES >> 20, FLIGHT_PATH_MAX_FRAMES, FLIGHT_KEYS_MAX_TOTAL,
            CLOUD_WORLD_MAX);
}

/* "frame%04d.png" with index → a name; a name without % stays as it is. */
static void frame_name(const char *pattern, int index, char *buf, size_t size)
{
    const char *pc = strchr(pattern, '%');
    if (!pc) {
        snprintf(buf, size, "%s", pattern);
        return;
    }
    /* only one conversion, %d or %0Nd, is allowed (checked in main) */
    const char *digits = pc + 1;
    int zero = digits[0] == '0';
    int width = atoi(digits);
    size_t spec = strspn(digits, "0123456789") + 2; /* '%', digits, 'd' */
    if (zero)
        snprintf(buf, size, "%.*s%0*d%s", (int)(pc - pattern), pattern, width, index, pc + spec);
    else
        snprintf(buf, size, "%.*s%*d%s", (int)(pc - pattern), pattern, width, index, pc + spec);
}

static int valid_pattern(const char *pattern)
{
    const char *pc = strchr(pattern, '%');
    if (!pc)
        return 1;
    size_t digits = strspn(pc + 1, "0123456789");
    return pc[1 + digits] == 'd' && !strchr(pc + 2 + digits, '%') && digits <= 2;
}

/* The frame just drawn as a PNG: the one world's frame as scene_draw kept it (headless),
 * else read from the default framebuffer. */
static CloudStatus write_frame(const Scene *scene, const GLApi *gl, int width, int height, const char *path,
                               Diagnostic *d)
{
    unsigned char *rgba = malloc((size_t)width * (size_t)height * 4);
    if (!rgba)
        return diag_set(d, CLOUD_ERR_NOMEM, NULL, 0, 0, "out of memory");
    int kept_width = 0, kept_height = 0;
    const unsigned char *kept = scene_frame_pixels(scene, &kept_width, &kept_height);
    if (kept && kept_width == width && kept_height == height) {
        size_t row = (size_t)width * 4; /* GL's rows run bottom-up; files top-down */
        for (int y = 0; y < height; y++)
            memcpy(rgba + (size_t)y * row, kept + (size_t)(height - 1 - y) * row, row);
    } else {
        context_read_frame(gl, width, height, rgba);
    }
    CloudStatus status = image_write_png_bytes(rgba, width, height, path, d);
    free(rgba);
    return status;
}

/* --benchmark: N frames turning half a degree each, timed; prints frames per second. */
static int run_benchmark(Scene *scene, const GLApi *gl, int width, int height, int frames)
{
    scene_draw(scene, width, height); /* warm up: textures, the shadow */
    gl->Finish();
    double t0 = clock_seconds();
    for (int f = 0; f < frames; f++) {
        scene->viewer.heading_deg += 0.5;
        scene_draw(scene, width, height);
        gl->Finish();
    }
    double seconds = clock_seconds() - t0;
    printf("%d frames of %d x %d in %.3f s: %.1f frames per second\n", frames, width, height, seconds,
           frames / seconds);
    return 0;
}

/* --path: one frame per viewer of the (already checked) path. */
static int run_path(Scene *scene, const GLApi *gl, int width, int height, const Viewer *frames, size_t count,
                    const char *output)
{
    Diagnostic diag;
    for (size_t f = 0; f < count; f++) {
        scene->viewer = frames[f];
        scene_draw(scene, width, height);
        char name[4096];
        frame_name(output, (int)f, name, sizeof name);
        if (write_frame(scene, gl, width, height, name, &diag) != CLOUD_OK) {
            diag_write(stderr, &diag);
            return 1;
        }
    }
    return 0;
}

/* --keys (or no option: one frame of the scene's viewer): the key steps replayed at a
 * fixed time step, a frame after each with a %d pattern, else one at the end. */
static int run_keys(Scene *scene, const GLApi *gl, int width, int height, const KeyStep *steps, size_t count,
                    double step, const char *output, int have_keys)
{
    Diagnostic diag;
    int frame = 0, every = have_keys && strchr(output, '%') != NULL;
    for (size_t i = 0; i < count; i++)
        for (int r = 0; r < steps[i].steps; r++) {
            int held[KEY_COUNT] = {0};
            if (steps[i].key >= 0)
                held[steps[i].key] = 1;
            scene_update(scene, held, step);
            if (every) {
                char name[4096];
                scene_draw(scene, width, height);
                frame_name(output, frame++, name, sizeof name);
                if (write_frame(scene, gl, width, height, name, &diag) != CLOUD_OK) {
                    diag_write(stderr, &diag);
                    return 1;
                }
            }
        }
    if (!every) {
        char name[4096];
        scene_draw(scene, width, height);
        frame_name(output, 0, name, sizeof name);
        if (write_frame(scene, gl, width, height, name, &diag) != CLOUD_OK) {
            diag_write(stderr, &diag);
            return 1;
        }
    }
    return 0;
}

/* The window: keys move the viewer by the frame's time, F12 writes --screenshot, the
 * title shows where the viewer is and the frame time. */
static int run_window(Scene *scene, const GLApi *gl, SceneContext *ctx, const char *screenshot)
{
    Diagnostic diag;
    double last = context_time(ctx), shown = last;
    int quit = 0, frames = 0;
    while (!quit) {
        int held[KEY_COUNT], shot;
        context_poll(ctx, held, &quit, &shot);
        double now = context_time(ctx), dt = now - last;
        last = now;
        scene_update(scene, held, dt > 0.25 ? 0.25 : dt);
        int w, h;
        context_size(ctx, &w, &h);
        scene_draw(scene, w, h);
        if (shot && screenshot) {
            if (write_frame(scene, gl, w, h, screenshot, &diag) != CLOUD_OK)
                diag_write(stderr, &diag);
            else
                fprintf(stderr, "cloudscene: wrote %s\n", screenshot);
        }
        context_swap(ctx);
        frames++;
        if (now - shown > 0.5) {
            char title[160];
            snprintf(title, sizeof title, "cloudscene: x %.0f z %.0f eye %.0f heading %.0f pitch %.0f, %.1f ms a frame",
                     scene->viewer.x, scene->viewer.z, scene->viewer.eye_height, scene->viewer.heading_deg,
                     scene->viewer.pitch_deg, 1000.0 * (now - shown) / frames);
            context_set_title(ctx, title);
            shown = now;
            frames = 0;
        }
    }
    return 0;
}

int main(int argc, char **argv)
{
    static const struct option options[] = {
        {"headless", no_argument, NULL, 'H'},       {"output", required_argument, NULL, 'o'},
        {"size", required_argument, NULL, 's'},     {"camera", required_argument, NULL, 'c'},
        {"path", required_argument, NULL, 'p'},     {"keys", required_argument, NULL, 'k'},
        {"step", required_argument, NULL, 't'},     {"benchmark", required_argument, NULL, 'b'},
        {"screenshot", required_argument, NULL, 'S'}, {"max-texture", required_argument, NULL, 'm'},
        {"cloud-layer", required_argument, NULL, 'L'},
        {"help", no_argument, NULL, 'h'},           {"version", no_argument, NULL, 'V'},
        {NULL, 0, NULL, 0},
    };
    cleanup_install_signal_handlers(); /* no temporary outlives Ctrl-C */
    int headless = 0, width = 0, height = 0, have_camera = 0, benchmark = 0, max_texture = 0;
    int cloud_layer = SCENE_LAYER_FULL;
    const char *output = "frame.png", *path_file = NULL, *keys_text = NULL, *screenshot = NULL;
    Viewer camera;
    double step = 1.0 / 30.0;
    memset(&camera, 0, sizeof camera);
    int c;
    while ((c = getopt_long(argc, argv, "o:hV", options, NULL)) != -1) {
        switch (c) {
        case 'H': headless = 1; break;
        case 'o': output = optarg; break;
        case 's': {
            char x;
            int used = 0;
            if (sscanf(optarg, "%d%c%d%n", &width, &x, &height, &used) != 3 || optarg[used] != '\0' ||
                (x != 'x' && x != 'X') || width < 16 || height < 16 || width > CLOUD_IMAGE_MAX_SIDE ||
                height > CLOUD_IMAGE_MAX_SIDE || (long)width * height > CLOUD_IMAGE_MAX_PIXELS) {
                fprintf(stderr, "cloudscene: --size wants WIDTHxHEIGHT, each 16 to %d and %ld pixels in all, "
                                "not '%s'\n", CLOUD_IMAGE_MAX_SIDE, CLOUD_IMAGE_MAX_PIXELS, optarg);
                return 2;
            }
            break;
        }
        case 'c': {
            const char *why = NULL;
            if (!viewer_parse_camera(optarg, &camera, &why)) {
                fprintf(stderr, "cloudscene: --camera wants X,Z,EYE,HEADING,PITCH (eye >= 0, |pitch| <= 89), "
                                "not '%s': %s\n", optarg, why);
                return 2;
            }
            have_camera = 1;
            break;
        }
        case 'p': path_file = optarg; break;
        case 'k': keys_text = optarg; break;
        case 't': {
            char *end;
            step = strtod(optarg, &end);
            if (end == optarg || *end || !(step > 0.0) || step > 10.0) {
                fprintf(stderr, "cloudscene: --step wants seconds in (0, 10], not '%s'\n", optarg);
                return 2;
            }
            break;
        }
        case 'b': {
            char *end;
            long v = strtol(optarg, &end, 10);
            if (*end || v < 1 || v > 100000) {
                fprintf(stderr, "cloudscene: --benchmark wants a frame count from 1 to 100000, not '%s'\n", optarg);
                return 2;
            }
            benchmark = (int)v;
            break;
        }
        case 'S': screenshot = optarg; break;
        case 'm': {
            char *end;
            long v = strtol(optarg, &end, 10);
            if (*end || v < 16 || v > 65536) {
                fprintf(stderr, "cloudscene: --max-texture wants 16 to 65536, not '%s'\n", optarg);
                return 2;
            }
            max_texture = (int)v;
            break;
        }
        case 'L':
            if (strcmp(optarg, "full") == 0)
                cloud_layer = SCENE_LAYER_FULL;
            else if (strcmp(optarg, "half") == 0)
                cloud_layer = SCENE_LAYER_HALF;
            else {
                fprintf(stderr, "cloudscene: --cloud-layer wants full or half, not '%s'\n", optarg);
                return 2;
            }
            break;
        case 'h': print_usage(stdout); return 0;
        case 'V': printf("cloudscene (cloudtools) %s\n", CLOUD_VERSION); return 0;
        default:
            fputs("Try 'cloudscene --help' for more information.\n", stderr);
            return 2;
        }
    }
    if (optind != argc - 1) {
        fprintf(stderr, "cloudscene: %s\nTry 'cloudscene --help' for more information.\n",
                optind == argc ? "missing the scene file" : "more than one scene file given");
        return 2;
    }
    if (!headless && (path_file || keys_text || benchmark)) {
        fputs("cloudscene: --path, --keys and --benchmark are for --headless\n", stderr);
        return 2;
    }
    if (headless && screenshot) {
        fputs("cloudscene: --screenshot is for the window; headless frames go to -o\n", stderr);
        return 2;
    }
    if ((path_file != NULL) + (keys_text != NULL) + (benchmark != 0) > 1) {
        fputs("cloudscene: choose one of --path, --keys and --benchmark\n", stderr);
        return 2;
    }
    if (!valid_pattern(output)) {
        fprintf(stderr, "cloudscene: the output pattern may hold one %%d (or %%0Nd), not '%s'\n", output);
        return 2;
    }
    KeyStep *steps = NULL;
    size_t step_count = 0;
    if (keys_text && !flight_keys_parse(keys_text, &steps, &step_count)) {
        fprintf(stderr, "cloudscene: --keys wants KEY[:STEPS],... with keys up down left right pageup "
                        "pagedown home end f1 f2 f3 f4 wait (at most %d steps each, %d in all), not '%s'\n",
                FLIGHT_KEYS_MAX_STEPS, FLIGHT_KEYS_MAX_TOTAL, keys_text);
        return 2;
    }
    /* The camera path is read before anything is drawn, so a bad line costs no frame. */
    Viewer *path_frames = NULL;
    size_t path_count = 0;

    Diagnostic diag;
    diag_clear(&diag);
    Scene scene;
    if (path_file && flight_path_load(path_file, &path_frames, &path_count, &diag) != CLOUD_OK) {
        diag_write(stderr, &diag);
        free(steps);
        return 1;
    }
    if (path_count > 1 && !strchr(output, '%')) {
        fprintf(stderr, "%s: error: a path of several frames needs an output pattern with %%d\n", path_file);
        free(steps);
        free(path_frames);
        return 1;
    }
    if (scene_load(&scene, argv[optind], &diag) != CLOUD_OK) {
        diag_write(stderr, &diag);
        size_t n = strlen(diag.path);
        if (diag.status == CLOUD_ERR_IO && strstr(diag.message, "cannot open") && n > 6 &&
            strcmp(diag.path + n - 6, ".views") == 0)
            fputs("note: view sets are made by cloudrender: cloudrender NAME.render --views 8 (in the folder\n"
                  "      the scene names them from; ./build.sh demo bakes the examples' into build/demo)\n",
                  stderr);
        free(steps);
        free(path_frames);
        return 1;
    }
    for (const char *w = scene.warnings; w && *w;) { /* one world: pictures baked in another light */
        size_t n = strcspn(w, "\n");
        fprintf(stderr, "cloudscene: warning: %.*s\n", (int)n, w);
        w += n + (w[n] == '\n');
    }
    if (have_camera)
        scene.viewer = camera;
    if (!width) {
        width = scene.desc.window_width;
        height = scene.desc.window_height;
    }
    int exit_code = 1;
    GLApi gl;
    SceneContext *ctx = NULL;
    CloudStatus status = headless ? context_open_headless(width, height, &ctx, &gl, &diag)
                                  : context_open_window(width, height, "cloudscene", &ctx, &gl, &diag);
    if (status == CLOUD_OK)
        status = scene_gl_init(&scene, &gl, max_texture, &diag);
    scene.frame_in_memory = headless;
    scene.cloud_layer = cloud_layer;
    if (status != CLOUD_OK) {
        diag_write(stderr, &diag);
        goto done;
    }
    if (headless && benchmark)
        exit_code = run_benchmark(&scene, &gl, width, height, benchmark);
    else if (headless && path_file)
        exit_code = run_path(&scene, &gl, width, height, path_frames, path_count, output);
    else if (headless)
        exit_code = run_keys(&scene, &gl, width, height, steps, step_count, step, output, keys_text != NULL);
    else
        exit_code = run_window(&scene, &gl, ctx, screenshot);
done:
    free(steps);
    free(path_frames);
    scene_free(&scene);
    context_close(ctx);
    return exit_code;
}
