/* The curve and surface types of appendix 2A (include/grecosim/nurbs_types.h) against direct
 * evaluation of each type's own basis, written here from the defining formulas: the Hermite
 * polynomials h00..h11, Bernstein polynomials, the cardinal B-spline by truncated powers (uniform),
 * the Cox-de Boor recursion (non-uniform, NURBS), the Catmull-Rom matrix, Barsky's beta-spline
 * basis (bias beta1, tension beta2).  Each NURBS conversion is evaluated by gs_nurbs_curve_point /
 * gs_nurbs_surface_point at 401 (curves) or 41 x 41 (surfaces) parameters, knots included, and must
 * agree to 1e-12 m (points of size 1).  Then every conversion goes through IGES (gs_iges_write,
 * gs_iges_read): knots and weights back bit for bit, non-rational points bit for bit, rational ones
 * to 1 ulp of (w x) / w (IGES stores x and w). */
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "grecosim/nurbs_model.h"
#include "grecosim/nurbs_types.h"
#include "testutil.h"

#define TOL 1e-12
#define MAXIN 64

static double binom(int n, int k)
{
    double r = 1;
    int i;
    for (i = 1; i <= k; i++)
        r = r * (n - k + i) / i;
    return r;
}

/* Cox-de Boor: N_{i,p}(u) on knots t with half-open spans [t_i, t_i+1); at the domain's right end
 * (right = 1) spans (t_i, t_i+1] instead, i.e. the left limit, which is the polynomial piece the
 * curve ends with. */
static double cox_de_boor(const double *t, int i, int p, double u, int right)
{
    double a = 0, b = 0;
    if (p == 0)
        return right ? (t[i] < u && u <= t[i + 1]) : (t[i] <= u && u < t[i + 1]);
    if (t[i + p] > t[i])
        a = (u - t[i]) / (t[i + p] - t[i]) * cox_de_boor(t, i, p - 1, u, right);
    if (t[i + p + 1] > t[i + 1])
        b = (t[i + p + 1] - u) / (t[i + p + 1] - t[i + 1]) * cox_de_boor(t, i + 1, p - 1, u, right);
    return a + b;
}

/* Cardinal B-spline of degree p on knots 0..p+1 by truncated powers:
 * M(x) = (1/p!) sum_k (-1)^k C(p+1, k) (x - k)_+^p. */
static double cardinal(int p, double x)
{
    double s = 0, f = 1;
    int k;
    if (x < 0 || x > p + 1)
        return 0;
    for (k = 0; k <= p + 1; k++)
        if (x > k)
            s += (k % 2 ? -1 : 1) * binom(p + 1, k) * pow(x - k, p);
    for (k = 2; k <= p; k++)
        f *= k;
    return s / f;
}

/* Barsky's uniform cubic beta-spline basis b_-2 .. b_1 at local t. */
static void beta_basis(double b1, double b2, double t, double b[4])
{
    double d = 2 * b1 * b1 * b1 + 4 * b1 * b1 + 4 * b1 + b2 + 2;
    b[0] = 2 * b1 * b1 * b1 * (1 - t) * (1 - t) * (1 - t) / d;
    b[1] = (2 * b1 * b1 * b1 * t * (t * t - 3 * t + 3) + 2 * b1 * b1 * (t * t * t - 3 * t * t + 2) +
            2 * b1 * (t * t * t - 3 * t + 2) + b2 * (2 * t * t * t - 3 * t * t + 1)) / d;
    b[2] = (2 * b1 * b1 * t * t * (-t + 3) + 2 * b1 * t * (-t * t + 3) + b2 * t * t * (-2 * t + 3) +
            2 * (-t * t * t + 1)) / d;
    b[3] = 2 * t * t * t / d;
}

/* Local segment and parameter of a chain of unit-length segments on [0, nseg]. */
static int segment_of(double u, int nseg, double *t)
{
    int s = (int)floor(u);
    if (s >= nseg)
        s = nseg - 1;
    if (s < 0)
        s = 0;
    *t = u - s;
    return s;
}

/* The weight f[a] of input a at parameter u, from the type's defining formulas. */
static void input_basis(const gs_curve_def *d, double u, double *f)
{
    int nin = gs_curve_def_inputs(d), a, s, i;
    double t, b[4];
    for (a = 0; a < nin; a++)
        f[a] = 0;
    switch (d->type) {
    case GS_CURVE_HERMITE:
        s = segment_of(u, d->n - 1, &t);
        f[2 * s] = 2 * t * t * t - 3 * t * t + 1;
        f[2 * s + 1] = t * t * t - 2 * t * t + t;
        f[2 * s + 2] = -2 * t * t * t + 3 * t * t;
        f[2 * s + 3] = t * t * t - t * t;
        break;
    case GS_CURVE_BEZIER:
        for (i = 0; i < d->n; i++)
            f[i] = binom(d->n - 1, i) * pow(u, i) * pow(1 - u, d->n - 1 - i);
        break;
    case GS_CURVE_BSPLINE_UNIFORM:
        /* N_i(u) = M(u - t_i), t_i = i - p */
        for (i = 0; i < d->n; i++)
            f[i] = cardinal(d->degree, u - (i - d->degree));
        break;
    case GS_CURVE_BSPLINE:
    case GS_CURVE_NURBS:
        for (i = 0; i < d->n; i++)
            f[i] = cox_de_boor(d->knots, i, d->degree, u, u == d->knots[d->n]);
        break;
    case GS_CURVE_CATMULL_ROM:
        s = segment_of(u, d->n - 3, &t);
        f[s] = 0.5 * (-t * t * t + 2 * t * t - t);
        f[s + 1] = 0.5 * (3 * t * t * t - 5 * t * t + 2);
        f[s + 2] = 0.5 * (-3 * t * t * t + 4 * t * t + t);
        f[s + 3] = 0.5 * (t * t * t - t * t);
        break;
    case GS_CURVE_BETA:
        s = segment_of(u, d->n - 3, &t);
        beta_basis(d->beta1, d->beta2, t, b);
        for (i = 0; i < 4; i++)
            f[s + i] = b[i];
        break;
    default:
        break;
    }
}

static double dist(gs_vec3 a, gs_vec3 b) { return gs_v3_norm(gs_v3_sub(a, b)); }

/* Parameter of step k of n over [lo, hi], exactly the knots where they are integers. */
static double param(double lo, double hi, int k, int n)
{
    return k == n ? hi : lo + (hi - lo) * k / n;
}

static void fill_inputs(uint64_t *rng, gs_vec3 *in, int nin, double *w, int nw)
{
    int a;
    for (a = 0; a < nin; a++)
        in[a] = gs_v3(gt_urange(rng, -1, 1), gt_urange(rng, -1, 1), gt_urange(rng, -1, 1));
    for (a = 0; a < nw; a++)
        w[a] = gt_urange(rng, 0.3, 3);
}

/* max distance between the converted curve and the direct evaluation */
static double curve_error(const gs_curve_def *d, const gs_vec3 *in, const double *w,
                          const gs_nurbs_curve *c)
{
    double lo, hi, f[MAXIN], worst = 0;
    int k, a, n = 400;
    gs_nurbs_curve_domain(c, &lo, &hi);
    for (k = 0; k <= n; k++) {
        double u = param(lo, hi, k, n), den = 0;
        gs_vec3 ref = gs_v3(0, 0, 0), got = gs_nurbs_curve_point(c, u);
        input_basis(d, u, f);
        for (a = 0; a < gs_curve_def_inputs(d); a++) {
            double fw = f[a] * (w ? w[a] : 1);
            ref = gs_v3_add(ref, gs_v3_scale(in[a], fw));
            den += fw;
        }
        if (d->type != GS_CURVE_HERMITE)
            ref = gs_v3_scale(ref, 1 / den);
        if (dist(ref, got) > worst)
            worst = dist(ref, got);
    }
    return worst;
}

static double surface_error(const gs_curve_def *du, const gs_curve_def *dv, const gs_vec3 *in,
                            const double *w, const gs_nurbs_surface *s)
{
    double u0, u1, v0, v1, fu[MAXIN], fv[MAXIN], worst = 0;
    int nu = gs_curve_def_inputs(du), nv = gs_curve_def_inputs(dv), i, j, a, b, n = 40;
    int herm = du->type == GS_CURVE_HERMITE || dv->type == GS_CURVE_HERMITE;
    gs_nurbs_surface_domain(s, &u0, &u1, &v0, &v1);
    for (i = 0; i <= n; i++)
        for (j = 0; j <= n; j++) {
            double u = param(u0, u1, i, n), v = param(v0, v1, j, n), den = 0;
            gs_vec3 ref = gs_v3(0, 0, 0), got = gs_nurbs_surface_point(s, u, v);
            input_basis(du, u, fu);
            input_basis(dv, v, fv);
            for (b = 0; b < nv; b++)
                for (a = 0; a < nu; a++) {
                    double fw = fu[a] * fv[b] * (w ? w[a + b * nu] : 1);
                    ref = gs_v3_add(ref, gs_v3_scale(in[a + b * nu], fw));
                    den += fw;
                }
            if (!herm)
                ref = gs_v3_scale(ref, 1 / den);
            if (dist(ref, got) > worst)
                worst = dist(ref, got);
        }
    return worst;
}

/* ulps between two doubles of the same sign */
static double ulps(double a, double b)
{
    if (a == b)
        return 0;
    return fabs(a - b) / (nextafter(fabs(a), INFINITY) - fabs(a));
}

/* Write surf as a one-face model, read it back, compare. */
static void iges_roundtrip(const char *what, const gs_nurbs_surface *surf)
{
    gs_nurbs_model md, back;
    gs_nurbs_face f;
    gs_err e;
    char path[512];
    int i, j, ok = 1, rational = 0;
    double worst_ulps = 0;
    gs_nurbs_model_init(&md);
    gs_nurbs_model_init(&back);
    gs_nurbs_face_init(&f);
    snprintf(path, sizeof path, "%s/types.igs", gt_tmpdir());
    if (gs_nurbs_surface_copy(&f.surf, surf, &e) || gs_nurbs_model_add_face(&md, &f, &e) ||
        gs_iges_write(path, &md, &e) || gs_iges_read(path, &back, NULL, NULL, NULL, &e)) {
        gt_check(0, "%s: IGES round trip: %s", what, e.msg);
        goto done;
    }
    if (back.nfaces != 1) {
        gt_check(0, "%s: IGES read back %d faces, want 1", what, back.nfaces);
        goto done;
    }
    {
        const gs_nurbs_surface *s = &back.faces[0].surf;
        if (s->degree_u != surf->degree_u || s->degree_v != surf->degree_v ||
            s->ncp_u != surf->ncp_u || s->ncp_v != surf->ncp_v ||
            memcmp(s->knots_u, surf->knots_u, (size_t)s->nknots_u * sizeof(double)) ||
            memcmp(s->knots_v, surf->knots_v, (size_t)s->nknots_v * sizeof(double)))
            ok = 0;
        for (j = 0; ok && j < s->ncp_v; j++)
            for (i = 0; i < s->ncp_u; i++) {
                double w0, w1;
                gs_vec3 p0 = gs_nurbs_surface_get_point(surf, i, j, &w0);
                gs_vec3 p1 = gs_nurbs_surface_get_point(s, i, j, &w1);
                double d = ulps(p0.x, p1.x);
                if (ulps(p0.y, p1.y) > d)
                    d = ulps(p0.y, p1.y);
                if (ulps(p0.z, p1.z) > d)
                    d = ulps(p0.z, p1.z);
                if (w0 != w1)
                    ok = 0;
                if (w0 != 1)
                    rational = 1;
                if (d > worst_ulps)
                    worst_ulps = d;
            }
    }
    gt_check(ok && worst_ulps <= (rational ? 1 : 0),
             "%s: IGES round trip: degrees, sizes, knots, weights bit for bit: %s; points within "
             "%g ulp (tolerance %d, %s)",
             what, ok ? "yes" : "NO", worst_ulps, rational ? 1 : 0,
             rational ? "rational" : "non-rational");
done:
    gs_nurbs_model_release(&md);
    gs_nurbs_model_release(&back);
}

/* The curve as the u direction of a surface ruled to a translated copy (so that it can go through
 * IGES's 128; its u row 0 is the curve's points, knots and weights). */
static void curve_roundtrip(const char *what, const gs_nurbs_curve *c)
{
    gs_nurbs_surface s;
    gs_err e;
    int i, k;
    gs_nurbs_surface_init(&s);
    if (gs_nurbs_surface_alloc(&s, c->degree, 1, c->ncp, 2, &e)) {
        gt_check(0, "%s: alloc: %s", what, e.msg);
        return;
    }
    memcpy(s.knots_u, c->knots, (size_t)c->nknots * sizeof(double));
    for (i = 0; i < c->ncp; i++) {
        double w;
        gs_vec3 p = gs_nurbs_curve_get_point(c, i, &w);
        for (k = 0; k < 4; k++)
            s.cpw[4 * i + k] = c->cpw[4 * i + k];
        gs_nurbs_surface_set_point(&s, i, 1, gs_v3_add(p, gs_v3(0.25, 0.5, 1)), w);
    }
    iges_roundtrip(what, &s);
    gs_nurbs_surface_release(&s);
}

int main(void)
{
    uint64_t rng = 0x2a2a17u;
    gs_vec3 in[MAXIN * MAXIN];
    double w[MAXIN * MAXIN];
    double nonuni[] = {0, 0, 0, 0, 0.7, 1.1, 1.1, 2.5, 3, 3, 3, 3}; /* 8 points, degree 3 */
    double unclamped[] = {-1, -0.5, 0.25, 1, 1.5, 2.75, 3, 4.5, 5}; /* 6 points, degree 2 */
    gs_curve_def defs[] = {
        {GS_CURVE_HERMITE, 5, 0, NULL, 0, 0},
        {GS_CURVE_BEZIER, 6, 0, NULL, 0, 0},
        {GS_CURVE_BSPLINE_UNIFORM, 7, 3, NULL, 0, 0},
        {GS_CURVE_BSPLINE_UNIFORM, 8, 5, NULL, 0, 0},
        {GS_CURVE_BSPLINE, 8, 3, nonuni, 0, 0},
        {GS_CURVE_BSPLINE, 6, 2, unclamped, 0, 0},
        {GS_CURVE_NURBS, 8, 3, nonuni, 0, 0},
        {GS_CURVE_CATMULL_ROM, 7, 0, NULL, 0, 0},
        {GS_CURVE_BETA, 7, 0, NULL, 1, 0},
        {GS_CURVE_BETA, 7, 0, NULL, 2.5, 0},
        {GS_CURVE_BETA, 7, 0, NULL, 0.6, 8},
    };
    int nd = (int)(sizeof defs / sizeof defs[0]), k;
    gs_err e;
    for (k = 0; k < nd; k++) {
        gs_nurbs_curve c;
        const gs_curve_def *d = &defs[k];
        int nin = gs_curve_def_inputs(d), rat = d->type == GS_CURVE_NURBS;
        char what[128];
        double err;
        snprintf(what, sizeof what, "%s n=%d p=%d beta=(%g,%g)", gs_curve_type_name(d->type),
                 d->n, d->degree, d->beta1, d->beta2);
        fill_inputs(&rng, in, nin, w, rat ? nin : 0);
        gs_nurbs_curve_init(&c);
        if (gs_curve_def_to_nurbs(d, in, rat ? w : NULL, &c, &e)) {
            gt_check(0, "%s: %s", what, e.msg);
            continue;
        }
        err = curve_error(d, in, rat ? w : NULL, &c);
        gt_check(err <= TOL, "%s: %d NURBS points, degree %d: max |C - direct| = %.3g (tol %g)",
                 what, c.ncp, c.degree, err, TOL);
        curve_roundtrip(what, &c);
        gs_nurbs_curve_release(&c);
    }
    /* Hermite: the NURBS derivative at each node is the given tangent */
    {
        gs_nurbs_curve c;
        gs_vec3 der[2];
        double worst = 0;
        int i;
        fill_inputs(&rng, in, 8, w, 0);
        gs_nurbs_curve_init(&c);
        if (!gs_curve_def_to_nurbs(&defs[0], in, NULL, &c, &e)) {
            for (i = 0; i < 4; i++) {
                /* left-open spans: evaluate just inside each segment's start */
                gs_nurbs_curve_derivs(&c, i, 1, der, &e);
                if (dist(der[1], in[2 * i + 1]) > worst)
                    worst = dist(der[1], in[2 * i + 1]);
            }
            gs_nurbs_curve_derivs(&c, 4, 1, der, &e);
            if (dist(der[1], in[9]) > worst)
                worst = dist(der[1], in[9]);
            gt_check(worst <= TOL, "hermite: dC/du at the 5 nodes vs the given tangents: %.3g (tol %g)",
                     worst, TOL);
        }
        gs_nurbs_curve_release(&c);
    }
    /* bad definitions */
    {
        gs_nurbs_curve c;
        gs_curve_def bad1 = {GS_CURVE_CATMULL_ROM, 3, 0, NULL, 0, 0};
        gs_curve_def bad2 = {GS_CURVE_BETA, 5, 0, NULL, 0, 1};
        gs_curve_def bad3 = {GS_CURVE_BEZIER, 13, 0, NULL, 0, 0};
        gs_nurbs_curve_init(&c);
        gt_check(gs_curve_def_to_nurbs(&bad1, in, NULL, &c, &e) == GS_ERR_ARG,
                 "catmull-rom with 3 points refused: %s", e.msg);
        gt_check(gs_curve_def_to_nurbs(&bad2, in, NULL, &c, &e) == GS_ERR_ARG,
                 "beta1 = 0 refused: %s", e.msg);
        gt_check(gs_curve_def_to_nurbs(&bad3, in, NULL, &c, &e) == GS_ERR_ARG,
                 "bezier of degree 12 refused: %s", e.msg);
        gt_check(gs_curve_def_to_nurbs(&defs[7], in, w, &c, &e) == GS_ERR_ARG,
                 "weights on catmull-rom refused: %s", e.msg);
    }
    /* tensor-product surfaces */
    {
        static const int pairs[][2] = {{0, 0}, {1, 0}, {7, 10}, {2, 4}, {6, 6}, {8, 5}, {1, 3}};
        int np = (int)(sizeof pairs / sizeof pairs[0]);
        for (k = 0; k < np; k++) {
            const gs_curve_def *du = &defs[pairs[k][0]], *dv = &defs[pairs[k][1]];
            int nu = gs_curve_def_inputs(du), nv = gs_curve_def_inputs(dv);
            int rat = du->type == GS_CURVE_NURBS && dv->type == GS_CURVE_NURBS;
            gs_nurbs_surface s;
            char what[160];
            double err;
            snprintf(what, sizeof what, "surface %s x %s", gs_curve_type_name(du->type),
                     gs_curve_type_name(dv->type));
            fill_inputs(&rng, in, nu * nv, w, rat ? nu * nv : 0);
            gs_nurbs_surface_init(&s);
            if (gs_surface_def_to_nurbs(du, dv, in, rat ? w : NULL, &s, &e)) {
                gt_check(0, "%s: %s", what, e.msg);
                continue;
            }
            err = surface_error(du, dv, in, rat ? w : NULL, &s);
            gt_check(err <= TOL, "%s: %d x %d net: max |S - direct| over 41 x 41 = %.3g (tol %g)",
                     what, s.ncp_u, s.ncp_v, err, TOL);
            iges_roundtrip(what, &s);
            gs_nurbs_surface_release(&s);
        }
    }
    gt_cleanup_tmpdir();
    return gt_finish("test_curve_types");
}
