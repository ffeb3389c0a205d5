/*
 * OpenEXR images of a frame (OpenEXRCore's C API; optional: without GS_HAVE_OPENEXR every
 * function exists and fails with GS_ERR_ARG).
 *
 * gs_exr_write_frame writes one single-part scanline EXR (ZIP compression, lossless) with FLOAT
 * channels, rows top first (EXR's y runs down: file row 0 is the frame's top row, frame row
 * height-1), pixel (i, file row r) = frame pixel (i, height-1-r):
 *   N.x, N.y, N.z  the decoded unit screen-space normal (gs_hw_decode_normal), 0 where uncovered
 *   Z              height toward the radar, m (gs_view_height), 0 where uncovered; only with a view
 *   A              coverage, 1 covered, 0 not
 *   re, im         the per-pixel PO term (m^2), only when po is given
 * EXR stores the channel list sorted by name (A, N.x, N.y, N.z, Z, im, re).  With a view the
 * header also carries double attributes grecosim.pixel_m, grecosim.theta_deg,
 * grecosim.phi_deg, grecosim.hmin_m, grecosim.hmax_m.
 */
#ifndef GRECOSIM_EXR_H
#define GRECOSIM_EXR_H

#include <complex.h>

#include "grecosim/render.h"

/* The pixel type a channel is stored with in the file (values as EXR's). */
typedef enum gs_exr_type { GS_EXR_UINT = 0, GS_EXR_HALF = 1, GS_EXR_FLOAT = 2 } gs_exr_type;

typedef struct gs_exr_channel {
    char *name;        /* NUL-terminated */
    gs_exr_type type;  /* as stored in the file */
    float *data;       /* width*height values, row 0 = the file's first (top) row */
} gs_exr_channel;

/* A decoded image: every channel converted to float.  Owner: gs_exr_read; gs_exr_image_release. */
typedef struct gs_exr_image {
    int width, height;
    int nchannels;
    gs_exr_channel *channels; /* in the file's order (EXR sorts them by name) */
} gs_exr_image;

/* 1 if this build has OpenEXR. */
int gs_exr_available(void);

/* Write the frame (see above).  v may be NULL (no Z channel); po (width*height, indexed like the
 * frame's buffers: row-major, row 0 bottom; only covered pixels are read) may be NULL (no re, im).
 * Atomic: a failed write leaves no file. */
gs_status gs_exr_write_frame(const char *path, const gs_frame *fb, const gs_view *v, const double complex *po,
                             gs_err *err);

/* Read every channel of a scanline EXR (part 0): FLOAT, HALF or UINT converted to float, any
 * channel order; subsampled channels, tiled and deep files are refused.  Errors: GS_ERR_IO when
 * the file cannot be opened or read, GS_ERR_PARSE "FILE: why" when it is not a (complete) EXR.
 * On failure img is left empty. */
/* nch FLOAT channels named names[] of a w x h image, planes[c] top row first, ZIP compressed. */
gs_status gs_exr_write_image(const char *path, int w, int h, int nch, const char *const *names,
                             const float *const *planes, gs_err *err);
gs_status gs_exr_read(const char *path, gs_exr_image *img, gs_err *err);
void gs_exr_image_release(gs_exr_image *img);
/* The channel called name, or NULL. */
const gs_exr_channel *gs_exr_find(const gs_exr_image *img, const char *name);
/* "uint", "half", "float". */
const char *gs_exr_type_name(gs_exr_type t);

#endif
