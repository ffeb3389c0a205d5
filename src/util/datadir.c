/* Data folders (include/grecosim/data.h): $GRECOSIM_DATA, the install prefix of the module that
 * holds this code, the source tree. */
#define _GNU_SOURCE /* dladdr */
#include "grecosim/data.h"

#include <dlfcn.h>
#include <errno.h>
#include <limits.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <sys/stat.h>
#include <unistd.h>

#ifndef GS_SOURCE_DIR
#define GS_SOURCE_DIR ""
#endif

static int is_file(const char *path)
{
    struct stat st;
    return stat(path, &st) == 0 && S_ISREG(st.st_mode);
}

static int is_dir(const char *path)
{
    struct stat st;
    return stat(path, &st) == 0 && S_ISDIR(st.st_mode);
}

/* An object of this file: dladdr finds the module that holds it. */
static const char module_anchor = 0;

/* The real path of the shared library or program holding this code, into out. */
static int module_path(char *out, size_t cap)
{
    Dl_info info;
    char buf[PATH_MAX];
    const char *p = NULL;
    if (dladdr(&module_anchor, &info) && info.dli_fname) {
        const char *base = strrchr(info.dli_fname, '/');
        if (strstr(base ? base : info.dli_fname, ".so"))
            p = info.dli_fname; /* in libgrecosim.so; else in a program: /proc/self/exe */
    }
    if (p) {
        if (!realpath(p, buf))
            return -1;
    } else {
        ssize_t n = readlink("/proc/self/exe", buf, sizeof buf - 1);
        if (n <= 0)
            return -1;
        buf[n] = 0;
    }
    if (strlen(buf) >= cap)
        return -1;
    strcpy(out, buf);
    return 0;
}

/* path without its last n components. */
static void strip_components(char *path, int n)
{
    while (n-- > 0) {
        char *s = strrchr(path, '/');
        if (!s)
            return;
        *s = 0;
    }
}

size_t gs_data_dirs(char (*dirs)[4096], size_t max)
{
    const char *env = getenv("GRECOSIM_DATA");
    char mod[4096], tmp[4096];
    size_t n = 0, src = strlen(GS_SOURCE_DIR);
    if (env && *env && n < max)
        snprintf(dirs[n++], 4096, "%s", env);
    if (module_path(mod, sizeof mod) == 0) {
        strcpy(tmp, mod);
        strip_components(tmp, 2); /* PREFIX/bin/grecosim, PREFIX/lib/libgrecosim.so */
        if (n < max && strlen(tmp) + 16 < sizeof tmp) {
            strcat(tmp, "/share/grecosim");
            if (is_dir(tmp))
                snprintf(dirs[n++], 4096, "%s", tmp);
        }
        if (n < max && src > 0 && strncmp(mod, GS_SOURCE_DIR, src) == 0 && mod[src] == '/')
            snprintf(dirs[n++], 4096, "%s", GS_SOURCE_DIR);
    }
    return n;
}

/* rel inside folder dir: the source tree keeps machines/ in hw/machines/. */
static void join(char *out, size_t cap, const char *dir, const char *rel)
{
    size_t src = strlen(GS_SOURCE_DIR);
    if (src > 0 && strcmp(dir, GS_SOURCE_DIR) == 0 && strncmp(rel, "machines/", 9) == 0)
        snprintf(out, cap, "%s/hw/%s", dir, rel);
    else
        snprintf(out, cap, "%s/%s", dir, rel);
}

gs_status gs_data_find(const char *rel, char *out, size_t cap, gs_err *err)
{
    char dirs[3][4096], path[8200], list[2048] = "";
    size_t n = gs_data_dirs(dirs, 3), i;
    for (i = 0; i < n; i++) {
        join(path, sizeof path, dirs[i], rel);
        if (is_file(path)) {
            if (strlen(path) >= cap)
                return gs_err_set(err, GS_ERR_IO, "%s: path too long", path);
            strcpy(out, path);
            return GS_OK;
        }
        snprintf(list + strlen(list), sizeof list - strlen(list), "%s%s", i ? ", " : "", dirs[i]);
    }
    return gs_err_set(err, GS_ERR_IO, "%s: not found in the data folders (%s; set GRECOSIM_DATA)", rel,
                      n ? list : "none");
}

gs_status gs_data_machine(const char *name, char *out, size_t cap, gs_err *err)
{
    char rel[512];
    size_t n = strlen(name);
    if (is_file(name) || strchr(name, '/')) {
        if (n >= cap)
            return gs_err_set(err, GS_ERR_ARG, "--machine: path too long");
        if (!is_file(name))
            return gs_err_set(err, GS_ERR_IO, "%s: %s", name, strerror(errno ? errno : ENOENT));
        strcpy(out, name);
        return GS_OK;
    }
    if (n == 0 || n > 200)
        return gs_err_set(err, GS_ERR_ARG, "--machine: '%s' is not a machine name", name);
    snprintf(rel, sizeof rel, "machines/%s%s", name, n > 4 && strcmp(name + n - 4, ".ini") == 0 ? "" : ".ini");
    return gs_data_find(rel, out, cap, err);
}
