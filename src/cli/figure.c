/* Figures of a grid in dB (src/cli/figure.h): PNG/PPM with axes and a colour bar, EXR. */
#include "figure.h"

#include "grecosim/exr.h"
#include "grecosim/io.h"
#include "preview_font.h"

#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

/* Layout, pixels */
#define FIG_LEFT 64
#define FIG_RIGHT 96
#define FIG_TOP 30
#define FIG_BOTTOM 44
#define FIG_MIN_SIDE 360 /* the plot area's smaller side at least this (cells drawn as blocks) */
#define FIG_BAR_W 16

static double tick_step(double span, int n)
{
    double raw = span / n, mag = pow(10.0, floor(log10(raw))), r = raw / mag;
    return (r < 1.5 ? 1 : r < 3 ? 2 : r < 7 ? 5 : 10) * mag;
}

/* buf is bottom row first (as preview_text draws) */
static void put(uint8_t *buf, int w, int h, int x, int y, const unsigned char c[3])
{
    if (x >= 0 && y >= 0 && x < w && y < h)
        memcpy(buf + 3 * ((size_t)y * (size_t)w + (size_t)x), c, 3);
}

/* text centred on x (align 0), ending at x (align 1), starting at x (-1); y_top from the top */
static void text(uint8_t *buf, int w, int h, int x, int y_top, int align, const char *s, const uint8_t fg[3])
{
    int tw = (int)strlen(s) * PREVIEW_CELL_W;
    preview_text(buf, w, h, align == 0 ? x - tw / 2 : align > 0 ? x - tw : x, y_top, 1, s, fg);
}

gs_status cli_figure_write(const char *path, const cli_grid *g, gs_err *err)
{
    static const uint8_t black[3] = {0, 0, 0}, grey[3] = {120, 120, 120};
    int sc = 1, pw, ph, W, H, i, j;
    uint8_t *buf, *flip;
    double lo = g->db_max - g->db_range, t, step;
    char lab[48];
    gs_status st;

    while (sc * (g->nx < g->ny ? g->nx : g->ny) < FIG_MIN_SIDE && sc < 16)
        sc++;
    pw = g->nx * sc;
    ph = g->ny * sc;
    W = FIG_LEFT + pw + FIG_RIGHT;
    if (g->title && (int)strlen(g->title) * PREVIEW_CELL_W + 2 * FIG_LEFT > W) /* room for the title */
        W = (int)strlen(g->title) * PREVIEW_CELL_W + 2 * FIG_LEFT;
    H = FIG_TOP + ph + FIG_BOTTOM;
    buf = malloc((size_t)W * (size_t)H * 3);
    flip = malloc((size_t)W * (size_t)H * 3);
    if (!buf || !flip) {
        free(buf);
        free(flip);
        return gs_err_set(err, GS_ERR_NOMEM, "%s: out of memory", path);
    }
    memset(buf, 255, (size_t)W * (size_t)H * 3);
    /* the cells; the plot's lower-left corner at (FIG_LEFT, FIG_BOTTOM) from the bottom */
    for (j = 0; j < g->ny; j++)
        for (i = 0; i < g->nx; i++) {
            unsigned char c[3];
            int a, b;
            gs_plot_colour((g->db[(size_t)j * g->nx + i] - lo) / g->db_range, c);
            for (b = 0; b < sc; b++)
                for (a = 0; a < sc; a++)
                    put(buf, W, H, FIG_LEFT + i * sc + a, FIG_BOTTOM + j * sc + b, c);
        }
    /* frame */
    for (i = -1; i <= pw; i++) {
        put(buf, W, H, FIG_LEFT + i, FIG_BOTTOM - 1, black);
        put(buf, W, H, FIG_LEFT + i, FIG_BOTTOM + ph, black);
    }
    for (j = -1; j <= ph; j++) {
        put(buf, W, H, FIG_LEFT - 1, FIG_BOTTOM + j, black);
        put(buf, W, H, FIG_LEFT + pw, FIG_BOTTOM + j, black);
    }
    /* ticks: cell i's centre at FIG_LEFT + (i + 0.5) sc */
    {
        double xmin = g->x0, xmax = g->x0 + (g->nx - 1) * g->dx, ymin = g->y0, ymax = g->y0 + (g->ny - 1) * g->dy;
        step = tick_step(fabs(xmax - xmin) > 0 ? fabs(xmax - xmin) : 1, 6);
        for (t = ceil(fmin(xmin, xmax) / step) * step; t <= fmax(xmin, xmax) + 1e-9 * step; t += step) {
            int px = FIG_LEFT + (int)lround(((t - g->x0) / g->dx + 0.5) * sc);
            for (j = 1; j <= 5; j++)
                put(buf, W, H, px, FIG_BOTTOM - 1 - j, black);
            snprintf(lab, sizeof lab, "%g", fabs(t) < step * 1e-9 ? 0.0 : t);
            text(buf, W, H, px, H - FIG_BOTTOM + 8, 0, lab, black);
        }
        step = tick_step(fabs(ymax - ymin) > 0 ? fabs(ymax - ymin) : 1, 6);
        for (t = ceil(fmin(ymin, ymax) / step) * step; t <= fmax(ymin, ymax) + 1e-9 * step; t += step) {
            int py = FIG_BOTTOM + (int)lround(((t - g->y0) / g->dy + 0.5) * sc);
            for (i = 1; i <= 5; i++)
                put(buf, W, H, FIG_LEFT - 1 - i, py, black);
            snprintf(lab, sizeof lab, "%g", fabs(t) < step * 1e-9 ? 0.0 : t);
            text(buf, W, H, FIG_LEFT - 9, H - py - PREVIEW_GLYPH_H / 2 - 1, 1, lab, black);
        }
    }
    /* labels and title */
    text(buf, W, H, FIG_LEFT + pw / 2, H - FIG_BOTTOM + 24, 0, g->xlabel ? g->xlabel : "", black);
    text(buf, W, H, 4, FIG_TOP - 12, -1, g->ylabel ? g->ylabel : "", black);
    text(buf, W, H, FIG_LEFT + pw / 2, 6, 0, g->title ? g->title : "", black);
    /* the colour bar: FIG_BAR_W wide, 12 px right of the plot, the plot's height */
    {
        int bx = FIG_LEFT + pw + 12;
        for (j = 0; j < ph; j++) {
            unsigned char c[3];
            gs_plot_colour((j + 0.5) / ph, c);
            for (i = 0; i < FIG_BAR_W; i++)
                put(buf, W, H, bx + i, FIG_BOTTOM + j, c);
        }
        step = tick_step(g->db_range, 5);
        for (t = ceil(lo / step) * step; t <= g->db_max + 1e-9 * step; t += step) {
            int py = FIG_BOTTOM + (int)lround((t - lo) / g->db_range * ph);
            for (i = 0; i < 4; i++)
                put(buf, W, H, bx + FIG_BAR_W + i, py, black);
            snprintf(lab, sizeof lab, "%g", fabs(t) < step * 1e-9 ? 0.0 : t);
            text(buf, W, H, bx + FIG_BAR_W + 6, H - py - PREVIEW_GLYPH_H / 2 - 1, -1, lab, black);
        }
        text(buf, W, H, bx, FIG_TOP - 12, -1, "dB", grey);
    }
    /* top row first for the writer */
    for (j = 0; j < H; j++)
        memcpy(flip + (size_t)j * W * 3, buf + (size_t)(H - 1 - j) * W * 3, (size_t)W * 3);
    st = gs_image_write_rgb8(path, W, H, flip, err);
    free(buf);
    free(flip);
    return st;
}

gs_status cli_figure_write_exr(const char *path, const cli_grid *g, gs_err *err)
{
    float *plane = malloc((size_t)g->nx * (size_t)g->ny * sizeof *plane);
    const char *names[1] = {"Y"};
    const float *planes[1];
    gs_status st;
    int i, j;
    if (!plane)
        return gs_err_set(err, GS_ERR_NOMEM, "%s: out of memory", path);
    for (j = 0; j < g->ny; j++)
        for (i = 0; i < g->nx; i++)
            plane[(size_t)j * g->nx + i] = (float)g->db[(size_t)(g->ny - 1 - j) * g->nx + i];
    planes[0] = plane;
    st = gs_exr_write_image(path, g->nx, g->ny, 1, names, planes, err);
    free(plane);
    return st;
}
