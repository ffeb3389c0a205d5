/* Atomic output files: write to a temporary beside the target, rename on success. */
#include "grecosim/file.h"

#include <ctype.h>
#include <errno.h>
#include <stdlib.h>
#include <string.h>
#include <unistd.h>

gs_status gs_outfile_open(gs_outfile *o, const char *path, gs_err *err)
{
    int fd;
    memset(o, 0, sizeof *o);
    if (!path || !*path)
        return gs_err_set(err, GS_ERR_ARG, "output file: empty name");
    if (strlen(path) + 16 >= sizeof o->tmp)
        return gs_err_set(err, GS_ERR_ARG, "%s: name too long", path);
    strcpy(o->path, path);
    snprintf(o->tmp, sizeof o->tmp, "%s.tmpXXXXXX", path);
    fd = mkstemp(o->tmp);
    if (fd < 0) {
        int e = errno;
        o->tmp[0] = 0;
        return gs_err_set(err, GS_ERR_IO, "%s: %s", path, strerror(e));
    }
    o->f = fdopen(fd, "wb");
    if (!o->f) {
        int e = errno;
        close(fd);
        unlink(o->tmp);
        o->tmp[0] = 0;
        return gs_err_set(err, GS_ERR_IO, "%s: %s", path, strerror(e));
    }
    return GS_OK;
}

gs_status gs_outfile_commit(gs_outfile *o, gs_err *err)
{
    int bad;
    if (!o->f)
        return gs_err_set(err, GS_ERR_INTERNAL, "%s: not open", o->path);
    bad = ferror(o->f) != 0;
    bad |= fflush(o->f) != 0;
    {
        int e = errno;
        bad |= fclose(o->f) != 0;
        o->f = NULL;
        if (bad) {
            unlink(o->tmp);
            o->tmp[0] = 0;
            return gs_err_set(err, GS_ERR_IO, "%s: write failed: %s", o->path, strerror(e ? e : EIO));
        }
    }
    if (rename(o->tmp, o->path) != 0) {
        int e = errno;
        unlink(o->tmp);
        o->tmp[0] = 0;
        return gs_err_set(err, GS_ERR_IO, "%s: %s", o->path, strerror(e));
    }
    o->tmp[0] = 0;
    return GS_OK;
}

void gs_outfile_abort(gs_outfile *o)
{
    if (o->f) {
        fclose(o->f);
        o->f = NULL;
    }
    if (o->tmp[0]) {
        unlink(o->tmp);
        o->tmp[0] = 0;
    }
}

int gs_path_has_ext(const char *path, const char *ext)
{
    size_t lp = strlen(path), le = strlen(ext), i;
    if (lp < le)
        return 0;
    for (i = 0; i < le; i++)
        if (tolower((unsigned char)path[lp - le + i]) != tolower((unsigned char)ext[i]))
            return 0;
    return 1;
}

gs_status gs_outfile_open_named(gs_outfile *o, const char *path, gs_err *err)
{
    gs_status st = gs_outfile_open(o, path, err);
    if (st)
        return st;
    if (fclose(o->f) != 0) {
        int e = errno;
        o->f = NULL;
        gs_outfile_abort(o);
        return gs_err_set(err, GS_ERR_IO, "%s: %s", path, strerror(e));
    }
    o->f = NULL;
    return GS_OK;
}

gs_status gs_outfile_commit_named(gs_outfile *o, gs_err *err)
{
    if (o->f || !o->tmp[0])
        return gs_err_set(err, GS_ERR_INTERNAL, "%s: not open by name", o->path);
    /* through gs_outfile_commit, so that both commit alike (the stream writes nothing) */
    if (!(o->f = fopen(o->tmp, "ab"))) {
        int e = errno;
        gs_outfile_abort(o);
        return gs_err_set(err, GS_ERR_IO, "%s: %s", o->path, strerror(e));
    }
    return gs_outfile_commit(o, err);
}
