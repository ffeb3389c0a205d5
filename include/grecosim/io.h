/*
 * Images of the read-back buffers and SVG plots, written through the atomic output files of
 * file.h (src/util), which this header includes for its users.
 */
#ifndef GRECOSIM_IO_H
#define GRECOSIM_IO_H

#include <stdio.h>

#include "grecosim/file.h"
#include "grecosim/hw.h"

/* The colour buffer as an 8-bit RGB image (codes scaled from colour_bits), top row first:
 * .ppm (binary P6) always, .png where built with libpng (16-bit when colour_bits > 8). */
gs_status gs_image_write_colour(const char *path, const gs_frame *fb, gs_err *err);
/* The depth buffer as a 16-bit grey image, top row first: covered pixels 1 + 65534 (1 - d) for
 * window depth d (near is bright), background 0.  .pgm (binary P5, maxval 65535), .png. */
gs_status gs_image_write_depth(const char *path, const gs_frame *fb, gs_err *err);
/* An 8-bit RGB image (w x h, 3 bytes a pixel, top row first): .ppm always, .png with libpng. */
gs_status gs_image_write_rgb8(const char *path, int w, int h, const uint8_t *rgb, gs_err *err);
/* 1 if this build can write PNG. */
int gs_image_have_png(void);

/* One line of a plot: n points (x[i], y[i]); y may be -INFINITY (drawn at the bottom edge). */
typedef struct gs_plot_series {
    const char *label;
    size_t n;
    const double *x, *y;
} gs_plot_series;

/* An SVG line plot with labelled axes, a grid and a legend. */
gs_status gs_plot_svg(const char *path, const char *title, const char *xlabel, const char *ylabel,
                      const gs_plot_series *series, size_t nseries, gs_err *err);

#endif
