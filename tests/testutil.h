/*
 * Small helpers for grecosim's test programs.  A test exits 0 (pass), 77 (skip) or 1 (fail),
 * prints what it compared, and counts failures with gt_check().
 */
#ifndef GRECOSIM_TESTUTIL_H
#define GRECOSIM_TESTUTIL_H

#include "grecosim/cmd.h"
#include "grecosim/mesh.h"

#include <stdint.h>
#include <stdio.h>

extern int gt_failures;
extern int gt_checks;

/* Record one check; prints "ok"/"FAIL" with the formatted description.  Returns cond. */
int gt_check(int cond, const char *fmt, ...)
#if defined(__GNUC__)
    __attribute__((format(printf, 2, 3)))
#endif
    ;
/* Summary line and exit status: 0 if no failures (and at least one check), 1 otherwise. */
int gt_finish(const char *name);
/* Skip with a reason: prints it and returns 77. */
int gt_skip(const char *reason);

/* Path of the build directory ($GS_BUILD, default "build") joined with rel, in a static buffer. */
const char *gt_build_path(const char *rel);
/* A fresh temporary directory (under $TMPDIR or /tmp), created once per process. */
const char *gt_tmpdir(void);
/* Run a shell command: its stdout into buf, then what it wrote on stderr appended after all of
 * stdout (never interleaved with the data: a library's or a compiler's message on stderr cannot
 * land inside a CSV), NUL-terminated, truncated to cap; returns the exit status (or -1). */
int gt_run(const char *cmd, char *buf, size_t cap);
/* Run a shell command, stdout into out and stderr into err (each NUL-terminated and truncated to
 * its cap; either may be NULL); returns the exit status (or -1). */
int gt_run2(const char *cmd, char *out, size_t outcap, char *err, size_t errcap);
/* Size of a file in bytes, -1 if it cannot be opened. */
long gt_file_size(const char *path);
/* Entries of a directory other than those starting with '.' (-1 if it cannot be opened). */
int gt_count_files(const char *dir);
/* Write text to path (silently nothing if it cannot be opened). */
void gt_write_file(const char *path, const char *text);
/* Newlines in s. */
int gt_count_lines(const char *s);
/* 1 if the file exists. */
int gt_exists(const char *path);
double gt_db(double x);
/* Remove gt_tmpdir() and its files when no check has failed (kept for inspection otherwise). */
void gt_cleanup_tmpdir(void);

/* xorshift64*: advances *state (which must not be 0) and returns the next pseudo-random value. */
uint64_t gt_rand(uint64_t *state);
/* xorshift64 (shifts 13, 7, 17): advances *state (which must not be 0) and returns it.  The tests'
 * own streams of random numbers are built on this one, each from its own seed. */
uint64_t gt_xorshift(uint64_t *state);
/* Uniform in [0, 1): the top 53 bits of gt_xorshift(state). */
double gt_urand(uint64_t *state);
/* Uniform in [lo, hi): lo + (hi - lo) * gt_urand(state). */
double gt_urange(uint64_t *state, double lo, double hi);
/* Bits 11..42 of gt_xorshift(state). */
uint32_t gt_rand32(uint64_t *state);
/* lo + gt_rand32(state) % (hi - lo + 1): an integer in [lo, hi] (hi - lo below 2^32). */
int64_t gt_rand_range(uint64_t *state, int64_t lo, int64_t hi);

/* A command with opcode op and integer payload (i0, i1), every other field zero. */
gs_cmd gt_cmd(gs_cmd_op op, int32_t i0, int32_t i1);
/* Append c to b; on failure prints the error and exits 1. */
void gt_cmd_push(gs_cmdbuf *b, const gs_cmd *c);
/* gt_cmd_push(b, gt_cmd(op, i0, i1)). */
void gt_cmd_op(gs_cmdbuf *b, gs_cmd_op op, int32_t i0, int32_t i1);
/* VIEWPORT w x h (x and y scale 1, z scale zscale) and identity XFORM and NXFORM: window
 * coordinates are the object coordinates. */
void gt_cmd_viewport(gs_cmdbuf *b, int w, int h, double zscale);
/* VERTEX with f[0..5] = (x, y, z, a, bb, cc) (position, then normal or colour as the mode says). */
void gt_cmd_vertex(gs_cmdbuf *b, double x, double y, double z, double a, double bb, double cc);

/* (b - a) x (c - a) for face f = (a, b, c): along its CCW normal, length twice its area, m^2. */
gs_vec3 gt_face_winding(const gs_mesh *m, size_t f);
/* Sum of the face areas, m^2. */
double gt_mesh_area(const gs_mesh *m);
/* Number of entries of m->edges of the given kind. */
size_t gt_count_edges(const gs_mesh *m, gs_edge_kind kind);
/* A flat-shaded square bar into an empty mesh: x, z in [-w/2, w/2], y in [-l/2, l/2], 12 faces
 * wound about their outward normals, edges found at a 30 degree crease angle.  0 or -1. */
int gt_box_mesh(gs_mesh *m, double w, double l);
/* Edges, by vertex position, not used exactly twice in opposite directions (0: the mesh is
 * closed and consistently oriented; (size_t)-1 if out of memory). */
size_t gt_open_edges(const gs_mesh *m);
/* |S|^2 (m^2) of VV and HH at every aspect of the sweeps theta x phi (START:STOP:STEP, degrees,
 * theta-major) at one frequency: plain PO (no edge currents) with the silhouette and sub-pixel edge
 * terms, 16 pixels per wavelength, one thread, on mach (NULL: the default machine).  Returns the
 * row count, 0 on failure (printed) or when more than cap. */
struct gs_machine;
size_t gt_rcs_po(const gs_mesh *m, const struct gs_machine *mach, double freq_hz, const char *theta, const char *phi,
                 double *vv, double *hh, size_t cap);

#endif
