/* viewset_folder.h — where a view set is written: the file policy of --out-dir, apart
 * from the library's pictures and manifest (viewset.c).
 *
 * The target folder must be new, empty, or a previous view set of the same name whose
 * manifest parses and names every file in it (the manifest, its pictures, their EXR
 * twins); anything else there is the user's, so the folder is refused, naming the first
 * stray file. A symbolic link is refused (emptying it would empty what it points to).
 * The set is made in a temporary folder beside the target (registered with cleanup.h, so
 * a signal removes it) and moved into place when complete: the previous set aside, the
 * new one in, the previous one removed — or put back if the move fails.
 */
#ifndef CLOUD_VIEWSET_FOLDER_H
#define CLOUD_VIEWSET_FOLDER_H

#include "diag.h"

typedef struct SetFolder {
    char *dir;            /* the target, without trailing slashes */
    char *temp_dir;       /* where the set is being written */
    char *manifest_name;  /* NAME.views */
    int exists;           /* the target holds a previous set (or is empty) */
    int cleanup;          /* cleanup.h handle of temp_dir */
} SetFolder;

/* Checks the target and makes the temporary folder. On failure nothing was made. */
CloudStatus set_folder_begin(SetFolder *f, const char *out_dir, const char *name, Diagnostic *d);

/* Moves the complete set into place; on failure the temporary is removed and a previous
 * set stays where it was. Either way f is finished. */
CloudStatus set_folder_commit(SetFolder *f, Diagnostic *d);

/* Removes the temporary folder and what it holds; f is finished. */
void set_folder_abort(SetFolder *f);

#endif
