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

/* One frame's part: the covered pixels of frame a (pa decoded from fba, view va) that the other
 * frame b (fbb, vb) does not hide, each weighted by its share (of_tx: a is the transmitter's
 * frame), appended to bf from slot n; returns the new count.  The amplitudes go to bf->amp with
 * stride cap. */
static size_t bi_part(gs_bi_frame *bf, size_t n, int of_tx, const gs_po_frame *pa, const gs_frame *fba,
                      const gs_view *va, const gs_frame *fbb, const gs_view *vb, const gs_vec3 ep[2], const gs_vec3 eq[2],
                      gs_vec3 t)
{
    double ox = gs_v3_dot(vb->ez, va->ex), oy = gs_v3_dot(vb->ez, va->ey), oz = gs_v3_dot(vb->ez, va->ez);
    double tx_ = gs_v3_dot(t, va->ex), ty_ = gs_v3_dot(t, va->ey), tz_ = gs_v3_dot(t, va->ez);
    double eqa[2][3], ep_t[2], epq[2][2], D = pa->pixel_m, tol;
    uint32_t zb = gs_frame_zclear(fbb);
    size_t i;
    int a, b;
    for (a = 0; a < 2; a++) {
        ep_t[a] = gs_v3_dot(ep[a], t);
        for (b = 0; b < 2; b++)
            epq[a][b] = gs_v3_dot(ep[a], eq[b]);
        eqa[a][0] = gs_v3_dot(eq[a], va->ex);
        eqa[a][1] = gs_v3_dot(eq[a], va->ey);
        eqa[a][2] = gs_v3_dot(eq[a], va->ez);
    }
    /* the depth tolerance: GS_BI_DEPTH_TOL steps of the coarser frame's depth code */
    tol = GS_BI_DEPTH_TOL * fmax((va->hmax_m - va->hmin_m) / (double)gs_frame_zclear(fba),
                                 (vb->hmax_m - vb->hmin_m) / (double)zb);
    for (i = 0; i < pa->n; i++) {
        size_t p = pa->pix[i];
        int pi = (int)(p % (size_t)va->width), pj = (int)(p / (size_t)va->width);
        double sx = pa->sx[i], sy = pa->sy[i], x, y, h = pa->h_m[i], fu, fv, hp, hmin = INFINITY, hmax = -INFINITY;
        double no = sx * ox + sy * oy + oz, nt = sx * tx_ + sy * ty_ + tz_, w, c[2];
        gs_vec3 X;
        int iu, iv, di, dj, outline = 0;
        /* n . (this frame's direction) / n_z is 1: the share (n.d)^2 / ((n.t)^2 + (n.r)^2) =
         * 1 / (1 + no^2).  A
         * receiver pixel facing away from the transmitter is unlit, or a sheet lit from its other
         * side, which the transmitter's frame holds (its share there is 1) */
        w = no > 0 ? 1.0 / (1.0 + no * no) : of_tx ? 1.0 : 0.0;
        if (w <= 0)
            continue;
        gs_view_pixel_xy(va, pi, pj, &x, &y);
        X = gs_v3_add(gs_v3_add(gs_v3_scale(va->ex, x), gs_v3_scale(va->ey, y)), gs_v3_scale(va->ez, h));
        /* into the other frame: the four pixel centres around the projection */
        fu = (gs_v3_dot(X, vb->ex) - vb->x0_m) / vb->pixel_m - 0.5;
        fv = (gs_v3_dot(X, vb->ey) - vb->y0_m) / vb->pixel_m - 0.5;
        hp = gs_v3_dot(X, vb->ez);
        iu = (int)floor(fu);
        iv = (int)floor(fv);
        for (dj = 0; dj <= 1; dj++)
            for (di = 0; di <= 1; di++) {
                double hh = other_height(fbb, vb, zb, iu + di, iv + dj);
                if (hh > -INFINITY) {
                    hmin = fmin(hmin, hh);
                    hmax = fmax(hmax, hh);
                } else {
                    outline = 1;
                }
            }
        /* hidden from the other antenna: behind the lowest surrounding height by more than the
         * tolerance (include/grecosim/bistatic.h) */
        if (hmin < INFINITY && !(outline && no > 0)) {
            double spread = hmax - hmin;
            double lim = no > 0 ? tol + GS_BI_PIXEL_TOL * vb->pixel_m + spread : tol + GS_BI_SNAP_TOL * spread;
            if (hp < hmin - lim)
                continue;
        } else if (no <= 0) {
            continue; /* facing away and outside the other frame's outline: the far side of a body */
        }
        bf->g_m[n] = (1.0 + oz) * h + ox * x + oy * y;
        bf->ux[n] = D * (ox - (1.0 + oz) * sx);
        bf->uy[n] = D * (oy - (1.0 + oz) * sy);
        /* (n . e_q) / n_z and (n . t) / n_z with n / n_z = (s_x, s_y, 1) in this frame's axes */
        for (b = 0; b < 2; b++)
            c[b] = sx * eqa[b][0] + sy * eqa[b][1] + eqa[b][2];
        w *= D * D;
        bf->amp[GS_POL_VV * bf->cap + n] = w * (epq[0][0] * nt - ep_t[0] * c[0]);
        bf->amp[GS_POL_HH * bf->cap + n] = w * (epq[1][1] * nt - ep_t[1] * c[1]);
        bf->amp[GS_POL_HV * bf->cap + n] = w * (epq[1][0] * nt - ep_t[1] * c[0]); /* receive H, transmit V */
        bf->amp[GS_POL_VH * bf->cap + n] = w * (epq[0][1] * nt - ep_t[0] * c[1]);
        n++;
    }
    return n;
}

gs_status gs_bi_frame_build(gs_bi_frame *bf, const gs_po_frame *pt, const gs_frame *fbt, const gs_view *vt,
                            const gs_po_frame *pr, const gs_frame *fbr, const gs_view *vr, gs_err *err)
{
    gs_vec3 t = vt->ez, ep[2], eq[2];
    size_t n;
    int a;
    gs_status st;

    bf->n = 0;
    if ((st = bi_reserve(bf, pt->n + pr->n ? pt->n + pr->n : 1, err)))
        return st;
    /* the receiver's basis and the transmitter's (docs/conventions.md, Bistatic) */
    ep[0] = gs_theta_hat(vr->theta_rad, vr->phi_rad);
    ep[1] = gs_phi_hat(vr->theta_rad, vr->phi_rad);
    eq[0] = gs_theta_hat(vt->theta_rad, vt->phi_rad);
    eq[1] = gs_phi_hat(vt->theta_rad, vt->phi_rad);
    n = bi_part(bf, 0, 1, pt, fbt, vt, fbr, vr, ep, eq, t);
    n = bi_part(bf, n, 0, pr, fbr, vr, fbt, vt, ep, eq, t);
    /* compact the amplitudes to stride n */
    for (a = 1; a < GS_NPOL; a++)
        memmove(bf->amp + (size_t)a * n, bf->amp + (size_t)a * bf->cap, n * sizeof *bf->amp);
    bf->n = n;
    return GS_OK;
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
