/*
 * Whole-file reader shared by the model and trace loaders (include/grecosim/file.h).
 */
#include "grecosim/file.h"

#include <errno.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#define READ_CHUNK 65536 /* bytes: the first buffer, and the least free room before each fread */

gs_status gs_read_file(const char *path, char **data, size_t *size, gs_err *err)
{
    FILE *f = fopen(path, "rb");
    char *buf = NULL;
    size_t len = 0, cap = 0;
    if (!f)
        return gs_err_set(err, GS_ERR_IO, "%s: %s", path, strerror(errno));
    for (;;) {
        size_t got;
        if (cap - len < READ_CHUNK) {
            size_t nc = cap ? 2 * cap : READ_CHUNK + 1;
            char *nb;
            if (nc < cap) {
                free(buf);
                fclose(f);
                return gs_err_set(err, GS_ERR_NOMEM, "%s: file too large", path);
            }
            nb = realloc(buf, nc);
            if (!nb) {
                free(buf);
                fclose(f);
                return gs_err_set(err, GS_ERR_NOMEM, "%s: out of memory", path);
            }
            buf = nb;
            cap = nc;
        }
        got = fread(buf + len, 1, cap - len - 1, f);
        len += got;
        if (got == 0) {
            if (ferror(f)) {
                int e = errno;
                free(buf);
                fclose(f);
                return gs_err_set(err, GS_ERR_IO, "%s: %s", path, strerror(e ? e : EIO));
            }
            break;
        }
    }
    fclose(f);
    buf[len] = '\0';
    *data = buf;
    *size = len;
    return GS_OK;
}

uint64_t gs_fnv64(uint64_t h, const void *data, size_t n)
{
    const unsigned char *p = data;
    size_t i;
    for (i = 0; i < n; i++) {
        h ^= p[i];
        h *= 0x100000001b3ull;
    }
    return h;
}
