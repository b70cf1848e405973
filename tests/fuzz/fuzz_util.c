/* fuzz_util.c - scratch files of the fuzz harnesses (fuzz_util.h). */
#define _POSIX_C_SOURCE 200809L
#include "fuzz_util.h"

#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <unistd.h>

const char *rd_fuzz_dir(void)
{
    static char dir[512];
    if (dir[0])
        return dir;
    const char *tmp = getenv("TMPDIR");
    snprintf(dir, sizeof(dir), "%s/rd-fuzz-XXXXXX", tmp && *tmp ? tmp : "/tmp");
    if (!mkdtemp(dir))
        abort();
    char link[600];
    snprintf(link, sizeof(link), "%s/data", dir);
    if (symlink(RD_SOURCE_DIR "/examples/fit/data", link) != 0)
        abort();
    return dir;
}

const char *rd_fuzz_file(const char *name, const uint8_t *data, size_t size)
{
    static char path[600];
    snprintf(path, sizeof(path), "%s/%s", rd_fuzz_dir(), name);
    FILE *fp = fopen(path, "wb");
    if (!fp || fwrite(data, 1, size, fp) != size || fclose(fp) != 0)
        abort();
    return path;
}
