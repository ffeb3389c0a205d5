/*
 * Files (src/util): whole-file reads for the loaders, and output files written atomically
 * (temporary name in the same folder, renamed on success), so a failed run never leaves a
 * partial file.  Uses nothing of ours but common.h.
 */
#ifndef GRECOSIM_FILE_H
#define GRECOSIM_FILE_H

#include <stddef.h>
#include <stdio.h>

#include "grecosim/common.h"

typedef struct gs_outfile {
    char path[4096]; /* final name */
    char tmp[4096];  /* temporary name while writing */
    FILE *f;         /* open stream, write to it */
} gs_outfile;

/* Open a temporary file beside path.  On failure nothing is left behind. */
gs_status gs_outfile_open(gs_outfile *o, const char *path, gs_err *err);
/* Flush, close and rename onto the final name; on any error the temporary is removed. */
gs_status gs_outfile_commit(gs_outfile *o, gs_err *err);
/* Close and remove the temporary (safe to call on a committed or never-opened outfile). */
void gs_outfile_abort(gs_outfile *o);

/* For libraries that write a file by name (HDF5): gs_outfile_open, then the stream closed, so
 * o->tmp names the empty temporary to write; gs_outfile_commit_named renames it onto o->path (and
 * removes it on failure); gs_outfile_abort removes it. */
gs_status gs_outfile_open_named(gs_outfile *o, const char *path, gs_err *err);
gs_status gs_outfile_commit_named(gs_outfile *o, gs_err *err);

/* 1 if the path ends with ext (case-insensitive, ext includes the dot). */
int gs_path_has_ext(const char *path, const char *ext);

/* FNV-1a, 64 bits, of n bytes, continuing from h (start with GS_FNV64_INIT): job hashes, the
 * hashes of model files, the OpenCL kernel cache's keys. */
#define GS_FNV64_INIT 0xcbf29ce484222325ull
uint64_t gs_fnv64(uint64_t h, const void *data, size_t n);

/*
 * PURPOSE  Read the file at path into memory.
 * OUTPUT   *data: malloc'd copy of the file's bytes with a NUL after the last one (the caller
 *          frees it); *size: the number of bytes, not counting that NUL.  Both are left alone
 *          on failure.
 * RETURNS  GS_OK; GS_ERR_IO "PATH: strerror" when the file cannot be opened or read;
 *          GS_ERR_NOMEM "PATH: out of memory" or "PATH: file too large".
 */
gs_status gs_read_file(const char *path, char **data, size_t *size, gs_err *err);

#endif
