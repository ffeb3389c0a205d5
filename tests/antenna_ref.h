/*
 * Independent references for the antenna tests and benchmark (REFERENCES section 8), written
 * without src/antenna: the PO surface integral of a reflector z = z(x, y) over its aperture disc by
 * Gauss-Legendre quadrature in the radius and the periodic trapezoid rule in the angle, with the
 * test's own feed models (a balanced cos^n feed and a short dipole) and the GO aperture integral
 * of a focus-fed paraboloid with a shadow mask.
 *
 * Frames: antenna z is the axis, the reflector faces +z; the feed at F aimed at A; its x axis is
 * the antenna x projected normal to the aim.  Time e^{+jwt}, feed field e(s) e^{-jk r}/r with
 * 1 W radiated, PO J = 2 n x H, far field rE = jk/(4 pi) N_perp + e(r) e^{jk r . F}.
 */
#ifndef GRECOSIM_TESTS_ANTENNA_REF_H
#define GRECOSIM_TESTS_ANTENNA_REF_H

#include <complex.h>
#include <math.h>
#include <stdlib.h>
#include <string.h>

#define REF_PI 3.14159265358979323846
#define REF_ETA 376.730313668

typedef struct ref_v {
    double x, y, z;
} ref_v;

static inline ref_v rv(double x, double y, double z)
{
    ref_v v = {x, y, z};
    return v;
}
static inline double rdot(ref_v a, ref_v b) { return a.x * b.x + a.y * b.y + a.z * b.z; }
static inline ref_v rsub(ref_v a, ref_v b) { return rv(a.x - b.x, a.y - b.y, a.z - b.z); }
static inline ref_v rscale(ref_v a, double s) { return rv(a.x * s, a.y * s, a.z * s); }
static inline ref_v rcross(ref_v a, ref_v b) { return rv(a.y * b.z - a.z * b.y, a.z * b.x - a.x * b.z, a.x * b.y - a.y * b.x); }
static inline ref_v runit(ref_v a) { return rscale(a, 1 / sqrt(rdot(a, a))); }

/* Reflector surfaces as height fields over the aperture disc (centre (0, yc), radius a). */
typedef enum { REF_PARABOLOID, REF_SPHERE, REF_FLAT } ref_kind;
typedef struct ref_refl {
    ref_kind kind;
    double f, R;  /* paraboloid focal length; sphere radius (centre (0,0,R)) */
    double a, yc; /* aperture radius and centre's y */
} ref_refl;

static inline void ref_surface(const ref_refl *s, double x, double y, double *z, double *zx, double *zy)
{
    switch (s->kind) {
    case REF_PARABOLOID:
        *z = (x * x + y * y) / (4 * s->f);
        *zx = x / (2 * s->f);
        *zy = y / (2 * s->f);
        return;
    case REF_SPHERE: {
        double q = sqrt(s->R * s->R - x * x - y * y);
        *z = s->R - q;
        *zx = x / q;
        *zy = y / q;
        return;
    }
    default:
        *z = *zx = *zy = 0;
    }
}

/* Feeds: kind 0 balanced cos^n, 1 short dipole along the feed's x. */
typedef struct ref_feed {
    int dipole;
    double n;
    ref_v F, ex, ey, ez; /* position and frame */
} ref_feed;

static inline void ref_feed_frame(ref_feed *fd, ref_v F, ref_v aim_at)
{
    ref_v x = rv(1, 0, 0);
    fd->F = F;
    fd->ez = runit(rsub(aim_at, F));
    fd->ex = runit(rsub(x, rscale(fd->ez, rdot(x, fd->ez))));
    fd->ey = rcross(fd->ez, fd->ex);
}

/* The feed's e(s) (V), 1 W radiated. */
static inline void ref_feed_e(const ref_feed *fd, ref_v s, double complex e[3])
{
    double cx = rdot(s, fd->ex), cy = rdot(s, fd->ey), cz = rdot(s, fd->ez);
    ref_v v;
    double amp;
    if (fd->dipole) {
        /* G = 1.5 sin^2 psi: |e|^2 = eta G / (2 pi); e along ex's part normal to s */
        ref_v t = rsub(fd->ex, rscale(s, cx));
        amp = sqrt(REF_ETA * 1.5 / (2 * REF_PI));
        e[0] = amp * t.x, e[1] = amp * t.y, e[2] = amp * t.z;
        return;
    }
    if (cz <= 0) {
        e[0] = e[1] = e[2] = 0;
        return;
    }
    {
        /* balanced: E = cos^{n/2} theta (theta-hat cos phi - phi-hat sin phi); in the feed frame this is
         * cos^{n/2} theta times (ex - (ex . s) s)(1 + cos theta)^-1 ... written out directly below */
        double t = acos(fmin(1.0, cz)), p = atan2(cy, cx), st = sin(t), ct = cos(t);
        double g = pow(ct, 0.5 * fd->n);
        ref_v th, ph;
        if (st < 1e-12)
            p = 0;
        th = rv(ct * cos(p), ct * sin(p), -st);
        ph = rv(-sin(p), cos(p), 0);
        /* in the feed frame, then to the antenna frame */
        v = rsub(rscale(th, cos(p)), rscale(ph, sin(p)));
        v = rv(v.x * fd->ex.x + v.y * fd->ey.x + v.z * fd->ez.x, v.x * fd->ex.y + v.y * fd->ey.y + v.z * fd->ez.y,
               v.x * fd->ex.z + v.y * fd->ey.z + v.z * fd->ez.z);
        amp = sqrt(REF_ETA * 2 * (fd->n + 1) / (2 * REF_PI)) * g;
        e[0] = amp * v.x, e[1] = amp * v.y, e[2] = amp * v.z;
    }
}

/* Gauss-Legendre nodes and weights on [0, 1] (Newton on P_n). */
static inline void ref_gauss(int n, double *x, double *w)
{
    int i, it, j;
    for (i = 0; i < n; i++) {
        double z = cos(REF_PI * (i + 0.75) / (n + 0.5)), p0, p1, p2, dp = 1;
        for (it = 0; it < 100; it++) {
            p0 = 1, p1 = 0;
            for (j = 0; j < n; j++) {
                p2 = p1;
                p1 = p0;
                p0 = ((2 * j + 1) * z * p1 - j * p2) / (j + 1);
            }
            dp = n * (z * p0 - p1) / (z * z - 1);
            {
                double dz = p0 / dp;
                z -= dz;
                if (fabs(dz) < 1e-15)
                    break;
            }
        }
        x[i] = 0.5 * (1 - z);
        w[i] = 1 / ((1 - z * z) * dp * dp);
    }
}

/* The quadrature points of the reflector: position, the current a = 2 n x (s x e) dS / rho and
 * the phase k rho, masked by keep(x, y) when given. */
typedef struct ref_pts {
    size_t n;
    double *x, *y, *z, *kr;
    double complex *a; /* 3 n */
} ref_pts;

static inline void ref_pts_free(ref_pts *p)
{
    free(p->x), free(p->y), free(p->z), free(p->kr), free(p->a);
    memset(p, 0, sizeof *p);
}

/* nr Gauss points in the radius, na in the angle. */
static inline int ref_pts_build(const ref_refl *s, const ref_feed *fd, double k, int nr, int na, ref_pts *p)
{
    double *gx = malloc((size_t)nr * sizeof *gx), *gw = malloc((size_t)nr * sizeof *gw);
    size_t m = (size_t)nr * (size_t)na, q = 0;
    int i, j;
    memset(p, 0, sizeof *p);
    p->x = malloc(m * sizeof *p->x);
    p->y = malloc(m * sizeof *p->y);
    p->z = malloc(m * sizeof *p->z);
    p->kr = malloc(m * sizeof *p->kr);
    p->a = malloc(3 * m * sizeof *p->a);
    if (!gx || !gw || !p->x || !p->y || !p->z || !p->kr || !p->a) {
        free(gx), free(gw);
        return -1;
    }
    ref_gauss(nr, gx, gw);
    for (i = 0; i < nr; i++)
        for (j = 0; j < na; j++) {
            double r = s->a * gx[i], t = 2 * REF_PI * j / na, x = r * cos(t), y = s->yc + r * sin(t), z, zx, zy;
            double dS, rho;
            double complex e[3], h[3];
            ref_v P, sv, nn;
            ref_surface(s, x, y, &z, &zx, &zy);
            dS = sqrt(1 + zx * zx + zy * zy) * r * s->a * gw[i] * (2 * REF_PI / na);
            P = rv(x, y, z);
            nn = runit(rv(-zx, -zy, 1));
            rho = sqrt(rdot(rsub(P, fd->F), rsub(P, fd->F)));
            sv = rscale(rsub(P, fd->F), 1 / rho);
            if (rdot(nn, sv) > 0)
                nn = rscale(nn, -1); /* the normal faces the feed */
            ref_feed_e(fd, sv, e);
            h[0] = sv.y * e[2] - sv.z * e[1];
            h[1] = sv.z * e[0] - sv.x * e[2];
            h[2] = sv.x * e[1] - sv.y * e[0];
            p->a[3 * q] = 2 * (nn.y * h[2] - nn.z * h[1]) * dS / rho;
            p->a[3 * q + 1] = 2 * (nn.z * h[0] - nn.x * h[2]) * dS / rho;
            p->a[3 * q + 2] = 2 * (nn.x * h[1] - nn.y * h[0]) * dS / rho;
            p->x[q] = x, p->y[q] = y, p->z[q] = z, p->kr[q] = k * rho;
            q++;
        }
    p->n = q;
    free(gx), free(gw);
    return 0;
}

/* rE toward unit r (with the feed's direct field when direct). */
static inline void ref_field(const ref_pts *p, const ref_feed *fd, double k, ref_v r, int direct, double complex E[3])
{
    double complex N[3] = {0, 0, 0}, rn;
    size_t q;
    int c;
    for (q = 0; q < p->n; q++) {
        double complex ph = cexp(I * (k * (r.x * p->x[q] + r.y * p->y[q] + r.z * p->z[q]) - p->kr[q]));
        for (c = 0; c < 3; c++)
            N[c] += p->a[3 * q + c] * ph;
    }
    rn = r.x * N[0] + r.y * N[1] + r.z * N[2];
    E[0] = I * k / (4 * REF_PI) * (N[0] - rn * r.x);
    E[1] = I * k / (4 * REF_PI) * (N[1] - rn * r.y);
    E[2] = I * k / (4 * REF_PI) * (N[2] - rn * r.z);
    if (direct) {
        double complex ef[3], ph = cexp(I * k * rdot(r, fd->F));
        ref_feed_e(fd, r, ef);
        for (c = 0; c < 3; c++)
            E[c] += ef[c] * ph;
    }
}

/* Ludwig 3 co and cross gains (linear) of rE at (t, p). */
static inline void ref_ludwig(const double complex E[3], double t, double p, double *gco, double *gcx)
{
    ref_v th = rv(cos(t) * cos(p), cos(t) * sin(p), -sin(t)), ph = rv(-sin(p), cos(p), 0);
    double complex et = th.x * E[0] + th.y * E[1] + th.z * E[2], ep = ph.x * E[0] + ph.y * E[1] + ph.z * E[2];
    double complex co = et * cos(p) - ep * sin(p), cx = et * sin(p) + ep * cos(p);
    *gco = 2 * REF_PI * creal(co * conj(co)) / REF_ETA;
    *gcx = 2 * REF_PI * creal(cx * conj(cx)) / REF_ETA;
}

#endif
