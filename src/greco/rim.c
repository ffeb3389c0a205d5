/*
 * The silhouette (shadow-boundary) term of the PO integral, taken from the model's contour
 * generator with visibility from the z-buffer.  See greco.h for the formula and why.
 */
#include "grecosim/greco.h"

#include <math.h>
#include <stdlib.h>

/* Smallest normal-section curvature (1/m) kept: a flatter fold (a cusp of the contour) has no
 * square-root profile and no term of this form. */
#define GS_RIM_MIN_CURV 1e-9
/* The visibility probe sits this many pixels outside the silhouette, in the image. */
#define GS_RIM_PROBE_PX 1.5

void gs_rim_init(gs_rim *rim)
{
    rim->n = 0;
    rim->hidden = 0;
    rim->h_m = rim->dh_m = rim->w = NULL;
    rim->face = NULL;
    rim->ox = rim->oy = rim->kap = NULL;
}

void gs_rim_release(gs_rim *rim)
{
    free(rim->h_m);
    free(rim->dh_m);
    free(rim->w);
    free(rim->face);
    free(rim->ox);
    free(rim->oy);
    free(rim->kap);
    gs_rim_init(rim);
}

/* Gradient within the triangle plane of the linear function with values g[] at p[]. */
static gs_vec3 facet_gradient(const gs_vec3 p[3], const double g[3])
{
    gs_vec3 e1 = gs_v3_sub(p[1], p[0]), e2 = gs_v3_sub(p[2], p[0]);
    double a = gs_v3_dot(e1, e1), b = gs_v3_dot(e1, e2), c = gs_v3_dot(e2, e2), det = a * c - b * b;
    double d1 = g[1] - g[0], d2 = g[2] - g[0], al, be;
    if (!(fabs(det) > 0))
        return gs_v3(0, 0, 0);
    al = (c * d1 - b * d2) / det;
    be = (a * d2 - b * d1) / det;
    return gs_v3_add(gs_v3_scale(e1, al), gs_v3_scale(e2, be));
}

/* 1 if the silhouette point x (height h) is hidden by something nearer in the z-buffer. */
static int occluded(const gs_view *v, const gs_frame *fb, gs_vec3 x, double h, double out_x, double out_y)
{
    double sx = gs_v3_dot(x, v->ex) + GS_RIM_PROBE_PX * v->pixel_m * out_x;
    double sy = gs_v3_dot(x, v->ey) + GS_RIM_PROBE_PX * v->pixel_m * out_y;
    long i = (long)floor((sx - v->x0_m) / v->pixel_m), j = (long)floor((sy - v->y0_m) / v->pixel_m);
    size_t p;
    double tol;
    if (i < 0 || j < 0 || i >= fb->width || j >= fb->height)
        return 0;
    p = (size_t)j * fb->width + (size_t)i;
    if (!gs_frame_covered(fb, p))
        return 0;
    /* a nearer surface than the silhouette, by more than two pixels' worth of depth plus a few
     * z steps, hides it */
    tol = 2 * v->pixel_m + 4 * (v->hmax_m - v->hmin_m) / (double)gs_frame_zclear(fb);
    return gs_view_height(v, fb, fb->z[p]) > h + tol;
}

gs_status gs_rim_extract(gs_rim *rim, const gs_mesh *m, const gs_view *v, const gs_frame *fb, gs_err *err)
{
    size_t f, cap = 0;
    gs_rim_release(rim);
    if (!m->nrm)
        return GS_OK;
    for (f = 0; f < m->nfaces; f++) {
        gs_vec3 p[3], pts[2], grad, rf, mid, d;
        double g[3], kap, rfn, out_x, out_y, on;
        int k, npt = 0;
        for (k = 0; k < 3; k++) {
            p[k] = m->pos[m->tri[f][k]];
            g[k] = gs_v3_dot(m->nrm[m->tri[f][k]], v->ez);
        }
        /* g >= 0 counts as lit, so a contour through a vertex is crossed once */
        if ((g[0] >= 0) == (g[1] >= 0) && (g[1] >= 0) == (g[2] >= 0))
            continue;
        for (k = 0; k < 3; k++) {
            int a = k, b = (k + 1) % 3;
            if ((g[a] >= 0) != (g[b] >= 0)) {
                double t = g[a] / (g[a] - g[b]);
                pts[npt++] = gs_v3_add(p[a], gs_v3_scale(gs_v3_sub(p[b], p[a]), t));
            }
        }
        if (npt != 2)
            continue;
        grad = facet_gradient(p, g);
        /* curvature of the normal section along r: dg per unit length along r within the facet */
        {
            gs_vec3 nf = gs_v3_unit(gs_v3_cross(gs_v3_sub(p[1], p[0]), gs_v3_sub(p[2], p[0])));
            rf = gs_v3_sub(v->ez, gs_v3_scale(nf, gs_v3_dot(v->ez, nf)));
            rfn = gs_v3_norm(rf);
        }
        if (!(rfn > 0))
            continue;
        kap = gs_v3_dot(grad, rf) / rfn;
        if (!(kap > GS_RIM_MIN_CURV))
            continue;
        mid = gs_v3_scale(gs_v3_add(pts[0], pts[1]), 0.5);
        d = gs_v3_sub(pts[1], pts[0]);
        /* outward in the image: the surface normal there lies in the image plane */
        {
            gs_vec3 na = gs_v3_add(gs_v3_add(m->nrm[m->tri[f][0]], m->nrm[m->tri[f][1]]), m->nrm[m->tri[f][2]]);
            out_x = gs_v3_dot(na, v->ex);
            out_y = gs_v3_dot(na, v->ey);
        }
        on = hypot(out_x, out_y);
        if (on > 0)
            out_x /= on, out_y /= on;
        if (occluded(v, fb, mid, gs_v3_dot(mid, v->ez), out_x, out_y)) {
            rim->hidden++;
            continue;
        }
        if (rim->n == cap) {
            size_t nc = cap ? 2 * cap : 1024;
            double *h = realloc(rim->h_m, nc * sizeof *h), *dh, *w;
            if (h)
                rim->h_m = h;
            dh = h ? realloc(rim->dh_m, nc * sizeof *dh) : NULL;
            if (dh)
                rim->dh_m = dh;
            w = dh ? realloc(rim->w, nc * sizeof *w) : NULL;
            if (!w) {
                gs_rim_release(rim);
                return gs_err_set(err, GS_ERR_NOMEM, "silhouette: out of memory");
            }
            rim->w = w;
            {
                /* materials: the segment's face, in-plane normal and curvature */
                int32_t *fc = realloc(rim->face, nc * sizeof *fc);
                double *ox, *oy, *kp;
                if (fc)
                    rim->face = fc;
                ox = fc ? realloc(rim->ox, nc * sizeof *ox) : NULL;
                if (ox)
                    rim->ox = ox;
                oy = ox ? realloc(rim->oy, nc * sizeof *oy) : NULL;
                if (oy)
                    rim->oy = oy;
                kp = oy ? realloc(rim->kap, nc * sizeof *kp) : NULL;
                if (!kp) {
                    gs_rim_release(rim);
                    return gs_err_set(err, GS_ERR_NOMEM, "silhouette: out of memory");
                }
                rim->kap = kp;
            }
            cap = nc;
        }
        rim->h_m[rim->n] = gs_v3_dot(mid, v->ez);
        rim->dh_m[rim->n] = gs_v3_dot(d, v->ez);
        rim->w[rim->n] = hypot(gs_v3_dot(d, v->ex), gs_v3_dot(d, v->ey)) * kap;
        rim->face[rim->n] = (int32_t)f;
        rim->ox[rim->n] = out_x;
        rim->oy[rim->n] = out_y;
        rim->kap[rim->n] = kap;
        rim->n++;
    }
    return GS_OK;
}

void gs_rim_integral(const gs_rim *rim, const double *freq_hz, size_t nfreq, double complex *I_acc)
{
    size_t f, s;
    for (f = 0; f < nfreq; f++) {
        double k = 2.0 * GS_PI * freq_hz[f] / GS_C0, re = 0, im = 0;
        for (s = 0; s < rim->n; s++) {
            /* the phase is linear along the segment: its mean over the segment is a sinc */
            double u = k * rim->dh_m[s], q = fabs(u) < 1e-4 ? 1.0 - u * u / 6.0 : sin(u) / u;
            double ph = 2.0 * k * rim->h_m[s];
            re += rim->w[s] * q * cos(ph);
            im += rim->w[s] * q * sin(ph);
        }
        I_acc[f] -= (re + I * im) / (4.0 * k * k);
    }
}

double complex gs_rim_term(const gs_rim *rim, double freq_hz, size_t s)
{
    double k = 2.0 * GS_PI * freq_hz / GS_C0;
    double u = k * rim->dh_m[s], q = fabs(u) < 1e-4 ? 1.0 - u * u / 6.0 : sin(u) / u;
    double ph = 2.0 * k * rim->h_m[s];
    return -(rim->w[s] * q * cos(ph) + I * (rim->w[s] * q * sin(ph))) / (4.0 * k * k);
}
