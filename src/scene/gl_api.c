/* gl_api.c — filling the GL function table (see gl_api.h). */
#include "gl_api.h"

#include <string.h>

CloudStatus gl_api_load(GLApi *gl, GLGetProc get_proc, void *user, Diagnostic *d)
{
    memset(gl, 0, sizeof *gl);
    GLProc p;
#define GL_API_LOAD(ret, name, args)                                                            \
    p = get_proc(user, "gl" #name);                                                             \
    if (!p)                                                                                     \
        return diag_set(d, CLOUD_ERR_IO, NULL, 0, 0, "the OpenGL function gl%s is missing", #name); \
    memcpy(&gl->name, &p, sizeof p);
    GL_API_FUNCTIONS(GL_API_LOAD)
#undef GL_API_LOAD
#define GL_API_LOAD_OPTIONAL(ret, name, args) \
    p = get_proc(user, "gl" #name);           \
    memcpy(&gl->name, &p, sizeof p);
    GL_API_OPTIONAL(GL_API_LOAD_OPTIONAL)
#undef GL_API_LOAD_OPTIONAL
    return CLOUD_OK;
}
