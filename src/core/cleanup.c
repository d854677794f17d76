/* cleanup.c — the registry of temporaries and the signal handler (see cleanup.h). */
#define _DEFAULT_SOURCE /* syscall(): reading a folder inside a signal handler */
#include "cleanup.h"

#include <fcntl.h>
#include <signal.h>
#include <stdatomic.h>
#include <stdlib.h>
#include <string.h>
#include <unistd.h>
#if defined(__linux__)
#include <sys/syscall.h>
#endif

enum { CLEANUP_SLOTS = 256 };

/* "d" or "f" followed by the path, or NULL */
static _Atomic(char *) slot_path[CLEANUP_SLOTS];

int cleanup_register(const char *path, int is_folder)
{
    /* The kind travels in the string's first byte, so one atomic pointer says it all. */
    size_t n = strlen(path) + 1;
    char *entry = malloc(n + 1);
    if (!entry)
        return 0;
    entry[0] = is_folder ? 'd' : 'f';
    memcpy(entry + 1, path, n);
    for (int i = 0; i < CLEANUP_SLOTS; i++) {
        char *expected = NULL;
        if (atomic_compare_exchange_strong(&slot_path[i], &expected, entry))
            return i + 1;
    }
    free(entry);
    return 0;
}

void cleanup_forget(int handle)
{
    if (handle < 1 || handle > CLEANUP_SLOTS)
        return;
    free(atomic_exchange(&slot_path[handle - 1], NULL));
}

#if defined(__linux__)
/* The kernel's record of getdents64, which opendir/readdir would wrap with malloc. */
struct folder_entry {
    unsigned long long inode;
    long long next;
    unsigned short length;
    unsigned char type;
    char name[];
};
#endif

/* Removes the plain files of a folder and the folder, with async-signal-safe calls only. */
static void remove_folder_now(const char *folder)
{
#if defined(__linux__)
    int fd = open(folder, O_RDONLY | O_DIRECTORY);
    if (fd >= 0) {
        _Alignas(8) char buffer[4096];
        for (;;) {
            long got = syscall(SYS_getdents64, fd, buffer, sizeof buffer);
            if (got <= 0)
                break;
            for (long at = 0; at < got;) {
                const struct folder_entry *e = (const struct folder_entry *)(const void *)(buffer + at);
                if (strcmp(e->name, ".") != 0 && strcmp(e->name, "..") != 0)
                    unlinkat(fd, e->name, 0);
                at += e->length;
            }
        }
        close(fd);
    }
#endif
    rmdir(folder);
}

static void on_signal(int sig)
{
    for (int i = 0; i < CLEANUP_SLOTS; i++) {
        const char *entry = atomic_load(&slot_path[i]);
        if (!entry)
            continue;
        if (entry[0] == 'd')
            remove_folder_now(entry + 1);
        else
            unlink(entry + 1);
    }
    /* SA_RESETHAND | SA_NODEFER: this ends the program the way the signal would have. */
    raise(sig);
}

void cleanup_install_signal_handlers(void)
{
    static const int signals[] = {SIGINT, SIGTERM, SIGHUP, SIGQUIT, SIGPIPE, SIGXFSZ};
    for (size_t i = 0; i < sizeof signals / sizeof signals[0]; i++) {
        struct sigaction old;
        if (sigaction(signals[i], NULL, &old) == 0 && old.sa_handler == SIG_IGN)
            continue;
        struct sigaction action;
        memset(&action, 0, sizeof action);
        action.sa_handler = on_signal;
        sigemptyset(&action.sa_mask);
        action.sa_flags = (int)(SA_RESETHAND | SA_NODEFER);
        sigaction(signals[i], &action, NULL);
    }
}
