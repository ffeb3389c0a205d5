/*
 * IGES 5.3 import: entities to a trimmed NURBS model (gs_iges_read).  The file structure (records,
 * sections, Global, Directory Entries, parameters) is read by src/io/iges_lex.c.
 *
 * Entities (IGES 5.3 chapter 4; docs/iges.md has the subset and the tolerated variants):
 *   128 rational B-spline surface (u index fastest; its parameter range U0..U1 x V0..V1 cut out of
 *       the knot domain when smaller), 126 rational B-spline curve, 110 line, 100 circular arc,
 *       102 composite curve, 106 copious data (forms 1, 2, 11, 12, 63) as curves;
 *   142 curve on a parametric surface (its parameter-space curve BPTR is used; when there is only
 *       the model-space curve CPTR, it is projected to parameter space by point inversion,
 *       The NURBS Book section 6.1, as a polyline);
 *   144 trimmed surface (N1 = 0: the outer boundary is the domain's), 143 bounded surface with
 *       its 141 boundaries, the B-rep set 186 -> 514 -> 510 -> 508 -> 504 / 502;
 *   124 transformation matrices (chains of them) applied to model-space geometry, 314 colours as
 *       materials.
 * A 128 is rendered on its own only when it is visible (status BB = 00), not physically dependent
 * (DD = 00 or 02) and not the base of a face already read.  Coordinates are scaled to metres by
 * the Global section's unit and model space scale.
 */
#include "iges_int.h"
#include "grecosim/file.h"

#include <float.h>
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#define IG_MAX_DEPTH 32        /* nesting of composite curves and transformation chains */
#define IG_MAX_NET 20000000L   /* control points of one surface, at most */
/* Curves and faces made by expanding references (a composite curve may list the same child any
 * number of times, a shell the same face), counted as they are made: at most this many per
 * directory entry of the file, plus IG_EXPAND_BASE (docs/limits.md). */
#define IG_EXPAND_PER_DE 64L
#define IG_EXPAND_BASE 10000L
#define IG_KNOT_FIX_TOL 1e-9   /* knot decreases up to this fraction of the knot range are fixed */
#define IG_GAP_WARN 1e-4       /* loop gaps above this fraction of the domain are warned about */
#define IG_PROJ_WARN 1e-3      /* projected curves farther than this fraction of the surface size */
#define IG_PROJ_MIN 17         /* samples of a projected model-space curve, at least */
#define IG_PROJ_MAX 1025       /* and at most */
#define IG_PROJ_RESTARTS 16    /* grid restarts of the point inversion per curve, at most */

typedef struct ig_xf {
    double r[3][3]; /* x' = r x + t */
    double t[3];
} ig_xf;

typedef struct ig_clist {
    int n, cap;
    gs_nurbs_curve *c;
} ig_clist;

typedef struct ig_reader {
    ig_file f;
    gs_nurbs_model *md;
    gs_iges_info info;
    int *mat_of;       /* per DE: material id of a 314, -1 not yet */
    int skip;          /* the face being read cannot be rendered (reason in why) */
    char why[256];
    long expanded;     /* curves and faces made so far (IG_EXPAND_PER_DE) */
} ig_reader;

/* The status of a failed call reported through ig_error: GS_ERR_NOMEM stays GS_ERR_NOMEM (the
 * file is not at fault), anything else is the parse error e. */
static gs_status keep_nomem(gs_status st, gs_status e) { return st == GS_ERR_NOMEM ? st : e; }

/* "FILE:LINE: entity T (DE N): MSG" for a failed check of entity i; its status, but
 * GS_ERR_NOMEM stays GS_ERR_NOMEM (the file is not at fault). */
static gs_status sub_error(ig_reader *r, int i, gs_status st, const char *msg)
{
    gs_status e = ig_error(&r->f, r->f.de[i].line, "entity %d (DE %ld): %s", r->f.de[i].type, ig_seq(i), msg);
    return st == GS_ERR_NOMEM ? st : e;
}

/* Count one curve or face made from the file; an error beyond the expansion limit. */
static gs_status count_expansion(ig_reader *r, int i)
{
    long cap = IG_EXPAND_PER_DE * (long)r->f.nde + IG_EXPAND_BASE;
    if (++r->expanded > cap)
        return ig_error(&r->f, r->f.de[i].line,
                        "DE %ld: references expand to more than %ld curves and faces (limit: %ld per entity + %ld)",
                        ig_seq(i), cap, IG_EXPAND_PER_DE, IG_EXPAND_BASE);
    return GS_OK;
}

/* ---------------------------------------------------------------- small helpers ---- */

static void clist_free(ig_clist *l)
{
    int k;
    for (k = 0; k < l->n; k++)
        gs_nurbs_curve_release(&l->c[k]);
    free(l->c);
    l->c = NULL;
    l->n = l->cap = 0;
}

/* Append c (taken over, re-init'ed). */
static gs_status clist_push(ig_reader *r, ig_clist *l, gs_nurbs_curve *c)
{
    if (l->n == l->cap) {
        int nc = l->cap ? 2 * l->cap : 8;
        gs_nurbs_curve *n = realloc(l->c, (size_t)nc * sizeof *n);
        if (!n)
            return gs_err_set(r->f.err, GS_ERR_NOMEM, "%s: out of memory", r->f.path);
        l->c = n;
        l->cap = nc;
    }
    l->c[l->n++] = *c;
    gs_nurbs_curve_init(c);
    return GS_OK;
}

static void skip_face(ig_reader *r, const char *why)
{
    if (!r->skip) {
        r->skip = 1;
        snprintf(r->why, sizeof r->why, "%s", why);
    }
}

static const char *type_name(int t)
{
    switch (t) {
    case 100: return "circular arc";
    case 102: return "composite curve";
    case 104: return "conic arc";
    case 106: return "copious data";
    case 108: return "plane";
    case 110: return "line";
    case 112: return "parametric spline curve";
    case 114: return "parametric spline surface";
    case 118: return "ruled surface";
    case 120: return "surface of revolution";
    case 122: return "tabulated cylinder";
    case 126: return "rational B-spline curve";
    case 128: return "rational B-spline surface";
    case 130: return "offset curve";
    case 140: return "offset surface";
    case 190: return "plane surface";
    case 192: return "right circular cylindrical surface";
    case 194: return "right circular conical surface";
    case 196: return "spherical surface";
    case 198: return "toroidal surface";
    default: return "entity";
    }
}

static void xf_identity(ig_xf *x)
{
    memset(x, 0, sizeof *x);
    x->r[0][0] = x->r[1][1] = x->r[2][2] = 1;
}

/* out = a(b(.)) */
static void xf_compose(const ig_xf *a, const ig_xf *b, ig_xf *out)
{
    ig_xf o;
    int i, j, k;
    for (i = 0; i < 3; i++) {
        for (j = 0; j < 3; j++) {
            o.r[i][j] = 0;
            for (k = 0; k < 3; k++)
                o.r[i][j] += a->r[i][k] * b->r[k][j];
        }
        o.t[i] = a->t[i];
        for (k = 0; k < 3; k++)
            o.t[i] += a->r[i][k] * b->t[k];
    }
    *out = o;
}

/* The transformation of entity i (its chain of 124s), identity when none. */
static gs_status entity_xform(ig_reader *r, int i, ig_xf *out)
{
    ig_file *f = &r->f;
    int depth = 0, cur = i;
    gs_status st;
    xf_identity(out);
    while (f->de[cur].xform) {
        int m = (int)((f->de[cur].xform - 1) / 2), k;
        ig_xf x;
        if (++depth > IG_MAX_DEPTH)
            return ig_error(f, f->de[i].line, "DE %ld: transformation matrix chain longer than %d (a loop?)",
                            ig_seq(i), IG_MAX_DEPTH);
        if (f->de[m].type != 124)
            return ig_error(f, f->de[cur].line, "DE %ld: transformation matrix pointer %ld is entity %d, not 124",
                            ig_seq(cur), ig_seq(m), f->de[m].type);
        if ((st = ig_params(f, m)))
            return st;
        for (k = 0; k < 12; k++) {
            double v;
            if ((st = ig_real(f, m, k + 1, &v)))
                return st;
            if (k % 4 == 3)
                x.t[k / 4] = v;
            else
                x.r[k / 4][k % 4] = v;
        }
        xf_compose(&x, out, out); /* the parent's matrix applies after the child's */
        cur = m;
    }
    return GS_OK;
}

/* Homogeneous points: (w p, w) -> (w (s (R p + t)), w). */
static void xf_points(const ig_xf *x, double s, double *cpw, long n)
{
    long k;
    for (k = 0; k < n; k++) {
        double *p = cpw + 4 * k, w = p[3], q[3];
        int i;
        for (i = 0; i < 3; i++)
            q[i] = s * (x->r[i][0] * p[0] + x->r[i][1] * p[1] + x->r[i][2] * p[2] + x->t[i] * w);
        p[0] = q[0];
        p[1] = q[1];
        p[2] = q[2];
    }
}

/* Knots: finite (already), nondecreasing; decreases up to IG_KNOT_FIX_TOL of the range are set
 * equal with a warning. */
static gs_status fix_knots(ig_reader *r, int i, int k0, double *kn, int n, const char *what)
{
    double lo = kn[0], hi = kn[n - 1], tol, worst = 0;
    int j, fixed = 0;
    tol = IG_KNOT_FIX_TOL * fmax(fabs(hi - lo), fmax(fabs(lo), fabs(hi)));
    for (j = 1; j < n; j++)
        if (kn[j] < kn[j - 1]) {
            double d = kn[j - 1] - kn[j];
            if (!(d <= tol))
                return ig_perr(&r->f, i, k0 + j, "%s knot %d (%.17g) is below the one before (%.17g)", what, j, kn[j],
                               kn[j - 1]);
            if (d > worst)
                worst = d;
            kn[j] = kn[j - 1];
            fixed++;
        }
    if (fixed)
        ig_warn(&r->f, ig_pline(&r->f, i, k0), "entity %d (DE %ld): %s knot vector decreases by up to %.3g at %d "
                                               "place(s): set nondecreasing", r->f.de[i].type, ig_seq(i), what, worst,
                fixed);
    return GS_OK;
}

/* Read n reals from parameter k0 on. */
static gs_status reals(ig_reader *r, int i, int k0, long n, double *out)
{
    long k;
    gs_status st;
    for (k = 0; k < n; k++)
        if ((st = ig_real(&r->f, i, (int)(k0 + k), &out[k])))
            return st;
    return GS_OK;
}

static gs_status need_params(ig_reader *r, int i, long long total, const char *what)
{
    if (r->f.de[i].ntok - 1 < total)
        return ig_error(&r->f, ig_pline(&r->f, i, r->f.de[i].ntok - 1), "entity %d (DE %ld): %s needs %lld parameters, "
                                                                      "the entity has %d (wrong count?)",
                        r->f.de[i].type, ig_seq(i), what, total, r->f.de[i].ntok - 1);
    return GS_OK;
}

/* ---------------------------------------------------------------- surfaces ---- */

/* Entity 128 into s (init'ed), in metres.  Other surface types: r->skip. */
static gs_status read_surface(ig_reader *r, int i, gs_nurbs_surface *s)
{
    ig_file *f = &r->f;
    long K1, K2, M1, M2, prop3, nku, nkv, ncp, k;
    long long total;
    int kw;
    double dom[4], rng[4];
    ig_xf xf;
    gs_err e;
    gs_status st;
    if (f->de[i].type != 128) {
        char why[128];
        snprintf(why, sizeof why, "its surface DE %ld is entity %d (%s), not supported", ig_seq(i), f->de[i].type,
                 type_name(f->de[i].type));
        skip_face(r, why);
        return GS_OK;
    }
    if ((st = ig_params(f, i)))
        return st;
    if ((st = ig_int(f, i, 1, &K1)) || (st = ig_int(f, i, 2, &K2)) || (st = ig_int(f, i, 3, &M1)) ||
        (st = ig_int(f, i, 4, &M2)) || (st = ig_int(f, i, 7, &prop3)))
        return st;
    if (M1 < 1 || M1 > GS_NURBS_MAX_DEGREE || M2 < 1 || M2 > GS_NURBS_MAX_DEGREE)
        return ig_perr(f, i, M1 < 1 || M1 > GS_NURBS_MAX_DEGREE ? 3 : 4, "degrees (%ld, %ld) outside 1..%d", M1, M2,
                       GS_NURBS_MAX_DEGREE);
    if (K1 < M1 || K2 < M2)
        return ig_perr(f, i, K1 < M1 ? 1 : 2, "upper indices (%ld, %ld) below the degrees (%ld, %ld)", K1, K2, M1, M2);
    if ((K1 + 1) * (K2 + 1) > IG_MAX_NET || K1 > IG_MAX_NET || K2 > IG_MAX_NET)
        return ig_perr(f, i, 1, "control net %ld x %ld is too large", K1 + 1, K2 + 1);
    nku = K1 + M1 + 2;
    nkv = K2 + M2 + 2;
    ncp = (K1 + 1) * (K2 + 1);
    total = 9 + nku + nkv + 4LL * ncp + 4;
    if ((st = need_params(r, i, total, "a 128 of this size")))
        return st;
    if ((st = gs_nurbs_surface_alloc(s, (int)M1, (int)M2, (int)(K1 + 1), (int)(K2 + 1), &e)))
        return keep_nomem(st, ig_error(f, f->de[i].line, "entity 128 (DE %ld): %s", ig_seq(i), e.msg));
    kw = 10;
    if ((st = reals(r, i, kw, nku, s->knots_u)) || (st = fix_knots(r, i, kw, s->knots_u, (int)nku, "u")))
        return st;
    kw += (int)nku;
    if ((st = reals(r, i, kw, nkv, s->knots_v)) || (st = fix_knots(r, i, kw, s->knots_v, (int)nkv, "v")))
        return st;
    kw += (int)nkv;
    for (k = 0; k < ncp; k++) {
        double w, p[3];
        if ((st = ig_real(f, i, (int)(kw + k), &w)))
            return st;
        if (prop3 == 1)
            w = 1; /* polynomial: the weights are not used */
        else if (!(w > 0))
            return ig_perr(f, i, (int)(kw + k), "weight %.17g of control point %ld is not positive", w, k);
        if ((st = reals(r, i, (int)(kw + ncp + 3 * k), 3, p)))
            return st;
        s->cpw[4 * k + 0] = w * p[0];
        s->cpw[4 * k + 1] = w * p[1];
        s->cpw[4 * k + 2] = w * p[2];
        s->cpw[4 * k + 3] = w;
        if (!isfinite(s->cpw[4 * k]) || !isfinite(s->cpw[4 * k + 1]) || !isfinite(s->cpw[4 * k + 2]))
            return ig_perr(f, i, (int)(kw + ncp + 3 * k), "control point %ld overflows", k);
    }
    kw += (int)(4 * ncp);
    if ((st = reals(r, i, kw, 4, rng)))
        return st;
    if ((st = entity_xform(r, i, &xf)))
        return st;
    xf_points(&xf, f->to_m, s->cpw, ncp);
    for (k = 0; k < 4 * ncp; k++)
        if (!isfinite(s->cpw[k]))
            return ig_error(f, f->de[i].line, "entity 128 (DE %ld): control points overflow in metres", ig_seq(i));
    if ((st = gs_nurbs_surface_check(s, &e)))
        return keep_nomem(st, ig_error(f, f->de[i].line, "entity 128 (DE %ld): %s", ig_seq(i), e.msg));
    /* the parameter range U0..U1 x V0..V1: cut out of the knot domain when it lies inside it */
    gs_nurbs_surface_domain(s, &dom[0], &dom[1], &dom[2], &dom[3]);
    for (k = 0; k < 2; k++) {
        double a = dom[2 * k], b = dom[2 * k + 1], u0 = rng[2 * k], u1 = rng[2 * k + 1], eps = 1e-12 * (b - a);
        gs_nurbs_dir dir = k == 0 ? GS_NURBS_U : GS_NURBS_V;
        gs_nurbs_surface tmp;
        if (fabs(u0 - a) <= eps && fabs(u1 - b) <= eps)
            continue;
        if (!(u0 >= a - eps && u1 <= b + eps && u0 < u1)) {
            ig_warn(f, ig_pline(f, i, kw + 2 * (int)k), "entity 128 (DE %ld): parameter range [%.17g, %.17g] in %c is "
                                                        "not inside the knot domain [%.17g, %.17g]: the domain is used",
                    ig_seq(i), u0, u1, k ? 'v' : 'u', a, b);
            continue;
        }
        gs_nurbs_surface_init(&tmp);
        if (u0 > a + eps && (st = gs_nurbs_surface_split(&tmp, s, s, dir, u0, &e)))
            return keep_nomem(st, ig_error(f, f->de[i].line, "entity 128 (DE %ld): cutting the parameter range: %s", ig_seq(i), e.msg));
        if (u1 < b - eps && (st = gs_nurbs_surface_split(s, &tmp, s, dir, u1, &e))) {
            gs_nurbs_surface_release(&tmp);
            return keep_nomem(st, ig_error(f, f->de[i].line, "entity 128 (DE %ld): cutting the parameter range: %s", ig_seq(i), e.msg));
        }
        gs_nurbs_surface_release(&tmp);
    }
    return GS_OK;
}

/* ---------------------------------------------------------------- curves ---- */

/* Model-space (space 0: transformed, in metres) or parameter-space (space 1: transformed in
 * (u, v), z dropped) curve from the homogeneous points the entity defines. */
static gs_status place_curve(ig_reader *r, int i, int param_space, gs_nurbs_curve *c)
{
    ig_xf xf;
    gs_err e;
    gs_status st;
    int k;
    if ((st = entity_xform(r, i, &xf)))
        return st;
    xf_points(&xf, param_space ? 1.0 : r->f.to_m, c->cpw, c->ncp);
    if (param_space)
        for (k = 0; k < c->ncp; k++)
            c->cpw[4 * k + 2] = 0;
    for (k = 0; k < 4 * c->ncp; k++)
        if (!isfinite(c->cpw[k]))
            return ig_error(&r->f, r->f.de[i].line, "entity %d (DE %ld): control points overflow", r->f.de[i].type,
                            ig_seq(i));
    if ((st = gs_nurbs_curve_check(c, &e)))
        return sub_error(r, i, st, e.msg);
    return GS_OK;
}

static gs_status read_126(ig_reader *r, int i, gs_nurbs_curve *c)
{
    ig_file *f = &r->f;
    long K, M, prop3, nk, k;
    double rng[2], a, b, eps;
    int kw = 7;
    gs_err e;
    gs_status st;
    if ((st = ig_int(f, i, 1, &K)) || (st = ig_int(f, i, 2, &M)) || (st = ig_int(f, i, 5, &prop3)))
        return st;
    if (M < 1 || M > GS_NURBS_MAX_DEGREE)
        return ig_perr(f, i, 2, "degree %ld outside 1..%d", M, GS_NURBS_MAX_DEGREE);
    if (K < M || K > IG_MAX_NET)
        return ig_perr(f, i, 1, "upper index %ld below the degree %ld or too large", K, M);
    nk = K + M + 2;
    if ((st = need_params(r, i, 6 + nk + 4 * (K + 1) + 2, "a 126 of this size")))
        return st;
    if ((st = gs_nurbs_curve_alloc(c, (int)M, (int)(K + 1), &e)))
        return keep_nomem(st, ig_error(f, f->de[i].line, "entity 126 (DE %ld): %s", ig_seq(i), e.msg));
    if ((st = reals(r, i, kw, nk, c->knots)) || (st = fix_knots(r, i, kw, c->knots, (int)nk, "curve")))
        return st;
    kw += (int)nk;
    for (k = 0; k <= K; k++) {
        double w, p[3];
        if ((st = ig_real(f, i, (int)(kw + k), &w)))
            return st;
        if (prop3 == 1)
            w = 1;
        else if (!(w > 0))
            return ig_perr(f, i, (int)(kw + k), "weight %.17g of control point %ld is not positive", w, k);
        if ((st = reals(r, i, (int)(kw + K + 1 + 3 * k), 3, p)))
            return st;
        c->cpw[4 * k + 0] = w * p[0];
        c->cpw[4 * k + 1] = w * p[1];
        c->cpw[4 * k + 2] = w * p[2];
        c->cpw[4 * k + 3] = w;
    }
    kw += (int)(4 * (K + 1));
    if ((st = reals(r, i, kw, 2, rng)))
        return st;
    if ((st = gs_nurbs_curve_check(c, &e)))
        return keep_nomem(st, ig_error(f, f->de[i].line, "entity 126 (DE %ld): %s", ig_seq(i), e.msg));
    gs_nurbs_curve_domain(c, &a, &b);
    eps = 1e-12 * (b - a);
    if (fabs(rng[0] - a) > eps || fabs(rng[1] - b) > eps) {
        if (rng[0] >= a - eps && rng[1] <= b + eps && rng[0] < rng[1]) {
            gs_nurbs_curve tmp;
            gs_nurbs_curve_init(&tmp);
            if (rng[0] > a + eps && (st = gs_nurbs_curve_split(&tmp, c, c, rng[0], &e)))
                return keep_nomem(st, ig_error(f, f->de[i].line, "entity 126 (DE %ld): cutting the range: %s", ig_seq(i), e.msg));
            if (rng[1] < b - eps && (st = gs_nurbs_curve_split(c, &tmp, c, rng[1], &e))) {
                gs_nurbs_curve_release(&tmp);
                return keep_nomem(st, ig_error(f, f->de[i].line, "entity 126 (DE %ld): cutting the range: %s", ig_seq(i), e.msg));
            }
            gs_nurbs_curve_release(&tmp);
        } else {
            ig_warn(f, ig_pline(f, i, kw), "entity 126 (DE %ld): parameter range [%.17g, %.17g] is not inside the "
                                           "knot domain [%.17g, %.17g]: the domain is used",
                    ig_seq(i), rng[0], rng[1], a, b);
        }
    }
    return GS_OK;
}

static gs_status read_110(ig_reader *r, int i, gs_nurbs_curve *c)
{
    double p[6];
    gs_err e;
    gs_status st;
    if ((st = reals(r, i, 1, 6, p)))
        return st;
    if ((st = gs_nurbs_curve_line(c, gs_v3(p[0], p[1], p[2]), gs_v3(p[3], p[4], p[5]), &e)))
        return keep_nomem(st, ig_error(&r->f, r->f.de[i].line, "entity 110 (DE %ld): %s", ig_seq(i), e.msg));
    return GS_OK;
}

static gs_status read_100(ig_reader *r, int i, gs_nurbs_curve *c)
{
    double p[7], rad, a0, a1, r1;
    gs_err e;
    gs_status st;
    if ((st = reals(r, i, 1, 7, p)))
        return st;
    rad = hypot(p[3] - p[1], p[4] - p[2]);
    r1 = hypot(p[5] - p[1], p[6] - p[2]);
    if (!(rad > 0) || !isfinite(rad))
        return ig_perr(&r->f, i, 4, "circular arc of radius 0");
    if (fabs(r1 - rad) > 1e-6 * rad)
        ig_warn(&r->f, ig_pline(&r->f, i, 6), "entity 100 (DE %ld): end point %.9g from the centre, start %.9g: the "
                                              "start's radius is used", ig_seq(i), r1, rad);
    a0 = atan2(p[4] - p[2], p[3] - p[1]);
    a1 = atan2(p[6] - p[2], p[5] - p[1]);
    if (hypot(p[5] - p[3], p[6] - p[4]) <= 1e-12 * rad)
        a1 = a0 + 2 * GS_PI; /* full circle */
    else
        while (a1 <= a0)
            a1 += 2 * GS_PI;
    if ((st = gs_nurbs_curve_arc(c, gs_v3(p[1], p[2], p[0]), gs_v3(1, 0, 0), gs_v3(0, 1, 0), rad, a0, a1, &e)))
        return keep_nomem(st, ig_error(&r->f, r->f.de[i].line, "entity 100 (DE %ld): %s", ig_seq(i), e.msg));
    return GS_OK;
}

/* 106 copious data, forms 1, 2, 11, 12, 63: a polyline. */
static gs_status read_106(ig_reader *r, int i, gs_nurbs_curve *c)
{
    ig_file *f = &r->f;
    long ip, n, k;
    double zt = 0;
    int k0, stride;
    gs_err e;
    gs_status st;
    if ((st = ig_int(f, i, 1, &ip)) || (st = ig_int(f, i, 2, &n)))
        return st;
    if (ip < 1 || ip > 3)
        return ig_perr(f, i, 1, "interpretation flag %ld is not 1, 2 or 3", ip);
    if (n < 2 || n > IG_MAX_NET)
        return ig_perr(f, i, 2, "%ld points (at least 2)", n);
    if (ip == 1) {
        if ((st = ig_real(f, i, 3, &zt)))
            return st;
        k0 = 4;
        stride = 2;
    } else {
        k0 = 3;
        stride = ip == 2 ? 3 : 6;
    }
    if ((st = need_params(r, i, k0 - 1 + (long long)stride * n, "this copious data")))
        return st;
    if ((st = gs_nurbs_curve_alloc(c, 1, (int)n, &e)))
        return keep_nomem(st, ig_error(f, f->de[i].line, "entity 106 (DE %ld): %s", ig_seq(i), e.msg));
    for (k = 0; k < n; k++) {
        double p[3] = {0, 0, zt};
        if ((st = reals(r, i, (int)(k0 + stride * k), ip == 1 ? 2 : 3, p)))
            return st;
        gs_nurbs_curve_set_point(c, (int)k, gs_v3(p[0], p[1], p[2]), 1);
    }
    return GS_OK;
}

/* The curve entity i as one or more curves appended to out.  Unsupported types: r->skip. */
static gs_status read_curve(ig_reader *r, int i, int param_space, ig_clist *out, int depth)
{
    ig_file *f = &r->f;
    ig_de *d = &f->de[i];
    gs_nurbs_curve c;
    gs_status st;
    if (depth > IG_MAX_DEPTH)
        return ig_error(f, d->line, "DE %ld: curves nested deeper than %d (a loop?)", ig_seq(i), IG_MAX_DEPTH);
    if ((st = ig_params(f, i)))
        return st;
    d->used = 1;
    if (d->type == 102) {
        long n, k;
        if ((st = ig_int(f, i, 1, &n)))
            return st;
        if (n < 0 || n > d->ntok)
            return ig_perr(f, i, 1, "%ld curves, but the entity has %d parameters", n, d->ntok - 1);
        if ((st = need_params(r, i, 1 + n, "this composite curve")))
            return st;
        if (d->busy)
            return ig_error(f, d->line, "DE %ld: composite curve contains itself", ig_seq(i));
        d->busy = 1;
        for (k = 0; k < n && !r->skip; k++) {
            int ci;
            if ((st = ig_ptr(f, i, (int)(2 + k), 0, &ci)) || (st = read_curve(r, ci, param_space, out, depth + 1))) {
                d->busy = 0;
                return st;
            }
        }
        d->busy = 0;
        return GS_OK;
    }
    gs_nurbs_curve_init(&c);
    switch (d->type) {
    case 126: st = read_126(r, i, &c); break;
    case 110: st = read_110(r, i, &c); break;
    case 100: st = read_100(r, i, &c); break;
    case 106:
        if (d->form == 1 || d->form == 2 || d->form == 11 || d->form == 12 || d->form == 63) {
            st = read_106(r, i, &c);
            break;
        }
        /* fall through */
    default: {
        char why[160];
        snprintf(why, sizeof why, "curve DE %ld is entity %d form %d (%s), not supported", ig_seq(i), d->type, d->form,
                 type_name(d->type));
        skip_face(r, why);
        return GS_OK;
    }
    }
    if (!st)
        st = count_expansion(r, i);
    if (!st)
        st = place_curve(r, i, param_space, &c);
    if (!st)
        st = clist_push(r, out, &c);
    gs_nurbs_curve_release(&c);
    return st;
}

/* ---------------------------------------------------------------- point inversion ---- */

/* Closest point of s to p (The NURBS Book section 6.1: Newton on f = S_u.(S-P), g = S_v.(S-P)),
 * from (*u, *v) when guess, else from the nearest point of a grid.  Returns the distance. */
static double invert_point(const gs_nurbs_surface *s, const double dom[4], gs_vec3 p, double *u, double *v,
                           int guess)
{
    double bu = *u, bv = *v, best;
    int it;
    if (!guess) {
        int nu = s->ncp_u * 4, nv = s->ncp_v * 4, a, b;
        nu = nu < 16 ? 16 : nu > 96 ? 96 : nu;
        nv = nv < 16 ? 16 : nv > 96 ? 96 : nv;
        best = INFINITY;
        for (b = 0; b <= nv; b++)
            for (a = 0; a <= nu; a++) {
                double uu = dom[0] + (dom[1] - dom[0]) * a / nu, vv = dom[2] + (dom[3] - dom[2]) * b / nv;
                double dd = gs_v3_norm(gs_v3_sub(gs_nurbs_surface_point(s, uu, vv), p));
                if (dd < best) {
                    best = dd;
                    bu = uu;
                    bv = vv;
                }
            }
    }
    for (it = 0; it < 30; it++) {
        gs_vec3 skl[GS_NURBS_SDIM][GS_NURBS_SDIM], rr;
        double fu, fv, j11, j12, j22, det, du, dv, nu_, nv_;
        if (gs_nurbs_surface_derivs(s, bu, bv, 2, skl, NULL))
            break;
        rr = gs_v3_sub(skl[0][0], p);
        fu = gs_v3_dot(skl[1][0], rr);
        fv = gs_v3_dot(skl[0][1], rr);
        j11 = gs_v3_dot(skl[1][0], skl[1][0]) + gs_v3_dot(rr, skl[2][0]);
        j12 = gs_v3_dot(skl[1][0], skl[0][1]) + gs_v3_dot(rr, skl[1][1]);
        j22 = gs_v3_dot(skl[0][1], skl[0][1]) + gs_v3_dot(rr, skl[0][2]);
        det = j11 * j22 - j12 * j12;
        if (!(fabs(det) > 0))
            break;
        du = -(fu * j22 - fv * j12) / det;
        dv = -(fv * j11 - fu * j12) / det;
        nu_ = fmin(fmax(bu + du, dom[0]), dom[1]);
        nv_ = fmin(fmax(bv + dv, dom[2]), dom[3]);
        if (!isfinite(nu_) || !isfinite(nv_))
            break;
        du = nu_ - bu;
        dv = nv_ - bv;
        bu = nu_;
        bv = nv_;
        if (fabs(du) <= 1e-15 * (dom[1] - dom[0]) && fabs(dv) <= 1e-15 * (dom[3] - dom[2]))
            break;
    }
    *u = bu;
    *v = bv;
    return gs_v3_norm(gs_v3_sub(gs_nurbs_surface_point(s, bu, bv), p));
}

/* The model-space curve c (metres) as a parameter-space polyline on s. */
static gs_status project_curve(ig_reader *r, int de_i, const gs_nurbs_surface *s, const gs_nurbs_curve *c,
                               gs_nurbs_curve *uv)
{
    double dom[4], t0, t1, u = 0, v = 0, worst = 0, size = 0;
    int spans = 0, n, k, restarts = 0;
    gs_err e;
    gs_status st;
    gs_nurbs_surface_domain(s, &dom[0], &dom[1], &dom[2], &dom[3]);
    gs_nurbs_curve_domain(c, &t0, &t1);
    for (k = c->degree; k < c->ncp; k++)
        spans += c->knots[k + 1] > c->knots[k];
    n = 8 * c->degree * spans + 1;
    n = n < IG_PROJ_MIN ? IG_PROJ_MIN : n > IG_PROJ_MAX ? IG_PROJ_MAX : n;
    if ((st = gs_nurbs_curve_alloc(uv, 1, n, &e)))
        return keep_nomem(st, ig_error(&r->f, r->f.de[de_i].line, "DE %ld: %s", ig_seq(de_i), e.msg));
    for (k = 0; k < s->ncp_u * s->ncp_v; k++) {
        double w = s->cpw[4 * k + 3];
        gs_vec3 q = gs_v3(s->cpw[4 * k] / w, s->cpw[4 * k + 1] / w, s->cpw[4 * k + 2] / w);
        double a = gs_v3_norm(gs_v3_sub(q, gs_v3(s->cpw[0] / s->cpw[3], s->cpw[1] / s->cpw[3], s->cpw[2] / s->cpw[3])));
        if (a > size)
            size = a;
    }
    for (k = 0; k < n; k++) {
        gs_vec3 p = gs_nurbs_curve_point(c, t0 + (t1 - t0) * k / (n - 1));
        double d = invert_point(s, dom, p, &u, &v, k > 0);
        if (k > 0 && d > 1e-9 * size && restarts < IG_PROJ_RESTARTS) {
            restarts++;
            double u2 = u, v2 = v, d2 = invert_point(s, dom, p, &u2, &v2, 0);
            if (d2 < d) {
                d = d2;
                u = u2;
                v = v2;
            }
        }
        if (d > worst)
            worst = d;
        gs_nurbs_curve_set_point(uv, k, gs_v3(u, v, 0), 1);
    }
    if (worst > IG_PROJ_WARN * size)
        ig_warn(&r->f, r->f.de[de_i].line, "DE %ld: model-space curve lies up to %.3g m from its surface (projected "
                                           "to parameter space)", ig_seq(de_i), worst);
    return GS_OK;
}

/* Model-space curve entity ci projected onto s, appended to out. */
static gs_status projected_curves(ig_reader *r, int ci, const gs_nurbs_surface *s, ig_clist *out)
{
    ig_clist model = {0, 0, NULL};
    gs_status st;
    int k;
    if ((st = read_curve(r, ci, 0, &model, 0)) || r->skip) {
        clist_free(&model);
        return st;
    }
    for (k = 0; k < model.n; k++) {
        gs_nurbs_curve uv;
        gs_nurbs_curve_init(&uv);
        if ((st = project_curve(r, ci, s, &model.c[k], &uv)) || (st = clist_push(r, out, &uv))) {
            gs_nurbs_curve_release(&uv);
            break;
        }
    }
    clist_free(&model);
    return st;
}

/* ---------------------------------------------------------------- loops ---- */

static void curve_ends(const gs_nurbs_curve *c, gs_vec3 *a, gs_vec3 *b)
{
    double t0, t1;
    gs_nurbs_curve_domain(c, &t0, &t1);
    *a = gs_nurbs_curve_point(c, t0);
    *b = gs_nurbs_curve_point(c, t1);
}

static double dist2d(gs_vec3 a, gs_vec3 b) { return hypot(a.x - b.x, a.y - b.y); }

static void curve_reverse(gs_nurbs_curve *c)
{
    int i, n = c->ncp, m = c->nknots, k;
    double a = c->knots[0], b = c->knots[m - 1];
    for (i = 0; i < n / 2; i++)
        for (k = 0; k < 4; k++) {
            double t = c->cpw[4 * i + k];
            c->cpw[4 * i + k] = c->cpw[4 * (n - 1 - i) + k];
            c->cpw[4 * (n - 1 - i) + k] = t;
        }
    for (i = 0; i < m / 2; i++) {
        double t = c->knots[i];
        c->knots[i] = c->knots[m - 1 - i];
        c->knots[m - 1 - i] = t;
    }
    for (i = 0; i < m; i++)
        c->knots[i] = a + b - c->knots[i];
    /* a + b - x rounds: keep the order exact */
    for (i = 1; i < m; i++)
        if (c->knots[i] < c->knots[i - 1])
            c->knots[i] = c->knots[i - 1];
}

/* Chain the curves of l head to tail into loop (taking them over): each curve turned to start
 * where the one before ends, gaps above the tolerance closed with straight segments, control
 * points kept inside the surface's domain. */
static gs_status make_loop(ig_reader *r, long line, int face_i, ig_clist *l, const double dom[4], gs_trim_loop *loop)
{
    double size = fmax(dom[1] - dom[0], dom[3] - dom[2]), tol = 0.25 * GS_TRIM_GAP_TOL * size, maxgap = 0;
    double excess = 0;
    gs_vec3 first, end0;
    ig_clist o = {0, 0, NULL};
    gs_status st = GS_OK;
    int j, k;
    if (l->n == 0)
        return ig_error(&r->f, line, "entity %d (DE %ld): empty trimming loop", r->f.de[face_i].type, ig_seq(face_i));
    /* orientation: the first curve by its neighbour, then each by the one before */
    if (l->n > 1) {
        gs_vec3 s0, e0, s1, e1;
        curve_ends(&l->c[0], &s0, &e0);
        curve_ends(&l->c[1], &s1, &e1);
        if (fmin(dist2d(s0, s1), dist2d(s0, e1)) < fmin(dist2d(e0, s1), dist2d(e0, e1)))
            curve_reverse(&l->c[0]);
        for (j = 1; j < l->n; j++) {
            gs_vec3 ps, pe, s, e;
            curve_ends(&l->c[j - 1], &ps, &pe);
            curve_ends(&l->c[j], &s, &e);
            if (dist2d(e, pe) < dist2d(s, pe))
                curve_reverse(&l->c[j]);
        }
    }
    /* control points into the domain */
    for (j = 0; j < l->n; j++)
        for (k = 0; k < l->c[j].ncp; k++) {
            double w;
            gs_vec3 p = gs_nurbs_curve_get_point(&l->c[j], k, &w), q;
            q.x = fmin(fmax(p.x, dom[0]), dom[1]);
            q.y = fmin(fmax(p.y, dom[2]), dom[3]);
            q.z = 0;
            excess = fmax(excess, dist2d(p, q));
            gs_nurbs_curve_set_point(&l->c[j], k, q, w);
        }
    if (excess > 1e-6 * size)
        ig_warn(&r->f, line, "entity %d (DE %ld): trimming curve control points up to %.3g outside the domain: "
                             "moved onto it", r->f.de[face_i].type, ig_seq(face_i), excess);
    curve_ends(&l->c[0], &first, &end0);
    for (j = 0; j < l->n; j++) {
        gs_vec3 s, e, ns, ne;
        double gap;
        curve_ends(&l->c[j], &s, &e);
        if (j + 1 < l->n)
            curve_ends(&l->c[j + 1], &ns, &ne);
        else
            ns = first; /* l->c[0] is already taken over */
        gap = dist2d(e, ns);
        if ((st = clist_push(r, &o, &l->c[j])))
            goto out;
        if (gap > tol) {
            gs_nurbs_curve seg;
            gs_nurbs_curve_init(&seg);
            if ((st = gs_nurbs_curve_line(&seg, e, ns, NULL)) || (st = clist_push(r, &o, &seg))) {
                gs_nurbs_curve_release(&seg);
                st = gs_err_set(r->f.err, GS_ERR_NOMEM, "%s: out of memory", r->f.path);
                goto out;
            }
        }
        if (gap > maxgap)
            maxgap = gap;
    }
    if (maxgap > IG_GAP_WARN * size)
        ig_warn(&r->f, line, "entity %d (DE %ld): trimming loop has a gap of %.3g (%.2g of the domain): closed with a "
                             "straight segment", r->f.de[face_i].type, ig_seq(face_i), maxgap, maxgap / size);
    gs_trim_loop_release(loop);
    loop->ncurves = o.n;
    loop->curves = o.c;
    o.c = NULL;
    o.n = 0;
out:
    clist_free(&o);
    clist_free(l);
    return st;
}

static gs_status face_add_loop(ig_reader *r, gs_nurbs_face *face, gs_trim_loop *loop)
{
    gs_trim_loop *nl = realloc(face->loops, (size_t)(face->nloops + 1) * sizeof *nl);
    if (!nl)
        return gs_err_set(r->f.err, GS_ERR_NOMEM, "%s: out of memory", r->f.path);
    face->loops = nl;
    face->loops[face->nloops++] = *loop;
    gs_trim_loop_init(loop);
    return GS_OK;
}

/* The domain's rectangle as a loop of four lines. */
static gs_status domain_loop(ig_reader *r, const double dom[4], gs_trim_loop *loop)
{
    gs_vec3 c[4];
    int k;
    c[0] = gs_v3(dom[0], dom[2], 0);
    c[1] = gs_v3(dom[1], dom[2], 0);
    c[2] = gs_v3(dom[1], dom[3], 0);
    c[3] = gs_v3(dom[0], dom[3], 0);
    loop->curves = calloc(4, sizeof *loop->curves);
    if (!loop->curves)
        return gs_err_set(r->f.err, GS_ERR_NOMEM, "%s: out of memory", r->f.path);
    loop->ncurves = 4;
    for (k = 0; k < 4; k++) {
        gs_nurbs_curve_init(&loop->curves[k]);
        if (gs_nurbs_curve_line(&loop->curves[k], c[k], c[(k + 1) % 4], NULL))
            return gs_err_set(r->f.err, GS_ERR_NOMEM, "%s: out of memory", r->f.path);
    }
    return GS_OK;
}

/* A 142 curve on surface: its parameter-space curve, or its model-space curve projected. */
static gs_status loop_from_142(ig_reader *r, int face_i, int ci, const gs_nurbs_face *face, gs_trim_loop *loop)
{
    ig_file *f = &r->f;
    ig_clist l = {0, 0, NULL};
    long crtn, pref;
    int sp, bp, cp;
    double dom[4];
    gs_status st;
    if (f->de[ci].type != 142)
        return ig_error(f, ig_pline(f, face_i, 0), "entity %d (DE %ld): boundary DE %ld is entity %d, not a 142 curve "
                                                   "on a surface", f->de[face_i].type, ig_seq(face_i), ig_seq(ci),
                        f->de[ci].type);
    if ((st = ig_params(f, ci)))
        return st;
    f->de[ci].used = 1;
    if ((st = ig_int(f, ci, 1, &crtn)) || (st = ig_ptr(f, ci, 2, 1, &sp)) || (st = ig_ptr(f, ci, 3, 1, &bp)) ||
        (st = ig_ptr(f, ci, 4, 1, &cp)))
        return st;
    pref = 0;
    if (f->de[ci].ntok > 5 && (st = ig_int(f, ci, 5, &pref)))
        return st;
    (void)crtn;
    (void)pref;
    if (sp >= 0 && ig_seq(sp) != face->surf_de)
        ig_warn(f, ig_pline(f, ci, 2), "entity 142 (DE %ld): surface DE %ld is not the face's surface DE %d",
                ig_seq(ci), ig_seq(sp), face->surf_de);
    gs_nurbs_surface_domain(&face->surf, &dom[0], &dom[1], &dom[2], &dom[3]);
    if (bp >= 0) {
        st = read_curve(r, bp, 1, &l, 0);
        if (!st && r->skip && cp >= 0) {
            /* an unsupported parameter-space curve: fall back on the model-space one */
            r->skip = 0;
            clist_free(&l);
            st = projected_curves(r, cp, &face->surf, &l);
        }
    } else if (cp >= 0) {
        st = projected_curves(r, cp, &face->surf, &l);
    } else {
        st = ig_perr(f, ci, 3, "the 142 has neither a parameter-space (BPTR) nor a model-space (CPTR) curve");
    }
    if (st || r->skip) {
        clist_free(&l);
        return st;
    }
    return make_loop(r, ig_pline(f, ci, 0), face_i, &l, dom, loop);
}

/* ---------------------------------------------------------------- materials ---- */

static gs_status colour_material(ig_reader *r, int i, int *mat)
{
    ig_file *f = &r->f;
    int ci;
    const char *s;
    int len, k, n = 0;
    char name[80];
    gs_err e;
    gs_status st;
    if (f->de[i].colour >= 0)
        return GS_OK;
    ci = (int)((-f->de[i].colour - 1) / 2);
    if (f->de[ci].type != 314) {
        ig_warn(f, f->de[i].line, "DE %ld: colour pointer %ld is entity %d, not 314: ignored", ig_seq(i), ig_seq(ci),
                f->de[ci].type);
        return GS_OK;
    }
    if (r->mat_of[ci] >= 0) {
        *mat = r->mat_of[ci];
        return GS_OK;
    }
    if ((st = ig_params(f, ci)))
        return st;
    f->de[ci].used = 1;
    for (k = 1; k <= 3; k++) {
        double c;
        if ((st = ig_real(f, ci, k, &c)))
            return st;
    }
    if (f->de[ci].ntok > 4 && f->de[ci].tok[4].kind == IG_STR && !(st = ig_str(f, ci, 4, &s, &len))) {
        for (k = 0; k < len && n < (int)sizeof name - 1; k++)
            if ((unsigned char)s[k] > ' ' && (unsigned char)s[k] < 127)
                name[n++] = s[k];
            else if (s[k] == ' ' && n > 0)
                name[n++] = '_';
        while (n > 0 && name[n - 1] == '_')
            n--;
    }
    name[n] = 0;
    if (n == 0)
        snprintf(name, sizeof name, "iges_color_%ld", ig_seq(ci));
    if ((st = gs_nurbs_model_material(r->md, name, mat, &e)))
        return gs_err_set(f->err, st, "%s: %s", f->path, e.msg);
    r->mat_of[ci] = *mat;
    return GS_OK;
}

/* ---------------------------------------------------------------- faces ---- */

/* Check the face and add it to the model (or warn and drop it when r->skip). */
static gs_status finish_face(ig_reader *r, int i, gs_nurbs_face *face)
{
    gs_nurbs_model one;
    gs_err e;
    gs_status st;
    if (r->skip) {
        ig_warn(&r->f, r->f.de[i].line, "entity %d (DE %ld) not rendered: %s", r->f.de[i].type, ig_seq(i), r->why);
        r->skip = 0;
        gs_nurbs_face_release(face);
        return GS_OK;
    }
    if ((st = count_expansion(r, i))) {
        gs_nurbs_face_release(face);
        return st;
    }
    one.nfaces = 1;
    one.faces = face;
    one.nmats = r->md->nmats;
    one.mat_names = r->md->mat_names;
    if ((st = gs_nurbs_model_check(&one, &e))) {
        gs_nurbs_face_release(face);
        return sub_error(r, i, st, e.msg);
    }
    if ((st = gs_nurbs_model_add_face(r->md, face, &e))) {
        gs_nurbs_face_release(face);
        return gs_err_set(r->f.err, st, "%s: %s", r->f.path, e.msg);
    }
    return GS_OK;
}

/* Start a face on surface entity si; material from the face entity i, else the surface. */
static gs_status start_face(ig_reader *r, int i, int si, gs_nurbs_face *face)
{
    gs_status st;
    gs_nurbs_face_init(face);
    face->de = (int)ig_seq(i);
    face->surf_de = (int)ig_seq(si);
    r->f.de[si].used = 1;
    if ((st = read_surface(r, si, &face->surf)))
        return st;
    if ((st = colour_material(r, si, &face->material)))
        return st;
    return colour_material(r, i, &face->material);
}

static gs_status face_128(ig_reader *r, int i)
{
    gs_nurbs_face face;
    gs_status st;
    if ((st = start_face(r, i, i, &face))) {
        gs_nurbs_face_release(&face);
        return st;
    }
    return finish_face(r, i, &face);
}

static gs_status face_144(ig_reader *r, int i)
{
    ig_file *f = &r->f;
    gs_nurbs_face face;
    gs_trim_loop loop;
    long n1, n2, k;
    int si, oi;
    double dom[4];
    gs_status st;
    gs_nurbs_face_init(&face);
    gs_trim_loop_init(&loop);
    if ((st = ig_params(f, i)) || (st = ig_ptr(f, i, 1, 0, &si)) || (st = ig_int(f, i, 2, &n1)) ||
        (st = ig_int(f, i, 3, &n2)) || (st = ig_ptr(f, i, 4, 1, &oi)))
        goto fail;
    if (n1 != 0 && n1 != 1) {
        st = ig_perr(f, i, 2, "outer boundary flag N1 = %ld (0 or 1)", n1);
        goto fail;
    }
    if (n2 < 0 || n2 > f->de[i].ntok) {
        st = ig_perr(f, i, 3, "%ld inner boundaries, but the entity has %d parameters", n2, f->de[i].ntok - 1);
        goto fail;
    }
    if ((st = need_params(r, i, 4 + n2, "this trimmed surface")))
        goto fail;
    if ((st = start_face(r, i, si, &face)) || r->skip)
        goto done;
    gs_nurbs_surface_domain(&face.surf, &dom[0], &dom[1], &dom[2], &dom[3]);
    if (n1 == 1) {
        if (oi < 0) {
            st = ig_perr(f, i, 4, "N1 = 1 but no outer boundary pointer");
            goto fail;
        }
        if ((st = loop_from_142(r, i, oi, &face, &loop)) || r->skip || (st = face_add_loop(r, &face, &loop)))
            goto done;
    } else if (n2 > 0) {
        if ((st = domain_loop(r, dom, &loop)) || (st = face_add_loop(r, &face, &loop)))
            goto done;
    }
    for (k = 0; k < n2; k++) {
        int hi;
        if ((st = ig_ptr(f, i, (int)(5 + k), 0, &hi)) || (st = loop_from_142(r, i, hi, &face, &loop)) || r->skip ||
            (st = face_add_loop(r, &face, &loop)))
            goto done;
    }
done:
    gs_trim_loop_release(&loop);
    if (st)
        goto fail;
    return finish_face(r, i, &face);
fail:
    gs_trim_loop_release(&loop);
    gs_nurbs_face_release(&face);
    r->skip = 0;
    return st;
}

/* Put the loop whose parameter-space box is the largest first (the outer boundary). */
static void outer_first(gs_nurbs_face *face)
{
    int j, best = 0;
    double barea = -1;
    for (j = 0; j < face->nloops; j++) {
        double lo[2] = {INFINITY, INFINITY}, hi[2] = {-INFINITY, -INFINITY}, a;
        int c, k;
        for (c = 0; c < face->loops[j].ncurves; c++)
            for (k = 0; k < face->loops[j].curves[c].ncp; k++) {
                gs_vec3 p = gs_nurbs_curve_get_point(&face->loops[j].curves[c], k, NULL);
                lo[0] = fmin(lo[0], p.x);
                lo[1] = fmin(lo[1], p.y);
                hi[0] = fmax(hi[0], p.x);
                hi[1] = fmax(hi[1], p.y);
            }
        a = (hi[0] - lo[0]) * (hi[1] - lo[1]);
        if (a > barea) {
            barea = a;
            best = j;
        }
    }
    if (best) {
        gs_trim_loop t = face->loops[0];
        face->loops[0] = face->loops[best];
        face->loops[best] = t;
    }
}

/* The head of list entity e (a 141 boundary or a 508 loop) that face owner (an entity owner_type)
 * points to as its role: its type checked against want, its parameters read, its count of what
 * (parameter count_par, at least 1) checked against its parameter count. */
static gs_status list_head(ig_file *f, int owner, int owner_type, int e, int want, const char *role, int count_par,
                           const char *what, long *n)
{
    gs_status st;
    if (f->de[e].type != want)
        return ig_error(f, ig_pline(f, owner, 0), "entity %d (DE %ld): %s DE %ld is entity %d, not %d", owner_type,
                        ig_seq(owner), role, ig_seq(e), f->de[e].type, want);
    if ((st = ig_params(f, e)))
        return st;
    f->de[e].used = 1;
    if ((st = ig_int(f, e, count_par, n)))
        return st;
    if (*n < 1 || *n > f->de[e].ntok)
        return ig_perr(f, e, count_par, "%ld %s, but the entity has %d parameters", *n, what, f->de[e].ntok - 1);
    return GS_OK;
}

/* The np parameter-space curves whose pointers are parameters first, first + stride, ... of e,
 * appended to l. */
static gs_status read_pcurves(ig_reader *r, int e, long first, long stride, long np, ig_clist *l)
{
    long j;
    gs_status st;
    for (j = 0; j < np && !r->skip; j++) {
        int pc;
        if ((st = ig_ptr(&r->f, e, (int)(first + stride * j), 0, &pc)) || (st = read_curve(r, pc, 1, l, 0)))
            return st;
    }
    return GS_OK;
}

/* 141 boundary of a 143: its curves (parameter-space ones where given, else model-space ones
 * projected) chained into one loop. */
static gs_status loop_from_141(ig_reader *r, int face_i, int bi, const gs_nurbs_face *face, gs_trim_loop *loop)
{
    ig_file *f = &r->f;
    ig_clist l = {0, 0, NULL};
    long n, k, kk = 5;
    double dom[4];
    gs_status st;
    if ((st = list_head(f, face_i, 143, bi, 141, "boundary", 4, "curves", &n)))
        return st;
    gs_nurbs_surface_domain(&face->surf, &dom[0], &dom[1], &dom[2], &dom[3]);
    for (k = 0; k < n && !r->skip; k++) {
        long sense, np;
        int mc;
        if ((st = ig_ptr(f, bi, (int)kk, 1, &mc)) || (st = ig_int(f, bi, (int)kk + 1, &sense)) ||
            (st = ig_int(f, bi, (int)kk + 2, &np)))
            goto fail;
        if (np < 0 || np > f->de[bi].ntok) {
            st = ig_perr(f, bi, (int)kk + 2, "%ld parameter-space curves: too many", np);
            goto fail;
        }
        if (np > 0) {
            if ((st = read_pcurves(r, bi, kk + 3, 1, np, &l)))
                goto fail;
        } else if (mc >= 0) {
            if ((st = projected_curves(r, mc, &face->surf, &l)))
                goto fail;
        } else {
            st = ig_perr(f, bi, (int)kk, "boundary curve %ld has no curve at all", k + 1);
            goto fail;
        }
        kk += 3 + np;
    }
    if (r->skip) {
        clist_free(&l);
        return GS_OK;
    }
    return make_loop(r, ig_pline(f, bi, 0), face_i, &l, dom, loop);
fail:
    clist_free(&l);
    return st;
}

static gs_status face_143(ig_reader *r, int i)
{
    ig_file *f = &r->f;
    gs_nurbs_face face;
    gs_trim_loop loop;
    long n, k;
    int si;
    gs_status st;
    gs_nurbs_face_init(&face);
    gs_trim_loop_init(&loop);
    if ((st = ig_params(f, i)) || (st = ig_ptr(f, i, 2, 0, &si)) || (st = ig_int(f, i, 3, &n)))
        goto fail;
    if (n < 0 || n > f->de[i].ntok) {
        st = ig_perr(f, i, 3, "%ld boundaries, but the entity has %d parameters", n, f->de[i].ntok - 1);
        goto fail;
    }
    if ((st = need_params(r, i, 3 + n, "this bounded surface")))
        goto fail;
    if ((st = start_face(r, i, si, &face)) || r->skip)
        goto done;
    for (k = 0; k < n; k++) {
        int bi;
        if ((st = ig_ptr(f, i, (int)(4 + k), 0, &bi)) || (st = loop_from_141(r, i, bi, &face, &loop)) || r->skip ||
            (st = face_add_loop(r, &face, &loop)))
            goto done;
    }
    outer_first(&face);
done:
    gs_trim_loop_release(&loop);
    if (st)
        goto fail;
    return finish_face(r, i, &face);
fail:
    gs_trim_loop_release(&loop);
    gs_nurbs_face_release(&face);
    r->skip = 0;
    return st;
}

/* 508 loop of a 510 face: per edge its parameter-space curves, or the 504 edge's model-space
 * curve projected; vertex edges (TYPE 1) and gaps become straight segments in make_loop. */
static gs_status loop_from_508(ig_reader *r, int face_i, int li, const gs_nurbs_face *face, gs_trim_loop *loop)
{
    ig_file *f = &r->f;
    ig_clist l = {0, 0, NULL};
    long n, k, kk = 2;
    double dom[4];
    gs_status st;
    if ((st = list_head(f, face_i, 510, li, 508, "loop", 1, "edges", &n)))
        return st;
    gs_nurbs_surface_domain(&face->surf, &dom[0], &dom[1], &dom[2], &dom[3]);
    for (k = 0; k < n && !r->skip; k++) {
        long type, ndx, of, np;
        int ei;
        if ((st = ig_int(f, li, (int)kk, &type)) || (st = ig_ptr(f, li, (int)kk + 1, 0, &ei)) ||
            (st = ig_int(f, li, (int)kk + 2, &ndx)) || (st = ig_int(f, li, (int)kk + 3, &of)) ||
            (st = ig_int(f, li, (int)kk + 4, &np)))
            goto fail;
        if (np < 0 || 2 * np > f->de[li].ntok) {
            st = ig_perr(f, li, (int)kk + 4, "%ld parameter-space curves: too many", np);
            goto fail;
        }
        if (np > 0) {
            if ((st = read_pcurves(r, li, kk + 6, 2, np, &l)))
                goto fail;
        } else if (type == 0) {
            long ne;
            int mc;
            if (f->de[ei].type != 504) {
                st = ig_perr(f, li, (int)kk + 1, "edge list DE %ld is entity %d, not 504", ig_seq(ei), f->de[ei].type);
                goto fail;
            }
            if ((st = ig_params(f, ei)) || (st = ig_int(f, ei, 1, &ne)))
                goto fail;
            f->de[ei].used = 1;
            if (ndx < 1 || ndx > ne || ne > f->de[ei].ntok) {
                st = ig_perr(f, li, (int)kk + 2, "edge index %ld outside the edge list's 1..%ld", ndx, ne);
                goto fail;
            }
            if ((st = ig_ptr(f, ei, (int)(2 + 5 * (ndx - 1)), 0, &mc)) ||
                (st = projected_curves(r, mc, &face->surf, &l)))
                goto fail;
        }
        /* a vertex edge (type 1) without parameter curve: a point; the gap closes it */
        kk += 5 + 2 * np;
    }
    if (r->skip) {
        clist_free(&l);
        return GS_OK;
    }
    if (l.n == 0) {
        clist_free(&l);
        return ig_error(f, ig_pline(f, li, 0), "entity 508 (DE %ld): loop without curves", ig_seq(li));
    }
    return make_loop(r, ig_pline(f, li, 0), face_i, &l, dom, loop);
fail:
    clist_free(&l);
    return st;
}

static gs_status face_510(ig_reader *r, int i, int reversed)
{
    ig_file *f = &r->f;
    gs_nurbs_face face;
    gs_trim_loop loop;
    long n, of, k;
    int si;
    gs_status st;
    gs_nurbs_face_init(&face);
    gs_trim_loop_init(&loop);
    if (f->de[i].type != 510) {
        st = ig_error(f, f->de[i].line, "DE %ld is entity %d where a 510 face is expected", ig_seq(i), f->de[i].type);
        goto fail;
    }
    f->de[i].used = 1;
    if ((st = ig_params(f, i)) || (st = ig_ptr(f, i, 1, 0, &si)) || (st = ig_int(f, i, 2, &n)) ||
        (st = ig_int(f, i, 3, &of)))
        goto fail;
    if (n < 0 || n > f->de[i].ntok) {
        st = ig_perr(f, i, 2, "%ld loops, but the entity has %d parameters", n, f->de[i].ntok - 1);
        goto fail;
    }
    if ((st = need_params(r, i, 3 + n, "this face")))
        goto fail;
    if ((st = start_face(r, i, si, &face)) || r->skip)
        goto done;
    face.reversed = reversed;
    for (k = 0; k < n; k++) {
        int li;
        if ((st = ig_ptr(f, i, (int)(4 + k), 0, &li)) || (st = loop_from_508(r, i, li, &face, &loop)) || r->skip ||
            (st = face_add_loop(r, &face, &loop)))
            goto done;
    }
    if (of != 1)
        outer_first(&face);
done:
    gs_trim_loop_release(&loop);
    if (st)
        goto fail;
    return finish_face(r, i, &face);
fail:
    gs_trim_loop_release(&loop);
    gs_nurbs_face_release(&face);
    r->skip = 0;
    return st;
}

/* 514 shell: its faces, each reversed when its orientation flag disagrees with the shell's. */
static gs_status faces_514(ig_reader *r, int i, int shell_reversed)
{
    ig_file *f = &r->f;
    long n, k;
    gs_status st;
    if (f->de[i].type != 514)
        return ig_error(f, f->de[i].line, "DE %ld is entity %d where a 514 shell is expected", ig_seq(i),
                        f->de[i].type);
    f->de[i].used = 1;
    if ((st = ig_params(f, i)) || (st = ig_int(f, i, 1, &n)))
        return st;
    if (n < 0 || 2 * n > f->de[i].ntok)
        return ig_perr(f, i, 1, "%ld faces, but the entity has %d parameters", n, f->de[i].ntok - 1);
    if ((st = need_params(r, i, 1 + 2 * n, "this shell")))
        return st;
    for (k = 0; k < n; k++) {
        long of;
        int fi;
        if ((st = ig_ptr(f, i, (int)(2 + 2 * k), 0, &fi)) || (st = ig_int(f, i, (int)(3 + 2 * k), &of)))
            return st;
        if (f->de[fi].used) {
            ig_warn(f, ig_pline(f, i, (int)(2 + 2 * k)), "entity 514 (DE %ld): face DE %ld listed again: ignored",
                    ig_seq(i), ig_seq(fi));
            continue;
        }
        if ((st = face_510(r, fi, (of == 0) != shell_reversed)))
            return st;
    }
    return GS_OK;
}

static gs_status faces_186(ig_reader *r, int i)
{
    ig_file *f = &r->f;
    long sof, n, k;
    int si;
    gs_status st;
    f->de[i].used = 1;
    if ((st = ig_params(f, i)) || (st = ig_ptr(f, i, 1, 0, &si)) || (st = ig_int(f, i, 2, &sof)) ||
        (st = ig_int(f, i, 3, &n)))
        return st;
    if (n < 0 || 2 * n > f->de[i].ntok)
        return ig_perr(f, i, 3, "%ld void shells, but the entity has %d parameters", n, f->de[i].ntok - 1);
    if ((st = need_params(r, i, 3 + 2 * n, "this solid")))
        return st;
    if ((st = faces_514(r, si, sof == 0)))
        return st;
    for (k = 0; k < n; k++) {
        long vof;
        int vi;
        if ((st = ig_ptr(f, i, (int)(4 + 2 * k), 0, &vi)) || (st = ig_int(f, i, (int)(5 + 2 * k), &vof)) ||
            (st = faces_514(r, vi, vof == 0)))
            return st;
    }
    return GS_OK;
}

/* ---------------------------------------------------------------- the file ---- */

/* Types read (as faces or their parts) or ignored without a warning: annotation (200-232),
 * definitions (300-320), structure (400-430), points and directions. */
static int is_known(int t)
{
    static const int known[] = {0,   100, 102, 106, 110, 116, 123, 124, 126, 128, 132, 134,
                                141, 142, 143, 144, 186, 314, 502, 504, 508, 510, 514};
    size_t k;
    if ((t >= 200 && t <= 232) || (t >= 300 && t <= 320) || (t >= 400 && t <= 430))
        return 1;
    for (k = 0; k < sizeof known / sizeof *known; k++)
        if (known[k] == t)
            return 1;
    return 0;
}

static gs_status read_entities(ig_reader *r)
{
    ig_file *f = &r->f;
    int i, pass;
    gs_status st;
    for (pass = 0; pass < 5; pass++)
        for (i = 0; i < f->nde; i++) {
            ig_de *d = &f->de[i];
            int t = d->type;
            if (d->used)
                continue;
            if (pass == 0 && t == 186) {
                if (d->blank) {
                    r->info.blanked++;
                    continue;
                }
                st = faces_186(r, i);
            } else if (pass == 1 && t == 514) {
                if (d->blank) {
                    r->info.blanked++;
                    continue;
                }
                st = faces_514(r, i, 0);
            } else if (pass == 2 && t == 510) {
                if (d->blank) {
                    r->info.blanked++;
                    continue;
                }
                st = face_510(r, i, 0);
            } else if (pass == 3 && (t == 144 || t == 143)) {
                if (d->blank) {
                    r->info.blanked++;
                    continue;
                }
                st = t == 144 ? face_144(r, i) : face_143(r, i);
            } else if (pass == 4 && t == 128) {
                if (d->blank || d->subord == 1 || d->subord == 3) {
                    r->info.blanked++;
                    continue;
                }
                st = face_128(r, i);
            } else {
                continue;
            }
            if (st)
                return st;
        }
    /* unsupported types: one warning each, with the count */
    for (i = 0; i < f->nde; i++) {
        int t = f->de[i].type, j, n = 0;
        if (is_known(t) || f->de[i].used)
            continue;
        for (j = 0; j < i; j++)
            if (f->de[j].type == t && !f->de[j].used)
                break;
        if (j < i)
            continue;
        for (j = i; j < f->nde; j++)
            n += f->de[j].type == t && !f->de[j].used;
        r->info.skipped += n;
        ig_warn(f, f->de[i].line, "entity type %d (%s) is not supported: %d ignored", t, type_name(t), n);
    }
    return GS_OK;
}

gs_status gs_iges_read(const char *path, gs_nurbs_model *md, gs_iges_info *info, gs_warn_fn warn, void *warn_ud,
                       gs_err *err)
{
    ig_reader r;
    char *data = NULL;
    size_t size = 0;
    int i;
    gs_status st;
    memset(&r, 0, sizeof r);
    if (info)
        memset(info, 0, sizeof *info);
    if (!path || !*path)
        return gs_err_set(err, GS_ERR_ARG, "IGES: no file name given");
    if ((st = gs_read_file(path, &data, &size, err)))
        return st;
    r.f.path = path;
    r.f.warn = warn;
    r.f.warn_ud = warn_ud;
    r.f.err = err;
    r.md = md;
    if ((st = ig_load(&r.f, data, size)))
        goto out;
    r.info.unit_m = r.f.to_m;
    r.info.entities = r.f.nde;
    r.mat_of = malloc((r.f.nde ? (size_t)r.f.nde : 1) * sizeof *r.mat_of);
    if (!r.mat_of) {
        st = gs_err_set(err, GS_ERR_NOMEM, "%s: out of memory", path);
        goto out;
    }
    for (i = 0; i < r.f.nde; i++)
        r.mat_of[i] = -1;
    if ((st = read_entities(&r)))
        goto out;
    if (md->nfaces == 0) {
        st = ig_error(&r.f, 0, "no surfaces to render (%d entities, %d of unsupported types, %d blanked or dependent)",
                      r.f.nde, r.info.skipped, r.info.blanked);
        goto out;
    }
    if (info)
        *info = r.info;
out:
    if (st) {
        gs_nurbs_model_release(md);
        gs_nurbs_model_init(md);
    }
    free(r.mat_of);
    ig_release(&r.f);
    free(data);
    return st;
}

int gs_is_iges_path(const char *path)
{
    size_t n;
    const char *e;
    if (!path)
        return 0;
    n = strlen(path);
    e = path + n;
    if (n >= 4 && (e[-4] == '.') && (e[-3] == 'i' || e[-3] == 'I') && (e[-2] == 'g' || e[-2] == 'G') &&
        (e[-1] == 's' || e[-1] == 'S'))
        return 1;
    return n >= 5 && e[-5] == '.' && (e[-4] == 'i' || e[-4] == 'I') && (e[-3] == 'g' || e[-3] == 'G') &&
           (e[-2] == 'e' || e[-2] == 'E') && (e[-1] == 's' || e[-1] == 'S');
}
