/* cleanup.h — temporary files and folders that a signal must not leave behind.
 *
 * Output is written to a temporary beside its target and renamed into place
 * (atomic_file.h); a view set is baked in a temporary folder. When SIGINT, SIGTERM,
 * SIGHUP, SIGQUIT, SIGPIPE or SIGXFSZ ends the program, the handler removes every
 * temporary still registered (a folder with the plain files in it), then lets the
 * signal end the program as it would have. This registry is the project's one piece of
 * mutable global state: a signal handler has no other way to know what to remove.
 * It is thread-safe (atomic slots) and the handler only makes async-signal-safe calls.
 */
#ifndef CLOUD_CLEANUP_H
#define CLOUD_CLEANUP_H

/* Registers `path` (a file, or with is_folder a folder of plain files) for removal on a
 * signal. Returns a handle (> 0) for cleanup_forget, or 0 when the registry is full or
 * out of memory (the temporary is then simply not protected). */
int cleanup_register(const char *path, int is_folder);

/* Forgets a registration (after the temporary was renamed or removed); 0 is ignored. */
void cleanup_forget(int handle);

/* Installs the handler for the signals above; programs call it first thing in main.
 * A signal that the parent set to be ignored stays ignored. */
void cleanup_install_signal_handlers(void);

#endif
