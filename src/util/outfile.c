/*
 * Atomic output files: write to a temporary beside the target, rename on success.
 *
 * - Mode: the file is created 0666 & ~umask, as open(2) would create it (mkstemp's own 0600 is
 *   widened with fchmod before the first byte is written).
 * - Symbolic links: an output path that is a symbolic link is written through it: the temporary
 *   is made beside the link's target and renamed onto the target, so the link stays and points
 *   at the new contents.  A dangling link or a loop is an error (nothing is written).
 * - Signals: while temporaries are open, SIGINT, SIGTERM and SIGHUP remove them before the
 *   process dies (only where the signal had its default action; a program with its own handler
 *   calls gs_outfile_remove_temps() from it).
 */
#include "grecosim/file.h"

#include <ctype.h>
#include <errno.h>
#include <limits.h>
#include <pthread.h>
#include <signal.h>
#include <stdlib.h>
#include <string.h>
#include <sys/stat.h>
#include <unistd.h>

/* ---- temporaries open now, for the signal handler ---- */
#define GS_OUTFILE_SLOTS 64
static const char *volatile open_tmp[GS_OUTFILE_SLOTS];
static pthread_mutex_t slot_lock = PTHREAD_MUTEX_INITIALIZER;
static pthread_once_t sig_once = PTHREAD_ONCE_INIT;

void gs_outfile_remove_temps(void)
{
    int i;
    for (i = 0; i < GS_OUTFILE_SLOTS; i++) {
        const char *t = open_tmp[i];
        if (t)
            (void)unlink(t); /* async-signal-safe */
    }
}

static void on_signal(int sig)
{
    gs_outfile_remove_temps();
    signal(sig, SIG_DFL);
    raise(sig);
}

static void install_handlers(void)
{
    static const int sigs[] = {SIGINT, SIGTERM, SIGHUP};
    size_t i;
    for (i = 0; i < sizeof sigs / sizeof sigs[0]; i++) {
        struct sigaction old, sa;
        if (sigaction(sigs[i], NULL, &old) != 0 || (old.sa_flags & SA_SIGINFO) || old.sa_handler != SIG_DFL)
            continue; /* ignored, or the program's own handler: leave it */
        memset(&sa, 0, sizeof sa);
        sa.sa_handler = on_signal;
        sigemptyset(&sa.sa_mask);
        (void)sigaction(sigs[i], &sa, NULL);
    }
}

static void slot_add(const char *tmp)
{
    int i;
    pthread_once(&sig_once, install_handlers);
    pthread_mutex_lock(&slot_lock);
    for (i = 0; i < GS_OUTFILE_SLOTS; i++)
        if (!open_tmp[i]) {
            open_tmp[i] = tmp;
            break;
        }
    pthread_mutex_unlock(&slot_lock);
}

static void slot_remove(const char *tmp)
{
    int i;
    pthread_mutex_lock(&slot_lock);
    for (i = 0; i < GS_OUTFILE_SLOTS; i++)
        if (open_tmp[i] == tmp)
            open_tmp[i] = NULL;
    pthread_mutex_unlock(&slot_lock);
}

/* The process's umask, without changing it where /proc tells it (Linux 4.7 and later); else
 * read by setting and restoring it under a lock. */
static mode_t current_umask(void)
{
    static pthread_mutex_t lock = PTHREAD_MUTEX_INITIALIZER;
    FILE *f = fopen("/proc/self/status", "r");
    char line[256];
    mode_t m;
    if (f) {
        while (fgets(line, sizeof line, f))
            if (strncmp(line, "Umask:", 6) == 0) {
                unsigned long v = strtoul(line + 6, NULL, 8);
                fclose(f);
                return (mode_t)(v & 0777);
            }
        fclose(f);
    }
    pthread_mutex_lock(&lock);
    m = umask(077);
    umask(m);
    pthread_mutex_unlock(&lock);
    return m;
}

/* The name to rename onto: path itself, or a symbolic link's final target. */
static gs_status final_name(const char *path, char *dst, size_t cap, gs_err *err)
{
    struct stat ls;
    if (lstat(path, &ls) == 0 && S_ISLNK(ls.st_mode)) {
        char *real = realpath(path, NULL);
        if (!real) {
            int e = errno;
            return gs_err_set(err, GS_ERR_IO, "%s: symbolic link not followed: %s", path,
                              e == ENOENT ? "its target does not exist" : strerror(e));
        }
        if (strlen(real) + 16 >= cap) {
            free(real);
            return gs_err_set(err, GS_ERR_ARG, "%s: name too long", path);
        }
        strcpy(dst, real);
        free(real);
        return GS_OK;
    }
    if (strlen(path) + 16 >= cap)
        return gs_err_set(err, GS_ERR_ARG, "%s: name too long", path);
    strcpy(dst, path);
    return GS_OK;
}

gs_status gs_outfile_open(gs_outfile *o, const char *path, gs_err *err)
{
    int fd;
    gs_status st;
    memset(o, 0, sizeof *o);
    if (!path || !*path)
        return gs_err_set(err, GS_ERR_ARG, "output file: empty name");
    if ((st = final_name(path, o->path, sizeof o->path, err)))
        return st;
    {
        struct stat s;
        if (stat(o->path, &s) == 0 && S_ISDIR(s.st_mode))
            return gs_err_set(err, GS_ERR_IO, "%s: is a directory", path);
    }
    snprintf(o->tmp, sizeof o->tmp, "%s.tmpXXXXXX", o->path);
    fd = mkstemp(o->tmp);
    if (fd < 0) {
        int e = errno;
        o->tmp[0] = 0;
        return gs_err_set(err, GS_ERR_IO, "%s: %s", path, strerror(e));
    }
    slot_add(o->tmp);
    if (fchmod(fd, 0666 & ~current_umask()) != 0 || !(o->f = fdopen(fd, "wb"))) {
        int e = errno;
        close(fd);
        unlink(o->tmp);
        slot_remove(o->tmp);
        o->tmp[0] = 0;
        return gs_err_set(err, GS_ERR_IO, "%s: %s", path, strerror(e));
    }
    return GS_OK;
}

gs_status gs_outfile_check(const char *path, gs_err *err)
{
    gs_outfile o;
    gs_status st = gs_outfile_open(&o, path, err);
    if (st == GS_OK)
        gs_outfile_abort(&o);
    return st;
}

gs_status gs_outfile_commit(gs_outfile *o, gs_err *err)
{
    int bad, e;
    if (!o->f)
        return gs_err_set(err, GS_ERR_INTERNAL, "%s: not open", o->path);
    errno = 0;
    bad = ferror(o->f) != 0;
    bad |= fflush(o->f) != 0;
    e = errno;
    if (fclose(o->f) != 0) {
        bad = 1;
        if (!e)
            e = errno;
    }
    o->f = NULL;
    if (bad) {
        unlink(o->tmp);
        slot_remove(o->tmp);
        o->tmp[0] = 0;
        return gs_err_set(err, GS_ERR_IO, "%s: write failed: %s", o->path, strerror(e ? e : EIO));
    }
    if (rename(o->tmp, o->path) != 0) {
        e = errno;
        unlink(o->tmp);
        slot_remove(o->tmp);
        o->tmp[0] = 0;
        return gs_err_set(err, GS_ERR_IO, "%s: %s", o->path, strerror(e));
    }
    slot_remove(o->tmp);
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
        slot_remove(o->tmp);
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
