/*
 * gs_model_load: pick the loader from the file name's extension (.stl or .obj, any case).
 */
#include "grecosim/targets.h"

#include <ctype.h>
#include <errno.h>
#include <stdio.h>
#include <string.h>

/* 1 if path ends in ext (".stl"), ignoring case. */
static int has_ext(const char *path, const char *ext)
{
    size_t n = strlen(path), e = strlen(ext), i;
    if (n < e)
        return 0;
    for (i = 0; i < e; i++)
        if (tolower((unsigned char)path[n - e + i]) != ext[i])
            return 0;
    return 1;
}

gs_status gs_model_load(const char *path, gs_mesh *m, gs_err *err)
{
    gs_status st;
    FILE *f;
    if (!path || !*path)
        return gs_err_set(err, GS_ERR_ARG, "model: no file name given");
    if (!has_ext(path, ".stl") && !has_ext(path, ".obj"))
        return gs_err_set(err, GS_ERR_ARG, "%s: unknown model format (expected .stl, .obj, .igs or .iges)", path);
    /* unreadable files are reported the same way whichever the format */
    f = fopen(path, "rb");
    if (!f)
        return gs_err_set(err, GS_ERR_IO, "%s: %s", path, strerror(errno));
    fclose(f);
    st = has_ext(path, ".stl") ? gs_stl_load(path, m, err) : gs_obj_load(path, m, err);
    if (!st && m->nfaces == 0) {
        gs_mesh_release(m);
        return gs_err_set(err, GS_ERR_PARSE, "%s: the model has no faces", path);
    }
    return st;
}
