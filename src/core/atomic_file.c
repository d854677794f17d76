/* atomic_file.c — temporary file + rename, or a direct write into a special file (see
 * atomic_file.h). */
#include "atomic_file.h"

#include <errno.h>
#include <fcntl.h>
#include <stdlib.h>
#include <string.h>
#include <sys/stat.h>
#include <unistd.h>

#include "cleanup.h"
#include "text_file.h"

enum { SYMLINK_DEPTH_MAX = 40, LINK_TARGET_MAX = 4096 };

static void release(AtomicFile *f)
{
    cleanup_forget(f->cleanup);
    free(f->final_path);
    free(f->temp_path);
    f->final_path = NULL;
    f->temp_path = NULL;
    f->stream = NULL;
    f->direct = 0;
    f->cleanup = 0;
}

/* Follows symbolic links from `path` to the name that is finally written (which need not
 * exist yet: a dangling link names the file to create). Returns an owned path, or NULL
 * with errno set (ELOOP for a cycle). *info is that name's lstat, *exists whether it has
 * one. */
static char *resolve_links(const char *path, struct stat *info, int *exists)
{
    char *current = strdup(path);
    for (int depth = 0; current; depth++) {
        if (lstat(current, info) != 0) {
            if (errno != ENOENT) {
                free(current);
                return NULL;
            }
            *exists = 0;
            return current;
        }
        *exists = 1;
        if (!S_ISLNK(info->st_mode))
            return current;
        if (depth == SYMLINK_DEPTH_MAX) {
            free(current);
            errno = ELOOP;
            return NULL;
        }
        char target[LINK_TARGET_MAX];
        ssize_t n = readlink(current, target, sizeof target - 1);
        if (n < 0) {
            free(current);
            return NULL;
        }
        target[n] = '\0';
        char *next;
        if (target[0] == '/') {
            next = strdup(target);
        } else {
            char *folder = path_dirname(current);
            next = folder ? path_join(folder, target) : NULL;
            free(folder);
        }
        free(current);
        current = next;
    }
    errno = ENOMEM;
    return NULL;
}

/* A FIFO or a device: written directly. A FIFO without a reader fails at once (ENXIO). */
static CloudStatus open_direct(AtomicFile *f, const char *path, const char *target, Diagnostic *d)
{
    int fd = open(target, O_WRONLY | O_NONBLOCK | O_NOCTTY);
    if (fd < 0) {
        int err = errno;
        return diag_set(d, CLOUD_ERR_IO, path, 0, 0, "cannot write: %s",
                        err == ENXIO ? "a FIFO that nobody reads" : strerror(err));
    }
    int flags = fcntl(fd, F_GETFL);
    if (flags >= 0)
        (void)fcntl(fd, F_SETFL, flags & ~O_NONBLOCK);
    f->stream = fdopen(fd, "wb");
    if (!f->stream) {
        int err = errno;
        close(fd);
        return diag_set(d, CLOUD_ERR_IO, path, 0, 0, "cannot write: %s", strerror(err));
    }
    f->final_path = strdup(path);
    if (!f->final_path) {
        fclose(f->stream);
        f->stream = NULL;
        return diag_set(d, CLOUD_ERR_NOMEM, path, 0, 0, "out of memory");
    }
    f->direct = 1;
    return CLOUD_OK;
}

CloudStatus atomic_file_open(AtomicFile *f, const char *path, Diagnostic *d)
{
    f->stream = NULL;
    f->final_path = NULL;
    f->temp_path = NULL;
    f->direct = 0;
    f->cleanup = 0;
    if (strcmp(path, "-") == 0) {
        f->stream = stdout;
        return CLOUD_OK;
    }
    size_t n = strlen(path);
    if (n == 0)
        return diag_set(d, CLOUD_ERR_IO, path, 0, 0, "empty output file name");
    if (path[n - 1] == '/')
        return diag_set(d, CLOUD_ERR_IO, path, 0, 0, "output name is a folder");

    /* What the name finally is, links followed by the kernel: a FIFO or a device (also
     * behind /dev/stdout's magic links, which name no path to rename onto) is written
     * directly. */
    struct stat info;
    if (stat(path, &info) == 0) {
        if (S_ISFIFO(info.st_mode) || S_ISCHR(info.st_mode) || S_ISBLK(info.st_mode))
            return open_direct(f, path, path, d);
        if (S_ISSOCK(info.st_mode))
            return diag_set(d, CLOUD_ERR_IO, path, 0, 0, "cannot write: it is a socket");
    }
    int exists = 0;
    char *target = resolve_links(path, &info, &exists);
    if (!target)
        return diag_set(d, CLOUD_ERR_IO, path, 0, 0, "cannot write: %s", strerror(errno));
    if (exists && !S_ISREG(info.st_mode)) {
        free(target);
        return diag_set(d, CLOUD_ERR_IO, path, 0, 0, "cannot write: %s",
                        S_ISDIR(info.st_mode) ? "it is a folder" : "it is not a regular file");
    }

    static const char suffix[] = ".tmp-XXXXXX";
    size_t tn = strlen(target);
    f->final_path = target;
    f->temp_path = malloc(tn + sizeof suffix);
    if (!f->temp_path) {
        release(f);
        return diag_set(d, CLOUD_ERR_NOMEM, path, 0, 0, "out of memory");
    }
    memcpy(f->temp_path, target, tn);
    memcpy(f->temp_path + tn, suffix, sizeof suffix);

    int fd = mkstemp(f->temp_path);
    if (fd < 0) {
        int err = errno;
        release(f);
        return diag_set(d, CLOUD_ERR_IO, path, 0, 0, "cannot create: %s", strerror(err));
    }
    f->cleanup = cleanup_register(f->temp_path, 0);
    /* mkstemp makes the file private (0600): give it the mode of the file it replaces,
     * or the one a plain fopen would. */
    mode_t mode;
    if (exists) {
        mode = info.st_mode & 07777;
    } else {
        mode_t mask = umask(0);
        umask(mask);
        mode = (mode_t)(0666 & ~mask);
    }
    (void)fchmod(fd, mode);

    f->stream = fdopen(fd, "wb");
    if (!f->stream) {
        int err = errno;
        close(fd);
        unlink(f->temp_path);
        release(f);
        return diag_set(d, CLOUD_ERR_IO, path, 0, 0, "cannot open: %s", strerror(err));
    }
    return CLOUD_OK;
}

CloudStatus atomic_file_commit(AtomicFile *f, Diagnostic *d)
{
    if (!f->temp_path && !f->direct) {
        /* Standard output: report a failed write (a full disk, a closed pipe). */
        if (fflush(f->stream) != 0 || ferror(f->stream)) {
            f->stream = NULL;
            return diag_set(d, CLOUD_ERR_IO, "<stdout>", 0, 0, "write error: %s", strerror(errno));
        }
        f->stream = NULL;
        return CLOUD_OK;
    }
    int failed = ferror(f->stream);
    int err = errno;
    if (fclose(f->stream) != 0 && !failed) {
        failed = 1;
        err = errno;
    }
    f->stream = NULL;
    if (!failed && !f->direct && rename(f->temp_path, f->final_path) != 0) {
        failed = 1;
        err = errno;
    }
    CloudStatus status = CLOUD_OK;
    if (failed) {
        if (!f->direct)
            unlink(f->temp_path);
        status = diag_set(d, CLOUD_ERR_IO, f->final_path, 0, 0, "cannot write: %s", strerror(err));
    }
    release(f);
    return status;
}

void atomic_file_abort(AtomicFile *f)
{
    if (f->stream && (f->temp_path || f->direct))
        fclose(f->stream);
    if (f->temp_path)
        unlink(f->temp_path);
    release(f);
}
