/* Data files (machine descriptions, the calibration table, sample models): where an installed or
 * a source-tree grecosim finds them (docs/getting-started.md, Installed use). */
#ifndef GRECOSIM_DATA_H
#define GRECOSIM_DATA_H

#include <stddef.h>

#include "grecosim/common.h"

/* The data folders, in search order, each laid out as an installed share/grecosim/
 * (machines/, models/):
 *   1. $GRECOSIM_DATA, when set (one folder);
 *   2. PREFIX/share/grecosim, where PREFIX is the folder above the one holding the library or
 *      the program that contains this code (PREFIX/lib/libgrecosim.so, PREFIX/bin/grecosim), so
 *      an installed tree works wherever it is copied;
 *   3. the source tree it was built from, only when that library or program lies inside it
 *      (machines/ is hw/machines/ there, models/ is models/).
 * Writes up to max folders into dirs (each cap bytes) and returns how many. */
size_t gs_data_dirs(char (*dirs)[4096], size_t max);

/* The first existing file rel ("machines/vgx.ini") in the data folders, its path in out (cap
 * bytes).  GS_ERR_IO naming rel and the folders searched when there is none. */
gs_status gs_data_find(const char *rel, char *out, size_t cap, gs_err *err);

/* A machine by path or by name: an existing file path as given; else a name ("vgx" or
 * "vgx.ini", no '/') as machines/NAME.ini in the data folders. */
gs_status gs_data_machine(const char *name_or_path, char *out, size_t cap, gs_err *err);

#endif
