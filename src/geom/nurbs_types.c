/*
 * Curve and surface types of appendix 2A (Hermite, Bezier, uniform and non-uniform B-splines,
 * NURBS, Catmull-Rom, beta-splines) converted exactly to NURBS (include/grecosim/nurbs_types.h,
 * docs/modelling.md).
 *
 * Every type is a linear map from its input vectors to B-spline control points plus a knot
 * vector.  Each output point depends on at most four consecutive inputs, so the map is kept as
 * one short row per output point (map_row) and applied to homogeneous points, first along u,
 * then along v for a tensor-product surface.  The types that take weights have identity maps, so
 * the rational forms are exact; without weights every weight is set to exactly 1 (a Hermite
 * tangent is a vector and carries none; the other rows sum to 1 only to rounding).
 */
#include "grecosim/nurbs_types.h"

#include <math.h>
#include <stdlib.h>
#include <string.h>

#define MAP_MAX_TERMS 4    /* inputs one output point depends on, at most */
#define TYPES_MAX_INPUTS 1000000 /* inputs per direction, at most (bounds input-driven work) */

typedef struct map_row {
    int first;                 /* index of the first input used */
    int count;                 /* inputs used, 1..MAP_MAX_TERMS */
    double c[MAP_MAX_TERMS];   /* their coefficients */
} map_row;

typedef struct type_map {
    int degree;
    int nout;                  /* B-spline control points */
    map_row *rows;             /* nout rows */
    double *knots;             /* nout + degree + 1 */
} type_map;

static const char *const type_names[GS_CURVE_NTYPES] = {
    "hermite", "bezier", "uniform-bspline", "bspline", "nurbs", "catmull-rom", "beta"};

const char *gs_curve_type_name(gs_curve_type t)
{
    return (t >= 0 && t < GS_CURVE_NTYPES) ? type_names[t] : "?";
}

gs_curve_type gs_curve_type_parse(const char *name)
{
    int t;
    for (t = 0; t < GS_CURVE_NTYPES; t++)
        if (strcmp(name, type_names[t]) == 0)
            return (gs_curve_type)t;
    return GS_CURVE_NTYPES;
}

int gs_curve_def_inputs(const gs_curve_def *d)
{
    return d->type == GS_CURVE_HERMITE ? 2 * d->n : d->n;
}

static int type_takes_weights(gs_curve_type t)
{
    return t == GS_CURVE_BEZIER || t == GS_CURVE_BSPLINE_UNIFORM || t == GS_CURVE_BSPLINE ||
           t == GS_CURVE_NURBS;
}

static void map_release(type_map *m)
{
    free(m->rows);
    free(m->knots);
    m->rows = NULL;
    m->knots = NULL;
}

static void set_row(map_row *r, int first, int count, double c0, double c1, double c2, double c3)
{
    r->first = first;
    r->count = count;
    r->c[0] = c0;
    r->c[1] = c1;
    r->c[2] = c2;
    r->c[3] = c3;
}

/* Knots of a chain of nseg cubic Bezier segments on [0, nseg]: 0 x4, 1 x3, ..., nseg x4. */
static void bezier_chain_knots(double *k, int nseg)
{
    int i, j, n = 0;
    for (j = 0; j < 4; j++)
        k[n++] = 0;
    for (i = 1; i < nseg; i++)
        for (j = 0; j < 3; j++)
            k[n++] = i;
    for (j = 0; j < 4; j++)
        k[n++] = nseg;
}

/*
 * PURPOSE: The uniform cubic beta-spline's four segment basis functions in power form.
 * INPUT:   beta1 (bias), beta2 (tension).
 * OUTPUT:  a[r][k]: coefficient of t^k in b_{r-2}(t), r = 0..3 (Barsky's b_-2 .. b_1).
 * METHOD:  Barsky and Beatty (1983), with delta = 2 b1^3 + 4 b1^2 + 4 b1 + b2 + 2:
 *          b_-2 = 2 b1^3 (1-t)^3 / delta,
 *          b_-1 = [2 b1^3 t(t^2-3t+3) + 2 b1^2 (t^3-3t^2+2) + 2 b1 (t^3-3t+2) + b2 (2t^3-3t^2+1)] / delta,
 *          b_0  = [2 b1^2 t^2 (3-t) + 2 b1 t (3-t^2) + b2 t^2 (3-2t) + 2 (1-t^3)] / delta,
 *          b_1  = 2 t^3 / delta, expanded.
 */
static void beta_power(double b1, double b2, double a[4][4])
{
    double b1s = b1 * b1, b1c = b1s * b1, d = 2 * b1c + 4 * b1s + 4 * b1 + b2 + 2;
    double p[4][4] = {
        {2 * b1c, -6 * b1c, 6 * b1c, -2 * b1c},
        {4 * b1s + 4 * b1 + b2, 6 * b1c - 6 * b1, -6 * b1c - 6 * b1s - 3 * b2,
         2 * b1c + 2 * b1s + 2 * b1 + 2 * b2},
        {2, 6 * b1, 6 * b1s + 3 * b2, -2 * b1s - 2 * b1 - 2 * b2 - 2},
        {0, 0, 0, 2}};
    int r, k;
    for (r = 0; r < 4; r++)
        for (k = 0; k < 4; k++)
            a[r][k] = p[r][k] / d;
}

/*
 * PURPOSE: Build the linear map and knots of one definition.
 * INPUT:   d, checked here.
 * OUTPUT:  *m (caller releases with map_release).
 * METHOD:  the table in nurbs_types.h; cubic segments become Bezier segments by the Hermite
 *          relations B1 = P0 + T0/3, B2 = P1 - T1/3 (Catmull-Rom: T = (P(i+1) - P(i-1))/2) or
 *          power-to-Bernstein conversion (beta: B0 = a0, B1 = a0 + a1/3,
 *          B2 = a0 + 2 a1/3 + a2/3, B3 = a0 + a1 + a2 + a3).
 */
static gs_status build_map(const gs_curve_def *d, type_map *m, gs_err *err)
{
    int n = d->n, i, nseg = 0;
    const char *name = gs_curve_type_name(d->type);
    memset(m, 0, sizeof *m);
    if (d->type < 0 || d->type >= GS_CURVE_NTYPES)
        return gs_err_set(err, GS_ERR_ARG, "curve type: unknown (%d)", (int)d->type);
    if (n < 1 || n > TYPES_MAX_INPUTS)
        return gs_err_set(err, GS_ERR_ARG, "%s: %d points (1..%d)", name, n, TYPES_MAX_INPUTS);
    switch (d->type) {
    case GS_CURVE_HERMITE:
        if (n < 2)
            return gs_err_set(err, GS_ERR_ARG, "hermite: %d nodes, need at least 2", n);
        nseg = n - 1;
        m->degree = 3;
        m->nout = 3 * nseg + 1;
        break;
    case GS_CURVE_BEZIER:
        if (n < 2 || n > GS_NURBS_MAX_DEGREE + 1)
            return gs_err_set(err, GS_ERR_ARG, "bezier: %d points (2..%d: degree <= %d)", n,
                              GS_NURBS_MAX_DEGREE + 1, GS_NURBS_MAX_DEGREE);
        m->degree = n - 1;
        m->nout = n;
        break;
    case GS_CURVE_BSPLINE_UNIFORM:
    case GS_CURVE_BSPLINE:
    case GS_CURVE_NURBS:
        if (d->degree < 1 || d->degree > GS_NURBS_MAX_DEGREE)
            return gs_err_set(err, GS_ERR_ARG, "%s: degree %d (1..%d)", name, d->degree,
                              GS_NURBS_MAX_DEGREE);
        if (n < d->degree + 1)
            return gs_err_set(err, GS_ERR_ARG, "%s: %d points, degree %d needs at least %d", name,
                              n, d->degree, d->degree + 1);
        if (d->type != GS_CURVE_BSPLINE_UNIFORM && !d->knots)
            return gs_err_set(err, GS_ERR_ARG, "%s: no knots", name);
        m->degree = d->degree;
        m->nout = n;
        break;
    case GS_CURVE_CATMULL_ROM:
    case GS_CURVE_BETA:
        if (n < 4)
            return gs_err_set(err, GS_ERR_ARG, "%s: %d points, need at least 4", name, n);
        if (d->type == GS_CURVE_BETA &&
            !(d->beta1 > 0 && isfinite(d->beta1) && d->beta2 >= 0 && isfinite(d->beta2)))
            return gs_err_set(err, GS_ERR_ARG, "beta: beta1 = %g must be > 0, beta2 = %g >= 0",
                              d->beta1, d->beta2);
        nseg = n - 3;
        m->degree = 3;
        m->nout = 3 * nseg + 1;
        break;
    default:
        break;
    }
    m->rows = malloc((size_t)m->nout * sizeof *m->rows);
    m->knots = malloc((size_t)(m->nout + m->degree + 1) * sizeof *m->knots);
    if (!m->rows || !m->knots) {
        map_release(m);
        return gs_err_set(err, GS_ERR_NOMEM, "%s: out of memory", name);
    }
    switch (d->type) {
    case GS_CURVE_HERMITE:
        for (i = 0; i < nseg; i++) {
            set_row(&m->rows[3 * i], 2 * i, 1, 1, 0, 0, 0);
            set_row(&m->rows[3 * i + 1], 2 * i, 2, 1, 1.0 / 3.0, 0, 0);
            set_row(&m->rows[3 * i + 2], 2 * i + 2, 2, 1, -1.0 / 3.0, 0, 0);
        }
        set_row(&m->rows[3 * nseg], 2 * nseg, 1, 1, 0, 0, 0);
        bezier_chain_knots(m->knots, nseg);
        break;
    case GS_CURVE_CATMULL_ROM:
        for (i = 0; i < nseg; i++) {
            set_row(&m->rows[3 * i], i + 1, 1, 1, 0, 0, 0);
            set_row(&m->rows[3 * i + 1], i, 3, -1.0 / 6.0, 1, 1.0 / 6.0, 0);
            set_row(&m->rows[3 * i + 2], i + 1, 3, 1.0 / 6.0, 1, -1.0 / 6.0, 0);
        }
        set_row(&m->rows[3 * nseg], nseg + 1, 1, 1, 0, 0, 0);
        bezier_chain_knots(m->knots, nseg);
        break;
    case GS_CURVE_BETA: {
        double a[4][4], e[4];
        int r;
        beta_power(d->beta1, d->beta2, a);
        for (i = 0; i < nseg; i++) {
            map_row *r0 = &m->rows[3 * i], *r1 = r0 + 1, *r2 = r0 + 2;
            r0->first = r1->first = r2->first = i;
            r0->count = r1->count = r2->count = 4;
            for (r = 0; r < 4; r++) {
                r0->c[r] = a[r][0];
                r1->c[r] = a[r][0] + a[r][1] / 3.0;
                r2->c[r] = a[r][0] + (2.0 * a[r][1] + a[r][2]) / 3.0;
            }
        }
        /* the last end point, b_r(1) = sum of the coefficients */
        for (r = 0; r < 4; r++)
            e[r] = a[r][0] + a[r][1] + a[r][2] + a[r][3];
        set_row(&m->rows[3 * nseg], nseg - 1, 4, e[0], e[1], e[2], e[3]);
        bezier_chain_knots(m->knots, nseg);
        break;
    }
    case GS_CURVE_BEZIER:
        for (i = 0; i < n; i++) {
            set_row(&m->rows[i], i, 1, 1, 0, 0, 0);
            m->knots[i] = 0;
            m->knots[n + i] = 1;
        }
        break;
    case GS_CURVE_BSPLINE_UNIFORM:
        for (i = 0; i < n; i++)
            set_row(&m->rows[i], i, 1, 1, 0, 0, 0);
        for (i = 0; i < n + m->degree + 1; i++)
            m->knots[i] = i - m->degree;
        break;
    default: /* BSPLINE, NURBS: the identity with the given knots (checked by the caller) */
        for (i = 0; i < n; i++)
            set_row(&m->rows[i], i, 1, 1, 0, 0, 0);
        memcpy(m->knots, d->knots, (size_t)(n + m->degree + 1) * sizeof *m->knots);
        break;
    }
    return GS_OK;
}

static gs_status check_weights(const gs_curve_def *d, const double *weights, gs_err *err)
{
    if (weights && !type_takes_weights(d->type))
        return gs_err_set(err, GS_ERR_ARG,
                          "%s: weights are only for bezier, uniform-bspline, bspline and nurbs",
                          gs_curve_type_name(d->type));
    return GS_OK;
}

/* Homogeneous input i: (w p, w). */
static void hom_input(const gs_vec3 *in, const double *weights, size_t i, double h[4])
{
    double w = weights ? weights[i] : 1.0;
    h[0] = w * in[i].x;
    h[1] = w * in[i].y;
    h[2] = w * in[i].z;
    h[3] = w;
}

gs_status gs_curve_def_to_nurbs(const gs_curve_def *d, const gs_vec3 *in, const double *weights,
                                gs_nurbs_curve *out, gs_err *err)
{
    type_map m;
    gs_nurbs_curve c;
    gs_status st;
    int i, k, j;
    if ((st = check_weights(d, weights, err)) != GS_OK)
        return st;
    if ((st = build_map(d, &m, err)) != GS_OK)
        return st;
    gs_nurbs_curve_init(&c);
    if ((st = gs_nurbs_curve_alloc(&c, m.degree, m.nout, err)) != GS_OK)
        goto done;
    memcpy(c.knots, m.knots, (size_t)c.nknots * sizeof *c.knots);
    for (i = 0; i < m.nout; i++) {
        const map_row *r = &m.rows[i];
        double acc[4] = {0, 0, 0, 0}, h[4];
        for (j = 0; j < r->count; j++) {
            hom_input(in, weights, (size_t)(r->first + j), h);
            for (k = 0; k < 4; k++)
                acc[k] += r->c[j] * h[k];
        }
        if (!weights)
            acc[3] = 1; /* Hermite tangents carry no weight; the others' sums are 1 to rounding */
        memcpy(&c.cpw[4 * i], acc, sizeof acc);
    }
    if ((st = gs_nurbs_curve_check(&c, err)) != GS_OK)
        goto done;
    gs_nurbs_curve_release(out);
    *out = c;
    gs_nurbs_curve_init(&c);
done:
    gs_nurbs_curve_release(&c);
    map_release(&m);
    return st;
}

gs_status gs_surface_def_to_nurbs(const gs_curve_def *du, const gs_curve_def *dv,
                                  const gs_vec3 *in, const double *weights,
                                  gs_nurbs_surface *out, gs_err *err)
{
    type_map mu, mv;
    gs_nurbs_surface s;
    gs_status st;
    double *mid = NULL; /* u mapped, v not yet: nout_u x nin_v homogeneous points */
    int nin_u = gs_curve_def_inputs(du), nin_v = gs_curve_def_inputs(dv), i, j, k, t;
    if ((st = check_weights(du, weights, err)) != GS_OK ||
        (st = check_weights(dv, weights, err)) != GS_OK)
        return st;
    if ((st = build_map(du, &mu, err)) != GS_OK)
        return st;
    if ((st = build_map(dv, &mv, err)) != GS_OK) {
        map_release(&mu);
        return st;
    }
    gs_nurbs_surface_init(&s);
    if ((double)mu.nout * nin_v > 1e8 || (double)mu.nout * mv.nout > 1e8) {
        st = gs_err_set(err, GS_ERR_RANGE, "surface: %d x %d control points is too many",
                        mu.nout, mv.nout);
        goto done;
    }
    mid = malloc((size_t)mu.nout * (size_t)nin_v * 4 * sizeof *mid);
    if (!mid) {
        st = gs_err_set(err, GS_ERR_NOMEM, "surface: out of memory");
        goto done;
    }
    for (j = 0; j < nin_v; j++)
        for (i = 0; i < mu.nout; i++) {
            const map_row *r = &mu.rows[i];
            double *acc = &mid[4 * ((size_t)i + (size_t)j * mu.nout)], h[4];
            acc[0] = acc[1] = acc[2] = acc[3] = 0;
            for (t = 0; t < r->count; t++) {
                hom_input(in, weights, (size_t)(r->first + t) + (size_t)j * nin_u, h);
                for (k = 0; k < 4; k++)
                    acc[k] += r->c[t] * h[k];
            }
        }
    if ((st = gs_nurbs_surface_alloc(&s, mu.degree, mv.degree, mu.nout, mv.nout, err)) != GS_OK)
        goto done;
    memcpy(s.knots_u, mu.knots, (size_t)s.nknots_u * sizeof *s.knots_u);
    memcpy(s.knots_v, mv.knots, (size_t)s.nknots_v * sizeof *s.knots_v);
    for (j = 0; j < mv.nout; j++) {
        const map_row *r = &mv.rows[j];
        for (i = 0; i < mu.nout; i++) {
            double *acc = &s.cpw[4 * ((size_t)i + (size_t)j * mu.nout)];
            acc[0] = acc[1] = acc[2] = acc[3] = 0;
            for (t = 0; t < r->count; t++) {
                const double *h = &mid[4 * ((size_t)i + (size_t)(r->first + t) * mu.nout)];
                for (k = 0; k < 4; k++)
                    acc[k] += r->c[t] * h[k];
            }
            if (!weights)
                acc[3] = 1;
        }
    }
    if ((st = gs_nurbs_surface_check(&s, err)) != GS_OK)
        goto done;
    gs_nurbs_surface_release(out);
    *out = s;
    gs_nurbs_surface_init(&s);
done:
    free(mid);
    gs_nurbs_surface_release(&s);
    map_release(&mu);
    map_release(&mv);
    return st;
}
