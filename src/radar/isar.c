/*
 * Range profiles and ISAR images (include/grecosim/radar.h).
 */
#include "grecosim/radar.h"

#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#ifdef GS_HAVE_FFTW
#include <complex.h> /* first: fftw_complex is then double complex */
#include <fftw3.h>
#include <pthread.h>
/* FFTW's planner is not thread-safe */
static pthread_mutex_t plan_lock = PTHREAD_MUTEX_INITIALIZER;
#endif

int gs_radar_available(void)
{
#ifdef GS_HAVE_FFTW
    return 1;
#else
    return 0;
#endif
}

/* ---- windows ---- */

gs_status gs_window_parse(const char *text, const char *what, gs_window *w, gs_err *err)
{
    char buf[128], *tok, *save = NULL;
    w->kind = GS_WIN_RECT;
    w->nbar = 4;
    w->sll_db = 35;
    if (!text || strcmp(text, "rect") == 0 || strcmp(text, "none") == 0)
        return GS_OK;
    if (strcmp(text, "hann") == 0) {
        w->kind = GS_WIN_HANN;
        return GS_OK;
    }
    if (strcmp(text, "hamming") == 0) {
        w->kind = GS_WIN_HAMMING;
        return GS_OK;
    }
    if (strncmp(text, "taylor", 6) != 0 || (text[6] && text[6] != ':'))
        return gs_err_set(err, GS_ERR_ARG, "%s: '%s' must be rect, hann, hamming or taylor[:nbar=N,sll=DB]", what, text);
    w->kind = GS_WIN_TAYLOR;
    if (!text[6])
        return GS_OK;
    if (strlen(text + 7) >= sizeof buf)
        return gs_err_set(err, GS_ERR_ARG, "%s: '%s' is too long", what, text);
    strcpy(buf, text + 7);
    for (tok = strtok_r(buf, ",", &save); tok; tok = strtok_r(NULL, ",", &save)) {
        double v;
        char *eq = strchr(tok, '=');
        if (!eq || gs_parse_double(eq + 1, &v))
            return gs_err_set(err, GS_ERR_ARG, "%s: '%s': expected nbar=N or sll=DB", what, tok);
        *eq = 0;
        if (strcmp(tok, "nbar") == 0) {
            if (v != floor(v) || v < 2 || v > 20)
                return gs_err_set(err, GS_ERR_ARG, "%s: nbar=%g must be a whole number from 2 to 20", what, v);
            w->nbar = (int)v;
        } else if (strcmp(tok, "sll") == 0) {
            v = fabs(v);
            if (v < 13.3 || v > 120)
                return gs_err_set(err, GS_ERR_ARG, "%s: sll=%g dB must be from 13.3 to 120 dB below the peak", what, v);
            w->sll_db = v;
        } else {
            return gs_err_set(err, GS_ERR_ARG, "%s: unknown taylor key '%s' (nbar, sll)", what, tok);
        }
    }
    return GS_OK;
}

void gs_window_name(const gs_window *w, char *buf, size_t n)
{
    switch (w->kind) {
    case GS_WIN_HANN: snprintf(buf, n, "hann"); break;
    case GS_WIN_HAMMING: snprintf(buf, n, "hamming"); break;
    case GS_WIN_TAYLOR: snprintf(buf, n, "taylor:nbar=%d,sll=%g", w->nbar, w->sll_db); break;
    default: snprintf(buf, n, "rect"); break;
    }
}

/* Taylor's window (Carrara, Goodman and Majewski, Spotlight SAR, 1995, appendix D): with
 * A = acosh(10^(sll/20)) / pi and sigma^2 = nbar^2 / (A^2 + (nbar - 1/2)^2),
 * w(x) = 1 + 2 sum_{m=1}^{nbar-1} F_m cos(2 pi m x), x in [-1/2, 1/2], where
 * F_m = (-1)^(m+1)/2 prod_{i=1}^{nbar-1} (1 - m^2 / (sigma^2 (A^2 + (i - 1/2)^2)))
 *       / prod_{i != m} (1 - m^2 / i^2). */
static void taylor(int nbar, double sll_db, size_t n, double *out)
{
    double A = acosh(pow(10.0, sll_db / 20.0)) / GS_PI, s2 = nbar * nbar / (A * A + (nbar - 0.5) * (nbar - 0.5));
    double F[21];
    int m, i;
    size_t k;
    for (m = 1; m < nbar; m++) {
        double num = 1, den = 1;
        for (i = 1; i < nbar; i++) {
            num *= 1.0 - (double)m * m / (s2 * (A * A + (i - 0.5) * (i - 0.5)));
            if (i != m)
                den *= 1.0 - (double)m * m / ((double)i * i);
        }
        F[m] = ((m % 2) ? 0.5 : -0.5) * num / den;
    }
    for (k = 0; k < n; k++) {
        double x = ((double)k + 0.5) / (double)n - 0.5, v = 1;
        for (m = 1; m < nbar; m++)
            v += 2 * F[m] * cos(2 * GS_PI * m * x);
        out[k] = v;
    }
}

void gs_window_fill(const gs_window *w, size_t n, double *out)
{
    size_t k;
    if (w->kind == GS_WIN_TAYLOR) {
        taylor(w->nbar, w->sll_db, n, out);
        return;
    }
    for (k = 0; k < n; k++) {
        double c = n > 1 ? cos(2 * GS_PI * (double)k / (double)(n - 1)) : 1;
        out[k] = w->kind == GS_WIN_HANN ? 0.5 - 0.5 * c : w->kind == GS_WIN_HAMMING ? 0.54 - 0.46 * c : 1.0;
    }
    /* Hann's end samples are 0: take the n-point window as the inner n of n + 2 */
    if (w->kind == GS_WIN_HANN)
        for (k = 0; k < n; k++)
            out[k] = 0.5 - 0.5 * cos(2 * GS_PI * (double)(k + 1) / (double)(n + 1));
}

/* ---- images ---- */

void gs_radar_image_init(gs_radar_image *im) { memset(im, 0, sizeof *im); }

void gs_radar_image_release(gs_radar_image *im)
{
    free(im->value);
    gs_radar_image_init(im);
}

/* The data's checks. */
static gs_status data_check(const gs_radar_data *d, size_t min_phi, int pad, gs_err *err)
{
    size_t i;
    if (!gs_radar_available())
        return gs_err_set(err, GS_ERR_ARG, "range profiles and ISAR images need FFTW: this build has none "
                                           "(install libfftw3-dev and rebuild)");
    if (d->nf < 2)
        return gs_err_set(err, GS_ERR_ARG, "--freq: a range profile needs at least 2 frequencies (START:STOP:STEP)");
    if (d->nphi < min_phi)
        return gs_err_set(err, GS_ERR_ARG, "--phi: an ISAR image needs at least %zu angles (START:STOP:STEP)", min_phi);
    if (pad < 1 || pad > 16)
        return gs_err_set(err, GS_ERR_ARG, "--pad: %d must be from 1 to 16", pad);
    if ((d->nf * (size_t)pad) * (d->nphi * (size_t)pad) > ((size_t)1 << 26))
        return gs_err_set(err, GS_ERR_ARG, "image: %zu x %zu samples padded %d times is more than 2^26 cells", d->nf,
                          d->nphi, pad);
    for (i = 0; i < d->nf; i++)
        if (!(d->freq_hz[i] > 0) || (i && !(d->freq_hz[i] > d->freq_hz[i - 1])))
            return gs_err_set(err, GS_ERR_ARG, "--freq: the frequencies must be positive and increasing");
    if (d->nphi > 1 && !(d->phi_deg[d->nphi - 1] - d->phi_deg[0] < 180))
        return gs_err_set(err, GS_ERR_ARG, "--phi: the angle span must be increasing and under 180 degrees");
    if (!(sin(d->theta_deg * GS_PI / 180) > 1e-3))
        return gs_err_set(err, GS_ERR_ARG, "--theta: %g deg: the image plane needs theta away from the poles",
                          d->theta_deg);
    return GS_OK;
}

/* The sample at (i, j) referred to the centre. */
static double complex centred(const gs_radar_data *d, size_t i, size_t j)
{
    double t = d->theta_deg * GS_PI / 180, p = d->phi_deg[j] * GS_PI / 180, k = 2 * GS_PI * d->freq_hz[i] / GS_C0;
    double h = sin(t) * cos(p) * d->centre.x + sin(t) * sin(p) * d->centre.y + cos(t) * d->centre.z;
    return d->S[j * d->nf + i] * cexp(-I * 2.0 * k * h);
}

#ifdef GS_HAVE_FFTW
/* fftshift of an n-point transform index: output cell c of n holds coordinate (c - n/2). */
static size_t shifted(size_t c, size_t n) { return (c + n - n / 2) % n; }
#endif

gs_status gs_isar_form(const gs_radar_data *d, const gs_window *w, int pad, gs_radar_image *im, gs_err *err)
{
    gs_status st;
    gs_radar_image_release(im);
    if ((st = data_check(d, 2, pad, err)))
        return st;
#ifndef GS_HAVE_FFTW
    return GS_ERR_ARG;
#else
    {
        size_t nf = d->nf, np = d->nphi, M = nf * (size_t)pad, N = np * (size_t)pad, i, j;
        double st_ = sin(d->theta_deg * GS_PI / 180), phc = 0.5 * (d->phi_deg[0] + d->phi_deg[np - 1]);
        double half = 0.5 * (d->phi_deg[np - 1] - d->phi_deg[0]) * GS_PI / 180;
        double k0 = 2 * GS_PI * d->freq_hz[0] / GS_C0, k1 = 2 * GS_PI * d->freq_hz[nf - 1] / GS_C0, kc = 0.5 * (k0 + k1);
        double kx0 = 2 * k0 * st_, kx1 = 2 * k1 * st_, ky1 = 2 * kc * st_ * sin(half), dkx, dky;
        double df = (d->freq_hz[nf - 1] - d->freq_hz[0]) / (double)(nf - 1);
        double dph = (d->phi_deg[np - 1] - d->phi_deg[0]) / (double)(np - 1);
        double *wf = malloc(nf * sizeof *wf), *wp = malloc(np * sizeof *wp);
        fftw_complex *buf = fftw_malloc(M * N * sizeof *buf);
        fftw_plan plan;
        if (!wf || !wp || !buf || !(im->value = malloc(M * N * sizeof *im->value))) {
            free(wf);
            free(wp);
            fftw_free(buf);
            return gs_err_set(err, GS_ERR_NOMEM, "ISAR image: out of memory");
        }
        gs_window_fill(w, nf, wf);
        gs_window_fill(w, np, wp);
        memset(buf, 0, M * N * sizeof *buf);
        dkx = (kx1 - kx0) / (double)(nf - 1);
        dky = 2 * ky1 / (double)(np - 1);
        /* polar to rectangular: bilinear in (f, phi), clamped to the edge samples */
        for (j = 0; j < np; j++)
            for (i = 0; i < nf; i++) {
                double kx = kx0 + (double)i * dkx, ky = -ky1 + (double)j * dky;
                double k = sqrt(kx * kx + ky * ky) / (2 * st_), ph = phc + atan2(ky, kx) * 180 / GS_PI;
                double fi = (k * GS_C0 / (2 * GS_PI) - d->freq_hz[0]) / df, pj = (ph - d->phi_deg[0]) / dph;
                size_t i0, j0;
                double a, b;
                double complex v;
                fi = fmin(fmax(fi, 0), (double)(nf - 1));
                pj = fmin(fmax(pj, 0), (double)(np - 1));
                i0 = (size_t)fi < nf - 1 ? (size_t)fi : nf - 2;
                j0 = (size_t)pj < np - 1 ? (size_t)pj : np - 2;
                a = fi - (double)i0;
                b = pj - (double)j0;
                v = (1 - a) * (1 - b) * centred(d, i0, j0) + a * (1 - b) * centred(d, i0 + 1, j0) +
                    (1 - a) * b * centred(d, i0, j0 + 1) + a * b * centred(d, i0 + 1, j0 + 1);
                v *= wf[i] * wp[j];
                /* buf is N rows (cross) of M (down) */
                buf[j * M + i] = v; /* fftw_complex is double complex after <complex.h> */
            }
        pthread_mutex_lock(&plan_lock);
        plan = fftw_plan_dft_2d((int)N, (int)M, buf, buf, FFTW_FORWARD, FFTW_ESTIMATE);
        pthread_mutex_unlock(&plan_lock);
        fftw_execute(plan);
        pthread_mutex_lock(&plan_lock);
        fftw_destroy_plan(plan);
        pthread_mutex_unlock(&plan_lock);
        /* I(u, v) = sum G e^{-j (i dkx u + j dky v)}: cell (m, n) at u = m 2 pi / (M dkx); down = -u */
        im->nx = (int)M;
        im->ny = (int)N;
        im->dx = 2 * GS_PI / ((double)M * dkx);
        im->dy = 2 * GS_PI / ((double)N * dky);
        im->x0 = -(double)(M - M / 2 - 1) * im->dx; /* down = -u: cell x holds u = -(x0 + x dx) */
        im->y0 = -(double)(N / 2) * im->dy;
        im->res_x_m = GS_C0 / (2 * (double)nf * df * st_);
        im->res_y_m = 2 * GS_PI / kc / (2 * (double)np * dph * GS_PI / 180 * st_);
        for (j = 0; j < N; j++) {
            size_t sj = shifted(j, N);
            for (i = 0; i < M; i++) {
                /* down-range cell i holds u = -(x0 + i dx) = (M - M/2 - 1 - i) dx: FFT index of that u */
                long u = (long)(M - M / 2 - 1) - (long)i;
                size_t si = (size_t)((u % (long)M + (long)M) % (long)M);
                im->value[j * M + i] = cabs(buf[sj * M + si]);
            }
        }
        free(wf);
        free(wp);
        fftw_free(buf);
        return GS_OK;
    }
#endif
}

gs_status gs_hrrp_form(const gs_radar_data *d, const gs_window *w, int pad, gs_radar_image *im, gs_err *err)
{
    gs_status st;
    gs_radar_image_release(im);
    if ((st = data_check(d, 1, pad, err)))
        return st;
#ifndef GS_HAVE_FFTW
    return GS_ERR_ARG;
#else
    {
        size_t nf = d->nf, np = d->nphi, M = nf * (size_t)pad, i, j;
        double st_ = sin(d->theta_deg * GS_PI / 180), df = (d->freq_hz[nf - 1] - d->freq_hz[0]) / (double)(nf - 1);
        double dkx = 2 * (2 * GS_PI * df / GS_C0) * st_;
        double *wf = malloc(nf * sizeof *wf);
        fftw_complex *buf = fftw_malloc(M * sizeof *buf);
        fftw_plan plan;
        if (!wf || !buf || !(im->value = malloc(M * np * sizeof *im->value))) {
            free(wf);
            fftw_free(buf);
            return gs_err_set(err, GS_ERR_NOMEM, "range profile: out of memory");
        }
        gs_window_fill(w, nf, wf);
        pthread_mutex_lock(&plan_lock);
        plan = fftw_plan_dft_1d((int)M, buf, buf, FFTW_FORWARD, FFTW_ESTIMATE);
        pthread_mutex_unlock(&plan_lock);
        im->nx = (int)M;
        im->ny = (int)np;
        im->dx = 2 * GS_PI / ((double)M * dkx);
        im->x0 = -(double)(M - M / 2 - 1) * im->dx;
        im->y0 = d->phi_deg[0];
        im->dy = np > 1 ? (d->phi_deg[np - 1] - d->phi_deg[0]) / (double)(np - 1) : 0;
        im->res_x_m = GS_C0 / (2 * (double)nf * df * st_);
        im->res_y_m = 0;
        for (j = 0; j < np; j++) {
            memset(buf, 0, M * sizeof *buf);
            for (i = 0; i < nf; i++) {
                double complex v = centred(d, i, j) * wf[i];
                buf[i] = v;
            }
            fftw_execute(plan);
            for (i = 0; i < M; i++) {
                long u = (long)(M - M / 2 - 1) - (long)i;
                size_t si = (size_t)((u % (long)M + (long)M) % (long)M);
                im->value[j * M + i] = cabs(buf[si]);
            }
        }
        pthread_mutex_lock(&plan_lock);
        fftw_destroy_plan(plan);
        pthread_mutex_unlock(&plan_lock);
        free(wf);
        fftw_free(buf);
        return GS_OK;
    }
#endif
}
