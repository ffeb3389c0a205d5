/*
 * Edge diffraction by equivalent edge currents on the model's edges, with visibility from the
 * z-buffer.  The fringe coefficients and their sources are in include/grecosim/mec.h.
 *
 * Per aspect: every boundary or crease edge of the mesh gets its wedge (the two faces' in-face
 * directions across the edge; a boundary edge is a half-plane), the sector holding the radar
 * direction, and its three per-unit-length coefficients (VV, HH, HV), which are the same all
 * along a straight edge.  The edge is sampled at min(lambda/4, one pixel); each sample is tested
 * against the z-buffer; runs of visible samples become straight pieces whose integral along the
 * edge, with the phase linear in the length, is a sinc at each frequency.
 */
#include "grecosim/mec.h"

#include <math.h>
#include <stdlib.h>
#include <string.h>

/* Within this of a face's specular direction (|cos| of the angle from the face) the poles of
 * the coefficient are cancelled by averaging the two sides at MEC_POLE_STEP. */
#define MEC_POLE_NEAR 1e-4
#define MEC_POLE_STEP 3e-4
/* Exterior angles within this of pi (in units of pi) are a flat continuation: no edge. */
#define MEC_FLAT_N 1e-6
/* Visibility tolerance: this many z steps plus this fraction of a pixel, plus the steepest
 * adjacent face's slope (capped at MEC_MAX_SLOPE) times the distance to the pixel centre. */
#define MEC_TOL_STEPS 4.0
#define MEC_TOL_PIXEL 0.02
#define MEC_MAX_SLOPE 50.0
/* An edge is cut into at most this many samples. */
#define MEC_MAX_SAMPLES 1000000

static void fringe_raw(double n, double phi, int lit0, int litn, double *c_s, double *c_h)
{
    double s = sin(GS_PI / n) / n, cpn = cos(GS_PI / n);
    double a = 1.0 / (cpn - 1.0), b = 1.0 / (cpn - cos(2.0 * phi / n));
    double p = 0.0, rpi = 1.0 / sqrt(GS_PI);
    if (lit0)
        p += tan(phi);
    if (litn)
        p += tan(n * GS_PI - phi);
    p *= 0.5 * rpi;
    *c_s = rpi * s * (a - b) - p;
    *c_h = -rpi * s * (a + b) - p;
}

void gs_mec_fringe(double n, double phi, int lit0, int litn, double *c_s, double *c_h)
{
    if (fabs(n - 1.0) < MEC_FLAT_N) {
        *c_s = *c_h = 0.0;
        return;
    }
    if ((lit0 && fabs(cos(phi)) < MEC_POLE_NEAR) || (litn && fabs(cos(n * GS_PI - phi)) < MEC_POLE_NEAR)) {
        double s1, h1, s2, h2;
        fringe_raw(n, phi - MEC_POLE_STEP, lit0, litn, &s1, &h1);
        fringe_raw(n, phi + MEC_POLE_STEP, lit0, litn, &s2, &h2);
        *c_s = 0.5 * (s1 + s2);
        *c_h = 0.5 * (h1 + h2);
        return;
    }
    fringe_raw(n, phi, lit0, litn, c_s, c_h);
}

/* Angle of x about t from u1 (toward u2 = t x u1), in [0, 2 pi). */
static double angle_about(gs_vec3 x, gs_vec3 u1, gs_vec3 u2)
{
    double a = atan2(gs_v3_dot(x, u2), gs_v3_dot(x, u1));
    return a < 0 ? a + 2.0 * GS_PI : a;
}

int gs_mec_edge_coeffs(gs_vec3 t, gs_vec3 d0, const gs_vec3 *d1, double theta_rad, double phi_rad, double w[3])
{
    gs_vec3 r = gs_radar_dir(theta_rad, phi_rad), V = gs_theta_hat(theta_rad, phi_rad), H = gs_phi_hat(theta_rad, phi_rad);
    gs_vec3 rt, u2;
    double tv = gs_v3_dot(t, V), th = gs_v3_dot(t, H), sb2 = tv * tv + th * th, n, phi, thr, cs, ch;
    int lit0, litn;

    w[0] = w[1] = w[2] = 0.0;
    if (!(sqrt(sb2) >= GS_MEC_MIN_SINB))
        return 0;
    rt = gs_v3_sub(r, gs_v3_scale(t, gs_v3_dot(r, t)));
    u2 = gs_v3_cross(t, d0);
    thr = angle_about(rt, d0, u2);
    if (!d1) {
        n = 2.0;
        phi = thr;
    } else {
        double thb = angle_about(*d1, d0, u2);
        if (thr <= thb) {
            n = thb / GS_PI;
            phi = thr;
        } else {
            n = (2.0 * GS_PI - thb) / GS_PI;
            phi = thr - thb;
        }
    }
    if (n < 1.0 - MEC_FLAT_N)
        return 0; /* re-entrant sector: see mec.h */
    if (n > 2.0)
        n = 2.0;
    if (phi > n * GS_PI)
        phi = n * GS_PI;
    lit0 = phi < GS_PI;
    litn = n * GS_PI - phi < GS_PI;
    gs_mec_fringe(n, phi, lit0, litn, &cs, &ch);
    w[0] = (tv * tv * cs + th * th * ch) / sb2;
    w[1] = (th * th * cs + tv * tv * ch) / sb2;
    w[2] = tv * th * (cs - ch) / sb2;
    return 1;
}

void gs_mec_init(gs_mec *mec) { memset(mec, 0, sizeof *mec); }

void gs_mec_release(gs_mec *mec)
{
    free(mec->h_m);
    free(mec->dh_m);
    free(mec->w);
    gs_mec_init(mec);
}

gs_status gs_mec_push(gs_mec *mec, double h_m, double dh_m, const double w[3], double len_m, gs_err *err)
{
    if (mec->n == mec->cap) {
        size_t nc = mec->cap ? 2 * mec->cap : 256;
        double *h = realloc(mec->h_m, nc * sizeof *h), *dh, *ww;
        if (h)
            mec->h_m = h;
        dh = h ? realloc(mec->dh_m, nc * sizeof *dh) : NULL;
        if (dh)
            mec->dh_m = dh;
        ww = dh ? realloc(mec->w, 3 * nc * sizeof *ww) : NULL;
        if (!ww)
            return gs_err_set(err, GS_ERR_NOMEM, "edge currents: out of memory");
        mec->w = ww;
        mec->cap = nc;
    }
    mec->h_m[mec->n] = h_m;
    mec->dh_m[mec->n] = dh_m;
    mec->w[3 * mec->n] = w[0] * len_m;
    mec->w[3 * mec->n + 1] = w[1] * len_m;
    mec->w[3 * mec->n + 2] = w[2] * len_m;
    mec->n++;
    return GS_OK;
}

/* 1 if the edge point x is seen: some pixel of the 3 x 3 block around it is empty, outside the
 * window, or no nearer than x by more than the tolerance (z steps, a fraction of a pixel, and
 * the adjacent faces' slope over the distance to that pixel's centre). */
static int sample_visible(const gs_view *v, const gs_frame *fb, gs_vec3 x, double slope, double tolz)
{
    double D = v->pixel_m, sx = gs_v3_dot(x, v->ex), sy = gs_v3_dot(x, v->ey), h = gs_v3_dot(x, v->ez);
    long i0 = gs_view_pixel_floor((sx - v->x0_m) / D), j0 = gs_view_pixel_floor((sy - v->y0_m) / D), i, j;
    for (j = j0 - 1; j <= j0 + 1; j++)
        for (i = i0 - 1; i <= i0 + 1; i++) {
            size_t p;
            double cx, cy;
            if (i < 0 || j < 0 || i >= fb->width || j >= fb->height)
                return 1;
            p = (size_t)j * (size_t)fb->width + (size_t)i;
            if (!gs_frame_covered(fb, p))
                return 1;
            gs_view_pixel_xy(v, (int)i, (int)j, &cx, &cy);
            if (gs_view_height(v, fb, fb->z[p]) <= h + tolz + slope * hypot(cx - sx, cy - sy))
                return 1;
        }
    return 0;
}

/* Unit vector normal to t from a toward the face's centroid (into the face); 0 if degenerate. */
static int into_face(const gs_mesh *m, int32_t f, gs_vec3 a, gs_vec3 t, gs_vec3 *d)
{
    const uint32_t *tri = m->tri[f];
    gs_vec3 c = gs_v3_scale(gs_v3_add(gs_v3_add(m->pos[tri[0]], m->pos[tri[1]]), m->pos[tri[2]]), 1.0 / 3.0);
    gs_vec3 q = gs_v3_sub(c, a);
    q = gs_v3_sub(q, gs_v3_scale(t, gs_v3_dot(q, t)));
    if (!(gs_v3_norm(q) > 0))
        return 0;
    *d = gs_v3_unit(q);
    return 1;
}

static double face_slope(const gs_mesh *m, int32_t f, const gs_view *v)
{
    gs_vec3 n = gs_mesh_face_normal(m, (size_t)f);
    double nx = gs_v3_dot(n, v->ex), ny = gs_v3_dot(n, v->ey), nz = fabs(gs_v3_dot(n, v->ez));
    double g = hypot(nx, ny);
    return g >= MEC_MAX_SLOPE * nz ? MEC_MAX_SLOPE : g / nz;
}

gs_status gs_mec_extract(gs_mec *mec, const gs_mesh *m, const gs_view *v, const gs_frame *fb, double freq_max_hz,
                         gs_err *err)
{
    double D = v->pixel_m, step, tolz;
    size_t e;
    gs_status st;

    mec->n = 0;
    mec->samples = mec->hidden = mec->skipped = mec->dropped_mat = 0;
    if (!(freq_max_hz > 0))
        return gs_err_set(err, GS_ERR_ARG, "edge currents: frequency %g Hz is not positive", freq_max_hz);
    step = GS_MEC_SAMPLE_LAMBDA * GS_C0 / freq_max_hz;
    if (D < step)
        step = D;
    tolz = MEC_TOL_STEPS * (v->hmax_m - v->hmin_m) / (double)gs_frame_zclear(fb) + MEC_TOL_PIXEL * D;
    for (e = 0; e < m->nedges; e++) {
        const gs_edge *ed = &m->edges[e];
        gs_vec3 a = m->pos[ed->v[0]], b = m->pos[ed->v[1]], t, d0, d1;
        double L = gs_v3_norm(gs_v3_sub(b, a)), w[3], slope;
        int has1 = ed->face[1] >= 0, ok;
        long ns, i, run = -1;
        if (!(L > 0) || ed->face[0] < 0)
            continue;
        if (mec->mats && m->mat &&
            (!gs_material_is_pec(&mec->mats[m->mat[ed->face[0]]]) ||
             (has1 && !gs_material_is_pec(&mec->mats[m->mat[ed->face[1]]])))) {
            mec->dropped_mat++; /* a PEC wedge's currents do not hold on a coated or resistive face */
            continue;
        }
        t = gs_v3_scale(gs_v3_sub(b, a), 1.0 / L);
        if (!into_face(m, ed->face[0], a, t, &d0) || (has1 && !into_face(m, ed->face[1], a, t, &d1))) {
            mec->skipped++;
            continue;
        }
        ok = gs_mec_edge_coeffs(t, d0, has1 ? &d1 : NULL, v->theta_rad, v->phi_rad, w);
        if (!ok) {
            mec->skipped++;
            continue;
        }
        if (w[0] == 0 && w[1] == 0 && w[2] == 0)
            continue;
        slope = face_slope(m, ed->face[0], v);
        if (has1) {
            double s1 = face_slope(m, ed->face[1], v);
            if (s1 > slope)
                slope = s1;
        }
        { /* in double first: a huge edge's count does not fit a long */
            double nsd = ceil(L / step);
            ns = nsd >= 1 ? (nsd < MEC_MAX_SAMPLES ? (long)nsd : MEC_MAX_SAMPLES) : 1;
        }
        for (i = 0; i < ns; i++) {
            gs_vec3 x = gs_v3_add(a, gs_v3_scale(t, L * (i + 0.5) / ns));
            int vis = sample_visible(v, fb, x, slope, tolz);
            mec->samples++;
            if (!vis)
                mec->hidden++;
            if (vis && run < 0)
                run = i;
            if (run >= 0 && (!vis || i == ns - 1)) {
                long end = vis ? i + 1 : i;
                gs_vec3 p0 = gs_v3_add(a, gs_v3_scale(t, L * run / ns)), p1 = gs_v3_add(a, gs_v3_scale(t, L * end / ns));
                double h0 = gs_v3_dot(p0, v->ez), h1 = gs_v3_dot(p1, v->ez);
                if ((st = gs_mec_push(mec, 0.5 * (h0 + h1), h1 - h0, w, L * (double)(end - run) / ns, err)))
                    return st;
                run = -1;
            }
        }
    }
    return GS_OK;
}

void gs_mec_integral(const gs_mec *mec, const double *freq_hz, size_t nfreq, double complex *acc)
{
    size_t f, i;
    for (f = 0; f < nfreq; f++) {
        double k = 2.0 * GS_PI * freq_hz[f] / GS_C0;
        double vr = 0, vi = 0, hr = 0, hi = 0, xr = 0, xi = 0;
        for (i = 0; i < mec->n; i++) {
            double u = k * mec->dh_m[i], q = fabs(u) < 1e-4 ? 1.0 - u * u / 6.0 : sin(u) / u;
            double ph = 2.0 * k * mec->h_m[i], c = q * cos(ph), s = q * sin(ph);
            const double *w = mec->w + 3 * i;
            vr += w[0] * c;
            vi += w[0] * s;
            hr += w[1] * c;
            hi += w[1] * s;
            xr += w[2] * c;
            xi += w[2] * s;
        }
        acc[3 * f] += vr + I * vi;
        acc[3 * f + 1] += hr + I * hi;
        acc[3 * f + 2] += xr + I * xi;
    }
}

/* ---- shared with src/greco/mec2.c (double diffraction): one point's visibility ---- */
int gs_mec_point_visible(const gs_mesh *m, int32_t face, const gs_view *v, const gs_frame *fb, gs_vec3 x)
{
    double tolz = MEC_TOL_STEPS * (v->hmax_m - v->hmin_m) / (double)gs_frame_zclear(fb) + MEC_TOL_PIXEL * v->pixel_m;
    return sample_visible(v, fb, x, face_slope(m, face, v), tolz);
}
