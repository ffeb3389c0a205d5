/* Images of a quantity on a grid, in dB, as the radar commands write them (src/cli/figure.c):
 * PNG/PPM figures with axes, tick labels and a dB colour bar, EXR planes, CSV rows. */
#ifndef GRECOSIM_CLI_FIGURE_H
#define GRECOSIM_CLI_FIGURE_H

#include "grecosim/common.h"

/* A grid of values in dB: db[iy * nx + ix] at x = x0 + ix dx (the horizontal axis), y = y0 + iy dy
 * (the vertical axis, up); -inf allowed (below the range). */
typedef struct cli_grid {
    int nx, ny;
    double x0, dx, y0, dy;
    const double *db;
    double db_max, db_range;   /* colours span [db_max - db_range, db_max] */
    const char *title, *xlabel, *ylabel;
} cli_grid;

/* The figure as .png (with libpng) or .ppm: the grid's cells in a colour map, the axes with ticks
 * and labels, the title and a colour bar labelled in dB (the colours of gs_plot_colour). */
gs_status cli_figure_write(const char *path, const cli_grid *g, gs_err *err);
/* .exr: one FLOAT channel "Y" holding the dB values (-inf as -inf), nx x ny, the top row the
 * largest y (the axes are the CSV's). */
gs_status cli_figure_write_exr(const char *path, const cli_grid *g, gs_err *err);

#endif
