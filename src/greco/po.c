/*
 * Physical optics over the pixel image (GRECO), REFERENCES section 2.
 */
#include "grecosim/greco.h"

#include <math.h>
#include <stdlib.h>
#include <string.h>

/* Largest tangent-plane slope kept: beyond it (n_z -> 0 at the silhouette, where the decoded
 * normal is least accurate) the slope is clamped.  At 1000 the sinc factors already make the
 * pixel's contribution negligible at any resolution above 1 pixel per wavelength. */
#define GS_PO_MAX_SLOPE 1000.0

const char *gs_pol_name(gs_pol p)
{
    static const char *names[GS_NPOL] = {"VV", "HH", "HV", "VH"};
    return (unsigned)p < GS_NPOL ? names[p] : "?";
}

void gs_po_frame_init(gs_po_frame *pf)
{
    pf->n = 0;
    pf->pixel_m = 0;
    pf->h_m = pf->sx = pf->sy = pf->w = NULL;
    pf->pix = NULL;
    pf->cap = 0;
    pf->has_w = 0;
}

void gs_po_frame_release(gs_po_frame *pf)
{
    free(pf->h_m);
    free(pf->sx);
    free(pf->sy);
    free(pf->w);
    free(pf->pix);
    gs_po_frame_init(pf);
}

static double clamp_slope(double s)
{
    if (s > GS_PO_MAX_SLOPE)
        return GS_PO_MAX_SLOPE;
    if (s < -GS_PO_MAX_SLOPE)
        return -GS_PO_MAX_SLOPE;
    return s;
}

/* Quintic smoothstep from 0 at n_z <= GS_PO_WIN_NZ0 to 1 at n_z >= GS_PO_WIN_NZ1. */
static double window_weight(double nz)
{
    double t;
    if (nz <= GS_PO_WIN_NZ0)
        return 0.0;
    if (nz >= GS_PO_WIN_NZ1)
        return 1.0;
    t = (nz - GS_PO_WIN_NZ0) / (GS_PO_WIN_NZ1 - GS_PO_WIN_NZ0);
    return t * t * t * (t * (6 * t - 15) + 10);
}

/* Largest angle between the decoded normals of two adjacent pixels that still counts as the
 * surface turning within the pixel pitch; a larger jump is a crease between faces (the mesh's
 * crease angle is 30 degrees), whose flat faces must not be tapered: measured on a flat-faceted
 * square bar 2 x 20 wavelengths at theta 18 deg, tapering the 2-pixel strips beside its creases
 * took 0.49, 0.60 and 0.86 dB off its PO at 16, 32 and 64 px/lambda. */
#define GS_PO_SMOOTH_COS 0.8660254037844386 /* cos 30 deg */

/* 1 if the covered pixels a and b have different colour codes whose normals are within 30 degrees
 * of each other.  For unit normals |n_a - n_b|^2 = 2 - 2 cos(angle), and n = 2 c / (2^b - 1) - 1
 * per channel, so the test is on the code difference alone: |c_a - c_b|^2 <= lim2 with
 * lim2 = (2 - 2 GS_PO_SMOOTH_COS) ((2^b - 1) / 2)^2 (to within the one-code rounding, far below
 * the 30 degrees that separate curvature from a crease).  The squared difference is an integer
 * (below 3 4095^2 < 2^26), so d <= lim2 is d <= ilim = floor(lim2), in integers. */
static inline int smooth_pair(const uint16_t *restrict rgb, size_t a, size_t b, int64_t ilim)
{
    const uint16_t *x = rgb + 3 * a, *y = rgb + 3 * b;
    int32_t d0 = (int32_t)x[0] - y[0], d1 = (int32_t)x[1] - y[1], d2 = (int32_t)x[2] - y[2];
    int64_t d = (int64_t)d0 * d0 + (int64_t)d1 * d1 + (int64_t)d2 * d2;
    return d > 0 && d <= ilim;
}

/* The "curved" map (where the window may taper): 1 where a pair of 4-adjacent covered pixels
 * with different colour codes but normals within 30 degrees (smooth_pair) lies within 2 pixels
 * (Chebyshev) of the pixel.  Flat facets (one normal) are 0 inside, and so are flat faces beside a
 * crease.  Computed in separable passes over bands of rows (dec_pairs, dec_curved, dec_dilate_x,
 * dec_dilate_y below), on one thread or several. */

/* Covered pixel p of fb into pf's slot q: height, slopes, window weight (tapered where tapered
 * is set and the normal leans past GS_PO_WIN_NZ1); returns 0 if its weight is 0 (nothing
 * written), else 1.  The normal is decoded as gs_hw_decode_normal, channel by channel from lut. */
static int decode_pixel(const gs_frame *fb, size_t p, const double *lut, int tapered, double hmax, double hscale,
                        gs_po_frame *pf, size_t q)
{
    const uint16_t *rgb = fb->rgb + 3 * p;
    double nv[3], nz, w = 1.0, len;
    nv[0] = lut[rgb[0]];
    nv[1] = lut[rgb[1]];
    nv[2] = lut[rgb[2]];
    len = sqrt(nv[0] * nv[0] + nv[1] * nv[1] + nv[2] * nv[2]);
    if (len == 0.0) {
        nv[0] = nv[1] = 0.0;
        nv[2] = 1.0;
    } else {
        nv[0] /= len;
        nv[1] /= len;
        nv[2] /= len;
    }
    if (tapered && nv[2] < GS_PO_WIN_NZ1) {
        w = window_weight(nv[2]);
        if (w == 0.0)
            return 0;
    }
    nz = nv[2] > 1e-12 ? nv[2] : 1e-12;
    pf->h_m[q] = hmax - (double)fb->z[p] * hscale;
    pf->sx[q] = clamp_slope(nv[0] / nz);
    pf->sy[q] = clamp_slope(nv[1] / nz);
    pf->w[q] = w;
    pf->pix[q] = p;
    return 1;
}

/* pf emptied for a frame of up to n pixels (its arrays grown to n if smaller); GS_ERR_NOMEM (pf
 * released) if they cannot be. */
static gs_status frame_reserve(gs_po_frame *pf, size_t n, double pixel_m, int window, gs_err *err)
{
    pf->n = 0;
    pf->pixel_m = pixel_m;
    pf->has_w = window;
    if (n > pf->cap) {
        double *a = realloc(pf->h_m, n * sizeof *a), *b = a ? realloc(pf->sx, n * sizeof *b) : NULL;
        double *c2 = NULL, *d = NULL;
        size_t *ix;
        if (a)
            pf->h_m = a;
        if (b)
            pf->sx = b;
        c2 = b ? realloc(pf->sy, n * sizeof *c2) : NULL;
        if (c2)
            pf->sy = c2;
        d = c2 ? realloc(pf->w, n * sizeof *d) : NULL;
        if (d)
            pf->w = d;
        if (!d || !(ix = realloc(pf->pix, n * sizeof *ix))) {
            gs_po_frame_release(pf);
            return gs_err_set(err, GS_ERR_NOMEM, "PO: out of memory for %zu pixels", n);
        }
        pf->pix = ix;
        pf->cap = n;
    }
    return GS_OK;
}

gs_status gs_po_frame_decode(gs_po_frame *pf, const gs_frame *fb, const gs_view *v, int window, gs_err *err)
{
    return gs_po_frame_decode_map_mt(pf, fb, v, window, NULL, 1, err);
}

/* ---- gs_po_frame_decode_mt: the same decode in bands of rows ---- */

typedef struct dec_band {
    const gs_frame *fb;
    const gs_view *v;
    gs_po_frame *pf;
    int j0, j1, window, phase;
    unsigned char *curved, *tmp, *pairs; /* width * height each (window) */
    const double *lut;
    const unsigned char *map; /* GS_PIX_* per pixel, or NULL */
    int64_t ilim;
    double hscale;
    size_t ncov, off, nout; /* covered pixels of the band, where its entries start, how many it wrote */
} dec_band;

/* The phases, each over the band's rows: 0 the covered count; 1 the smooth pairs (bit 0 the pair
 * (p, p + 1), bit 1 the pair (p, p + w)); 2 the curved map before the dilation;
 * 3 its horizontal and 4 its vertical dilation; 5 the decode into the band's slots from b->off on
 * (as gs_po_frame_decode). */
static void dec_count(dec_band *b)
{
    const gs_frame *fb = b->fb;
    uint32_t zc = gs_frame_zclear(fb);
    size_t p, p0 = (size_t)b->j0 * fb->width, p1 = (size_t)b->j1 * fb->width, n = 0;
    for (p = p0; p < p1; p++)
        n += fb->z[p] != zc && !(b->map && (b->map[p] & GS_PIX_FACET));
    b->ncov = n;
}

static void dec_pairs(dec_band *b)
{
    const gs_frame *fb = b->fb;
    const int w = fb->width, h = fb->height;
    const uint32_t zc = gs_frame_zclear(fb);
    const uint32_t *restrict z = fb->z;
    const uint16_t *restrict rgb = fb->rgb;
    unsigned char *restrict pairs = b->pairs;
    int i, j;
    for (j = b->j0; j < b->j1; j++) {
        size_t p0 = (size_t)j * w;
        int up = j + 1 < h;
        for (i = 0; i < w; i++) {
            size_t p = p0 + (size_t)i;
            int r = 0, u = 0;
            if (z[p] != zc) {
                r = i + 1 < w && z[p + 1] != zc && smooth_pair(rgb, p, p + 1, b->ilim);
                u = up && z[p + w] != zc && smooth_pair(rgb, p, p + w, b->ilim);
            }
            pairs[p] = (unsigned char)(r | u << 1);
        }
    }
}

static void dec_curved(dec_band *b)
{
    const int w = b->fb->width;
    const unsigned char *restrict pairs = b->pairs;
    unsigned char *restrict curved = b->curved;
    int i, j;
    for (j = b->j0; j < b->j1; j++) {
        const unsigned char *pr = pairs + (size_t)j * w, *pd = j > 0 ? pr - w : NULL;
        unsigned char *out = curved + (size_t)j * w;
        for (i = 0; i < w; i++)
            out[i] = (unsigned char)((pr[i] & 3) != 0 || (i > 0 && (pr[i - 1] & 1)) || (pd && (pd[i] & 2)));
    }
}

/* The map's values are 0 or 1, so the 5-wide dilation (the first non-zero of the window, as
 * before) is the OR of the window: branch-free in the interior of a row. */
static void dec_dilate_x(dec_band *b)
{
    const int w = b->fb->width;
    const unsigned char *restrict in = b->curved;
    unsigned char *restrict out = b->tmp;
    int i, j, d;
    for (j = b->j0; j < b->j1; j++) {
        const unsigned char *r = in + (size_t)j * w;
        unsigned char *o = out + (size_t)j * w;
        for (i = 0; i < w && i < 2; i++) {
            unsigned char c = 0;
            for (d = -2; d <= 2; d++)
                if (i + d >= 0 && i + d < w)
                    c |= r[i + d];
            o[i] = c;
        }
        for (; i < w - 2; i++)
            o[i] = r[i - 2] | r[i - 1] | r[i] | r[i + 1] | r[i + 2];
        for (; i < w; i++) {
            unsigned char c = 0;
            for (d = -2; d <= 2; d++)
                if (i + d >= 0 && i + d < w)
                    c |= r[i + d];
            o[i] = c;
        }
    }
}

static void dec_dilate_y(dec_band *b)
{
    const int w = b->fb->width, h = b->fb->height;
    const unsigned char *restrict in = b->tmp;
    unsigned char *restrict out = b->curved;
    int i, j, d;
    for (j = b->j0; j < b->j1; j++) {
        unsigned char *o = out + (size_t)j * w;
        const unsigned char *r[5];
        int nr = 0;
        for (d = -2; d <= 2; d++)
            if (j + d >= 0 && j + d < h)
                r[nr++] = in + (size_t)(j + d) * w;
        if (nr == 5) {
            for (i = 0; i < w; i++)
                o[i] = r[0][i] | r[1][i] | r[2][i] | r[3][i] | r[4][i];
        } else {
            for (i = 0; i < w; i++) {
                unsigned char c = 0;
                for (d = 0; d < nr; d++)
                    c |= r[d][i];
                o[i] = c;
            }
        }
    }
}

static void dec_decode(dec_band *b)
{
    const gs_frame *fb = b->fb;
    gs_po_frame *pf = b->pf;
    uint32_t zc = gs_frame_zclear(fb);
    size_t p, p0 = (size_t)b->j0 * fb->width, p1 = (size_t)b->j1 * fb->width, q = b->off;
    for (p = p0; p < p1; p++) {
        if (fb->z[p] == zc || (b->map && (b->map[p] & GS_PIX_FACET)))
            continue;
        q += decode_pixel(fb, p, b->lut, b->window && b->curved[p] && !(b->map && (b->map[p] & GS_PIX_FLAT)),
                          b->v->hmax_m, b->hscale, pf, q);
    }
    b->nout = q - b->off;
}

static void dec_rows(dec_band *b)
{
    static void (*const phase[])(dec_band *) = {dec_count, dec_pairs, dec_curved, dec_dilate_x, dec_dilate_y, dec_decode};
    phase[b->phase](b);
}

static void *dec_work(void *arg)
{
    dec_rows(arg);
    return NULL;
}

static void dec_phase(dec_band *b, int n, int phase)
{
    int k;
    for (k = 0; k < n; k++)
        b[k].phase = phase;
    gs_run_parallel(n, dec_work, b, sizeof *b);
}

gs_status gs_po_frame_decode_mt(gs_po_frame *pf, const gs_frame *fb, const gs_view *v, int window, int threads,
                                gs_err *err)
{
    return gs_po_frame_decode_map_mt(pf, fb, v, window, NULL, threads, err);
}

gs_status gs_po_frame_decode_map_mt(gs_po_frame *pf, const gs_frame *fb, const gs_view *v, int window,
                                    const unsigned char *map, int threads, gs_err *err)
{
    dec_band b[GS_MAX_THREADS];
    size_t npix = (size_t)fb->width * (size_t)fb->height, n = 0, dst;
    double lut[1 << 12], cmax = (double)((1u << fb->colour_bits) - 1);
    double half = 0.5 * cmax;
    unsigned char *maps = NULL;
    unsigned c;
    int nb = threads > GS_MAX_THREADS ? GS_MAX_THREADS : threads, k;
    if (nb > fb->height / 8)
        nb = fb->height / 8;
    if (nb < 1 || npix < 65536)
        nb = 1; /* one band: the same passes on this thread */
    memset(b, 0, sizeof b);
    for (c = 0; c < (1u << fb->colour_bits) && c < (1u << 12); c++)
        lut[c] = 2.0 * (double)c / cmax - 1.0;
    for (k = 0; k < nb; k++) {
        b[k].fb = fb;
        b[k].v = v;
        b[k].pf = pf;
        b[k].j0 = (int)((long)fb->height * k / nb);
        b[k].j1 = (int)((long)fb->height * (k + 1) / nb);
        b[k].window = window;
        b[k].lut = lut;
        b[k].map = map;
        b[k].ilim = (int64_t)floor((2 - 2 * GS_PO_SMOOTH_COS) * half * half);
        b[k].hscale = (v->hmax_m - v->hmin_m) / (double)gs_frame_zclear(fb);
    }
    dec_phase(b, nb, 0);
    for (k = 0; k < nb; k++) {
        b[k].off = n;
        n += b[k].ncov;
    }
    if (frame_reserve(pf, n, v->pixel_m, window, err))
        return GS_ERR_NOMEM;
    if (n == 0)
        return GS_OK;
    if (window) {
        if (!(maps = malloc(3 * npix)))
            return gs_err_set(err, GS_ERR_NOMEM, "PO: out of memory for %zu pixels", npix);
        for (k = 0; k < nb; k++) {
            b[k].curved = maps;
            b[k].tmp = maps + npix;
            b[k].pairs = maps + 2 * npix;
        }
        dec_phase(b, nb, 1);
        dec_phase(b, nb, 2);
        dec_phase(b, nb, 3);
        dec_phase(b, nb, 4);
    }
    dec_phase(b, nb, 5);
    /* the bands' entries one after another, in row order (as the one-thread decode) */
    for (k = 0, dst = 0; k < nb; k++) {
        if (dst != b[k].off && b[k].nout > 0) {
            memmove(pf->h_m + dst, pf->h_m + b[k].off, b[k].nout * sizeof *pf->h_m);
            memmove(pf->sx + dst, pf->sx + b[k].off, b[k].nout * sizeof *pf->sx);
            memmove(pf->sy + dst, pf->sy + b[k].off, b[k].nout * sizeof *pf->sy);
            memmove(pf->w + dst, pf->w + b[k].off, b[k].nout * sizeof *pf->w);
            memmove(pf->pix + dst, pf->pix + b[k].off, b[k].nout * sizeof *pf->pix);
        }
        dst += b[k].nout;
    }
    pf->n = dst;
    free(maps);
    return GS_OK;
}

/* sin(u)/u from the sine s of u: 1 - u^2/6 for |u| < 1e-4 */
static inline double sinc_of(double u, double s) { return fabs(u) < 1e-4 ? 1.0 - u * u / 6.0 : s / u; }

void gs_po_block(const gs_po_frame *pf, gs_quad quad, double k, size_t i0, size_t n, double *t, double *u)
{
    double ph[GS_PO_BLOCK], a[GS_PO_BLOCK], b[GS_PO_BLOCK], sa[GS_PO_BLOCK], sb[GS_PO_BLOCK];
    double kd = k * pf->pixel_m;
    size_t j;
    if (n == 0 || n > GS_PO_BLOCK)
        return;
    for (j = 0; j < n; j++) {
        ph[j] = 2.0 * k * pf->h_m[i0 + j];
        a[j] = kd * pf->sx[i0 + j];
        b[j] = kd * pf->sy[i0 + j];
    }
    gs_sincos_n(ph, n, u, t); /* u = sin, t = cos, weighted below */
    if (quad == GS_QUAD_SINC) {
        gs_sincos_n(a, n, sa, NULL);
        gs_sincos_n(b, n, sb, NULL);
    }
    for (j = 0; j < n; j++) {
        double w = quad == GS_QUAD_SINC ? sinc_of(a[j], sa[j]) * sinc_of(b[j], sb[j]) : 1.0;
        if (pf->has_w)
            w *= pf->w[i0 + j];
        t[j] *= w;
        u[j] *= w;
    }
}

void gs_po_integral(const gs_po_frame *pf, gs_quad quad, const double *freq_hz, size_t nfreq,
                    double complex *I_out)
{
    size_t f, p, j;
    double d2 = pf->pixel_m * pf->pixel_m, t[GS_PO_BLOCK], u[GS_PO_BLOCK];
    for (f = 0; f < nfreq; f++) {
        double k = 2.0 * GS_PI * freq_hz[f] / GS_C0;
        double re = 0, im = 0;
        for (p = 0; p < pf->n; p += GS_PO_BLOCK) {
            size_t n = pf->n - p < GS_PO_BLOCK ? pf->n - p : GS_PO_BLOCK;
            gs_po_block(pf, quad, k, p, n, t, u);
            for (j = 0; j < n; j++) {
                re += t[j];
                im += u[j];
            }
        }
        I_out[f] = d2 * (re + I * im);
    }
}

typedef struct direct_part {
    const gs_po_frame *pf;
    gs_quad quad;
    const double *freq_hz;
    size_t nfreq;
    double complex *I_out;
} direct_part;

static void *direct_work(void *arg)
{
    direct_part *d = arg;
    gs_po_integral(d->pf, d->quad, d->freq_hz, d->nfreq, d->I_out);
    return NULL;
}

void gs_po_integral_mt(const gs_po_frame *pf, gs_quad quad, const double *freq_hz, size_t nfreq,
                       double complex *I_out, int threads)
{
    direct_part part[GS_MAX_THREADS];
    int nthr = threads < 1 ? 1 : threads > GS_MAX_THREADS ? GS_MAX_THREADS : threads, t;
    size_t f0 = 0;
    if ((size_t)nthr > nfreq)
        nthr = nfreq > 0 ? (int)nfreq : 1;
    /* contiguous shares of the frequencies */
    for (t = 0; t < nthr; t++) {
        size_t nf = nfreq / (size_t)nthr + ((size_t)t < nfreq % (size_t)nthr);
        part[t] = (direct_part){pf, quad, freq_hz + f0, nf, I_out + f0};
        f0 += nf;
    }
    gs_run_parallel(nthr, direct_work, part, sizeof *part);
}

double complex gs_po_pixel_term(const gs_po_frame *pf, gs_quad quad, double freq_hz, size_t i)
{
    double k = 2.0 * GS_PI * freq_hz / GS_C0, t, u;
    gs_po_block(pf, quad, k, i, 1, &t, &u); /* the sum's term, bit for bit */
    return pf->pixel_m * pf->pixel_m * (t + I * u);
}

void gs_po_smatrix_pec(double complex Ipo, double freq_hz, gs_smatrix *S)
{
    double lambda = GS_C0 / freq_hz;
    double complex co = -I * (2.0 * sqrt(GS_PI) / lambda) * Ipo;
    S->s[GS_POL_VV] = co;
    S->s[GS_POL_HH] = co;
    S->s[GS_POL_HV] = 0;
    S->s[GS_POL_VH] = 0;
}

double gs_dbsm(double sigma_m2)
{
    if (sigma_m2 <= 0)
        return -INFINITY;
    return 10.0 * log10(sigma_m2);
}
