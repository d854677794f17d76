/* viewset_folder.c — the file policy of --out-dir (see viewset_folder.h). */
#include "viewset_folder.h"

#include <dirent.h>
#include <errno.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <sys/stat.h>
#include <unistd.h>

#include "cleanup.h"
#include "text_file.h"
#include "viewset_manifest.h"

/* Removes the plain files of a folder and the folder (the sets we write have no subfolders). */
static void remove_folder(const char *folder)
{
    DIR *dir = opendir(folder);
    if (dir) {
        struct dirent *e;
        while ((e = readdir(dir)) != NULL) {
            if (strcmp(e->d_name, ".") == 0 || strcmp(e->d_name, "..") == 0)
                continue;
            char *path = path_join(folder, e->d_name);
            if (path) {
                unlink(path);
                free(path);
            }
        }
        closedir(dir);
    }
    rmdir(folder);
}

/* Whether `name` is the manifest, a picture it names, or that picture's EXR twin. */
static int named_by_set(const ViewSetManifest *m, const char *manifest_name, const char *name)
{
    if (strcmp(name, manifest_name) == 0)
        return 1;
    const char *pictures[2 * VIEWSET_MAX_VIEWS + 4];
    size_t n = 0;
    for (size_t i = 0; i < m->view_count && i < VIEWSET_MAX_VIEWS; i++) {
        pictures[n++] = m->views[i].file;
        pictures[n++] = m->views[i].depth_file;
    }
    pictures[n++] = m->below.file;
    if (m->has_above)
        pictures[n++] = m->above.file;
    pictures[n++] = m->shadow_file;
    pictures[n++] = m->inside_file;
    size_t length = strlen(name);
    for (size_t i = 0; i < n; i++) {
        const char *p = pictures[i];
        size_t pl = p ? strlen(p) : 0;
        if (!p)
            continue;
        if (strcmp(p, name) == 0)
            return 1;
        /* NAME_x.png is written with NAME_x.exr beside it */
        if (pl == length && pl > 4 && strcmp(p + pl - 4, ".png") == 0 && strncmp(p, name, pl - 4) == 0 &&
            strcmp(name + pl - 4, ".exr") == 0)
            return 1;
    }
    return 0;
}

/* Whether `folder` may be replaced: its NAME.views parses, and every entry in it is a
 * plain file that manifest names (itself, its pictures, their EXR twins). Anything else
 * in the folder is the user's, so the folder is not ours to delete: *stray gets its name
 * (or stays "" when the manifest is missing or unreadable). */
static int is_previous_set(const char *folder, const char *manifest_name, char *stray, size_t stray_size)
{
    stray[0] = '\0';
    char *manifest_path = path_join(folder, manifest_name);
    ViewSetManifest m;
    Diagnostic ignored;
    memset(&m, 0, sizeof m);
    if (!manifest_path || viewset_manifest_load(manifest_path, &m, &ignored) != CLOUD_OK) {
        free(manifest_path);
        return 0;
    }
    free(manifest_path);
    DIR *dir = opendir(folder);
    int ours = dir != NULL;
    struct dirent *e;
    while (ours && (e = readdir(dir)) != NULL) {
        if (strcmp(e->d_name, ".") == 0 || strcmp(e->d_name, "..") == 0)
            continue;
        char *path = path_join(folder, e->d_name);
        struct stat info;
        if (!path || lstat(path, &info) != 0 || !S_ISREG(info.st_mode) ||
            !named_by_set(&m, manifest_name, e->d_name)) {
            snprintf(stray, stray_size, "%s", e->d_name);
            ours = 0;
        }
        free(path);
    }
    if (dir)
        closedir(dir);
    viewset_manifest_free(&m);
    return ours;
}

static int folder_is_empty(const char *folder)
{
    DIR *dir = opendir(folder);
    if (!dir)
        return 0;
    int empty = 1;
    struct dirent *e;
    while ((e = readdir(dir)) != NULL)
        if (strcmp(e->d_name, ".") != 0 && strcmp(e->d_name, "..") != 0)
            empty = 0;
    closedir(dir);
    return empty;
}

static void release(SetFolder *f)
{
    cleanup_forget(f->cleanup);
    free(f->dir);
    free(f->temp_dir);
    free(f->manifest_name);
    memset(f, 0, sizeof *f);
}

CloudStatus set_folder_begin(SetFolder *f, const char *out_dir, const char *name, Diagnostic *d)
{
    memset(f, 0, sizeof *f);
    f->dir = strdup(out_dir);
    size_t manifest_len = strlen(name) + 7;
    f->manifest_name = malloc(manifest_len);
    if (!f->dir || !f->manifest_name) {
        release(f);
        return diag_set(d, CLOUD_ERR_NOMEM, NULL, 0, 0, "out of memory");
    }
    size_t dl = strlen(f->dir);
    while (dl > 1 && f->dir[dl - 1] == '/') /* "out/" names the folder "out" */
        f->dir[--dl] = '\0';
    snprintf(f->manifest_name, manifest_len, "%s.views", name);
    struct stat info;
    f->exists = lstat(f->dir, &info) == 0;
    if (f->exists && S_ISLNK(info.st_mode)) {
        /* moving a link aside and emptying it would empty the folder it points to */
        diag_set(d, CLOUD_ERR_IO, f->dir, 0, 0, "is a symbolic link: give the folder itself as --out-dir");
        release(f);
        return CLOUD_ERR_IO;
    }
    char stray[256] = "";
    if (f->exists && (!S_ISDIR(info.st_mode) || !(folder_is_empty(f->dir) ||
                                                   is_previous_set(f->dir, f->manifest_name, stray, sizeof stray)))) {
        if (stray[0])
            diag_set(d, CLOUD_ERR_IO, f->dir, 0, 0,
                     "holds '%s', which the view set '%s' there does not name: not replacing the folder",
                     stray, f->manifest_name);
        else
            diag_set(d, CLOUD_ERR_IO, f->dir, 0, 0,
                     "exists and is not an empty folder or a view set named '%s' with a readable "
                     "manifest: not replacing it",
                     name);
        release(f);
        return CLOUD_ERR_IO;
    }
    f->temp_dir = malloc(dl + 16);
    if (!f->temp_dir) {
        release(f);
        return diag_set(d, CLOUD_ERR_NOMEM, NULL, 0, 0, "out of memory");
    }
    snprintf(f->temp_dir, dl + 16, "%s.tmp-XXXXXX", f->dir);
    if (!mkdtemp(f->temp_dir)) {
        int err = errno;
        diag_set(d, CLOUD_ERR_IO, f->dir, 0, 0, "cannot create the view set's folder: %s", strerror(err));
        release(f);
        return CLOUD_ERR_IO;
    }
    chmod(f->temp_dir, 0755);
    f->cleanup = cleanup_register(f->temp_dir, 1); /* a signal removes the half-made set */
    return CLOUD_OK;
}

CloudStatus set_folder_commit(SetFolder *f, Diagnostic *d)
{
    /* The previous set (if any) aside, the new one in, the old one removed. */
    CloudStatus status = CLOUD_OK;
    size_t dl = strlen(f->dir);
    char *old = NULL;
    if (f->exists) {
        old = malloc(dl + 16);
        if (old) {
            snprintf(old, dl + 16, "%s.old-XXXXXX", f->dir);
            if (!mkdtemp(old) || rmdir(old) != 0 || rename(f->dir, old) != 0) {
                status = diag_set(d, CLOUD_ERR_IO, f->dir, 0, 0, "cannot move the previous view set aside: %s",
                                  strerror(errno));
                free(old);
                old = NULL;
            }
        } else {
            status = diag_set(d, CLOUD_ERR_NOMEM, NULL, 0, 0, "out of memory");
        }
    }
    if (status == CLOUD_OK && rename(f->temp_dir, f->dir) != 0) {
        status = diag_set(d, CLOUD_ERR_IO, f->dir, 0, 0, "cannot move the view set into place: %s", strerror(errno));
        if (old)
            rename(old, f->dir); /* put the previous set back */
    } else if (old) {
        remove_folder(old);
    }
    free(old);
    if (status != CLOUD_OK)
        remove_folder(f->temp_dir);
    release(f);
    return status;
}

void set_folder_abort(SetFolder *f)
{
    if (f->temp_dir)
        remove_folder(f->temp_dir);
    release(f);
}
