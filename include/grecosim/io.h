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

/* One line of a plot: n points (x[i], y[i]); a y that is not finite (-INFINITY: a zero
 * cross-section) leaves a gap in the line, and the legend says so. */
typedef struct gs_plot_series {
    const char *label;
    size_t n;
    const double *x, *y;
} gs_plot_series;

/* How a line plot is drawn (gs_plot_opts_init: cartesian, automatic limits). */
typedef struct gs_plot_opts {
    const char *title, *xlabel, *ylabel;
    int polar;                 /* 1: x is an angle in degrees (counter-clockwise from the right), y the
                                  radius (dB) from ymin at the centre to ymax at the rim */
    double xmin, xmax;         /* x limits (NAN: the data's); polar: ignored */
    double ymin, ymax;         /* y limits (NAN: the data's, at most 80 dB of range); points beyond
                                  them are clipped at the plot's edge (polar: below ymin, gaps) */
    const char *note;          /* a line of text under the title, or NULL */
} gs_plot_opts;
void gs_plot_opts_init(gs_plot_opts *o);

/* An SVG line plot with labelled axes, a grid and a legend. */
gs_status gs_plot_svg(const char *path, const char *title, const char *xlabel, const char *ylabel,
                      const gs_plot_series *series, size_t nseries, gs_err *err);
/* The same with options: polar, limits, a note. */
gs_status gs_plot_svg_opts(const char *path, const gs_plot_opts *o, const gs_plot_series *series, size_t nseries,
                           gs_err *err);

/* A grid of values as an image: v[iy * nx + ix] at x = x0 + ix dx (across), y = y0 + iy dy (up);
 * colours span [vmax - vrange, vmax] (values below: the lowest colour; not finite: white). */
typedef struct gs_plot_image {
    int nx, ny;
    double x0, dx, y0, dy;
    const double *v;
    double vmax, vrange;
    const char *vlabel;        /* the colour bar's unit, e.g. "dB" */
} gs_plot_image;
/* The image as SVG: cells, axes with ticks, title, colour bar. */
gs_status gs_plot_svg_image(const char *path, const char *title, const char *xlabel, const char *ylabel,
                            const gs_plot_image *im, gs_err *err);
/* The colour of t in [0, 1] of the images' map (dark blue through purple and orange to yellow). */
void gs_plot_colour(double t, unsigned char rgb[3]);

#endif
