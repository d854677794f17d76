/* input_file.c — opening files to read (see input_file.h). */
#include "input_file.h"

#include <errno.h>
#include <fcntl.h>
#include <string.h>
#include <sys/stat.h>
#include <unistd.h>

CloudStatus input_file_open(InputFile *f, const char *path, const char *what, Diagnostic *d)
{
    f->stream = NULL;
    f->shown = path;
    f->size = -1;
    if (strcmp(path, "-") == 0) {
        f->shown = "<stdin>";
        f->stream = stdin;
        return CLOUD_OK;
    }
    /* O_NONBLOCK: opening a FIFO must not wait for a writer; cleared again below. */
    int fd = open(path, O_RDONLY | O_NONBLOCK | O_NOCTTY);
    if (fd < 0)
        return diag_set(d, CLOUD_ERR_IO, path, 0, 0, "cannot open: %s", strerror(errno));
    struct stat info;
    if (fstat(fd, &info) != 0) {
        int err = errno;
        close(fd);
        return diag_set(d, CLOUD_ERR_IO, path, 0, 0, "cannot read: %s", strerror(err));
    }
    const char *refused = S_ISDIR(info.st_mode)    ? "a folder"
                          : S_ISCHR(info.st_mode)  ? "a device"
                          : S_ISBLK(info.st_mode)  ? "a device"
                          : S_ISSOCK(info.st_mode) ? "a socket"
                          : !S_ISREG(info.st_mode) && !S_ISFIFO(info.st_mode) ? "not a file"
                                                                               : NULL;
    if (refused) {
        close(fd);
        return diag_set(d, CLOUD_ERR_IO, path, 0, 0, "cannot read: it is %s, not a %s", refused, what);
    }
    int flags = fcntl(fd, F_GETFL);
    if (flags < 0 || fcntl(fd, F_SETFL, flags & ~O_NONBLOCK) < 0) {
        int err = errno;
        close(fd);
        return diag_set(d, CLOUD_ERR_IO, path, 0, 0, "cannot read: %s", strerror(err));
    }
    f->stream = fdopen(fd, "rb");
    if (!f->stream) {
        int err = errno;
        close(fd);
        return diag_set(d, CLOUD_ERR_IO, path, 0, 0, "cannot read: %s", strerror(err));
    }
    if (S_ISREG(info.st_mode))
        f->size = (long long)info.st_size;
    return CLOUD_OK;
}

void input_file_close(InputFile *f)
{
    if (f->stream && f->stream != stdin)
        fclose(f->stream);
    f->stream = NULL;
}
