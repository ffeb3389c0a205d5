/* SVG plots (RCS patterns): line plots (cartesian or polar) with labelled axes, grid and legend,
 * and images of a grid of values with a colour bar. */
#include "grecosim/io.h"

#include <math.h>
#include <string.h>

#define PLOT_W 900.0   /* canvas, px */
#define PLOT_H 560.0
#define PL 80.0        /* plot area margins, px */
#define PR 190.0
#define PT 60.0
#define PB 60.0

static const char *palette[] = {"#1f77b4", "#d62728", "#2ca02c", "#ff7f0e", "#9467bd",
                                "#8c564b", "#e377c2", "#7f7f7f", "#bcbd22", "#17becf"};
/* lines after the first are dashed, so that lines lying on each other (VV = HH) both show */
static const char *dash[] = {"", " stroke-dasharray=\"8 4\"", " stroke-dasharray=\"2 3\"", " stroke-dasharray=\"10 3 2 3\""};

/* A "nice" tick step for a span divided into about n intervals. */
static double nice_step(double span, int n)
{
    double raw = span / n, mag = pow(10.0, floor(log10(raw))), r = raw / mag;
    return (r < 1.5 ? 1 : r < 3 ? 2 : r < 7 ? 5 : 10) * mag;
}

static void xml_text(FILE *f, const char *s)
{
    for (; s && *s; s++) {
        if (*s == '<') fputs("&lt;", f);
        else if (*s == '>') fputs("&gt;", f);
        else if (*s == '&') fputs("&amp;", f);
        else fputc(*s, f);
    }
}

void gs_plot_opts_init(gs_plot_opts *o)
{
    memset(o, 0, sizeof *o);
    o->xmin = o->xmax = o->ymin = o->ymax = NAN;
}

void gs_plot_colour(double t, unsigned char rgb[3])
{
    static const double stops[5][3] = {{0.05, 0.03, 0.20}, {0.35, 0.05, 0.55}, {0.75, 0.20, 0.45},
                                       {0.98, 0.55, 0.15}, {0.99, 0.95, 0.40}};
    double u;
    int k, c;
    if (!(t > 0))
        t = 0;
    if (t > 1)
        t = 1;
    u = t * 4;
    k = u >= 4 ? 3 : (int)u;
    u -= k;
    for (c = 0; c < 3; c++)
        rgb[c] = (unsigned char)lround(255 * ((1 - u) * stops[k][c] + u * stops[k + 1][c]));
}

static void header(FILE *f, const char *title, const char *note, double cx)
{
    fprintf(f, "<?xml version=\"1.0\" encoding=\"UTF-8\"?>\n");
    fprintf(f, "<svg xmlns=\"http://www.w3.org/2000/svg\" width=\"%.0f\" height=\"%.0f\" "
               "viewBox=\"0 0 %.0f %.0f\" font-family=\"sans-serif\" font-size=\"13\">\n",
            PLOT_W, PLOT_H, PLOT_W, PLOT_H);
    fprintf(f, "<rect width=\"100%%\" height=\"100%%\" fill=\"white\"/>\n");
    fprintf(f, "<text x=\"%.1f\" y=\"26\" text-anchor=\"middle\" font-size=\"16\">", cx);
    xml_text(f, title);
    fprintf(f, "</text>\n");
    if (note) {
        fprintf(f, "<text x=\"%.1f\" y=\"46\" text-anchor=\"middle\" fill=\"#555555\">", cx);
        xml_text(f, note);
        fprintf(f, "</text>\n");
    }
}

/* The data's range of x and of finite y. */
static void data_range(const gs_plot_series *series, size_t nseries, double *xmin, double *xmax, double *ymin,
                       double *ymax, int *gaps)
{
    size_t s, i;
    *xmin = *ymin = INFINITY;
    *xmax = *ymax = -INFINITY;
    *gaps = 0;
    for (s = 0; s < nseries; s++)
        for (i = 0; i < series[s].n; i++) {
            double x = series[s].x[i], y = series[s].y[i];
            if (isfinite(x)) { *xmin = fmin(*xmin, x); *xmax = fmax(*xmax, x); }
            if (isfinite(y)) { *ymin = fmin(*ymin, y); *ymax = fmax(*ymax, y); }
            else *gaps = 1;
        }
}

static void legend(FILE *f, const gs_plot_series *series, size_t nseries, int gaps)
{
    size_t s;
    double x0 = PLOT_W - PR + 15;
    for (s = 0; s < nseries; s++) {
        const char *col = palette[s % (sizeof palette / sizeof *palette)];
        fprintf(f, "<line x1=\"%.1f\" y1=\"%.1f\" x2=\"%.1f\" y2=\"%.1f\" stroke=\"%s\" stroke-width=\"2\"%s/>\n", x0,
                PT + 12 + 20.0 * s, x0 + 25, PT + 12 + 20.0 * s, col, dash[s % 4]);
        fprintf(f, "<text x=\"%.1f\" y=\"%.1f\">", x0 + 31, PT + 16 + 20.0 * s);
        xml_text(f, series[s].label ? series[s].label : "");
        fprintf(f, "</text>\n");
    }
    if (gaps)
        fprintf(f, "<text x=\"%.1f\" y=\"%.1f\" fill=\"#555555\">gaps: zero (-inf dB)</text>\n", x0,
                PT + 16 + 20.0 * (double)nseries + 6);
}

gs_status gs_plot_svg(const char *path, const char *title, const char *xlabel, const char *ylabel,
                      const gs_plot_series *series, size_t nseries, gs_err *err)
{
    gs_plot_opts o;
    gs_plot_opts_init(&o);
    o.title = title;
    o.xlabel = xlabel;
    o.ylabel = ylabel;
    return gs_plot_svg_opts(path, &o, series, nseries, err);
}

/* y limits: the options' or the data's (at most 80 dB of range), on tick steps. */
static void y_limits(const gs_plot_opts *o, double dmin, double dmax, double *ymin, double *ymax, double *step)
{
    double lo = dmin, hi = dmax;
    if (!isfinite(lo)) { lo = -60; hi = 0; }
    if (lo < hi - 80) lo = hi - 80; /* keep 80 dB of dynamic range: nulls go off the bottom */
    if (isfinite(o->ymin)) lo = o->ymin;
    if (isfinite(o->ymax)) hi = o->ymax;
    if (!(hi > lo)) hi = lo + 1;
    *step = nice_step(hi - lo, 8);
    if (!isfinite(o->ymin)) lo = floor(lo / *step) * *step;
    if (!isfinite(o->ymax)) hi = ceil(hi / *step) * *step;
    if (hi <= lo) hi = lo + *step;
    *ymin = lo;
    *ymax = hi;
}

static gs_status plot_polar(gs_outfile *out, const gs_plot_opts *o, const gs_plot_series *series, size_t nseries,
                            double dmin, double dmax, int gaps)
{
    FILE *f = out->f;
    double ymin, ymax, step, cx = PL + (PLOT_W - PL - PR) / 2, cy = PT + (PLOT_H - PT - PB) / 2 + 10;
    double R = fmin(PLOT_W - PL - PR, PLOT_H - PT - PB) / 2 - 10, t, a;
    size_t s, i;
    y_limits(o, dmin, dmax, &ymin, &ymax, &step);
    header(f, o->title, o->note, cx);
#define RR(y) (((y) <= ymin ? 0 : (y) >= ymax ? 1 : ((y) - ymin) / (ymax - ymin)) * R)
    fprintf(f, "<g stroke=\"#dddddd\" fill=\"none\">\n");
    for (t = ymin + step; t <= ymax + step * 1e-6; t += step)
        fprintf(f, "<circle cx=\"%.1f\" cy=\"%.1f\" r=\"%.1f\"/>\n", cx, cy, RR(t));
    for (a = 0; a < 360; a += 30)
        fprintf(f, "<line x1=\"%.1f\" y1=\"%.1f\" x2=\"%.1f\" y2=\"%.1f\"/>\n", cx, cy, cx + R * cos(a * GS_PI / 180),
                cy - R * sin(a * GS_PI / 180));
    fprintf(f, "</g>\n<circle cx=\"%.1f\" cy=\"%.1f\" r=\"%.1f\" fill=\"none\" stroke=\"black\"/>\n", cx, cy, R);
    fprintf(f, "<g text-anchor=\"middle\" fill=\"#333333\">\n");
    for (a = 0; a < 360; a += 30)
        fprintf(f, "<text x=\"%.1f\" y=\"%.1f\">%g</text>\n", cx + (R + 16) * cos(a * GS_PI / 180),
                cy - (R + 16) * sin(a * GS_PI / 180) + 4, a);
    for (t = ymin; t <= ymax + step * 1e-6; t += step)
        fprintf(f, "<text x=\"%.1f\" y=\"%.1f\" font-size=\"11\">%g</text>\n", cx + RR(t) * cos(75 * GS_PI / 180),
                cy - RR(t) * sin(75 * GS_PI / 180), fabs(t) < step * 1e-9 ? 0.0 : t);
    fprintf(f, "</g>\n<text x=\"%.1f\" y=\"%.1f\" text-anchor=\"middle\">", cx, PLOT_H - 12);
    xml_text(f, o->xlabel);
    fprintf(f, " (angle), ");
    xml_text(f, o->ylabel);
    fprintf(f, " (radius, %g at the centre)</text>\n", ymin);
    for (s = 0; s < nseries; s++) {
        int pen = 0;
        fprintf(f, "<path fill=\"none\" stroke=\"%s\" stroke-width=\"1.5\"%s d=\"",
                palette[s % (sizeof palette / sizeof *palette)], dash[s % 4]);
        for (i = 0; i < series[s].n; i++) {
            double x = series[s].x[i], y = series[s].y[i], r;
            if (!isfinite(x) || !isfinite(y) || y < ymin) { /* a gap: zero, or inside the floor */
                pen = 0;
                continue;
            }
            r = RR(y);
            fprintf(f, "%c%.2f,%.2f ", pen ? 'L' : 'M', cx + r * cos(x * GS_PI / 180), cy - r * sin(x * GS_PI / 180));
            pen = 1;
        }
        fprintf(f, "\"/>\n");
    }
#undef RR
    legend(f, series, nseries, gaps);
    fprintf(f, "</svg>\n");
    return GS_OK;
}

gs_status gs_plot_svg_opts(const char *path, const gs_plot_opts *o, const gs_plot_series *series, size_t nseries,
                           gs_err *err)
{
    gs_outfile out;
    gs_status st;
    double xmin, xmax, dmin, dmax, ymin, ymax, t, step;
    double aw = PLOT_W - PL - PR, ah = PLOT_H - PT - PB;
    size_t s, i;
    int gaps;
    FILE *f;

    data_range(series, nseries, &xmin, &xmax, &dmin, &dmax, &gaps);
    if ((st = gs_outfile_open(&out, path, err)))
        return st;
    f = out.f;
    if (o->polar) {
        plot_polar(&out, o, series, nseries, dmin, dmax, gaps);
        return gs_outfile_commit(&out, err);
    }
    if (!isfinite(xmin)) { xmin = 0; xmax = 1; }
    if (isfinite(o->xmin)) xmin = o->xmin;
    if (isfinite(o->xmax)) xmax = o->xmax;
    if (!(xmax > xmin)) { xmin -= 0.5; xmax = xmin + 1; }
    y_limits(o, dmin, dmax, &ymin, &ymax, &step);
#define XP(x) (PL + ((x) - xmin) / (xmax - xmin) * aw)
#define YP(y) (PT + (ymax - (y)) / (ymax - ymin) * ah)
    header(f, o->title, o->note, PL + aw / 2);
    fprintf(f, "<g stroke=\"#dddddd\" stroke-width=\"1\">\n");
    for (t = ymin; t <= ymax + step * 1e-6; t += step)
        fprintf(f, "<line x1=\"%.1f\" y1=\"%.1f\" x2=\"%.1f\" y2=\"%.1f\"/>\n", PL, YP(t), PL + aw, YP(t));
    {
        double xs = nice_step(xmax - xmin, 10), x0 = ceil(xmin / xs) * xs;
        for (t = x0; t <= xmax + xs * 1e-6; t += xs)
            fprintf(f, "<line x1=\"%.1f\" y1=\"%.1f\" x2=\"%.1f\" y2=\"%.1f\"/>\n", XP(t), PT, XP(t), PT + ah);
        fprintf(f, "</g>\n<g text-anchor=\"middle\">\n");
        for (t = x0; t <= xmax + xs * 1e-6; t += xs)
            fprintf(f, "<text x=\"%.1f\" y=\"%.1f\">%g</text>\n", XP(t), PT + ah + 18, fabs(t) < xs * 1e-9 ? 0.0 : t);
    }
    fprintf(f, "</g>\n<g text-anchor=\"end\">\n");
    for (t = ymin; t <= ymax + step * 1e-6; t += step)
        fprintf(f, "<text x=\"%.1f\" y=\"%.1f\">%g</text>\n", PL - 6, YP(t) + 4, fabs(t) < step * 1e-9 ? 0.0 : t);
    fprintf(f, "</g>\n<rect x=\"%.1f\" y=\"%.1f\" width=\"%.1f\" height=\"%.1f\" fill=\"none\" stroke=\"black\"/>\n",
            PL, PT, aw, ah);
    fprintf(f, "<text x=\"%.1f\" y=\"%.1f\" text-anchor=\"middle\">", PL + aw / 2, PLOT_H - 15);
    xml_text(f, o->xlabel);
    fprintf(f, "</text>\n<text transform=\"translate(22 %.1f) rotate(-90)\" text-anchor=\"middle\">", PT + ah / 2);
    xml_text(f, o->ylabel);
    fprintf(f, "</text>\n<defs><clipPath id=\"area\"><rect x=\"%.1f\" y=\"%.1f\" width=\"%.1f\" height=\"%.1f\"/></clipPath></defs>\n",
            PL, PT, aw, ah);
    for (s = 0; s < nseries; s++) {
        int pen = 0;
        /* a path broken at every value that is not finite: zero cross-sections are gaps; finite values
         * beyond the limits run off the plot's edge and are clipped there */
        fprintf(f, "<path clip-path=\"url(#area)\" fill=\"none\" stroke=\"%s\" stroke-width=\"1.5\"%s d=\"",
                palette[s % (sizeof palette / sizeof *palette)], dash[s % 4]);
        for (i = 0; i < series[s].n; i++) {
            double x = series[s].x[i], y = series[s].y[i];
            if (!isfinite(x) || !isfinite(y)) {
                pen = 0;
                continue;
            }
            /* far beyond the plot: held a little past the edge (the clip hides it) */
            if (y < ymin - (ymax - ymin)) y = ymin - (ymax - ymin);
            if (y > ymax + (ymax - ymin)) y = ymax + (ymax - ymin);
            fprintf(f, "%c%.2f,%.2f ", pen ? 'L' : 'M', XP(x), YP(y));
            pen = 1;
        }
        fprintf(f, "\"/>\n");
        /* a lone point between gaps: a dot */
        for (i = 0; i < series[s].n; i++) {
            int prev = i > 0 && isfinite(series[s].y[i - 1]), next = i + 1 < series[s].n && isfinite(series[s].y[i + 1]);
            if (isfinite(series[s].y[i]) && isfinite(series[s].x[i]) && !prev && !next && series[s].y[i] >= ymin &&
                series[s].y[i] <= ymax)
                fprintf(f, "<circle cx=\"%.2f\" cy=\"%.2f\" r=\"2.5\" fill=\"%s\"/>\n", XP(series[s].x[i]),
                        YP(series[s].y[i]), palette[s % (sizeof palette / sizeof *palette)]);
        }
    }
    legend(f, series, nseries, gaps);
    fprintf(f, "</svg>\n");
#undef XP
#undef YP
    return gs_outfile_commit(&out, err);
}

gs_status gs_plot_svg_image(const char *path, const char *title, const char *xlabel, const char *ylabel,
                            const gs_plot_image *im, gs_err *err)
{
    gs_outfile out;
    gs_status st;
    double aw = PLOT_W - PL - PR, ah = PLOT_H - PT - PB, lo = im->vmax - im->vrange, t, step;
    double xa = im->x0 - 0.5 * im->dx, xb = im->x0 + (im->nx - 0.5) * im->dx;
    double ya = im->y0 - 0.5 * im->dy, yb = im->y0 + (im->ny - 0.5) * im->dy;
    double cw = aw / im->nx, ch = ah / im->ny, bx = PL + aw + 20;
    int i, j;
    FILE *f;

    if (im->nx < 1 || im->ny < 1)
        return gs_err_set(err, GS_ERR_ARG, "%s: empty image", path);
    if ((st = gs_outfile_open(&out, path, err)))
        return st;
    f = out.f;
#define XP(x) (PL + ((x) - xa) / (xb - xa) * aw)
#define YP(y) (PT + (yb - (y)) / (yb - ya) * ah)
    header(f, title, NULL, PL + aw / 2);
    /* cells, in runs of one colour along each row (64 levels) */
    fprintf(f, "<g shape-rendering=\"crispEdges\">\n");
    for (j = 0; j < im->ny; j++) {
        i = 0;
        while (i < im->nx) {
            double v = im->v[(size_t)j * im->nx + i];
            int q = isfinite(v) ? (int)lround(fmin(fmax((v - lo) / im->vrange, 0), 1) * 63) : -1, e = i + 1;
            unsigned char c[3];
            while (e < im->nx) {
                double w = im->v[(size_t)j * im->nx + e];
                int qe = isfinite(w) ? (int)lround(fmin(fmax((w - lo) / im->vrange, 0), 1) * 63) : -1;
                if (qe != q)
                    break;
                e++;
            }
            if (q >= 0) {
                gs_plot_colour(q / 63.0, c);
                fprintf(f, "<rect x=\"%.2f\" y=\"%.2f\" width=\"%.2f\" height=\"%.2f\" fill=\"#%02x%02x%02x\"/>\n",
                        PL + i * cw, PT + (im->ny - 1 - j) * ch, (e - i) * cw + 0.05, ch + 0.05, c[0], c[1], c[2]);
            }
            i = e;
        }
    }
    fprintf(f, "</g>\n<rect x=\"%.1f\" y=\"%.1f\" width=\"%.1f\" height=\"%.1f\" fill=\"none\" stroke=\"black\"/>\n",
            PL, PT, aw, ah);
    fprintf(f, "<g text-anchor=\"middle\">\n");
    step = nice_step(fabs(xb - xa), 8);
    for (t = ceil(fmin(xa, xb) / step) * step; t <= fmax(xa, xb); t += step)
        fprintf(f, "<line x1=\"%.1f\" y1=\"%.1f\" x2=\"%.1f\" y2=\"%.1f\" stroke=\"black\"/><text x=\"%.1f\" y=\"%.1f\">%g</text>\n",
                XP(t), PT + ah, XP(t), PT + ah + 5, XP(t), PT + ah + 18, fabs(t) < step * 1e-9 ? 0.0 : t);
    fprintf(f, "</g>\n<g text-anchor=\"end\">\n");
    step = nice_step(fabs(yb - ya), 8);
    for (t = ceil(fmin(ya, yb) / step) * step; t <= fmax(ya, yb); t += step)
        fprintf(f, "<line x1=\"%.1f\" y1=\"%.1f\" x2=\"%.1f\" y2=\"%.1f\" stroke=\"black\"/><text x=\"%.1f\" y=\"%.1f\">%g</text>\n",
                PL - 5, YP(t), PL, YP(t), PL - 8, YP(t) + 4, fabs(t) < step * 1e-9 ? 0.0 : t);
    fprintf(f, "</g>\n<text x=\"%.1f\" y=\"%.1f\" text-anchor=\"middle\">", PL + aw / 2, PLOT_H - 15);
    xml_text(f, xlabel);
    fprintf(f, "</text>\n<text transform=\"translate(22 %.1f) rotate(-90)\" text-anchor=\"middle\">", PT + ah / 2);
    xml_text(f, ylabel);
    fprintf(f, "</text>\n");
    /* the colour bar */
    for (j = 0; j < 64; j++) {
        unsigned char c[3];
        gs_plot_colour(j / 63.0, c);
        fprintf(f, "<rect x=\"%.1f\" y=\"%.2f\" width=\"18\" height=\"%.2f\" fill=\"#%02x%02x%02x\"/>\n", bx,
                PT + ah * (63 - j) / 64.0, ah / 64.0 + 0.05, c[0], c[1], c[2]);
    }
    fprintf(f, "<rect x=\"%.1f\" y=\"%.1f\" width=\"18\" height=\"%.1f\" fill=\"none\" stroke=\"black\"/>\n", bx, PT, ah);
    step = nice_step(im->vrange, 6);
    for (t = ceil(lo / step) * step; t <= im->vmax + step * 1e-6; t += step)
        fprintf(f, "<text x=\"%.1f\" y=\"%.1f\">%g</text>\n", bx + 24, PT + (im->vmax - t) / im->vrange * ah + 4,
                fabs(t) < step * 1e-9 ? 0.0 : t);
    fprintf(f, "<text x=\"%.1f\" y=\"%.1f\">", bx, PT - 8);
    xml_text(f, im->vlabel);
    fprintf(f, "</text>\n</svg>\n");
#undef XP
#undef YP
    return gs_outfile_commit(&out, err);
}
