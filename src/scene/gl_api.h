/* gl_api.h — the OpenGL 1.x functions the scene draws with, as a table of pointers.
 *
 * The drawing code links no GL library: a window context (GLFW, which loads libGL itself)
 * and a headless one (OSMesa, opened at run time) each fill this table from their own
 * GetProcAddress. So one binary can do both without the pitfall of libGL and libOSMesa
 * exporting the same entry points (ECOSYSTEM.md: OSMesa frames came out black).
 * Only <GL/gl.h>'s types and constants are used from the headers.
 */
#ifndef CLOUD_GL_API_H
#define CLOUD_GL_API_H

#include <GL/gl.h>

#include "diag.h"

#define GL_API_FUNCTIONS(X)                                                              \
    X(void, Viewport, (GLint, GLint, GLsizei, GLsizei))                                  \
    X(void, ClearColor, (GLclampf, GLclampf, GLclampf, GLclampf))                        \
    X(void, Clear, (GLbitfield))                                                         \
    X(void, Enable, (GLenum))                                                            \
    X(void, Disable, (GLenum))                                                           \
    X(void, MatrixMode, (GLenum))                                                        \
    X(void, LoadIdentity, (void))                                                        \
    X(void, LoadMatrixf, (const GLfloat *))                                              \
    X(void, PushMatrix, (void))                                                          \
    X(void, PopMatrix, (void))                                                           \
    X(void, Translatef, (GLfloat, GLfloat, GLfloat))                                     \
    X(void, Begin, (GLenum))                                                             \
    X(void, End, (void))                                                                 \
    X(void, Vertex3f, (GLfloat, GLfloat, GLfloat))                                       \
    X(void, TexCoord2f, (GLfloat, GLfloat))                                              \
    X(void, Color4f, (GLfloat, GLfloat, GLfloat, GLfloat))                               \
    X(void, Lightfv, (GLenum, GLenum, const GLfloat *))                                  \
    X(void, LightModelfv, (GLenum, const GLfloat *))                                     \
    X(void, Materialfv, (GLenum, GLenum, const GLfloat *))                               \
    X(void, ShadeModel, (GLenum))                                                        \
    X(void, GenTextures, (GLsizei, GLuint *))                                            \
    X(void, DeleteTextures, (GLsizei, const GLuint *))                                   \
    X(void, BindTexture, (GLenum, GLuint))                                               \
    X(void, TexImage2D, (GLenum, GLint, GLint, GLsizei, GLsizei, GLint, GLenum, GLenum, const GLvoid *)) \
    X(void, TexSubImage2D, (GLenum, GLint, GLint, GLint, GLsizei, GLsizei, GLenum, GLenum, const GLvoid *)) \
    X(void, TexParameteri, (GLenum, GLenum, GLint))                                      \
    X(void, TexParameterfv, (GLenum, GLenum, const GLfloat *))                           \
    X(void, TexEnvi, (GLenum, GLenum, GLint))                                            \
    X(void, TexEnvfv, (GLenum, GLenum, const GLfloat *))                                 \
    X(void, TexGeni, (GLenum, GLenum, GLint))                                            \
    X(void, TexGenfv, (GLenum, GLenum, const GLfloat *))                                 \
    X(void, BlendFunc, (GLenum, GLenum))                                                 \
    X(void, DepthMask, (GLboolean))                                                      \
    X(void, DepthFunc, (GLenum))                                                         \
    X(void, DepthRange, (GLclampd, GLclampd))                                            \
    X(void, GetIntegerv, (GLenum, GLint *))                                              \
    X(void, ReadPixels, (GLint, GLint, GLsizei, GLsizei, GLenum, GLenum, GLvoid *))      \
    X(void, PixelStorei, (GLenum, GLint))                                                \
    X(void, Finish, (void))                                                              \
    X(void, EnableClientState, (GLenum))                                                 \
    X(void, DisableClientState, (GLenum))                                                \
    X(void, VertexPointer, (GLint, GLenum, GLsizei, const GLvoid *))                     \
    X(void, NormalPointer, (GLenum, GLsizei, const GLvoid *))                            \
    X(void, DrawElements, (GLenum, GLsizei, GLenum, const GLvoid *))                     \
    X(GLenum, GetError, (void))                                                          \
    X(void, ActiveTexture, (GLenum))                                                     \
    X(void, MultiTexCoord2f, (GLenum, GLfloat, GLfloat))                                 \
    X(const GLubyte *, GetString, (GLenum))                                              \
    X(void, ColorPointer, (GLint, GLenum, GLsizei, const GLvoid *))                      \
    X(void, DrawPixels, (GLsizei, GLsizei, GLenum, GLenum, const GLvoid *))              \
    X(void, Fogi, (GLenum, GLint))                                                       \
    X(void, Fogf, (GLenum, GLfloat))                                                     \
    X(void, Fogfv, (GLenum, const GLfloat *))                                            \
    X(void, AlphaFunc, (GLenum, GLclampf))

/* What a scene of one physical world (SPEC §10) needs beyond OpenGL 1.3, loaded when
 * present (NULL when not; scene_gl_init refuses such a scene without them): a framebuffer
 * object to draw in linear light (EXT_framebuffer_object), the secondary colour that adds
 * the terrain's sky light after texturing (EXT_secondary_color, GL 1.4), a raster position
 * in window coordinates for the tone-mapped frame (ARB_window_pos, GL 1.4), and unclamped
 * vertex colours (ARB_color_buffer_float); for the clouds' layer of half the frame's size,
 * a copy of the frame's depth into it (EXT_framebuffer_blit: without it the clouds are
 * drawn into the frame itself). And for any scene, fog coordinates per vertex
 * (EXT_fog_coord, GL 1.4), the optical depth of the cloud the eye is inside (inside.h);
 * without them the billboard fades as the eye enters but no fog is drawn. */
#define GL_API_OPTIONAL(X)                                                               \
    X(void, GenFramebuffersEXT, (GLsizei, GLuint *))                                     \
    X(void, DeleteFramebuffersEXT, (GLsizei, const GLuint *))                            \
    X(void, BindFramebufferEXT, (GLenum, GLuint))                                        \
    X(void, FramebufferRenderbufferEXT, (GLenum, GLenum, GLenum, GLuint))                \
    X(GLenum, CheckFramebufferStatusEXT, (GLenum))                                       \
    X(void, GenRenderbuffersEXT, (GLsizei, GLuint *))                                    \
    X(void, DeleteRenderbuffersEXT, (GLsizei, const GLuint *))                           \
    X(void, BindRenderbufferEXT, (GLenum, GLuint))                                       \
    X(void, RenderbufferStorageEXT, (GLenum, GLenum, GLsizei, GLsizei))                  \
    X(void, BlitFramebufferEXT, (GLint, GLint, GLint, GLint, GLint, GLint, GLint, GLint, GLbitfield, GLenum)) \
    X(void, SecondaryColorPointer, (GLint, GLenum, GLsizei, const GLvoid *))             \
    X(void, WindowPos2i, (GLint, GLint))                                                 \
    X(void, ClampColorARB, (GLenum, GLenum))                                             \
    X(void, FogCoordf, (GLfloat))                                                        \
    X(void, FogCoordPointer, (GLenum, GLsizei, const GLvoid *))

typedef struct GLApi {
#define GL_API_MEMBER(ret, name, args) ret(APIENTRY *name) args;
    GL_API_FUNCTIONS(GL_API_MEMBER)
    GL_API_OPTIONAL(GL_API_MEMBER)
#undef GL_API_MEMBER
} GLApi;

typedef void (*GLProc)(void);
typedef GLProc (*GLGetProc)(void *user, const char *name);

/* Fills the table through get_proc(user, "glViewport"), ...; fails naming the first
 * missing one of GL_API_FUNCTIONS (those of GL_API_OPTIONAL may stay NULL). `user` is the loader's own (OSMesa's GetProcAddress, which it found at
 * run time), so no loader needs a global. */
CloudStatus gl_api_load(GLApi *gl, GLGetProc get_proc, void *user, Diagnostic *d);

#endif
