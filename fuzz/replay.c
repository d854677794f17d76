/* replay — runs a fuzz target's entry point over files, without libFuzzer, so the kept
 * corpus replays as an ordinary regression test under any compiler (zstd's
 * regression_driver idea). Usage: replay FILE|FOLDER... */
#include <dirent.h>
#include <stdint.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <sys/stat.h>

int LLVMFuzzerTestOneInput(const uint8_t *data, size_t size);

static int replay_file(const char *path)
{
    FILE *f = fopen(path, "rb");
    if (!f) {
        fprintf(stderr, "replay: cannot open %s\n", path);
        return 1;
    }
    size_t capacity = 1 << 16, size = 0;
    uint8_t *data = malloc(capacity);
    size_t got;
    while (data && (got = fread(data + size, 1, capacity - size, f)) > 0) {
        size += got;
        if (size == capacity) {
            uint8_t *grown = realloc(data, capacity * 2);
            if (!grown) {
                free(data);
                data = NULL;
                break;
            }
            data = grown;
            capacity *= 2;
        }
    }
    fclose(f);
    if (!data) {
        fprintf(stderr, "replay: out of memory for %s\n", path);
        return 1;
    }
    LLVMFuzzerTestOneInput(data, size);
    free(data);
    return 0;
}

int main(int argc, char **argv)
{
    int failures = 0, count = 0;
    for (int a = 1; a < argc; a++) {
        struct stat info;
        if (stat(argv[a], &info) != 0) {
            fprintf(stderr, "replay: no such file or folder: %s\n", argv[a]);
            failures++;
            continue;
        }
        if (!S_ISDIR(info.st_mode)) {
            failures += replay_file(argv[a]);
            count++;
            continue;
        }
        DIR *dir = opendir(argv[a]);
        struct dirent *entry;
        while (dir && (entry = readdir(dir)) != NULL) {
            if (entry->d_name[0] == '.')
                continue;
            char path[4096];
            snprintf(path, sizeof path, "%s/%s", argv[a], entry->d_name);
            failures += replay_file(path);
            count++;
        }
        if (dir)
            closedir(dir);
    }
    printf("replayed %d input%s\n", count, count == 1 ? "" : "s");
    return failures ? 1 : (count ? 0 : 1);
}
