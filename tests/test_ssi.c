/*
 * Surface/surface intersection within a guaranteed tolerance (src/geom/ssi.c): for exact cases
 * (REFERENCES section 7) the interpolants of the three methods are sampled and each sample's
 * distance to the exact curve is computed here in closed form (or by a 1-D search on the exact
 * parametrisation), for eps over three decades: every distance within eps, the cubic needing
 * several times fewer points than the adaptive linear, lengths as the exact ones.  Viviani's
 * curve and two perpendicular cylinders: the tangential points found, the regular parts within
 * eps and as long as the exact curve less the stretches where the normals' sine is under the
 * threshold (found here from the exact normals).  Surfaces that only touch (sphere on a plane,
 * spheres touching outside and inside): no component, the point of contact reported.
 */
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "grecosim/ssi.h"
#include "testutil.h"

/* ---- exact curves ------------------------------------------------------------------------ */

typedef double (*dist_fn)(gs_vec3 q, const double *prm);

/* Golden-section minimum of f on [a, b]. */
static double golden_min(double (*f)(double, gs_vec3, const double *), double a, double b, gs_vec3 q, const double *prm)
{
    const double g = 0.5 * (sqrt(5.0) - 1);
    double c = b - g * (b - a), d = a + g * (b - a), fc = f(c, q, prm), fd = f(d, q, prm);
    int i;
    for (i = 0; i < 80; i++) {
        if (fc < fd) {
            b = d;
            d = c;
            fd = fc;
            c = b - g * (b - a);
            fc = f(c, q, prm);
        } else {
            a = c;
            c = d;
            fc = fd;
            d = a + g * (b - a);
            fd = f(d, q, prm);
        }
    }
    return fmin(fc, fd);
}

/* Two spheres centred (0, 0, +-1), radius sqrt(2): the unit circle in z = 0. */
static double dist_unit_circle(gs_vec3 q, const double *prm)
{
    (void)prm;
    return hypot(hypot(q.x, q.y) - 1, q.z);
}

/* Torus (R, r) about z cut by z = h: circles R +- sqrt(r^2 - h^2) at height h.  prm = R, r, h. */
static double dist_torus_h(gs_vec3 q, const double *prm)
{
    double R = prm[0], r = prm[1], h = prm[2], s = sqrt(r * r - h * h), rho = hypot(q.x, q.y);
    return fmin(hypot(rho - (R + s), q.z - h), hypot(rho - (R - s), q.z - h));
}

/* Torus (R, r) about z cut by y = 0: circles of radius r about (+-R, 0, 0) in the xz-plane. */
static double dist_torus_axial(gs_vec3 q, const double *prm)
{
    double R = prm[0], r = prm[1];
    return fmin(hypot(hypot(q.x - R, q.z) - r, q.y), hypot(hypot(q.x + R, q.z) - r, q.y));
}

/* Sphere (centre S, radius Rs) and a cylinder (point C, unit axis A, radius r) through it:
 * curve points P(phi) = C + r(cos phi e1 + sin phi e2) + z(phi) A, z the roots of
 * |D + z A|^2 = Rs^2, D = C + r(...) - S.  prm: S(3) Rs C(3) A(3) r e1(3) e2(3); branch sign. */
static gs_vec3 sc_point(double phi, const double *p, int sign)
{
    gs_vec3 S = gs_v3(p[0], p[1], p[2]), C = gs_v3(p[4], p[5], p[6]), A = gs_v3(p[7], p[8], p[9]);
    gs_vec3 e1 = gs_v3(p[11], p[12], p[13]), e2 = gs_v3(p[14], p[15], p[16]);
    double r = p[10], Rs = p[3], b, disc;
    gs_vec3 rim = gs_v3_add(C, gs_v3_add(gs_v3_scale(e1, r * cos(phi)), gs_v3_scale(e2, r * sin(phi))));
    gs_vec3 D = gs_v3_sub(rim, S);
    b = gs_v3_dot(D, A);
    disc = b * b - gs_v3_dot(D, D) + Rs * Rs;
    return gs_v3_add(rim, gs_v3_scale(A, -b + sign * sqrt(fmax(0.0, disc))));
}

static double sc_d2_plus(double phi, gs_vec3 q, const double *p)
{
    gs_vec3 d = gs_v3_sub(sc_point(phi, p, 1), q);
    return gs_v3_dot(d, d);
}

static double sc_d2_minus(double phi, gs_vec3 q, const double *p)
{
    gs_vec3 d = gs_v3_sub(sc_point(phi, p, -1), q);
    return gs_v3_dot(d, d);
}

static double dist_sphere_cyl(gs_vec3 q, const double *p)
{
    gs_vec3 C = gs_v3(p[4], p[5], p[6]), e1 = gs_v3(p[11], p[12], p[13]), e2 = gs_v3(p[14], p[15], p[16]);
    gs_vec3 w = gs_v3_sub(q, C);
    double phi = atan2(gs_v3_dot(w, e2), gs_v3_dot(w, e1));
    double a = golden_min(sc_d2_plus, phi - 0.3, phi + 0.3, q, p),
           b = golden_min(sc_d2_minus, phi - 0.3, phi + 0.3, q, p);
    return sqrt(fmin(a, b));
}

/* Viviani (a): c(t) = a (1 + cos t, sin t, 2 sin(t/2)), t in [0, 4 pi). */
static gs_vec3 viviani(double t, double a)
{
    return gs_v3(a * (1 + cos(t)), a * sin(t), 2 * a * sin(0.5 * t));
}

static double viv_d2(double t, gs_vec3 q, const double *p)
{
    gs_vec3 d = gs_v3_sub(viviani(t, p[0]), q);
    return gs_v3_dot(d, d);
}

static double dist_viviani(gs_vec3 q, const double *p)
{
    double t = atan2(q.y, q.x - p[0]);
    return sqrt(fmin(golden_min(viv_d2, t - 0.3, t + 0.3, q, p),
                     golden_min(viv_d2, t + 2 * GS_PI - 0.3, t + 2 * GS_PI + 0.3, q, p)));
}

/* Cylinders about z and about x, radius r: the ellipses (r cos f, r sin f, +-r cos f). */
static double cyl2_d2(double f, gs_vec3 q, const double *p)
{
    double r = p[0], s = p[1];
    gs_vec3 d = gs_v3_sub(gs_v3(r * cos(f), r * sin(f), s * r * cos(f)), q);
    return gs_v3_dot(d, d);
}

static double dist_cyl2(gs_vec3 q, const double *p)
{
    double f = atan2(q.y, q.x), pp[2] = {p[0], 1}, pm[2] = {p[0], -1};
    return sqrt(fmin(golden_min(cyl2_d2, f - 0.3, f + 0.3, q, pp), golden_min(cyl2_d2, f - 0.3, f + 0.3, q, pm)));
}

/* Ellipsoid (a, b, c) cut by z = h: the ellipse (A cos f, B sin f, h), A = a s, B = b s,
 * s = sqrt(1 - h^2/c^2).  prm = A, B, h. */
static double ell_d2(double f, gs_vec3 q, const double *p)
{
    gs_vec3 d = gs_v3_sub(gs_v3(p[0] * cos(f), p[1] * sin(f), p[2]), q);
    return gs_v3_dot(d, d);
}

static double dist_ellipse_h(gs_vec3 q, const double *p)
{
    double f = atan2(q.y / p[1], q.x / p[0]);
    return sqrt(golden_min(ell_d2, f - 0.4, f + 0.4, q, p));
}

/* ---- the harness ------------------------------------------------------------------------- */

typedef struct ssi_case {
    const char *name;
    const char *a, *b; /* surface specs */
    dist_fn dist;
    double prm[20];
    int ncomp;    /* expected components */
    int closed;   /* expected closed ones */
    int ntangent; /* expected tangential points */
    gs_vec3 tangent[2];
    double length;     /* expected total length of the interpolants, m */
    double length_tol; /* allowed |difference| beyond the eps-dependent term, m */
    double kappa;      /* largest curvature of the exact curve, 1/m */
    double eps_min;    /* smallest eps tried */
} ssi_case;

/* Largest sampled distance of a component's interpolant from the exact curve. */
static double interp_dist(const gs_ssi_component *c, const ssi_case *k)
{
    size_t i;
    int j, ns = c->ctrl ? 48 : 4;
    double worst = 0;
    for (i = 0; i + 1 < c->npts; i++) {
        gs_vec3 b0 = c->pts[i], b3 = c->pts[i + 1], b1, b2;
        if (c->ctrl) {
            b1 = c->ctrl[2 * i];
            b2 = c->ctrl[2 * i + 1];
        } else {
            b1 = gs_v3_add(b0, gs_v3_scale(gs_v3_sub(b3, b0), 1.0 / 3));
            b2 = gs_v3_add(b0, gs_v3_scale(gs_v3_sub(b3, b0), 2.0 / 3));
        }
        for (j = 0; j <= ns; j++) {
            double t = (double)j / ns, s = 1 - t;
            gs_vec3 q = gs_v3_add(gs_v3_add(gs_v3_scale(b0, s * s * s), gs_v3_scale(b1, 3 * s * s * t)),
                                  gs_v3_add(gs_v3_scale(b2, 3 * s * t * t), gs_v3_scale(b3, t * t * t)));
            worst = fmax(worst, k->dist(q, k->prm));
        }
    }
    return worst;
}

static void run_case(const ssi_case *k)
{
    static const double eps_list[] = {1e-2, 1e-3, 1e-4, 1e-5};
    size_t e;
    gs_surface a, b;
    gs_err err;
    printf("\n== %s: %s with %s\n", k->name, k->a, k->b);
    if (!gt_check(gs_surface_parse(k->a, &a, &err) == GS_OK && gs_surface_parse(k->b, &b, &err) == GS_OK,
                  "%s: specs parse", k->name))
        return;
    for (e = 0; e < sizeof eps_list / sizeof *eps_list; e++) {
        double eps = eps_list[e];
        size_t npts[3] = {0, 0, 0};
        int m;
        if (eps < k->eps_min * 0.999)
            continue;
        for (m = 0; m < 3; m++) {
            gs_ssi_opts o;
            gs_ssi_result r;
            gs_status st;
            size_t c, t;
            double worst = 0, len = 0, len_tol;
            int closed = 0, all_within = 1, rebuilds = 0;
            memset(&o, 0, sizeof o);
            o.eps_m = eps;
            o.method = (gs_ssi_method)m;
            st = gs_ssi(&a, &b, &o, &r, &err);
            if (!gt_check(st == GS_OK, "%s eps %g %s: gs_ssi (%s)", k->name, eps, gs_ssi_method_name(o.method),
                          st ? err.msg : "ok"))
                continue;
            for (c = 0; c < r.ncomp; c++) {
                worst = fmax(worst, interp_dist(&r.comp[c], k));
                len += r.comp[c].length_m;
                closed += r.comp[c].closed;
                npts[m] += gs_ssi_component_points(&r.comp[c]);
                all_within &= r.comp[c].within_eps;
                rebuilds += r.comp[c].refinements;
            }
            len_tol = k->length * k->kappa * eps + k->length_tol;
            gt_check((int)r.ncomp == k->ncomp && closed == k->closed,
                     "%s eps %g %s: %zu components (%d closed), expected %d (%d closed)", k->name, eps,
                     gs_ssi_method_name(o.method), r.ncomp, closed, k->ncomp, k->closed);
            gt_check(worst <= eps && all_within,
                     "%s eps %g %s: %zu points, distance from the exact curve %.3g <= eps %g (library measured "
                     "within eps: %d, rebuilds %d)",
                     k->name, eps, gs_ssi_method_name(o.method), npts[m], worst, eps, all_within, rebuilds);
            gt_check(fabs(len - k->length) <= len_tol, "%s eps %g %s: length %.7f, exact %.7f, |diff| %.2g <= %.2g",
                     k->name, eps, gs_ssi_method_name(o.method), len, k->length, fabs(len - k->length), len_tol);
            if (k->ntangent || r.ntangent) {
                int found = 0;
                gt_check((int)r.ntangent == k->ntangent, "%s eps %g %s: %zu tangential points, expected %d", k->name,
                         eps, gs_ssi_method_name(o.method), r.ntangent, k->ntangent);
                for (t = 0; t < (size_t)k->ntangent; t++) {
                    size_t i;
                    double best = INFINITY;
                    for (i = 0; i < r.ntangent; i++)
                        best = fmin(best, gs_v3_norm(gs_v3_sub(r.tangent[i], k->tangent[t])));
                    found += best <= 1e-5;
                    if (e == 0 && m == 0)
                        printf("    tangential point (%g, %g, %g): nearest reported at %.3g m\n", k->tangent[t].x,
                               k->tangent[t].y, k->tangent[t].z, best);
                }
                gt_check(found == k->ntangent, "%s eps %g %s: every tangential point found within 1e-5 m (%d of %d)",
                         k->name, eps, gs_ssi_method_name(o.method), found, k->ntangent);
            }
            gs_ssi_result_release(&r);
        }
        /* the ratio grows as eps^(-1/4) (steps ~ eps^(1/2) against eps^(1/4)): at least 3 from
         * eps = 1e-3 down, at least 2 at the coarsest eps, where a loop has a handful of points */
        {
            double need = eps >= 1e-2 ? 2.0 : 3.0;
            gt_check((double)npts[2] * need <= (double)npts[1],
                     "%s eps %g: cubic %zu points, adaptive linear %zu (ratio %.1f >= %.0f), linear %zu", k->name, eps,
                     npts[2], npts[1], npts[2] ? (double)npts[1] / (double)npts[2] : 0.0, need, npts[0]);
        }
    }
}

/* ---- expected covered lengths near tangential points -------------------------------------- */

/* Arc length of f over [t0, t1] by 20000 chords. */
static double arc_len(gs_vec3 (*f)(double, const double *), const double *p, double t0, double t1)
{
    int i;
    const int n = 20000;
    double len = 0;
    gs_vec3 prev = f(t0, p);
    for (i = 1; i <= n; i++) {
        gs_vec3 q = f(t0 + (t1 - t0) * i / n, p);
        len += gs_v3_norm(gs_v3_sub(q, prev));
        prev = q;
    }
    return len;
}

static gs_vec3 viv_f(double t, const double *p)
{
    return viviani(t, p[0]);
}

/* Sine of the angle between the sphere's and the cylinder's normals along Viviani's curve. */
static double viv_sine(double t, double a)
{
    gs_vec3 c = viviani(t, a), ns = gs_v3_scale(c, 1 / (2 * a)), nc = gs_v3((c.x - a) / a, c.y / a, 0);
    return gs_v3_norm(gs_v3_cross(ns, nc));
}

static gs_vec3 ell_f(double f, const double *p)
{
    return gs_v3(p[0] * cos(f), p[0] * sin(f), p[0] * cos(f));
}

static double ell_sine(double f, double r)
{
    gs_vec3 c = ell_f(f, &r), n1 = gs_v3(c.x / r, c.y / r, 0), n2 = gs_v3(0, c.y / r, c.z / r);
    return gs_v3_norm(gs_v3_cross(n1, n2));
}

/* t in (lo, hi) where g rises through the threshold (bisection). */
static double rise(double (*g)(double, double), double a, double lo, double hi, double thr)
{
    int i;
    for (i = 0; i < 200; i++) {
        double m = 0.5 * (lo + hi);
        if (g(m, a) < thr)
            lo = m;
        else
            hi = m;
    }
    return 0.5 * (lo + hi);
}

int main(void)
{
    ssi_case k;
    double t0, f0, full, cover, step;
    /* 1. two spheres: the unit circle */
    memset(&k, 0, sizeof k);
    k.name = "two spheres";
    k.a = "sphere:r=1.4142135623730951,cz=1";
    k.b = "sphere:r=1.4142135623730951,cz=-1";
    k.dist = dist_unit_circle;
    k.ncomp = 1;
    k.closed = 1;
    k.length = 2 * GS_PI;
    k.kappa = 1;
    k.eps_min = 1e-5;
    run_case(&k);

    /* 2. torus cut perpendicular to its axis: two circles */
    memset(&k, 0, sizeof k);
    k.name = "torus z=0.3";
    k.a = "torus:R=2,r=0.5";
    k.b = "plane:nz=1,d=0.3";
    k.dist = dist_torus_h;
    k.prm[0] = 2;
    k.prm[1] = 0.5;
    k.prm[2] = 0.3;
    k.ncomp = 2;
    k.closed = 2;
    k.length = 2 * GS_PI * (2.0 + 0.4) + 2 * GS_PI * (2.0 - 0.4);
    k.kappa = 1 / 1.6;
    k.eps_min = 1e-5;
    run_case(&k);

    /* 3. torus cut by a plane through its axis: two circles of the tube radius */
    memset(&k, 0, sizeof k);
    k.name = "torus y=0";
    k.a = "torus:R=2,r=0.5,cx=0,cy=0,cz=0";
    k.b = "plane:ny=1,d=0";
    k.dist = dist_torus_axial;
    k.prm[0] = 2;
    k.prm[1] = 0.5;
    k.ncomp = 2;
    k.closed = 2;
    k.length = 2 * 2 * GS_PI * 0.5;
    k.kappa = 2;
    k.eps_min = 1e-5;
    run_case(&k);

    /* 4. sphere and a tilted cylinder through it, off centre: two loops */
    memset(&k, 0, sizeof k);
    k.name = "sphere x cylinder";
    k.a = "sphere:r=1,cx=0.1,cy=-0.2,cz=0.3";
    k.b = "cylinder:r=0.3,cx=0.3,cy=0.1,cz=0,ax=0.2,ay=0.1,az=1";
    {
        gs_vec3 A = gs_v3_unit(gs_v3(0.2, 0.1, 1)), e1 = gs_v3_unit(gs_v3_cross(A, gs_v3(0, 1, 0))),
                e2 = gs_v3_cross(A, e1);
        double p[17] = {0.1, -0.2, 0.3, 1, 0.3, 0.1, 0, A.x, A.y, A.z, 0.3, e1.x, e1.y, e1.z, e2.x, e2.y, e2.z};
        memcpy(k.prm, p, sizeof p);
        /* exact length from the parametrisation: both loops */
        k.length = 0;
        {
            int i, s;
            const int n = 200000;
            for (s = -1; s <= 1; s += 2) {
                gs_vec3 prev = sc_point(0, k.prm, s);
                for (i = 1; i <= n; i++) {
                    gs_vec3 q = sc_point(2 * GS_PI * i / n, k.prm, s);
                    k.length += gs_v3_norm(gs_v3_sub(q, prev));
                    prev = q;
                }
            }
        }
    }
    k.dist = dist_sphere_cyl;
    k.ncomp = 2;
    k.closed = 2;
    k.kappa = 1 / 0.3 * 1.3;
    k.eps_min = 1e-5;
    printf("sphere x cylinder: exact length of the two loops from the parametrisation %.9f m\n", k.length);
    run_case(&k);

    /* 4b. ellipsoid cut by a plane: an ellipse */
    memset(&k, 0, sizeof k);
    k.name = "ellipsoid z=0.2";
    k.a = "ellipsoid:a=2,b=1,c=0.5";
    k.b = "plane:nz=1,d=0.2";
    k.dist = dist_ellipse_h;
    {
        double sc = sqrt(1 - 0.2 * 0.2 / (0.5 * 0.5)), A = 2 * sc, B = 1 * sc, prev[2] = {A, 0};
        int i;
        const int n = 200000;
        k.prm[0] = A;
        k.prm[1] = B;
        k.prm[2] = 0.2;
        for (i = 1; i <= n; i++) {
            double f = 2 * GS_PI * i / n, x = A * cos(f), y = B * sin(f);
            k.length += hypot(x - prev[0], y - prev[1]);
            prev[0] = x;
            prev[1] = y;
        }
        k.kappa = A / (B * B);
        printf("ellipsoid z=0.2: ellipse semi-axes %.9f, %.9f m, perimeter %.9f m (200000 chords)\n", A, B, k.length);
    }
    k.ncomp = 1;
    k.closed = 1;
    k.eps_min = 1e-5;
    run_case(&k);

    /* 5. Viviani (a = 1): the figure eight, tangential at (2a, 0, 0) */
    memset(&k, 0, sizeof k);
    k.name = "Viviani";
    k.a = "sphere:r=2";
    k.b = "cylinder:r=1,cx=1";
    k.dist = dist_viviani;
    k.prm[0] = 1;
    k.ncomp = 2;
    k.closed = 0;
    k.ntangent = 1;
    k.tangent[0] = gs_v3(2, 0, 0);
    full = arc_len(viv_f, k.prm, 0, 4 * GS_PI);
    t0 = rise(viv_sine, 1, 1e-9, 1, GS_SSI_SIN_TANGENT);
    /* the regular part: t in [t0, 2 pi - t0] and [2 pi + t0, 4 pi - t0] (by symmetry) */
    cover = 2 * arc_len(viv_f, k.prm, t0, 2 * GS_PI - t0);
    /* branch ends lie within one stage-1 chord of the threshold (at most the linear step) */
    step = sqrt((8.0 / 3.0) * 1e-2 * GS_SSI_SIN_TANGENT / (0.5 + 1.0));
    printf("Viviani: full length %.7f (REFERENCES 15.280791), sine %.2g at t = %.5f, regular part %.7f, "
           "step bound %.3g\n",
           full, GS_SSI_SIN_TANGENT, t0, cover, step);
    gt_check(fabs(full - 15.280791) < 1e-5, "Viviani: exact length %.7f vs 15.280791", full);
    k.length = cover;
    k.length_tol = 4 * step;
    k.kappa = 1.0;
    k.eps_min = 1e-4;
    run_case(&k);

    /* 6. two equal perpendicular cylinders: two ellipses, tangential at (0, +-r, 0) */
    memset(&k, 0, sizeof k);
    k.name = "perpendicular cylinders";
    k.a = "cylinder:r=1";
    k.b = "cylinder:r=1,ax=1,ay=0,az=0";
    k.dist = dist_cyl2;
    k.prm[0] = 1;
    k.ncomp = 4;
    k.closed = 0;
    k.ntangent = 2;
    k.tangent[0] = gs_v3(0, 1, 0);
    k.tangent[1] = gs_v3(0, -1, 0);
    full = arc_len(ell_f, k.prm, 0, 2 * GS_PI);
    {
        /* sine falls to the threshold at pi/2 - d; find d by bisection on the decreasing side */
        double lo = 0, hi = GS_PI / 2;
        int i;
        for (i = 0; i < 200; i++) {
            double m = 0.5 * (lo + hi);
            if (ell_sine(m, 1) > GS_SSI_SIN_TANGENT)
                lo = m;
            else
                hi = m;
        }
        f0 = 0.5 * (lo + hi);
    }
    /* the regular part of one ellipse: f in [-f0, f0] and [pi - f0, pi + f0] */
    cover = 2 * (2 * arc_len(ell_f, k.prm, -f0, f0));
    step = sqrt((8.0 / 3.0) * 1e-2 * GS_SSI_SIN_TANGENT / 2.0);
    printf("perpendicular cylinders: ellipse perimeter %.7f (REFERENCES 7.640396), sine %.2g at f = %.5f, "
           "regular part of both %.7f\n",
           full, GS_SSI_SIN_TANGENT, f0, cover);
    gt_check(fabs(full - 7.640396) < 1e-5, "cylinders: exact ellipse perimeter %.7f vs 7.640396", full);
    k.length = cover;
    k.length_tol = 8 * step;
    k.kappa = sqrt(2.0);
    k.eps_min = 1e-4;
    run_case(&k);

    /* 6b. two parallel cylinders: two straight lines, ending on the clipping box (both infinite) */
    {
        gs_surface a, b;
        gs_ssi_opts o;
        gs_ssi_result r;
        gs_err err;
        size_t c, j;
        double worst = 0, zspan = INFINITY;
        int ends = 0;
        memset(&o, 0, sizeof o);
        o.eps_m = 1e-3;
        o.method = GS_SSI_CUBIC;
        gs_surface_parse("cylinder:r=1", &a, &err);
        gs_surface_parse("cylinder:r=1,cx=1.5", &b, &err);
        if (gt_check(gs_ssi(&a, &b, &o, &r, &err) == GS_OK, "parallel cylinders: gs_ssi")) {
            for (c = 0; c < r.ncomp; c++) {
                const gs_ssi_component *line = &r.comp[c];
                double z0 = INFINITY, z1 = -INFINITY;
                ends += (line->end0 == GS_SSI_END_BOUNDARY) + (line->end1 == GS_SSI_END_BOUNDARY);
                for (j = 0; j < line->npts; j++) {
                    /* the lines x = 0.75, y = +-sqrt(1 - 0.75^2) */
                    worst = fmax(worst, hypot(line->pts[j].x - 0.75, fabs(line->pts[j].y) - sqrt(1 - 0.5625)));
                    z0 = fmin(z0, line->pts[j].z);
                    z1 = fmax(z1, line->pts[j].z);
                }
                zspan = fmin(zspan, z1 - z0);
            }
            gt_check(r.ncomp == 2 && ends == 4 && worst <= 1e-9 && zspan >= 6,
                     "parallel cylinders: %zu lines, %d boundary ends, points within %.2g m of the exact lines, "
                     "each at least %.3g m long (>= 6)",
                     r.ncomp, ends, worst, zspan);
            gs_ssi_result_release(&r);
        }
    }

    /* 7. tangential contact with no curve: a point reported, no component */
    {
        static const char *pairs[][2] = {
            {"sphere:r=1", "plane:nz=1,d=1"}, {"sphere:r=1", "sphere:r=1,cx=2"}, {"sphere:r=1", "sphere:r=0.5,cx=0.5"}};
        static const gs_vec3 contact[] = {{0, 0, 1}, {1, 0, 0}, {1, 0, 0}};
        size_t i;
        for (i = 0; i < 3; i++) {
            gs_surface a, b;
            gs_ssi_opts o;
            gs_ssi_result r;
            gs_err err;
            double d = INFINITY;
            memset(&o, 0, sizeof o);
            o.eps_m = 1e-3;
            o.method = GS_SSI_CUBIC;
            gs_surface_parse(pairs[i][0], &a, &err);
            gs_surface_parse(pairs[i][1], &b, &err);
            if (!gt_check(gs_ssi(&a, &b, &o, &r, &err) == GS_OK, "contact %s / %s: gs_ssi", pairs[i][0], pairs[i][1]))
                continue;
            if (r.ntangent)
                d = gs_v3_norm(gs_v3_sub(r.tangent[0], contact[i]));
            gt_check(r.ncomp == 0 && r.ntangent == 1 && d <= 1e-5,
                     "contact %s / %s: %zu components, %zu tangential points, at %.3g m from (%g, %g, %g) (sine %.2g)",
                     pairs[i][0], pairs[i][1], r.ncomp, r.ntangent, d, contact[i].x, contact[i].y, contact[i].z,
                     r.ntangent ? r.tangent_sin[0] : -1.0);
            gs_ssi_result_release(&r);
        }
    }
    return gt_finish("test_ssi");
}
