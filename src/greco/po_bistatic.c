/*
 * Bistatic physical optics over two frames (include/grecosim/bistatic.h).
 */
#include "grecosim/bistatic.h"

#include <math.h>
#include <stdlib.h>
#include <string.h>

void gs_bi_frame_init(gs_bi_frame *bf) { memset(bf, 0, sizeof *bf); }

void gs_bi_frame_release(gs_bi_frame *bf)
{
    free(bf->g_m);
    free(bf->ux);
    free(bf->uy);
    free(bf->amp);
    gs_bi_frame_init(bf);
}

void gs_bi_rx_direction(int ref, double theta_t_deg, double phi_t_deg, double d_theta_deg, double d_phi_deg,
                        double *theta_r_deg, double *phi_r_deg)
{
    double th, ph;
    if (ref == GS_RX_ABSOLUTE) {
        *theta_r_deg = d_theta_deg;
        *phi_r_deg = d_phi_deg;
        return;
    }
    th = (ref == GS_RX_SPECULAR ? theta_t_deg : 180.0 - theta_t_deg) + d_theta_deg;
    ph = phi_t_deg + 180.0 + d_phi_deg;
    th = fmod(th, 360.0);
    if (th < 0)
        th += 360.0;
    if (th > 180.0) { /* over the pole */
        th = 360.0 - th;
        ph += 180.0;
    }
    ph = fmod(ph, 360.0);
    if (ph < 0)
        ph += 360.0;
    *theta_r_deg = th;
    *phi_r_deg = ph;
}

static gs_status bi_reserve(gs_bi_frame *bf, size_t n, gs_err *err)
{
    if (n > bf->cap) {
        double *g = realloc(bf->g_m, n * sizeof *g), *ux, *uy, *amp;
        if (g)
            bf->g_m = g;
        ux = realloc(bf->ux, n * sizeof *ux);
        if (ux)
            bf->ux = ux;
        uy = realloc(bf->uy, n * sizeof *uy);
        if (uy)
            bf->uy = uy;
        amp = realloc(bf->amp, 4 * n * sizeof *amp);
        if (amp)
            bf->amp = amp;
        if (!g || !ux || !uy || !amp) {
            gs_bi_frame_release(bf);
            return gs_err_set(err, GS_ERR_NOMEM, "bistatic PO: out of memory for %zu pixels", n);
        }
        bf->cap = n;
    }
    return GS_OK;
}

/* Height toward its antenna of pixel (i, j) of a frame; -inf when uncovered or outside the frame
 * (nothing there hides anything). */
static double other_height(const gs_frame *fb, const gs_view *v, uint32_t zc, int i, int j)
{
    uint32_t z;
    if (i < 0 || j < 0 || i >= fb->width || j >= fb->height)
        return -INFINITY;
    z = fb->z[(size_t)j * (size_t)fb->width + (size_t)i];
    if (z == zc)
        return -INFINITY;
    return gs_view_height(v, fb, z);
}

/* One frame a (view va, frame fba) against the other b: what its terms share. */
typedef struct bi_side {
    int of_tx;                 /* a is the transmitter's frame */
    const gs_frame *fba, *fbb;
    const gs_view *va, *vb;
    uint32_t zb;               /* b's clear code */
    double ox, oy, oz;         /* the other direction in a's screen axes */
    double tx_, ty_, tz_;      /* t in a's screen axes */
    double eqa[2][3];          /* e_q (V_t, H_t) in a's screen axes */
    double ep_t[2], epq[2][2]; /* e_p . t, e_p . e_q */
    double tol;                /* the depth tolerance, m */
} bi_side;

static void side_init(bi_side *sd, int of_tx, const gs_frame *fba, const gs_view *va, const gs_frame *fbb,
                      const gs_view *vb, const gs_view *vt, const gs_view *vr)
{
    gs_vec3 t = vt->ez, ep[2], eq[2];
    int a, b;
    /* the receiver's basis and the transmitter's (docs/conventions.md, Bistatic) */
    ep[0] = gs_theta_hat(vr->theta_rad, vr->phi_rad);
    ep[1] = gs_phi_hat(vr->theta_rad, vr->phi_rad);
    eq[0] = gs_theta_hat(vt->theta_rad, vt->phi_rad);
    eq[1] = gs_phi_hat(vt->theta_rad, vt->phi_rad);
    sd->of_tx = of_tx;
    sd->fba = fba;
    sd->fbb = fbb;
    sd->va = va;
    sd->vb = vb;
    sd->zb = gs_frame_zclear(fbb);
    sd->ox = gs_v3_dot(vb->ez, va->ex);
    sd->oy = gs_v3_dot(vb->ez, va->ey);
    sd->oz = gs_v3_dot(vb->ez, va->ez);
    sd->tx_ = gs_v3_dot(t, va->ex);
    sd->ty_ = gs_v3_dot(t, va->ey);
    sd->tz_ = gs_v3_dot(t, va->ez);
    for (a = 0; a < 2; a++) {
        sd->ep_t[a] = gs_v3_dot(ep[a], t);
        for (b = 0; b < 2; b++)
            sd->epq[a][b] = gs_v3_dot(ep[a], eq[b]);
        sd->eqa[a][0] = gs_v3_dot(eq[a], va->ex);
        sd->eqa[a][1] = gs_v3_dot(eq[a], va->ey);
        sd->eqa[a][2] = gs_v3_dot(eq[a], va->ez);
    }
    /* the depth tolerance: GS_BI_DEPTH_TOL steps of the coarser frame's depth code */
    sd->tol = GS_BI_DEPTH_TOL * fmax((va->hmax_m - va->hmin_m) / (double)gs_frame_zclear(fba),
                                     (vb->hmax_m - vb->hmin_m) / (double)sd->zb);
}

/* The share of frame a at a point with slopes (sx, sy) in a's axes (n.o over n_z into *no): n . (a's
 * direction) / n_z is 1, so (n.d)^2 / ((n.t)^2 + (n.r)^2) = 1 / (1 + no^2).  A receiver pixel
 * facing away from the transmitter is unlit, or a sheet lit from its other side, which the
 * transmitter's frame holds (its share there is 1). */
static double side_share(const bi_side *sd, double sx, double sy, double *no)
{
    *no = sx * sd->ox + sy * sd->oy + sd->oz;
    return *no > 0 ? 1.0 / (1.0 + *no * *no) : sd->of_tx ? 1.0 : 0.0;
}

/* 1 if the point at screen (x, y) and height h of frame a, facing the other antenna by no, is not
 * hidden in frame b (include/grecosim/bistatic.h, "Matching the two frames"). */
static int side_seen(const bi_side *sd, double x, double y, double h, double no)
{
    const gs_view *va = sd->va, *vb = sd->vb;
    gs_vec3 X = gs_v3_add(gs_v3_add(gs_v3_scale(va->ex, x), gs_v3_scale(va->ey, y)), gs_v3_scale(va->ez, h));
    /* into the other frame: the four pixel centres around the projection */
    double fu = (gs_v3_dot(X, vb->ex) - vb->x0_m) / vb->pixel_m - 0.5, fv = (gs_v3_dot(X, vb->ey) - vb->y0_m) / vb->pixel_m - 0.5;
    double hp = gs_v3_dot(X, vb->ez), hmin = INFINITY, hmax = -INFINITY;
    int iu = (int)floor(fu), iv = (int)floor(fv), di, dj, outline = 0;
    for (dj = 0; dj <= 1; dj++)
        for (di = 0; di <= 1; di++) {
            double hh = other_height(sd->fbb, vb, sd->zb, iu + di, iv + dj);
            if (hh > -INFINITY) {
                hmin = fmin(hmin, hh);
                hmax = fmax(hmax, hh);
            } else {
                outline = 1;
            }
        }
    if (hmin < INFINITY && !(outline && no > 0)) {
        double spread = hmax - hmin;
        double lim = no > 0 ? sd->tol + GS_BI_PIXEL_TOL * vb->pixel_m + spread : sd->tol + GS_BI_SNAP_TOL * spread;
        return hp >= hmin - lim;
    }
    /* facing away and outside the other frame's outline: the far side of a body */
    return no > 0;
}

/* The four amplitudes [(e_p . e_q)(n . t) - (e_p . t)(n . e_q)] / n_z at slopes (sx, sy), times w. */
static void side_amp(const bi_side *sd, double sx, double sy, double w, double amp[GS_NPOL])
{
    double nt = sx * sd->tx_ + sy * sd->ty_ + sd->tz_, c[2];
    int b;
    /* (n . e_q) / n_z and (n . t) / n_z with n / n_z = (s_x, s_y, 1) in this frame's axes */
    for (b = 0; b < 2; b++)
        c[b] = sx * sd->eqa[b][0] + sy * sd->eqa[b][1] + sd->eqa[b][2];
    amp[GS_POL_VV] = w * (sd->epq[0][0] * nt - sd->ep_t[0] * c[0]);
    amp[GS_POL_HH] = w * (sd->epq[1][1] * nt - sd->ep_t[1] * c[1]);
    amp[GS_POL_HV] = w * (sd->epq[1][0] * nt - sd->ep_t[1] * c[0]); /* receive H, transmit V */
    amp[GS_POL_VH] = w * (sd->epq[0][1] * nt - sd->ep_t[0] * c[1]);
}

/* One frame's part: the covered pixels of frame a (pa decoded) that the other frame does not
 * hide, each weighted by its share, appended to bf from slot n; returns the new count.  The
 * amplitudes go to bf->amp with stride cap. */
static size_t bi_part(gs_bi_frame *bf, size_t n, const bi_side *sd, const gs_po_frame *pa)
{
    double D = pa->pixel_m;
    size_t i;
    int p;
    for (i = 0; i < pa->n; i++) {
        size_t q = pa->pix[i];
        int pi = (int)(q % (size_t)sd->va->width), pj = (int)(q / (size_t)sd->va->width);
        double sx = pa->sx[i], sy = pa->sy[i], x, y, h = pa->h_m[i], no, w = side_share(sd, sx, sy, &no), amp[GS_NPOL];
        if (w <= 0)
            continue;
        gs_view_pixel_xy(sd->va, pi, pj, &x, &y);
        if (!side_seen(sd, x, y, h, no))
            continue;
        bf->g_m[n] = (1.0 + sd->oz) * h + sd->ox * x + sd->oy * y;
        bf->ux[n] = D * (sd->ox - (1.0 + sd->oz) * sx);
        bf->uy[n] = D * (sd->oy - (1.0 + sd->oz) * sy);
        side_amp(sd, sx, sy, w * D * D, amp);
        for (p = 0; p < GS_NPOL; p++)
            bf->amp[(size_t)p * bf->cap + n] = amp[p];
        n++;
    }
    return n;
}

gs_status gs_bi_frame_build(gs_bi_frame *bf, const gs_po_frame *pt, const gs_frame *fbt, const gs_view *vt,
                            const gs_po_frame *pr, const gs_frame *fbr, const gs_view *vr, gs_err *err)
{
    bi_side st_, sr;
    size_t n;
    int a;
    gs_status st;

    bf->n = 0;
    if ((st = bi_reserve(bf, pt->n + pr->n ? pt->n + pr->n : 1, err)))
        return st;
    side_init(&st_, 1, fbt, vt, fbr, vr, vt, vr);
    side_init(&sr, 0, fbr, vr, fbt, vt, vt, vr);
    n = bi_part(bf, 0, &st_, pt);
    n = bi_part(bf, n, &sr, pr);
    /* compact the amplitudes to stride n */
    for (a = 1; a < GS_NPOL; a++)
        memmove(bf->amp + (size_t)a * n, bf->amp + (size_t)a * bf->cap, n * sizeof *bf->amp);
    bf->n = n;
    return GS_OK;
}

void gs_bi_edges_add(const gs_edgefix *ef, int of_tx, const gs_frame *fba, const gs_view *va, const gs_frame *fbb,
                     const gs_view *vb, const gs_view *vt, const gs_view *vr, const double *freq_hz,
                     const unsigned char *on, size_t nfreq, double complex *I_acc)
{
    bi_side sd;
    size_t i, f;
    int p;
    side_init(&sd, of_tx, fba, va, fbb, vb, vt, vr);
    for (i = 0; i < ef->n; i++) {
        /* the polygon lies in its face's plane h = h0 + gx dx + gy dy: slopes n_x/n_z = -gx */
        double sx = -ef->gx[i], sy = -ef->gy[i], no, w = side_share(&sd, sx, sy, &no), amp[GS_NPOL];
        double ax, ay, g0;
        if (w <= 0 || !side_seen(&sd, ef->cx[i], ef->cy[i], ef->h0[i], no))
            continue;
        side_amp(&sd, sx, sy, w, amp);
        g0 = (1.0 + sd.oz) * ef->h0[i] + sd.ox * ef->cx[i] + sd.oy * ef->cy[i];
        ax = (1.0 + sd.oz) * ef->gx[i] + sd.ox;
        ay = (1.0 + sd.oz) * ef->gy[i] + sd.oy;
        for (f = 0; f < nfreq; f++) {
            double k = 2.0 * GS_PI * freq_hz[f] / GS_C0;
            double complex v;
            if (on && !on[f])
                continue;
            v = cexp(I * k * g0) * gs_edgefix_poly(ef, i, k * ax, k * ay);
            for (p = 0; p < GS_NPOL; p++)
                I_acc[4 * f + (size_t)p] += amp[p] * v;
        }
    }
}

static double sinc(double u) { return fabs(u) < 1e-8 ? 1.0 : sin(u) / u; }

/* The sums at one frequency. */
static void bi_sum1(const gs_bi_frame *bf, gs_quad quad, double f, double complex out[GS_NPOL])
{
    double k = 2.0 * GS_PI * f / GS_C0, hk = 0.5 * k;
    double re[GS_NPOL] = {0}, im[GS_NPOL] = {0};
    size_t i, n = bf->n;
    int p;
    for (i = 0; i < n; i++) {
        double ph = k * bf->g_m[i], q = 1.0, c = cos(ph), s = sin(ph);
        if (quad == GS_QUAD_SINC)
            q = sinc(hk * bf->ux[i]) * sinc(hk * bf->uy[i]);
        c *= q;
        s *= q;
        for (p = 0; p < GS_NPOL; p++) {
            double a = bf->amp[(size_t)p * n + i];
            re[p] += a * c;
            im[p] += a * s;
        }
    }
    for (p = 0; p < GS_NPOL; p++)
        out[p] = re[p] + im[p] * I;
}

typedef struct bi_job {
    const gs_bi_frame *bf;
    gs_quad quad;
    const double *freq_hz;
    size_t f0, f1;
    double complex *out;
} bi_job;

static void *bi_work(void *arg)
{
    bi_job *j = arg;
    size_t f;
    for (f = j->f0; f < j->f1; f++)
        bi_sum1(j->bf, j->quad, j->freq_hz[f], j->out + 4 * f);
    return NULL;
}

void gs_bi_integral(const gs_bi_frame *bf, gs_quad quad, const double *freq_hz, size_t nfreq, double complex *I_out,
                    int threads)
{
    bi_job jobs[GS_PAR_MAX];
    int nt = threads < 1 ? 1 : threads > GS_PAR_MAX ? GS_PAR_MAX : threads, k;
    if ((size_t)nt > nfreq)
        nt = nfreq ? (int)nfreq : 1;
    for (k = 0; k < nt; k++) {
        jobs[k].bf = bf;
        jobs[k].quad = quad;
        jobs[k].freq_hz = freq_hz;
        jobs[k].f0 = nfreq * (size_t)k / (size_t)nt;
        jobs[k].f1 = nfreq * (size_t)(k + 1) / (size_t)nt;
        jobs[k].out = I_out;
    }
    gs_run_parallel(nt, bi_work, jobs, sizeof jobs[0]);
}
