/* atomic_file.c — temporary file + rename (see atomic_file.h). */
#include "atomic_file.h"

#include <errno.h>
#include <stdlib.h>
#include <string.h>
#include <sys/stat.h>
#include <unistd.h>

static void release(AtomicFile *f)
{
    free(f->final_path);
    free(f->temp_path);
    f->final_path = NULL;
    f->temp_path = NULL;
    f->stream = NULL;
}

CloudStatus atomic_file_open(AtomicFile *f, const char *path, Diagnostic *d)
{
    f->stream = NULL;
    f->final_path = NULL;
    f->temp_path = NULL;
    if (strcmp(path, "-") == 0) {
        f->stream = stdout;
        return CLOUD_OK;
    }
    size_t n = strlen(path);
    if (n == 0)
        return diag_set(d, CLOUD_ERR_IO, path, 0, 0, "empty output file name");
    if (path[n - 1] == '/')
        return diag_set(d, CLOUD_ERR_IO, path, 0, 0, "output name is a folder");

    static const char suffix[] = ".tmp-XXXXXX";
    f->final_path = malloc(n + 1);
    f->temp_path = malloc(n + sizeof suffix);
    if (!f->final_path || !f->temp_path) {
        release(f);
        return diag_set(d, CLOUD_ERR_NOMEM, path, 0, 0, "out of memory");
    }
    memcpy(f->final_path, path, n + 1);
    memcpy(f->temp_path, path, n);
    memcpy(f->temp_path + n, suffix, sizeof suffix);

    int fd = mkstemp(f->temp_path);
    if (fd < 0) {
        int err = errno;
        release(f);
        return diag_set(d, CLOUD_ERR_IO, path, 0, 0, "cannot create: %s", strerror(err));
    }
    /* mkstemp makes the file private (0600); give it the mode a plain fopen would. */
    mode_t mask = umask(0);
    umask(mask);
    (void)fchmod(fd, (mode_t)(0666 & ~mask));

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
    if (!f->temp_path) {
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
    if (!failed && rename(f->temp_path, f->final_path) != 0) {
        failed = 1;
        err = errno;
    }
    CloudStatus status = CLOUD_OK;
    if (failed) {
        unlink(f->temp_path);
        status = diag_set(d, CLOUD_ERR_IO, f->final_path, 0, 0, "cannot write: %s", strerror(err));
    }
    release(f);
    return status;
}

void atomic_file_abort(AtomicFile *f)
{
    if (f->stream && f->temp_path)
        fclose(f->stream);
    if (f->temp_path)
        unlink(f->temp_path);
    release(f);
}
