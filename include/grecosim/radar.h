/*
 * Radar products formed from many results (src/radar/): range profiles and ISAR images from the
 * complex scattering amplitude over frequency and angle (REFERENCES section 9; docs/isar.md).
 *
 * Geometry.  The data are S(f_i, phi_j) at one theta (degrees), the radar direction
 * r = (sin t cos p, sin t sin p, cos t), phase e^{+j 2 k r . x} (docs/conventions.md).  The image
 * lies in the ground plane (xy) about the centre c: with phi_c the middle of the angle span, the
 * down-range axis is -(cos phi_c, sin phi_c, 0) (positive away from the radar) and the
 * cross-range axis is phi-hat at phi_c, (-sin phi_c, cos phi_c, 0).  A point scatterer at x
 * images at down = -[(x - c) . (cos phi_c, sin phi_c, 0) + (z - c_z) cot(theta)], cross =
 * (x - c) . (-sin phi_c, cos phi_c, 0) (for small angle spans); at theta 90 deg the cot term is
 * 0 and the ground plane is the slant plane.
 *
 * Image formation (gs_isar_form).  The samples are referred to c (times e^{-j 2 k r . c}), then
 * reformatted from the polar grid (k, phi) onto a rectangular grid of spatial frequency
 * K = 2 k sin(theta) (cos(phi - phi_c), sin(phi - phi_c)): nf x nphi points spanning
 * Kx in [2 k_0 sin t, 2 k_1 sin t] and Ky in [-2 k_c sin t sin(D), 2 k_c sin t sin(D)] (D half the
 * angle span, k_c at the centre frequency); each rectangular point takes the bilinear
 * interpolation in (f, phi) of the four polar samples around it (k = |K| / (2 sin t),
 * phi = phi_c + atan2(Ky, Kx)), clamped to the edge samples where it falls outside the polar
 * annulus sector (the corners, a fraction of order D^2 of the grid).  Then the separable
 * window, zero padding by `pad` in each direction, and the 2-D transform
 * I(u, v) = sum S w e^{-j (Kx u + Ky v)} through FFTW.  The image is |I|, its cells
 * 2 pi / (pad nf dKx) down range by 2 pi / (pad nphi dKy) cross range.
 *
 * Resolution (unwindowed): c / (2 B sin t) down range, B = nf df the sampled bandwidth, and
 * lambda_c / (2 dtheta sin t) cross range, dtheta = nphi dphi the sampled span (radians); a
 * window widens both by its 3-dB width in bins over the rectangular window's 0.886.
 */
#ifndef GRECOSIM_RADAR_H
#define GRECOSIM_RADAR_H

#include <complex.h>

#include "grecosim/common.h"

/* ---- windows ---- */
typedef enum gs_window_kind { GS_WIN_RECT = 0, GS_WIN_HANN, GS_WIN_HAMMING, GS_WIN_TAYLOR } gs_window_kind;
typedef struct gs_window {
    gs_window_kind kind;
    int nbar;                  /* Taylor: nearly constant sidelobes next to the main lobe (default 4) */
    double sll_db;             /* Taylor: designed peak sidelobe level, dB below the peak, > 0 (default 35) */
} gs_window;
/* "rect", "hann", "hamming" or "taylor[:nbar=N,sll=DB]" (sll as a level below the peak: 35 or
 * -35); what names the flag in messages.  GS_ERR_ARG with a one-line message. */
gs_status gs_window_parse(const char *text, const char *what, gs_window *w, gs_err *err);
/* n samples of the window (symmetric, peak 1 for hann/hamming/rect; Taylor's mean 1). */
void gs_window_fill(const gs_window *w, size_t n, double *out);
/* The window's name as parsed ("taylor:nbar=4,sll=35"). */
void gs_window_name(const gs_window *w, char *buf, size_t n);

/* 1 if this build has FFTW (range profiles and ISAR images need it). */
int gs_radar_available(void);

/* The data: S[j * nf + i] at freq_hz[i] (uniform, increasing) and phi_deg[j] (uniform,
 * increasing), theta_deg fixed; m, the one polarisation imaged. */
typedef struct gs_radar_data {
    size_t nf, nphi;
    const double *freq_hz;
    const double *phi_deg;
    double theta_deg;
    const double complex *S;
    gs_vec3 centre;            /* the image's centre, m (phase reference) */
} gs_radar_data;

/* An image of |I| on a grid: value[iy * nx + ix] at x = x0 + ix dx, y = y0 + iy dy. */
typedef struct gs_radar_image {
    int nx, ny;
    double x0, dx, y0, dy;     /* axis origin and step, units of the axis (m or deg) */
    double res_x_m, res_y_m;   /* nominal unwindowed resolutions along x and y, m (0: not an axis in m) */
    double *value;             /* nx * ny magnitudes (linear, not dB), malloc'd; gs_radar_image_release */
} gs_radar_image;
void gs_radar_image_init(gs_radar_image *im);
void gs_radar_image_release(gs_radar_image *im);

/*
 * PURPOSE  The ISAR image of d: x = down range, y = cross range, metres (see above).
 * INPUT    d (nf >= 2, nphi >= 2), w, pad (1..16: zero padding in each direction).
 * OUTPUT   im.  GS_ERR_ARG (too few samples, non-uniform or non-positive frequencies, an angle
 *          span of 180 deg or more, no FFTW in this build), GS_ERR_NOMEM.
 */
gs_status gs_isar_form(const gs_radar_data *d, const gs_window *w, int pad, gs_radar_image *im, gs_err *err);

/*
 * PURPOSE  Range profiles against angle: for each phi_j the 1-D transform over frequency,
 *          x = down range (m, as gs_isar_form), y = phi (degrees, the data's), referred to the
 *          centre, windowed, zero-padded by pad.
 * OUTPUT   im (res_y_m = 0).  The errors of gs_isar_form (nphi >= 1).
 */
gs_status gs_hrrp_form(const gs_radar_data *d, const gs_window *w, int pad, gs_radar_image *im, gs_err *err);

#endif
