/* context.h — where cloudscene draws: a GLFW window, or an OSMesa buffer opened at run time.
 *
 * Both fill the same GLApi table from their own GetProcAddress; libOSMesa is dlopen()ed
 * only for --headless and libGL is loaded by GLFW only for a window, so the two never
 * meet in one process (ECOSYSTEM.md's black-frames pitfall).
 */
#ifndef CLOUD_SCENE_CONTEXT_H
#define CLOUD_SCENE_CONTEXT_H

#include "diag.h"
#include "gl_api.h"
#include "scene.h"

typedef struct SceneContext SceneContext;

CloudStatus context_open_headless(int width, int height, SceneContext **out, GLApi *gl, Diagnostic *d);
CloudStatus context_open_window(int width, int height, const char *title, SceneContext **out, GLApi *gl,
                                Diagnostic *d);
void context_close(SceneContext *ctx);

/* Window only: events, the keys held (SceneKey order), whether Esc or the close box asked
 * to quit, whether F12 was pressed since the last call, the frame's end. */
void context_poll(SceneContext *ctx, int held[KEY_COUNT], int *quit, int *screenshot);
void context_swap(SceneContext *ctx);
void context_set_title(SceneContext *ctx, const char *title);
double context_time(SceneContext *ctx);
void context_size(SceneContext *ctx, int *width, int *height);

/* The frame just drawn as top-down 8-bit RGBA (width·height·4 bytes into rgba). */
void context_read_frame(const GLApi *gl, int width, int height, unsigned char *rgba);

#endif
