/*
 * Tessellation of NURBS models with a verified chordal error (see gs_nurbs_model_tessellate in
 * include/grecosim/nurbs_model.h, and docs/geometry.md "Tessellation and its guarantee").
 *
 * Per face:
 *  1. A priori steps.  On every Bezier patch (knot span in u x knot span in v) the second
 *     partials |S_uu|, |S_uv|, |S_vv| are sampled on a 5 x 5 grid and the maxima multiplied by
 *     TESS_HESS_SAFETY.  For a grid cell hu x hv split into two triangles, the distance between
 *     the linear interpolant and S at a parameter point is at most
 *         (1/8) (M_uu hu^2 + 2 M_uv hu hv + M_vv hv^2)
 *     (the error of linear interpolation on a right triangle peaks at the hypotenuse's middle),
 *     and that distance bounds the distance from the triangle's point to the surface.  Steps are
 *     chosen so that this bound is TESS_AIM of the chord (normal components of the partials only:
 *     the distance to the surface is the normal part of the deviation, to second order), and so
 *     that the normal turns by at most TESS_TURN_AIM per step.
 *  2. Verification.  Every triangle is sampled at the points of a barycentric grid of order
 *     TESS_VERIFY_ORDER (edge midpoints and the centroid among them); each sample's distance to
 *     the surface is found by point inversion (Newton on |S(u,v) - P|^2 from the sample's
 *     parameter point, The NURBS Book section 6.1), taking the smaller of that and the distance
 *     to S at the start point (both are distances to surface points, so both bound the true
 *     distance from above; when the start point is already within TESS_NEWTON_SKIP of the
 *     chord, that bound is taken without inversion).  A triangle whose largest sample distance exceeds TESS_ACCEPT of the
 *     chord (the margin covers the error between samples: for a quadratic error the samples miss
 *     at most about 1/36 of its peak) is refined, and the check repeats until every triangle
 *     passes.  Neighbouring vertex normals must also turn by at most TESS_MAX_TURN_RAD, so that
 *     gs_mesh_find_edges (crease 30 deg) sees no false creases on smooth surfaces.
 *  3. Vertex normals from unit(S_u x S_v) (flipped for reversed faces).  At a degenerate point
 *     (pole, collapsed side) the normal is the limit from inside the domain: the normal at a
 *     point moved towards the domain's centre by TESS_DEGEN_STEP of the domain (then 1e3 and 1e6
 *     times more if still degenerate).
 * Across faces: boundary curves that coincide in space are sampled once (boundary_setup), so both
 * sides have the same points; boundary vertices within TESS_WELD_REL of the model's size are
 * snapped to one position and become one vertex where their normals join (weld_boundary);
 * triangles that collapse (two vertices at one position, as at a pole) are dropped.
 */
#include "grecosim/nurbs_model.h"

#include "nurbs_cdt.h"

#include <float.h>
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#define TESS_HESS_SAFETY 1.25  /* factor on sampled second-derivative maxima */
#define TESS_AIM 1.1           /* a priori bound aimed at, fraction of the chord */
#define TESS_ACCEPT 0.9        /* verified sample distance accepted, fraction of the chord */
#define TESS_VERIFY_ORDER 6    /* barycentric grid order of the verification samples */
#define TESS_MAX_TURN_RAD (15.0 * GS_PI / 180.0) /* normal turn along a triangle's edges */
#define TESS_FACET_TURN_RAD (14.0 * GS_PI / 180.0) /* facet normal against its vertex normals */
#define TESS_CREASE_RAD (30.0 * GS_PI / 180.0)   /* as TGT_CREASE_RAD in targets.c */
#define TESS_DEGEN_STEP 1e-7   /* offset into the domain for limit normals, fraction of it */
#define TESS_WELD_DEGEN_RAD 1e-3 /* limit normals at a degenerate point weld within this */
#define TESS_WELD_REL 1e-9     /* weld distance, fraction of the model size */
#define TESS_MAX_PASSES 24     /* verification/refinement passes per face */
#define TESS_TURN_AIM (12.0 * GS_PI / 180.0) /* a priori normal turn per grid step */
#define TESS_STALL_PASS 6      /* from this pass on, failures must decrease over 2 passes */
#define TESS_NEWTON_ITERS 8    /* point inversion iterations at most */
#define TESS_NEWTON_SKIP 0.45  /* no inversion when the start point is already this close (x chord) */
#define TESS_NEWTON_TOL 1e-4   /* point inversion stops when a step moves < this x chord */
#define TESS_HESS_SAMPLES 5    /* samples per Bezier patch side for the a priori bounds */
#define TESS_BOUNDARY_AIM 0.5  /* boundary curve sagitta aimed at, fraction of the chord */
#define TESS_CURVE_MIN_PIECES 4 /* first subdivision of each knot span of a boundary curve */
#define TESS_SLAVE_DENSITY 4   /* dense samples per master segment when projecting a slave */
#define TESS_CLEARANCE 0.5     /* interior grid points this x the local step from the boundary */
#define TESS_SLIVER_SIN 1e-6   /* sine of a pole's angle (in its tangent plane): sliver below */
#define TESS_BOUNDARY_GRID 1.5 /* boundary segments at most this x the grid cell next to them */
#define TESS_MATCH_REL 1e-6    /* boundary curves closer than this x model size are shared */
/* Work budget of one triangulation of a face (docs/limits.md): point-location steps, scanned
 * triangles and flips, at most TESS_WORK_PER_POINT per point it is given, plus TESS_WORK_SQRT x
 * n sqrt(n) for its n points, plus TESS_WORK_BASE.  A sound face with short boundaries needs well
 * under 100 per point; one with a long trimming loop (a CSG face, 7815 loop points) walks further
 * per insertion, as sqrt(n): measured 1716 per point = 9.2 sqrt(n) on 34,622 points (test_csg).
 * A degenerate one (a moved control point folding the domain, collinear boundary samples) goes
 * quadratic and is stopped, with the face named. */
#define TESS_WORK_PER_POINT 400
#define TESS_WORK_SQRT 16
#define TESS_WORK_BASE 2000000LL
/* Boundary samples of one face at most: each is a constrained vertex; more means a boundary
 * curve far finer than the chord needs (a degenerate curve or parameterisation). */
#define TESS_MAX_BOUNDARY 200000

/* ---- growable arrays ------------------------------------------------------------------- */

typedef struct dvec {
    double *v;
    size_t n, cap;
} dvec;

static gs_status dvec_push(dvec *a, double x)
{
    if (a->n == a->cap) {
        size_t cap = a->cap ? 2 * a->cap : 64;
        double *v = realloc(a->v, cap * sizeof *v);
        if (!v)
            return GS_ERR_NOMEM;
        a->v = v;
        a->cap = cap;
    }
    a->v[a->n++] = x;
    return GS_OK;
}

/* A vertex of a face's tessellation. */
typedef struct tess_vert {
    double u, v;   /* parameters */
    gs_vec3 p;     /* S(u, v), m */
    gs_vec3 n;     /* outward unit normal */
    int boundary;  /* 1 on the face's boundary (candidate for welding across faces) */
    int degen;     /* 0; else normal from the limit at a degenerate point, whose u (1) or v (2)
                      parameter is collapsed */
} tess_vert;

typedef struct tess_buf {
    tess_vert *vert;
    size_t nvert, capvert;
    uint32_t (*tri)[3];
    uint16_t *mat;
    size_t ntri, captri;
} tess_buf;

static gs_status buf_vert(tess_buf *b, const tess_vert *tv, uint32_t *idx)
{
    if (b->nvert >= UINT32_MAX - 1)
        return GS_ERR_RANGE;
    if (b->nvert == b->capvert) {
        size_t cap = b->capvert ? 2 * b->capvert : 1024;
        tess_vert *v = realloc(b->vert, cap * sizeof *v);
        if (!v)
            return GS_ERR_NOMEM;
        b->vert = v;
        b->capvert = cap;
    }
    b->vert[b->nvert] = *tv;
    *idx = (uint32_t)b->nvert++;
    return GS_OK;
}

static gs_status buf_tri(tess_buf *b, uint32_t a, uint32_t c, uint32_t d, uint16_t mat)
{
    if (b->ntri == b->captri) {
        size_t cap = b->captri ? 2 * b->captri : 1024;
        uint32_t(*t)[3] = realloc(b->tri, cap * sizeof *t);
        uint16_t *m;
        if (!t)
            return GS_ERR_NOMEM;
        b->tri = t;
        m = realloc(b->mat, cap * sizeof *m);
        if (!m)
            return GS_ERR_NOMEM;
        b->mat = m;
        b->captri = cap;
    }
    b->tri[b->ntri][0] = a;
    b->tri[b->ntri][1] = c;
    b->tri[b->ntri][2] = d;
    b->mat[b->ntri] = mat;
    b->ntri++;
    return GS_OK;
}

static void buf_free(tess_buf *b)
{
    free(b->vert);
    free(b->tri);
    free(b->mat);
    memset(b, 0, sizeof *b);
}

/* ---- surface queries ------------------------------------------------------------------- */

typedef struct face_ctx {
    const gs_nurbs_surface *s;
    double u0, u1, v0, v1; /* domain */
    int reversed;
    double chord;          /* chordal tolerance, m */
    double max_err;        /* largest verified sample distance, m */
    int degenerate;        /* degenerate vertices found */
} face_ctx;

static double clampd(double x, double lo, double hi)
{
    return x < lo ? lo : (x > hi ? hi : x);
}

/*
 * PURPOSE: distance from P to the surface, starting from the parameter point (u, v).
 * METHOD:  Newton on f = S_u.(S - P), g = S_v.(S - P) (The NURBS Book eq. 6.6), clamped to the
 *          domain, at most TESS_NEWTON_ITERS steps; returns the smallest |S - P| met (each is
 *          the distance to a surface point, so an upper bound of the distance to the surface).
 */
static double surface_distance(const face_ctx *fc, gs_vec3 P, double u, double v)
{
    gs_vec3 d[GS_NURBS_SDIM][GS_NURBS_SDIM];
    double best = HUGE_VAL;
    int it;
    for (it = 0; it <= TESS_NEWTON_ITERS; it++) {
        gs_vec3 r;
        double dist, f, g, a11, a12, a22, det, du, dv;
        gs_nurbs_surface_derivs(fc->s, u, v, 2, d, NULL);
        r = gs_v3_sub(d[0][0], P);
        dist = gs_v3_norm(r);
        if (dist < best)
            best = dist;
        if (it == 0 && dist <= TESS_NEWTON_SKIP * fc->chord)
            break; /* already an upper bound well inside the tolerance */
        if (it == TESS_NEWTON_ITERS || best <= 1e-6 * fc->chord)
            break;
        f = gs_v3_dot(d[1][0], r);
        g = gs_v3_dot(d[0][1], r);
        a11 = gs_v3_dot(d[1][0], d[1][0]) + gs_v3_dot(r, d[2][0]);
        a12 = gs_v3_dot(d[1][0], d[0][1]) + gs_v3_dot(r, d[1][1]);
        a22 = gs_v3_dot(d[0][1], d[0][1]) + gs_v3_dot(r, d[0][2]);
        det = a11 * a22 - a12 * a12;
        if (!(fabs(det) > 0.0) || !isfinite(det))
            break;
        du = -(a22 * f - a12 * g) / det;
        dv = -(a11 * g - a12 * f) / det;
        if (!isfinite(du) || !isfinite(dv))
            break;
        u = clampd(u + du, fc->u0, fc->u1);
        v = clampd(v + dv, fc->v0, fc->v1);
        /* converged when the step moves the surface point by a negligible length */
        if (gs_v3_norm(gs_v3_add(gs_v3_scale(d[1][0], du), gs_v3_scale(d[0][1], dv))) <
            TESS_NEWTON_TOL * fc->chord) {
            best = fmin(best, gs_v3_norm(gs_v3_sub(gs_nurbs_surface_point(fc->s, u, v), P)));
            break;
        }
    }
    return best;
}

/*
 * Largest sampled distance from triangle (parameters uv, positions p) to the surface.  dg[k]:
 * vertex k is degenerate with its u (1) or v (2) parameter collapsed (a pole): that coordinate
 * of a sample's start point is then interpolated from the other vertices only ("polar"
 * interpolation: the pole lies on every iso-line through it), so the start point is close to
 * the sample's foot and point inversion converges.
 */
static double triangle_error(const face_ctx *fc, double uv[3][2], const gs_vec3 p[3],
                             const int dg[3])
{
    const int n = TESS_VERIFY_ORDER;
    double worst = 0.0;
    int i, j, c, k;
    for (i = 0; i <= n; i++)
        for (j = 0; i + j <= n; j++) {
            double l[3] = {(double)i / n, (double)j / n, (double)(n - i - j) / n}, x[2], e;
            gs_vec3 P;
            if (i == n || j == n || i + j == 0)
                continue; /* vertices are on the surface */
            P = gs_v3_add(gs_v3_add(gs_v3_scale(p[0], l[0]), gs_v3_scale(p[1], l[1])),
                          gs_v3_scale(p[2], l[2]));
            for (c = 0; c < 2; c++) {
                double num = 0, den = 0, lin = 0;
                for (k = 0; k < 3; k++) {
                    lin += l[k] * uv[k][c];
                    if (dg[k] == c + 1)
                        continue;
                    num += l[k] * uv[k][c];
                    den += l[k];
                }
                x[c] = den > 1e-12 ? num / den : lin;
            }
            e = surface_distance(fc, P, x[0], x[1]);
            if (e > worst)
                worst = e;
        }
    return worst;
}

/*
 * PURPOSE: outward unit normal at (u, v), and whether it came from the degenerate-point limit.
 * METHOD:  unit(S_u x S_v), negated for a reversed face; at a degenerate point the normal at
 *          (u, v) moved towards the domain's centre by TESS_DEGEN_STEP (x 1, 1e3, 1e6) of the
 *          domain; if all fail, a zero vector (caller treats it as an error).
 */
static gs_vec3 vertex_normal(const face_ctx *fc, double u, double v, int *degen)
{
    gs_vec3 n;
    double uc = 0.5 * (fc->u0 + fc->u1), vc = 0.5 * (fc->v0 + fc->v1), step = TESS_DEGEN_STEP;
    int k;
    *degen = 0;
    if (gs_nurbs_surface_normal(fc->s, u, v, &n, NULL) != GS_OK) {
        gs_vec3 d[GS_NURBS_SDIM][GS_NURBS_SDIM];
        gs_nurbs_surface_derivs(fc->s, u, v, 1, d, NULL);
        *degen = gs_v3_norm(d[1][0]) <= gs_v3_norm(d[0][1]) ? 1 : 2;
        for (k = 0; k < 3; k++, step *= 1e3) {
            double uu = u + step * (uc - u) * 2.0, vv = v + step * (vc - v) * 2.0;
            if (gs_nurbs_surface_normal(fc->s, uu, vv, &n, NULL) == GS_OK)
                break;
        }
        if (k == 3)
            return gs_v3(0, 0, 0);
    }
    return fc->reversed ? gs_v3_scale(n, -1.0) : n;
}

/* ---- a priori steps -------------------------------------------------------------------- */

/* Distinct knot values inside [lo, hi] (including both ends), in out (n values). */
static gs_status span_breaks(const double *knots, int nknots, double lo, double hi, dvec *out)
{
    int i;
    gs_status st;
    if ((st = dvec_push(out, lo)) != GS_OK)
        return st;
    for (i = 0; i < nknots; i++)
        if (knots[i] > out->v[out->n - 1] && knots[i] < hi)
            if ((st = dvec_push(out, knots[i])) != GS_OK)
                return st;
    return dvec_push(out, hi);
}

/*
 * PURPOSE: the parameter lines of the a priori grid of a face.
 * INPUT:   fc; bu, bv: the knot breaks of each direction.
 * OUTPUT:  us, vs: increasing parameter values (ends included).  *est: the triangle count.
 * METHOD:  per Bezier patch, sampled second-partial maxima M (x TESS_HESS_SAFETY), steps
 *          hu = sqrt(4 a c / M_uu), hv = sqrt(4 a c / M_vv) (a = TESS_AIM, c = chord), scaled
 *          down together if (M_uu hu^2 + 2 M_uv hu hv + M_vv hv^2) > 8 a c; each u span gets the
 *          most steps any of its patches asks for (the grid is a tensor product).
 */
static gs_status apriori_grid(const face_ctx *fc, const dvec *bu, const dvec *bv, dvec *us,
                              dvec *vs, double *est)
{
    size_t nsu = bu->n - 1, nsv = bv->n - 1, i, j;
    int *nu = calloc(nsu, sizeof *nu), *nv = calloc(nsv, sizeof *nv), a, b, k;
    double target = 8.0 * TESS_AIM * fc->chord, cnt_u = 0, cnt_v = 0;
    gs_status st = GS_OK;
    if (!nu || !nv) {
        st = GS_ERR_NOMEM;
        goto done;
    }
    for (i = 0; i < nsu; i++)
        for (j = 0; j < nsv; j++) {
            double ua = bu->v[i], ub = bu->v[i + 1], va = bv->v[j], vb = bv->v[j + 1];
            double muu = 0, muv = 0, mvv = 0, hu, hv, q, du = ub - ua, dv = vb - va;
            double tu = HUGE_VAL, tv = HUGE_VAL; /* steps for the normal-turn limit */
            gs_vec3 d[GS_NURBS_SDIM][GS_NURBS_SDIM], n;
            for (a = 0; a < TESS_HESS_SAMPLES; a++)
                for (b = 0; b < TESS_HESS_SAMPLES; b++) {
                    double u = ua + du * a / (TESS_HESS_SAMPLES - 1);
                    double v = va + dv * b / (TESS_HESS_SAMPLES - 1);
                    /* stay inside the span so the span's own polynomial is evaluated */
                    u = clampd(u, ua + 1e-9 * du, ub - 1e-9 * du);
                    v = clampd(v, va + 1e-9 * dv, vb - 1e-9 * dv);
                    gs_nurbs_surface_derivs(fc->s, u, v, 2, d, NULL);
                    n = gs_v3_unit(gs_v3_cross(d[1][0], d[0][1]));
                    if (!(gs_v3_norm(n) > 0.5)) { /* degenerate point: whole vectors */
                        muu = fmax(muu, gs_v3_norm(d[2][0]));
                        muv = fmax(muv, gs_v3_norm(d[1][1]));
                        mvv = fmax(mvv, gs_v3_norm(d[0][2]));
                        continue;
                    }
                    muu = fmax(muu, fabs(gs_v3_dot(d[2][0], n)));
                    muv = fmax(muv, fabs(gs_v3_dot(d[1][1], n)));
                    mvv = fmax(mvv, fabs(gs_v3_dot(d[0][2], n)));
                    /* the normal turns by about |L| hu / |S_u| over a step hu (|N| hv / |S_v|) */
                    if (fabs(gs_v3_dot(d[2][0], n)) > 0)
                        tu = fmin(tu, TESS_TURN_AIM * gs_v3_norm(d[1][0]) /
                                          (TESS_HESS_SAFETY * fabs(gs_v3_dot(d[2][0], n))));
                    if (fabs(gs_v3_dot(d[0][2], n)) > 0)
                        tv = fmin(tv, TESS_TURN_AIM * gs_v3_norm(d[0][1]) /
                                          (TESS_HESS_SAFETY * fabs(gs_v3_dot(d[0][2], n))));
                }
            muu *= TESS_HESS_SAFETY;
            muv *= TESS_HESS_SAFETY;
            mvv *= TESS_HESS_SAFETY;
            hu = muu > 0 ? fmin(du, sqrt(0.5 * target / muu)) : du;
            hv = mvv > 0 ? fmin(dv, sqrt(0.5 * target / mvv)) : dv;
            q = muu * hu * hu + 2 * muv * hu * hv + mvv * hv * hv;
            if (q > target) {
                double f = sqrt(target / q);
                hu *= f;
                hv *= f;
            }
            hu = fmin(hu, tu);
            hv = fmin(hv, tv);
            k = (int)fmin(1e6, ceil(du / hu - 1e-9));
            if (k > nu[i])
                nu[i] = k;
            k = (int)fmin(1e6, ceil(dv / hv - 1e-9));
            if (k > nv[j])
                nv[j] = k;
        }
    for (i = 0; i < nsu; i++)
        cnt_u += nu[i] < 1 ? 1 : nu[i];
    for (j = 0; j < nsv; j++)
        cnt_v += nv[j] < 1 ? 1 : nv[j];
    *est = 2.0 * cnt_u * cnt_v;
    if (*est > GS_TESS_MAX_TRIS)
        goto done;
    for (i = 0; i < nsu && st == GS_OK; i++) {
        int n = nu[i] < 1 ? 1 : nu[i];
        for (k = 0; k < n && st == GS_OK; k++)
            st = dvec_push(us, bu->v[i] + (bu->v[i + 1] - bu->v[i]) * k / n);
    }
    if (st == GS_OK)
        st = dvec_push(us, bu->v[nsu]);
    for (j = 0; j < nsv && st == GS_OK; j++) {
        int n = nv[j] < 1 ? 1 : nv[j];
        for (k = 0; k < n && st == GS_OK; k++)
            st = dvec_push(vs, bv->v[j] + (bv->v[j + 1] - bv->v[j]) * k / n);
    }
    if (st == GS_OK)
        st = dvec_push(vs, bv->v[nsv]);
done:
    free(nu);
    free(nv);
    return st;
}

/* ---- boundary curves: sampling, and sharing between faces ------------------------------ */

static size_t grid_interval(const dvec *lines, double x);

static double angle_between(gs_vec3 a, gs_vec3 b)
{
    return atan2(gs_v3_norm(gs_v3_cross(a, b)), gs_v3_dot(a, b));
}

/* A boundary curve of a face: one trimming curve, or one side of the domain rectangle. */
typedef struct bcurve {
    int face;                 /* index into the model's faces */
    const gs_nurbs_curve *cv; /* the curve in (u, v, 0) */
    double t0, t1;            /* its domain */
    gs_vec3 x0, x1;           /* 3D end points */
    int collapsed;            /* 1: the 3D curve is one point (a pole, a collapsed side) */
    int loop_first;           /* 1 for the first curve of a loop */
    int master;               /* -1: sampled on its own; else the curve whose points it takes */
    int reversed;             /* with a master: runs the other way */
    int cyclic;               /* with a master: both closed, starting at different points */
    int shift;                /* cyclic: index of the master's sample where this curve starts */
    double lmax;              /* longest 3D segment wanted, m */
    gs_vec3 lo, hi;           /* box of 9 samples (a quick test before matching) */
    int n;                    /* samples, both ends included */
    double *t;                /* n parameters on cv */
    gs_vec3 *p;               /* n 3D points */
} bcurve;

/* Per face: what the tessellator knows before triangulating. */
typedef struct face_pre {
    face_ctx fc;
    dvec us, vs;              /* a priori grid lines */
    double su, sv;            /* parameter scales (RMS |S_u|, |S_v|), m per unit */
    double lmax;              /* longest 3D edge of the a priori grid, m */
    gs_nurbs_curve side[4];   /* the domain rectangle's sides (untrimmed faces) */
    int first_curve, ncurves; /* its boundary curves in the model's bcurve array */
    double est_tris;          /* a priori triangles, weighted by the evaluation cost (face_setup) */
} face_pre;

static gs_vec3 curve_on_surface(const face_pre *fp, const bcurve *b, double t)
{
    gs_vec3 q = gs_nurbs_curve_point(b->cv, t);
    return gs_nurbs_surface_point(fp->fc.s, q.x, q.y);
}

/* Distance from p to the segment a-b. */
static double point_segment(gs_vec3 p, gs_vec3 a, gs_vec3 b)
{
    gs_vec3 ab = gs_v3_sub(b, a), ap = gs_v3_sub(p, a);
    double l2 = gs_v3_dot(ab, ab), s = l2 > 0 ? gs_v3_dot(ap, ab) / l2 : 0.0;
    s = clampd(s, 0.0, 1.0);
    return gs_v3_norm(gs_v3_sub(ap, gs_v3_scale(ab, s)));
}

typedef struct sample_acc {
    dvec t;
    gs_vec3 *p;
    size_t n, cap;
} sample_acc;

static gs_status acc_push(sample_acc *a, double t, gs_vec3 p)
{
    gs_status st;
    if (a->n >= TESS_MAX_BOUNDARY)
        return GS_ERR_ARG; /* a degenerate curve: counted as it grows (boundary_setup names it) */
    if (a->n == a->cap) {
        size_t cap = a->cap ? 2 * a->cap : 64;
        gs_vec3 *q = realloc(a->p, cap * sizeof *q);
        if (!q)
            return GS_ERR_NOMEM;
        a->p = q;
        a->cap = cap;
    }
    if ((st = dvec_push(&a->t, t)) != GS_OK)
        return st;
    a->p[a->n++] = p;
    return GS_OK;
}

/* The longer 3D side of the a priori grid cell at parameter t of boundary curve b: boundary
 * samples are kept about as dense as the grid next to them (no slivers in between). */
static double grid_step(const face_pre *fp, const bcurve *b, double t)
{
    gs_vec3 q = gs_nurbs_curve_point(b->cv, t), d[GS_NURBS_SDIM][GS_NURBS_SDIM];
    double u = clampd(q.x, fp->fc.u0, fp->fc.u1), v = clampd(q.y, fp->fc.v0, fp->fc.v1);
    size_t i = grid_interval(&fp->us, u), j = grid_interval(&fp->vs, v);
    gs_nurbs_surface_derivs(fp->fc.s, u, v, 1, d, NULL);
    return fmax(gs_v3_norm(d[1][0]) * (fp->us.v[i + 1] - fp->us.v[i]),
                gs_v3_norm(d[0][1]) * (fp->vs.v[j + 1] - fp->vs.v[j]));
}

/*
 * PURPOSE: bisect [ta, tb] of a boundary curve until each piece's 3D sagitta is within
 *          TESS_BOUNDARY_AIM of the chord, its chord is at most lmax and the surface normal
 *          turns by at most TESS_MAX_TURN_RAD along it; append the piece ends after ta.
 * METHOD:  the sagitta is measured at 1/4, 1/2, 3/4 of the piece (distance to the chord).
 */
static gs_status sample_piece(const face_pre *fp, const bcurve *b, double ta, gs_vec3 pa,
                              double tb, gs_vec3 pb, int depth, sample_acc *acc)
{
    double sag = 0.0, tm = 0.5 * (ta + tb);
    gs_vec3 pm = curve_on_surface(fp, b, tm);
    int k, split = 0;
    gs_status st;
    if (depth < 40 && tb - ta > 1e-12 * (b->t1 - b->t0)) {
        for (k = 1; k <= 3; k++) {
            gs_vec3 q = k == 2 ? pm : curve_on_surface(fp, b, ta + 0.25 * k * (tb - ta));
            sag = fmax(sag, point_segment(q, pa, pb));
        }
        split = sag > TESS_BOUNDARY_AIM * fp->fc.chord || gs_v3_norm(gs_v3_sub(pb, pa)) > b->lmax ||
                gs_v3_norm(gs_v3_sub(pb, pa)) > TESS_BOUNDARY_GRID * grid_step(fp, b, tm);
        if (!split) {
            gs_vec3 qa = gs_nurbs_curve_point(b->cv, ta), qb = gs_nurbs_curve_point(b->cv, tb), na,
                    nb;
            int da, db;
            na = vertex_normal(&fp->fc, qa.x, qa.y, &da);
            nb = vertex_normal(&fp->fc, qb.x, qb.y, &db);
            split = !da && !db && angle_between(na, nb) > TESS_MAX_TURN_RAD;
        }
    }
    if (split) {
        if ((st = sample_piece(fp, b, ta, pa, tm, pm, depth + 1, acc)) != GS_OK)
            return st;
        return sample_piece(fp, b, tm, pm, tb, pb, depth + 1, acc);
    }
    return acc_push(acc, tb, pb);
}

/* Distinct interior knots of c as the first subdivision of its domain (plus a minimum of
 * TESS_CURVE_MIN_PIECES pieces), into brk. */
static gs_status curve_breaks(const gs_nurbs_curve *c, double t0, double t1, dvec *brk)
{
    dvec k = {NULL, 0, 0};
    size_t i;
    int j;
    gs_status st = span_breaks(c->knots, c->nknots, t0, t1, &k);
    for (i = 0; i + 1 < k.n && st == GS_OK; i++)
        for (j = 0; j < TESS_CURVE_MIN_PIECES && st == GS_OK; j++)
            st = dvec_push(brk, k.v[i] + (k.v[i + 1] - k.v[i]) * j / TESS_CURVE_MIN_PIECES);
    if (st == GS_OK)
        st = dvec_push(brk, t1);
    free(k.v);
    return st;
}

/* 1 if c is a straight segment in parameter space along u or v (a domain side, or a trimming
 * line on an iso-line), whose parameter runs linearly along it. */
static int iso_segment(const gs_nurbs_curve *c)
{
    gs_vec3 a, b;
    if (c->degree != 1 || c->ncp != 2)
        return 0;
    a = gs_nurbs_curve_get_point(c, 0, NULL);
    b = gs_nurbs_curve_get_point(c, 1, NULL);
    return a.x == b.x || a.y == b.y;
}

/* Parameters on the iso-segment b where it meets the current grid lines across it (ends
 * included, increasing). */
static gs_status grid_breaks(const face_pre *fp, const bcurve *b, dvec *brk)
{
    gs_vec3 qa = gs_nurbs_curve_point(b->cv, b->t0), qb = gs_nurbs_curve_point(b->cv, b->t1);
    const dvec *lines = fabs(qb.x - qa.x) * fp->su >= fabs(qb.y - qa.y) * fp->sv ? &fp->us : &fp->vs;
    double a = lines == &fp->us ? qa.x : qa.y, z = lines == &fp->us ? qb.x : qb.y;
    size_t i;
    gs_status st = dvec_push(brk, b->t0);
    for (i = 0; i < lines->n && st == GS_OK; i++) {
        double f = (lines->v[i] - a) / (z - a);
        if (f > 1e-9 && f < 1 - 1e-9)
            st = dvec_push(brk, b->t0 + f * (b->t1 - b->t0));
    }
    if (st == GS_OK)
        st = dvec_push(brk, b->t1);
    if (st == GS_OK && z < a) { /* keep increasing t */
        size_t lo = 1, hi = brk->n - 2;
        while (lo < hi) {
            double x = brk->v[lo];
            brk->v[lo++] = brk->v[hi];
            brk->v[hi--] = x;
        }
    }
    return st;
}

/* Sample b on its own (not from a master).  Collapsed curves (a point in space) take the grid
 * lines crossing them, so that a pole is fanned regularly; iso-segments start from the grid
 * lines (samples level with the interior grid), other curves from their knots; then both are
 * bisected to the chord (sample_piece). */
static gs_status sample_own(const face_pre *fp, bcurve *b)
{
    sample_acc acc = {{NULL, 0, 0}, NULL, 0, 0};
    dvec brk = {NULL, 0, 0};
    size_t i;
    gs_status st;
    if (b->collapsed) {
        st = grid_breaks(fp, b, &brk);
        for (i = 0; i < brk.n && st == GS_OK; i++)
            st = acc_push(&acc, brk.v[i], curve_on_surface(fp, b, brk.v[i]));
    } else {
        st = iso_segment(b->cv) ? grid_breaks(fp, b, &brk) : curve_breaks(b->cv, b->t0, b->t1, &brk);
        if (st == GS_OK)
            st = acc_push(&acc, b->t0, b->x0);
        for (i = 0; i + 1 < brk.n && st == GS_OK; i++) {
            gs_vec3 pa = acc.p[acc.n - 1];
            gs_vec3 pb = i + 2 == brk.n ? b->x1 : curve_on_surface(fp, b, brk.v[i + 1]);
            st = sample_piece(fp, b, brk.v[i], pa, brk.v[i + 1], pb, 0, &acc);
        }
    }
    free(brk.v);
    if (st != GS_OK) {
        free(acc.t.v);
        free(acc.p);
        return st;
    }
    b->n = (int)acc.n;
    b->t = acc.t.v;
    b->p = acc.p;
    return GS_OK;
}

/* Parameter on b (in [lo, hi]) of the point nearest to p: golden-section search. */
static double nearest_on_curve(const face_pre *fp, const bcurve *b, gs_vec3 p, double lo,
                               double hi)
{
    const double g = 0.6180339887498949;
    double x1 = hi - g * (hi - lo), x2 = lo + g * (hi - lo);
    double f1 = gs_v3_norm(gs_v3_sub(curve_on_surface(fp, b, x1), p));
    double f2 = gs_v3_norm(gs_v3_sub(curve_on_surface(fp, b, x2), p));
    int it;
    for (it = 0; it < 60; it++) {
        if (f1 < f2) {
            hi = x2;
            x2 = x1;
            f2 = f1;
            x1 = hi - g * (hi - lo);
            f1 = gs_v3_norm(gs_v3_sub(curve_on_surface(fp, b, x1), p));
        } else {
            lo = x1;
            x1 = x2;
            f1 = f2;
            x2 = lo + g * (hi - lo);
            f2 = gs_v3_norm(gs_v3_sub(curve_on_surface(fp, b, x2), p));
        }
    }
    return 0.5 * (lo + hi);
}

/*
 * PURPOSE: give slave b the 3D points of its master m (reversed if b->reversed), with b's own
 *          parameters found by projection onto b's 3D curve.
 * OUTPUT:  GS_OK; GS_ERR_RANGE if a projected point is farther than tol from b's curve (then
 *          the caller samples b on its own).
 * METHOD:  dense samples of b (TESS_SLAVE_DENSITY per master segment) and of m's points by
 *          cumulative 3D chord length give each point's starting bracket; golden section
 *          refines it (monotone: each bracket starts at the previous parameter).
 */
static gs_status sample_slave(const face_pre *fp, bcurve *b, const bcurve *m, double tol)
{
    int n = m->n, nd = TESS_SLAVE_DENSITY * n + 64, k, j;
    double *dt = malloc((size_t)(nd + 1) * sizeof *dt), *dl = malloc((size_t)(nd + 1) * sizeof *dl);
    double *ml = malloc((size_t)n * sizeof *ml), prev;
    gs_vec3 prevp = {0, 0, 0};
    gs_status st = GS_OK;
    b->t = malloc((size_t)n * sizeof *b->t);
    b->p = malloc((size_t)n * sizeof *b->p);
    if (!dt || !dl || !ml || !b->t || !b->p) {
        st = GS_ERR_NOMEM;
        goto done;
    }
    for (k = 0; k <= nd; k++) {
        gs_vec3 q;
        dt[k] = b->t0 + (b->t1 - b->t0) * k / nd;
        q = curve_on_surface(fp, b, dt[k]);
        dl[k] = k ? dl[k - 1] + gs_v3_norm(gs_v3_sub(q, prevp)) : 0.0;
        prevp = q;
    }
    for (k = 0; k < n; k++) {
        int mk = b->cyclic ? (b->reversed ? ((b->shift - k) % (n - 1) + (n - 1)) % (n - 1)
                                          : (b->shift + k) % (n - 1))
                           : (b->reversed ? n - 1 - k : k);
        ml[k] = k ? ml[k - 1] + gs_v3_norm(gs_v3_sub(m->p[mk], b->p[k - 1])) : 0.0;
        b->p[k] = m->p[mk];
    }
    b->n = n;
    b->t[0] = b->t0;
    b->t[n - 1] = b->t1;
    prev = b->t0;
    j = 0;
    for (k = 1; k + 1 < n; k++) {
        double f = ml[n - 1] > 0 ? ml[k] / ml[n - 1] * dl[nd] : 0.0, lo, hi;
        while (j < nd && dl[j + 1] < f)
            j++;
        lo = fmax(prev, dt[j > 2 ? j - 2 : 0]);
        hi = dt[j + 3 < nd ? j + 3 : nd];
        if (hi <= lo)
            hi = fmin(b->t1, lo + 3.0 * (b->t1 - b->t0) / nd);
        b->t[k] = nearest_on_curve(fp, b, b->p[k], lo, hi);
        prev = b->t[k];
        if (gs_v3_norm(gs_v3_sub(curve_on_surface(fp, b, b->t[k]), b->p[k])) > tol) {
            st = GS_ERR_RANGE;
            goto done;
        }
    }
done:
    free(dt);
    free(dl);
    free(ml);
    if (st != GS_OK) {
        free(b->t);
        free(b->p);
        b->t = NULL;
        b->p = NULL;
        b->n = 0;
    }
    return st;
}

/* 1 if boundary curves a and b (not collapsed) are the same 3D curve within tol; *rev set when
 * they run in opposite directions. */
static int curves_match(const face_pre *fa, const bcurve *a, const face_pre *fb, const bcurve *b,
                        double tol, int *rev, int *cyclic)
{
    double tk[3];
    int k, same = 0, swapped = 0, closed;
    if (gs_v3_norm(gs_v3_sub(a->x0, b->x0)) <= tol && gs_v3_norm(gs_v3_sub(a->x1, b->x1)) <= tol)
        same = 1;
    if (gs_v3_norm(gs_v3_sub(a->x0, b->x1)) <= tol && gs_v3_norm(gs_v3_sub(a->x1, b->x0)) <= tol)
        swapped = 1;
    closed = gs_v3_norm(gs_v3_sub(a->x0, a->x1)) <= tol && gs_v3_norm(gs_v3_sub(b->x0, b->x1)) <= tol;
    if (!same && !swapped && !closed)
        return 0;
    {
        /* boxes of 9 samples: the same curve's boxes differ by at most the samples' spacing */
        double ext = fmax(gs_v3_norm(gs_v3_sub(a->hi, a->lo)), gs_v3_norm(gs_v3_sub(b->hi, b->lo)));
        if (gs_v3_norm(gs_v3_sub(a->lo, b->lo)) > 0.25 * ext + tol ||
            gs_v3_norm(gs_v3_sub(a->hi, b->hi)) > 0.25 * ext + tol)
            return 0;
    }
    for (k = 1; k <= 3; k++) {
        gs_vec3 p = curve_on_surface(fa, a, a->t0 + 0.25 * k * (a->t1 - a->t0));
        int j, best = 0;
        double bd = HUGE_VAL, lo, hi;
        for (j = 0; j <= 32; j++) {
            double d = gs_v3_norm(gs_v3_sub(curve_on_surface(fb, b, b->t0 + (b->t1 - b->t0) * j / 32), p));
            if (d < bd) {
                bd = d;
                best = j;
            }
        }
        lo = b->t0 + (b->t1 - b->t0) * (best > 0 ? best - 1 : 0) / 32;
        hi = b->t0 + (b->t1 - b->t0) * (best < 32 ? best + 1 : 32) / 32;
        tk[k - 1] = nearest_on_curve(fb, b, p, lo, hi);
        if (gs_v3_norm(gs_v3_sub(curve_on_surface(fb, b, tk[k - 1]), p)) > tol)
            return 0;
    }
    *cyclic = 0;
    /* direction from the interior points (end points alone cannot tell for closed curves) */
    if (tk[0] < tk[1] && tk[1] < tk[2] && same)
        *rev = 0;
    else if (tk[0] > tk[1] && tk[1] > tk[2] && swapped)
        *rev = 1;
    else if (closed) {
        /* closed curves starting at different points: the order of the three points on b,
         * cyclically, gives the direction */
        int up = (tk[0] < tk[1]) + (tk[1] < tk[2]) + (tk[2] < tk[0]);
        if (up == 2)
            *rev = 0;
        else if (up == 1)
            *rev = 1;
        else
            return 0;
        *cyclic = 1;
    } else
        return 0;
    return 1;
}

/*
 * PURPOSE: make the (closed) master m hold a sample at the start point of its cyclic slave b,
 *          and set b->shift to its index.
 * METHOD:  the nearest sample of m to b's start; if it is farther than tol, the point of m's
 *          curve nearest to it (golden section between the neighbouring samples) is inserted.
 */
static gs_status cyclic_start(const face_pre *fm, bcurve *m, bcurve *b, double tol)
{
    int k, best = 0;
    double bd = HUGE_VAL, t, lo, hi, *nt;
    gs_vec3 p, *np;
    for (k = 0; k < m->n - 1; k++) {
        double d = gs_v3_norm(gs_v3_sub(m->p[k], b->x0));
        if (d < bd) {
            bd = d;
            best = k;
        }
    }
    if (bd <= tol) {
        b->shift = best;
        return GS_OK;
    }
    /* between best - 1 and best + 1 (cyclically: the closed curve's ends are one point) */
    lo = best > 0 ? m->t[best - 1] : m->t[0];
    hi = m->t[best + 1];
    t = nearest_on_curve(fm, m, b->x0, lo, hi);
    if (best == 0 && t <= m->t[0]) { /* before the master's start: look at its end instead */
        t = nearest_on_curve(fm, m, b->x0, m->t[m->n - 2], m->t[m->n - 1]);
        best = m->n - 2;
    }
    p = curve_on_surface(fm, m, t);
    nt = realloc(m->t, ((size_t)m->n + 1) * sizeof *nt);
    if (!nt)
        return GS_ERR_NOMEM;
    m->t = nt;
    np = realloc(m->p, ((size_t)m->n + 1) * sizeof *np);
    if (!np)
        return GS_ERR_NOMEM;
    m->p = np;
    k = t > m->t[best] ? best + 1 : best; /* insert before index k */
    if (k == 0)
        k = 1;
    memmove(m->t + k + 1, m->t + k, (size_t)(m->n - k) * sizeof *m->t);
    memmove(m->p + k + 1, m->p + k, (size_t)(m->n - k) * sizeof *m->p);
    m->t[k] = t;
    m->p[k] = p;
    m->n++;
    b->shift = k;
    return GS_OK;
}

/* ---- one face: constrained Delaunay triangulation in scaled parameter space ------------ */

typedef struct fvert {
    double u, v;
    gs_vec3 p, n;
    int boundary, degen;
} fvert;

typedef struct face_mesh {
    fvert *v;                 /* vertex k is the triangulation's vertex k + 3 */
    size_t n, cap;
} face_mesh;

static gs_status fm_push(face_mesh *m, const fvert *v)
{
    if (m->n == m->cap) {
        size_t cap = m->cap ? 2 * m->cap : 1024;
        fvert *q = realloc(m->v, cap * sizeof *q);
        if (!q)
            return GS_ERR_NOMEM;
        m->v = q;
        m->cap = cap;
    }
    m->v[m->n++] = *v;
    return GS_OK;
}

/* Insert a point (u, v) into the triangulation and the face's vertices (if new). */
static gs_status face_point(const face_pre *fp, cdt *c, face_mesh *fm, double u, double v,
                            const gs_vec3 *p_given, int boundary, int *id)
{
    gs_status st = cdt_insert(c, (u - fp->fc.u0) * fp->su, (v - fp->fc.v0) * fp->sv, id);
    fvert fv;
    if (st != GS_OK)
        return st;
    if ((size_t)*id < fm->n + 3)
        return GS_OK; /* an existing point */
    fv.u = u;
    fv.v = v;
    fv.p = p_given ? *p_given : gs_nurbs_surface_point(fp->fc.s, u, v);
    fv.n = vertex_normal(&fp->fc, u, v, &fv.degen);
    fv.boundary = boundary;
    return fm_push(fm, &fv);
}

/* Distance from (x, y) to the segment a-b in the plane. */
static double dist2d(double x, double y, const double *a, const double *b)
{
    double ex = b[0] - a[0], ey = b[1] - a[1], l2 = ex * ex + ey * ey, s;
    s = l2 > 0 ? ((x - a[0]) * ex + (y - a[1]) * ey) / l2 : 0.0;
    s = clampd(s, 0.0, 1.0);
    return hypot(x - a[0] - s * ex, y - a[1] - s * ey);
}

static int cmp_double(const void *a, const void *b)
{
    double x = *(const double *)a, y = *(const double *)b;
    return x < y ? -1 : x > y;
}

/* Index of the grid interval of lines holding x (0..n-2). */
static size_t grid_interval(const dvec *lines, double x)
{
    size_t lo = 0, hi = lines->n - 1;
    while (hi - lo > 1) {
        size_t mid = (lo + hi) / 2;
        if (lines->v[mid] <= x)
            lo = mid;
        else
            hi = mid;
    }
    return lo;
}

/*
 * PURPOSE: the interior grid points of a face: grid points inside the region (even-odd against
 *          the sampled loops, per grid row) and at least TESS_CLEARANCE of the local grid step
 *          away from every boundary segment (scaled parameter space), inserted into c.
 * INPUT:   segs: nseg boundary segments in scaled coordinates (x0, y0, x1, y1).
 */
static gs_status interior_points(const face_pre *fp, cdt *c, face_mesh *fm, const double (*segs)[4],
                                 size_t nseg)
{
    const dvec *us = &fp->us, *vs = &fp->vs;
    size_t nu = us->n, nv = vs->n, ncell = (nu - 1) * (nv - 1), i, j, s;
    size_t *start = calloc(ncell + 1, sizeof *start), *fill = NULL, *list = NULL, total = 0;
    double *xs = malloc((nseg + 1) * sizeof *xs);
    gs_status st = GS_OK;
    int id;
    if (!start || !xs) {
        st = GS_ERR_NOMEM;
        goto done;
    }
    /* bucket the segments by the grid cells their boxes touch (two passes: count, fill) */
    for (int pass = 0; pass < 2; pass++) {
        for (s = 0; s < nseg; s++) {
            double ua = fp->fc.u0 + fmin(segs[s][0], segs[s][2]) / fp->su;
            double ub = fp->fc.u0 + fmax(segs[s][0], segs[s][2]) / fp->su;
            double va = fp->fc.v0 + fmin(segs[s][1], segs[s][3]) / fp->sv;
            double vb = fp->fc.v0 + fmax(segs[s][1], segs[s][3]) / fp->sv;
            size_t i0 = grid_interval(us, ua), i1 = grid_interval(us, ub);
            size_t j0 = grid_interval(vs, va), j1 = grid_interval(vs, vb), a, b;
            i0 = i0 > 0 ? i0 - 1 : 0;
            j0 = j0 > 0 ? j0 - 1 : 0;
            i1 = i1 + 1 < nu - 1 ? i1 + 1 : nu - 2;
            j1 = j1 + 1 < nv - 1 ? j1 + 1 : nv - 2;
            for (b = j0; b <= j1; b++)
                for (a = i0; a <= i1; a++) {
                    size_t cell = a + b * (nu - 1);
                    if (pass == 0)
                        start[cell + 1]++;
                    else
                        list[fill[cell]++] = s;
                }
        }
        if (pass == 0) {
            for (i = 0; i < ncell; i++)
                start[i + 1] += start[i];
            total = start[ncell];
            list = malloc((total + 1) * sizeof *list);
            fill = malloc((ncell + 1) * sizeof *fill);
            if (!list || !fill) {
                st = GS_ERR_NOMEM;
                goto done;
            }
            memcpy(fill, start, ncell * sizeof *fill);
        }
    }
    for (j = 1; j + 1 < nv && st == GS_OK; j++) {
        double y = (vs->v[j] - fp->fc.v0) * fp->sv;
        size_t nx = 0, k = 0;
        for (s = 0; s < nseg; s++) {
            double ya = segs[s][1], yb = segs[s][3];
            if ((ya > y) != (yb > y))
                xs[nx++] = segs[s][0] + (y - ya) * (segs[s][2] - segs[s][0]) / (yb - ya);
        }
        qsort(xs, nx, sizeof *xs, cmp_double);
        for (i = 1; i + 1 < nu && st == GS_OK; i++) {
            double x = (us->v[i] - fp->fc.u0) * fp->su, h, dmin = HUGE_VAL;
            size_t ci, cj, a, b;
            while (k < nx && xs[k] <= x)
                k++;
            if ((nx - k) % 2 == 0)
                continue; /* outside: an even number of crossings to the right */
            h = fmin(fmin(us->v[i] - us->v[i - 1], us->v[i + 1] - us->v[i]) * fp->su,
                     fmin(vs->v[j] - vs->v[j - 1], vs->v[j + 1] - vs->v[j]) * fp->sv);
            for (cj = j - 1; cj <= j; cj++)
                for (ci = i - 1; ci <= i; ci++) {
                    size_t cell = ci + cj * (nu - 1);
                    for (a = start[cell]; a < start[cell + 1]; a++) {
                        b = list[a];
                        dmin = fmin(dmin, dist2d(x, y, segs[b], segs[b] + 2));
                    }
                }
            if (dmin < TESS_CLEARANCE * h)
                continue;
            st = face_point(fp, c, fm, us->v[i], vs->v[j], NULL, 0, &id);
        }
    }
done:
    free(start);
    free(fill);
    free(list);
    free(xs);
    return st;
}

/* Verification error and normal turn of triangle t of c; 1 if it passes. */
static int check_triangle(face_ctx *fc, const cdt *c, const face_mesh *fm, int t, double *err)
{
    double uv[3][2], turn = 0.0;
    gs_vec3 p[3];
    const fvert *w[3];
    int k, dg[3];
    for (k = 0; k < 3; k++) {
        w[k] = &fm->v[c->t[t].v[k] - 3];
        uv[k][0] = w[k]->u;
        uv[k][1] = w[k]->v;
        p[k] = w[k]->p;
        dg[k] = w[k]->degen;
    }
    *err = triangle_error(fc, uv, p, dg);
    for (k = 0; k < 3; k++) {
        const fvert *a = w[k], *b = w[(k + 1) % 3];
        if (a->degen || b->degen || (a->boundary && b->boundary))
            continue;
        turn = fmax(turn, angle_between(a->n, b->n));
    }
    {
        /* the flat triangle's own normal against its vertex normals: keeps neighbouring
         * triangles of a smooth surface within 2 TESS_FACET_TURN_RAD of each other, so no false
         * creases (30 deg) */
        gs_vec3 g = gs_v3_unit(gs_v3_cross(gs_v3_sub(p[1], p[0]), gs_v3_sub(p[2], p[0])));
        int nd = (w[0]->degen != 0) + (w[1]->degen != 0) + (w[2]->degen != 0);
        int nb = w[0]->boundary + w[1]->boundary + w[2]->boundary;
        if (fc->reversed)
            g = gs_v3_scale(g, -1.0);
        /* two degenerate vertices: the triangle collapses and is dropped; two boundary vertices:
         * the tilt comes from the fixed boundary chord, which interior refinement cannot
         * change (it would only steepen it) */
        for (k = 0; k < 3 && nd < 2 && nb < 2; k++)
            if (angle_between(g, w[k]->n) > TESS_FACET_TURN_RAD)
                return 0;
    }
    return *err <= TESS_ACCEPT * fc->chord && turn <= TESS_MAX_TURN_RAD;
}

/*
 * A triangle with one degenerate vertex P (a pole) whose other two vertices lie on one iso-line
 * through P (in space: P, a and b collinear, as when P is joined to two points of the same
 * meridian) is a zero-area sliver.  Returns the index (in t) of the vertex nearer to P in space,
 * whose opposite edge P-far should be flipped, or -1.
 */
static int pole_sliver(const cdt *c, const face_mesh *fm, int t)
{
    const fvert *w[3];
    int k, pk = -1, nd = 0;
    for (k = 0; k < 3; k++) {
        w[k] = &fm->v[c->t[t].v[k] - 3];
        if (w[k]->degen) {
            nd++;
            pk = k;
        }
    }
    if (nd != 1) {
        return -1;
    } else {
        /* directions from P to a and b in P's tangent plane: parallel for a sliver */
        gs_vec3 n = w[pk]->n, da = gs_v3_sub(w[(pk + 1) % 3]->p, w[pk]->p),
                db = gs_v3_sub(w[(pk + 2) % 3]->p, w[pk]->p), ta, tb;
        double la = gs_v3_norm(da), lb = gs_v3_norm(db);
        ta = gs_v3_sub(da, gs_v3_scale(n, gs_v3_dot(da, n)));
        tb = gs_v3_sub(db, gs_v3_scale(n, gs_v3_dot(db, n)));
        if (!(fabs(gs_v3_dot(gs_v3_cross(ta, tb), n)) <= TESS_SLIVER_SIN * gs_v3_norm(ta) * gs_v3_norm(tb)))
            return -1;
        return la <= lb ? (pk + 1) % 3 : (pk + 2) % 3;
    }
}

/* Insert the midpoints of the marked intervals of lines (marks[i] for [lines[i], lines[i+1]]). */
static gs_status split_marked(dvec *lines, const unsigned char *marks)
{
    dvec out = {NULL, 0, 0};
    size_t i;
    gs_status st = GS_OK;
    for (i = 0; i + 1 < lines->n && st == GS_OK; i++) {
        st = dvec_push(&out, lines->v[i]);
        if (st == GS_OK && marks[i])
            st = dvec_push(&out, 0.5 * (lines->v[i] + lines->v[i + 1]));
    }
    if (st == GS_OK)
        st = dvec_push(&out, lines->v[lines->n - 1]);
    if (st != GS_OK) {
        free(out.v);
        return st;
    }
    free(lines->v);
    *lines = out;
    return GS_OK;
}

typedef struct seg_list {
    double (*s)[4];
    size_t n, cap;
} seg_list;

static gs_status seg_push(seg_list *l, const double *a, const double *b)
{
    if (l->n == l->cap) {
        size_t cap = l->cap ? 2 * l->cap : 256;
        double(*q)[4] = realloc(l->s, cap * sizeof *q);
        if (!q)
            return GS_ERR_NOMEM;
        l->s = q;
        l->cap = cap;
    }
    l->s[l->n][0] = a[0];
    l->s[l->n][1] = a[1];
    l->s[l->n][2] = b[0];
    l->s[l->n][3] = b[1];
    l->n++;
    return GS_OK;
}

/* The boundary samples of face fp (a collapsed curve counted as its grid lines). */
static long long boundary_samples(const face_pre *fp, const bcurve *bc)
{
    long long n = 0;
    int ci;
    for (ci = fp->first_curve; ci < fp->first_curve + fp->ncurves; ci++)
        n += bc[ci].collapsed ? (long long)fp->us.n + (long long)fp->vs.n : bc[ci].n;
    return n;
}

/*
 * PURPOSE: one triangulation of a face from its boundary samples and its current grid.
 * OUTPUT:  c (classified), fm (its vertices).  GS_ERR_ARG (message set) for intersecting loops.
 */
static gs_status build_face(face_pre *fp, bcurve *bc, cdt *c, face_mesh *fm, int face_index,
                            gs_err *err)
{
    face_ctx *fc = &fp->fc;
    seg_list segs = {NULL, 0, 0};
    int *ids = NULL, nids, capids = 0, li, ci, k;
    gs_status st;
    fm->n = 0;
    st = cdt_init(c, -0.01 * (fc->u1 - fc->u0) * fp->su, -0.01 * (fc->v1 - fc->v0) * fp->sv,
                  1.01 * (fc->u1 - fc->u0) * fp->su, 1.01 * (fc->v1 - fc->v0) * fp->sv);
    if (st != GS_OK)
        return st;
    {
        double npts = (double)fp->us.n * (double)fp->vs.n + (double)boundary_samples(fp, bc);
        c->work_max = (long long)(TESS_WORK_PER_POINT * npts + TESS_WORK_SQRT * npts * sqrt(npts)) + TESS_WORK_BASE;
    }
    for (li = 0, ci = fp->first_curve; ci < fp->first_curve + fp->ncurves; li++) {
        int first_id = -1, prev_id = -1, last_curve;
        nids = 0;
        for (;;) {
            bcurve *b = &bc[ci];
            last_curve = ci + 1 >= fp->first_curve + fp->ncurves || bc[ci + 1].loop_first;
            if (b->collapsed) { /* re-sampled on the current grid lines */
                free(b->t);
                free(b->p);
                b->t = NULL;
                b->p = NULL;
                if ((st = sample_own(fp, b)) != GS_OK)
                    goto done;
            }
            for (k = 0; k < b->n; k++) {
                int id;
                gs_vec3 q = gs_nurbs_curve_point(b->cv, b->t[k]);
                if (k == 0 && prev_id >= 0)
                    continue; /* the previous curve's end */
                if (k == b->n - 1 && last_curve && first_id >= 0)
                    continue; /* the loop's start */
                st = face_point(fp, c, fm, clampd(q.x, fc->u0, fc->u1),
                                clampd(q.y, fc->v0, fc->v1), &b->p[k], 1, &id);
                if (st != GS_OK)
                    goto done;
                if (nids == capids) {
                    int cap = capids ? 2 * capids : 256, *q2 = realloc(ids, (size_t)cap * sizeof *q2);
                    if (!q2) {
                        st = GS_ERR_NOMEM;
                        goto done;
                    }
                    ids = q2;
                    capids = cap;
                }
                ids[nids++] = id;
                if (first_id < 0)
                    first_id = id;
                prev_id = id;
            }
            ci++;
            if (last_curve)
                break;
        }
        for (k = 0; k < nids; k++) {
            int a = ids[k], b = ids[(k + 1) % nids];
            if (a != b && (st = seg_push(&segs, c->xy[a], c->xy[b])) != GS_OK)
                goto done;
        }
        for (k = 0; k < nids; k++) {
            int a = ids[k], b = ids[(k + 1) % nids];
            if (a == b)
                continue;
            if ((st = cdt_constrain(c, a, b)) != GS_OK) {
                if (st == GS_ERR_ARG)
                    gs_err_set(err, GS_ERR_ARG,
                               "nurbs tessellation: face %d: trimming loops intersect (loop %d)",
                               face_index, li);
                goto done;
            }
        }
    }
    if ((st = interior_points(fp, c, fm, (const double(*)[4])segs.s, segs.n)) != GS_OK)
        goto done;
    st = cdt_classify(c);
done:
    free(segs.s);
    free(ids);
    return st;
}

/*
 * PURPOSE: triangulate one face: boundary samples as constraints, interior grid points, then
 *          verify and refine until every triangle passes.
 * OUTPUT:  vertices and triangles appended to out.
 * METHOD:  CDT in parameter space scaled by (su, sv) (so that its angles are about those in
 *          space).  Pole slivers (a pole joined to two points of one meridian) are flipped
 *          away.  Every triangle is verified; a failing one bisects the grid interval(s) of the
 *          grid cell holding its centroid (the direction whose 3D side is longer, both when they
 *          are within a factor 2), and the face is triangulated again.  Boundary samples never
 *          change (other faces share them), so refinement is a tensor refinement of the
 *          interior, which keeps pole fans regular.
 */
static gs_status tess_face(face_pre *fp, bcurve *bc, uint16_t mat, tess_buf *out, int face_index,
                           gs_err *err)
{
    face_ctx *fc = &fp->fc;
    cdt c;
    face_mesh fm = {NULL, 0, 0};
    unsigned char *mu = NULL, *mv = NULL;
    double face_err = 0.0;
    int k, pass, done_ok = 0, t, fail_hist[3] = {0, 0, 0};
    size_t i;
    gs_status st = GS_OK;
    memset(&c, 0, sizeof c);
    for (pass = 0; pass < TESS_MAX_PASSES; pass++) {
        int failed = 0, flips, round;
        double est = 2.0 * (double)fp->us.n * (double)fp->vs.n;
        if (est > 2.0 * GS_TESS_MAX_TRIS) {
            st = gs_err_set(err, GS_ERR_RANGE,
                            "nurbs tessellation: face %d needs more than %.3g triangles at chord "
                            "%g m (limit %d)", face_index, est, fc->chord, GS_TESS_MAX_TRIS);
            goto done;
        }
        cdt_free(&c);
        if (boundary_samples(fp, bc) > TESS_MAX_BOUNDARY) {
            st = gs_err_set(err, GS_ERR_RANGE,
                            "nurbs tessellation: face %d: %lld boundary samples at chord %g m (limit %d): "
                            "a degenerate trimming curve or surface",
                            face_index, boundary_samples(fp, bc), fc->chord, TESS_MAX_BOUNDARY);
            goto done;
        }
        if ((st = build_face(fp, bc, &c, &fm, face_index, err)) != GS_OK) {
            if (st == GS_ERR_ARG)
                goto done;
            goto fail;
        }
        for (round = 0; round < 8; round++) {
            flips = 0;
            for (t = 0; t < c.nt; t++) {
                if (!c.t[t].inside)
                    continue;
                k = pole_sliver(&c, &fm, t);
                if (k >= 0 && cdt_flip(&c, t, k))
                    flips++;
            }
            if (!flips)
                break;
        }
        free(mu);
        free(mv);
        mu = calloc(fp->us.n, 1);
        mv = calloc(fp->vs.n, 1);
        if (!mu || !mv) {
            st = GS_ERR_NOMEM;
            goto fail;
        }
        face_err = 0.0;
        for (t = 0; t < c.nt; t++) {
            const cdt_tri *T = &c.t[t];
            double e, uc = 0, vc = 0, lu, lv;
            size_t ci, cj;
            gs_vec3 q00, q10, q01, q11;
            if (!T->inside)
                continue;
            if (check_triangle(fc, &c, &fm, t, &e)) {
                face_err = fmax(face_err, e);
                continue;
            }
            failed++;
            for (k = 0; k < 3; k++) {
                uc += fm.v[T->v[k] - 3].u / 3;
                vc += fm.v[T->v[k] - 3].v / 3;
            }
            ci = grid_interval(&fp->us, uc);
            cj = grid_interval(&fp->vs, vc);
            q00 = gs_nurbs_surface_point(fc->s, fp->us.v[ci], fp->vs.v[cj]);
            q10 = gs_nurbs_surface_point(fc->s, fp->us.v[ci + 1], fp->vs.v[cj]);
            q01 = gs_nurbs_surface_point(fc->s, fp->us.v[ci], fp->vs.v[cj + 1]);
            q11 = gs_nurbs_surface_point(fc->s, fp->us.v[ci + 1], fp->vs.v[cj + 1]);
            lu = fmax(gs_v3_norm(gs_v3_sub(q10, q00)), gs_v3_norm(gs_v3_sub(q11, q01)));
            lv = fmax(gs_v3_norm(gs_v3_sub(q01, q00)), gs_v3_norm(gs_v3_sub(q11, q10)));
            if (lu >= 0.5 * lv)
                mu[ci] = 1;
            if (lv >= 0.5 * lu)
                mv[cj] = 1;
        }
        if (!failed) {
            done_ok = 1;
            break;
        }
        if (pass >= TESS_STALL_PASS && failed >= fail_hist[(pass - 2) % 3]) {
            st = gs_err_set(err, GS_ERR_RANGE,
                            "nurbs tessellation: face %d: refinement does not converge at chord "
                            "%g m (%d triangles still fail after %d passes)", face_index,
                            fc->chord, failed, pass + 1);
            goto done;
        }
        fail_hist[pass % 3] = failed;
        if ((st = split_marked(&fp->us, mu)) != GS_OK || (st = split_marked(&fp->vs, mv)) != GS_OK)
            goto fail;
    }
    if (!done_ok) {
        st = gs_err_set(err, GS_ERR_INTERNAL,
                        "nurbs tessellation: face %d not verified to chord %g m after %d "
                        "refinement passes", face_index, fc->chord, TESS_MAX_PASSES);
        goto done;
    }
    /* emit */
    {
        size_t base = out->nvert;
        uint32_t idx;
        for (i = 0; i < fm.n; i++) {
            tess_vert tv;
            if (!(gs_v3_norm(fm.v[i].n) > 0.5)) {
                st = gs_err_set(err, GS_ERR_RANGE,
                                "nurbs tessellation: face %d: no normal at (u, v) = (%g, %g)",
                                face_index, fm.v[i].u, fm.v[i].v);
                goto done;
            }
            tv.u = fm.v[i].u;
            tv.v = fm.v[i].v;
            tv.p = fm.v[i].p;
            tv.n = fm.v[i].n;
            tv.boundary = fm.v[i].boundary;
            tv.degen = fm.v[i].degen;
            if ((st = buf_vert(out, &tv, &idx)) != GS_OK)
                goto fail;
        }
        for (t = 0; t < c.nt; t++) {
            const cdt_tri *T = &c.t[t];
            uint32_t a, b, d;
            if (!T->inside)
                continue;
            a = (uint32_t)(base + (size_t)T->v[0] - 3);
            b = (uint32_t)(base + (size_t)T->v[1] - 3);
            d = (uint32_t)(base + (size_t)T->v[2] - 3);
            if (fc->reversed)
                st = buf_tri(out, a, d, b, mat);
            else
                st = buf_tri(out, a, b, d, mat);
            if (st != GS_OK)
                goto fail;
        }
    }
    fc->max_err = fmax(fc->max_err, face_err);
    st = GS_OK;
    goto done;
fail:
    /* a failure other than memory comes from the face's geometry: bad input, exit 2 */
    if (st == GS_ERR_NOMEM)
        gs_err_set(err, st, "nurbs tessellation: out of memory on face %d", face_index);
    else if (st == GS_ERR_RANGE && c.work_max && c.work > c.work_max)
        st = gs_err_set(err, GS_ERR_RANGE,
                        "nurbs tessellation: face %d: triangulation stopped after %lld steps (budget %lld for "
                        "its %d points): a degenerate surface or trimming curve",
                        face_index, c.work, c.work_max, c.nv);
    else if (st == GS_ERR_RANGE)
        gs_err_set(err, st, "nurbs tessellation: face %d: too many vertices", face_index);
    else
        st = gs_err_set(err, GS_ERR_ARG, "nurbs tessellation: face %d: triangulation failed", face_index);
done:
    cdt_free(&c);
    free(fm.v);
    free(mu);
    free(mv);
    return st;
}

/* ---- welding across faces -------------------------------------------------------------- */

typedef struct weld_key {
    double x;
    uint32_t idx;
} weld_key;

static int cmp_weld_key(const void *a, const void *b)
{
    const weld_key *p = a, *q = b;
    return p->x < q->x ? -1 : (p->x > q->x ? 1 : (p->idx < q->idx ? -1 : p->idx > q->idx));
}

/* 1 if boundary vertices a and b at one position may be one mesh vertex: their normals agree
 * (a smooth join) within TESS_CREASE_RAD, or within TESS_WELD_DEGEN_RAD when either is a limit
 * normal at a degenerate point (a cone's tip keeps one vertex per direction). */
static int normals_join(const tess_vert *a, const tess_vert *b)
{
    double lim = (a->degen || b->degen) ? TESS_WELD_DEGEN_RAD : TESS_CREASE_RAD;
    return angle_between(a->n, b->n) <= lim;
}

/*
 * PURPOSE: weld the faces' boundary vertices.
 * OUTPUT:  every boundary vertex within tol of others (a position cluster) gets the position of
 *          the cluster's lowest vertex; rep[i] = the mesh vertex i becomes: the first vertex of its
 *          cluster whose normal joins with i's (normals_join), else i itself, so that a crease
 *          (a cube's edge) keeps one vertex per side with its own face's normal at one position,
 *          and a smooth join (patches of a sphere) one vertex whose normal is the normalised
 *          sum of the joined ones.  Interior vertices: rep[i] = i.  *moved: the largest distance
 *          a vertex moved.
 * METHOD:  boundary vertices sorted by x; pairs whose x differ by at most tol are compared;
 *          union-find by the lower index gives the position clusters.
 */
static gs_status weld_boundary(tess_buf *b, double tol, uint32_t *rep, double *moved)
{
    weld_key *keys;
    uint32_t *pr, *next_head = NULL, *first_head = NULL;
    gs_vec3 *sum = NULL;
    size_t i, j, nk = 0;
    gs_status st = GS_OK;
    *moved = 0.0;
    keys = malloc((b->nvert + 1) * sizeof *keys);
    pr = malloc((b->nvert + 1) * sizeof *pr);
    next_head = malloc((b->nvert + 1) * sizeof *next_head);
    first_head = malloc((b->nvert + 1) * sizeof *first_head);
    sum = malloc((b->nvert + 1) * sizeof *sum);
    if (!keys || !pr || !next_head || !first_head || !sum) {
        st = GS_ERR_NOMEM;
        goto done;
    }
    for (i = 0; i < b->nvert; i++) {
        rep[i] = pr[i] = (uint32_t)i;
        first_head[i] = next_head[i] = UINT32_MAX;
        if (b->vert[i].boundary) {
            keys[nk].x = b->vert[i].p.x;
            keys[nk].idx = (uint32_t)i;
            nk++;
        }
    }
    qsort(keys, nk, sizeof *keys, cmp_weld_key);
    for (i = 0; i < nk; i++)
        for (j = i + 1; j < nk && keys[j].x - keys[i].x <= tol; j++) {
            uint32_t a = keys[i].idx, c = keys[j].idx, ra, rc;
            if (gs_v3_norm(gs_v3_sub(b->vert[a].p, b->vert[c].p)) > tol)
                continue;
            for (ra = a; pr[ra] != ra;)
                ra = pr[ra];
            for (rc = c; pr[rc] != rc;)
                rc = pr[rc];
            if (ra < rc)
                pr[rc] = ra;
            else if (rc < ra)
                pr[ra] = rc;
        }
    for (i = 0; i < b->nvert; i++) {
        uint32_t r = pr[i], h;
        if (!b->vert[i].boundary)
            continue;
        while (pr[r] != r)
            r = pr[r];
        pr[i] = r;
        *moved = fmax(*moved, gs_v3_norm(gs_v3_sub(b->vert[i].p, b->vert[r].p)));
        b->vert[i].p = b->vert[r].p;
        for (h = first_head[r]; h != UINT32_MAX; h = next_head[h])
            if (normals_join(&b->vert[h], &b->vert[i]))
                break;
        if (h == UINT32_MAX) { /* a new mesh vertex at this position */
            next_head[i] = first_head[r];
            first_head[r] = (uint32_t)i;
            sum[i] = b->vert[i].n;
            rep[i] = (uint32_t)i;
        } else {
            rep[i] = h;
            sum[h] = gs_v3_add(sum[h], b->vert[i].n);
        }
    }
    for (i = 0; i < b->nvert; i++)
        if (b->vert[i].boundary && rep[i] == i && gs_v3_norm(sum[i]) > 0)
            b->vert[i].n = gs_v3_unit(sum[i]);
done:
    free(keys);
    free(pr);
    free(next_head);
    free(first_head);
    free(sum);
    return st;
}

/* ---- the model ------------------------------------------------------------------------- */

/*
 * PURPOSE: everything about face f needed before its boundary is sampled: domain, a priori
 *          grid, parameter scales, longest grid edge, and the domain sides of an untrimmed face.
 */
static gs_status face_setup(face_pre *fp, const gs_nurbs_face *f, double chord, int fi,
                            gs_err *err)
{
    dvec bu = {NULL, 0, 0}, bv = {NULL, 0, 0};
    face_ctx *fc = &fp->fc;
    double est = 0, su2 = 0, sv2 = 0, lmax = 0;
    size_t i, j;
    int a, b, k;
    gs_status st;
    gs_vec3 *row = NULL, *prev = NULL;
    fc->s = &f->surf;
    gs_nurbs_surface_domain(fc->s, &fc->u0, &fc->u1, &fc->v0, &fc->v1);
    fc->reversed = f->reversed;
    fc->chord = chord;
    if ((st = span_breaks(fc->s->knots_u, fc->s->nknots_u, fc->u0, fc->u1, &bu)) != GS_OK ||
        (st = span_breaks(fc->s->knots_v, fc->s->nknots_v, fc->v0, fc->v1, &bv)) != GS_OK ||
        (st = apriori_grid(fc, &bu, &bv, &fp->us, &fp->vs, &est)) != GS_OK)
        goto nomem;
    free(bu.v);
    free(bv.v);
    bu.v = bv.v = NULL;
    /* the work of the grid evaluations grows with (p + 1)(q + 1): weighted against bicubic's 16 */
    est *= fmax(1.0, (fc->s->degree_u + 1) * (fc->s->degree_v + 1) / 16.0);
    fp->est_tris = est;
    if (est > GS_TESS_MAX_TRIS)
        return gs_err_set(err, GS_ERR_RANGE,
                          "nurbs tessellation: face %d needs about %.3g triangles at chord %g m "
                          "(limit %d)", fi, est, chord, GS_TESS_MAX_TRIS);
    for (a = 0; a < 9; a++)
        for (b = 0; b < 9; b++) {
            gs_vec3 d[GS_NURBS_SDIM][GS_NURBS_SDIM];
            gs_nurbs_surface_derivs(fc->s, fc->u0 + (fc->u1 - fc->u0) * (a + 0.5) / 9,
                                    fc->v0 + (fc->v1 - fc->v0) * (b + 0.5) / 9, 1, d, NULL);
            su2 += gs_v3_dot(d[1][0], d[1][0]);
            sv2 += gs_v3_dot(d[0][1], d[0][1]);
        }
    fp->su = sqrt(su2 / 81);
    fp->sv = sqrt(sv2 / 81);
    if (!(fp->su > 0) || !isfinite(fp->su))
        fp->su = fp->sv > 0 ? fp->sv : 1.0;
    if (!(fp->sv > 0) || !isfinite(fp->sv))
        fp->sv = fp->su;
    /* longest 3D edge of the a priori grid */
    row = malloc(fp->us.n * sizeof *row);
    prev = malloc(fp->us.n * sizeof *prev);
    if (!row || !prev)
        goto nomem;
    for (j = 0; j < fp->vs.n; j++) {
        for (i = 0; i < fp->us.n; i++) {
            row[i] = gs_nurbs_surface_point(fc->s, fp->us.v[i], fp->vs.v[j]);
            if (i > 0)
                lmax = fmax(lmax, gs_v3_norm(gs_v3_sub(row[i], row[i - 1])));
            if (j > 0)
                lmax = fmax(lmax, gs_v3_norm(gs_v3_sub(row[i], prev[i])));
        }
        memcpy(prev, row, fp->us.n * sizeof *row);
    }
    free(row);
    free(prev);
    row = prev = NULL;
    fp->lmax = lmax > 0 ? lmax : HUGE_VAL;
    if (f->nloops == 0) {
        double c[5][2] = {{fc->u0, fc->v0}, {fc->u1, fc->v0}, {fc->u1, fc->v1}, {fc->u0, fc->v1},
                          {fc->u0, fc->v0}};
        for (k = 0; k < 4; k++)
            if ((st = gs_nurbs_curve_line(&fp->side[k], gs_v3(c[k][0], c[k][1], 0),
                                          gs_v3(c[k + 1][0], c[k + 1][1], 0), NULL)) != GS_OK)
                goto nomem;
    }
    return GS_OK;
nomem:
    free(bu.v);
    free(bv.v);
    free(row);
    free(prev);
    return gs_err_set(err, GS_ERR_NOMEM, "nurbs tessellation: out of memory on face %d", fi);
}

static void face_pre_free(face_pre *fp)
{
    int k;
    free(fp->us.v);
    free(fp->vs.v);
    for (k = 0; k < 4; k++)
        gs_nurbs_curve_release(&fp->side[k]);
}

/*
 * PURPOSE: the boundary curves of every face, which of them coincide in space (the later one
 *          takes the earlier one's 3D points), and their samples.
 */
static gs_status boundary_setup(const gs_nurbs_model *md, face_pre *fps, bcurve **out, int *nout,
                                double weld_tol, double match_tol, gs_err *err)
{
    int nb = 0, fi, li, ci, i, j, k, bad = -1;
    bcurve *bc;
    unsigned char *is_master;
    gs_status st = GS_OK;
    for (fi = 0; fi < md->nfaces; fi++) {
        const gs_nurbs_face *f = &md->faces[fi];
        if (f->nloops == 0)
            nb += 4;
        for (li = 0; li < f->nloops; li++)
            nb += f->loops[li].ncurves;
    }
    bc = calloc((size_t)nb + 1, sizeof *bc);
    is_master = calloc((size_t)nb + 1, 1);
    if (!bc || !is_master) {
        free(bc);
        free(is_master);
        return gs_err_set(err, GS_ERR_NOMEM, "nurbs tessellation: out of memory");
    }
    *out = bc;
    *nout = nb;
    for (fi = 0, i = 0; fi < md->nfaces; fi++) {
        const gs_nurbs_face *f = &md->faces[fi];
        face_pre *fp = &fps[fi];
        int nl = f->nloops ? f->nloops : 1;
        fp->first_curve = i;
        for (li = 0; li < nl; li++) {
            int nc = f->nloops ? f->loops[li].ncurves : 4;
            for (ci = 0; ci < nc; ci++, i++) {
                bcurve *b = &bc[i];
                double dmax = 0;
                b->face = fi;
                b->cv = f->nloops ? &f->loops[li].curves[ci] : &fp->side[ci];
                gs_nurbs_curve_domain(b->cv, &b->t0, &b->t1);
                b->x0 = curve_on_surface(fp, b, b->t0);
                b->x1 = curve_on_surface(fp, b, b->t1);
                b->lo = b->hi = b->x0;
                for (k = 1; k <= 8; k++) {
                    gs_vec3 q = curve_on_surface(fp, b, b->t0 + (b->t1 - b->t0) * k / 8);
                    dmax = fmax(dmax, gs_v3_norm(gs_v3_sub(q, b->x0)));
                    b->lo = gs_v3(fmin(b->lo.x, q.x), fmin(b->lo.y, q.y), fmin(b->lo.z, q.z));
                    b->hi = gs_v3(fmax(b->hi.x, q.x), fmax(b->hi.y, q.y), fmax(b->hi.z, q.z));
                }
                b->collapsed = dmax <= weld_tol;
                b->loop_first = ci == 0;
                b->master = -1;
                b->lmax = fp->lmax;
            }
        }
        fp->ncurves = i - fp->first_curve;
    }
    /* shared curves: endpoints first (cheap), then three interior points */
    for (i = 0; i < nb; i++) {
        if (bc[i].collapsed || bc[i].master >= 0)
            continue;
        for (j = i + 1; j < nb; j++) {
            int rev, cyc;
            if (bc[j].collapsed || bc[j].master >= 0 || is_master[j])
                continue;
            if (!curves_match(&fps[bc[i].face], &bc[i], &fps[bc[j].face], &bc[j], match_tol, &rev,
                              &cyc))
                continue;
            bc[j].master = i;
            bc[j].reversed = rev;
            bc[j].cyclic = cyc;
            is_master[i] = 1;
            bc[i].lmax = fmin(bc[i].lmax, bc[j].lmax);
        }
    }
    for (i = 0; i < nb && st == GS_OK; i++)
        if (bc[i].master < 0 && (st = sample_own(&fps[bc[i].face], &bc[i])) != GS_OK)
            bad = i;
    for (i = 0; i < nb && st == GS_OK; i++)
        if (bc[i].master >= 0 && bc[i].cyclic)
            st = cyclic_start(&fps[bc[bc[i].master].face], &bc[bc[i].master], &bc[i], match_tol);
    for (i = 0; i < nb && st == GS_OK; i++)
        if (bc[i].master >= 0) {
            st = sample_slave(&fps[bc[i].face], &bc[i], &bc[bc[i].master], match_tol);
            if (st == GS_ERR_RANGE) { /* not the same curve after all */
                bc[i].master = -1;
                bc[i].cyclic = 0;
                if ((st = sample_own(&fps[bc[i].face], &bc[i])) != GS_OK)
                    bad = i;
            }
        }
    free(is_master);
    if (st == GS_ERR_ARG && bad >= 0)
        return gs_err_set(err, st,
                          "nurbs tessellation: face %d: a boundary curve needs more than %d samples at chord %g m "
                          "(limit): a degenerate trimming curve or surface",
                          bc[bad].face, TESS_MAX_BOUNDARY, fps[bc[bad].face].fc.chord);
    if (st != GS_OK)
        return gs_err_set(err, st, "nurbs tessellation: out of memory (boundary samples)");
    return GS_OK;
}

gs_status gs_nurbs_model_tessellate(const gs_nurbs_model *md, double chord_m, gs_mesh *out,
                                    gs_tess_report *rep, gs_err *err)
{
    tess_buf buf;
    face_pre *fps = NULL;
    bcurve *bc = NULL;
    uint32_t *wrep = NULL, *map = NULL;
    uint16_t *matmap = NULL;
    double size, moved = 0.0, max_err = 0.0, weld_tol, match_tol;
    int fi, nb = 0, degenerate = 0;
    size_t i;
    gs_status st;
    memset(&buf, 0, sizeof buf);
    if (rep)
        memset(rep, 0, sizeof *rep);
    if (!md || !out)
        return gs_err_set(err, GS_ERR_ARG, "nurbs tessellation: no model or no output mesh");
    if (!isfinite(chord_m) || !(chord_m > 0.0))
        return gs_err_set(err, GS_ERR_ARG,
                          "nurbs tessellation: chordal tolerance %g m must be positive and "
                          "finite", chord_m);
    if (md->nfaces <= 0)
        return gs_err_set(err, GS_ERR_ARG, "nurbs tessellation: the model has no faces");
    if ((st = gs_nurbs_model_check(md, err)) != GS_OK)
        return st;
    size = gs_nurbs_model_size(md);
    if (!(chord_m >= 1e-12 * size))
        return gs_err_set(err, GS_ERR_ARG,
                          "nurbs tessellation: chordal tolerance %g m below 1e-12 of the model "
                          "size %g m", chord_m, size);
    weld_tol = fmin(TESS_WELD_REL * (size > 0 ? size : 1.0), 0.01 * chord_m);
    match_tol = fmin(TESS_MATCH_REL * (size > 0 ? size : 1.0), 0.05 * chord_m);
    gs_mesh_release(out);
    matmap = calloc((size_t)(md->nmats > 0 ? md->nmats : 1), sizeof *matmap);
    fps = calloc((size_t)md->nfaces, sizeof *fps);
    if (!matmap || !fps) {
        st = gs_err_set(err, GS_ERR_NOMEM, "nurbs tessellation: out of memory");
        goto done;
    }
    for (fi = 0; fi < md->nfaces; fi++) {
        int k;
        for (k = 0; k < 4; k++)
            gs_nurbs_curve_init(&fps[fi].side[k]);
    }
    for (fi = 0; fi < md->nmats; fi++)
        if (gs_mesh_material(out, md->mat_names[fi], &matmap[fi]) != GS_OK) {
            st = gs_err_set(err, GS_ERR_NOMEM, "nurbs tessellation: out of memory (materials)");
            goto done;
        }
    {
        double total = 0; /* every face's estimate before any is triangulated (docs/limits.md) */
        for (fi = 0; fi < md->nfaces; fi++) {
            if ((st = face_setup(&fps[fi], &md->faces[fi], chord_m, fi, err)) != GS_OK)
                goto done;
            total += fps[fi].est_tris;
            if (total > GS_TESS_MAX_TRIS) {
                st = gs_err_set(err, GS_ERR_RANGE,
                                "nurbs tessellation: faces 0..%d need about %.3g triangles at chord %g m "
                                "(limit %d in all)", fi, total, chord_m, GS_TESS_MAX_TRIS);
                goto done;
            }
        }
    }
    if ((st = boundary_setup(md, fps, &bc, &nb, weld_tol, match_tol, err)) != GS_OK)
        goto done;
    for (fi = 0; fi < md->nfaces; fi++) {
        const gs_nurbs_face *f = &md->faces[fi];
        st = tess_face(&fps[fi], bc, md->nmats > 0 ? matmap[f->material] : 0, &buf, fi, err);
        if (st != GS_OK)
            goto done;
        max_err = fmax(max_err, fps[fi].fc.max_err);
        if ((double)buf.ntri > 2.0 * GS_TESS_MAX_TRIS) { /* refinement beyond twice the estimate */
            st = gs_err_set(err, GS_ERR_RANGE,
                            "nurbs tessellation: %zu triangles after face %d at chord %g m",
                            buf.ntri, fi, chord_m);
            goto done;
        }
    }
    wrep = malloc((buf.nvert + 1) * sizeof *wrep);
    map = malloc((buf.nvert + 1) * sizeof *map);
    if (!wrep || !map) {
        st = gs_err_set(err, GS_ERR_NOMEM, "nurbs tessellation: out of memory");
        goto done;
    }
    if ((st = weld_boundary(&buf, weld_tol, wrep, &moved)) != GS_OK) {
        st = gs_err_set(err, st, "nurbs tessellation: out of memory (weld)");
        goto done;
    }
    for (i = 0; i < buf.nvert; i++)
        map[i] = UINT32_MAX;
    if ((st = gs_mesh_reserve(out, buf.nvert, buf.ntri, 1)) != GS_OK) {
        st = gs_err_set(err, st, "nurbs tessellation: out of memory for %zu triangles", buf.ntri);
        goto done;
    }
    for (i = 0; i < buf.ntri; i++) {
        uint32_t v[3];
        int k;
        for (k = 0; k < 3; k++)
            v[k] = wrep[buf.tri[i][k]];
        if (v[0] == v[1] || v[1] == v[2] || v[0] == v[2])
            continue; /* collapsed at a pole or a collapsed side */
        {
            const gs_vec3 *p0 = &buf.vert[v[0]].p, *p1 = &buf.vert[v[1]].p, *p2 = &buf.vert[v[2]].p;
            if ((p0->x == p1->x && p0->y == p1->y && p0->z == p1->z) ||
                (p1->x == p2->x && p1->y == p2->y && p1->z == p2->z) ||
                (p0->x == p2->x && p0->y == p2->y && p0->z == p2->z))
                continue; /* two vertices at one position (a tip with several normals) */
        }
        for (k = 0; k < 3; k++) {
            if (map[v[k]] == UINT32_MAX) {
                const tess_vert *t = &buf.vert[v[k]];
                if ((st = gs_mesh_add_vertex(out, t->p, t->n, &map[v[k]])) != GS_OK) {
                    st = gs_err_set(err, st, "nurbs tessellation: out of memory");
                    goto done;
                }
                degenerate += t->degen != 0;
            }
            v[k] = map[v[k]];
        }
        if ((st = gs_mesh_add_face(out, v[0], v[1], v[2], buf.mat[i])) != GS_OK) {
            st = gs_err_set(err, st, "nurbs tessellation: out of memory");
            goto done;
        }
    }
    if (out->nfaces > GS_TESS_MAX_TRIS) {
        st = gs_err_set(err, GS_ERR_RANGE,
                        "nurbs tessellation: %zu triangles at chord %g m (limit %d)", out->nfaces,
                        chord_m, GS_TESS_MAX_TRIS);
        goto done;
    }
    out->chord_m = chord_m;
    if ((st = gs_mesh_find_edges(out, TESS_CREASE_RAD)) != GS_OK) {
        st = gs_err_set(err, st, "nurbs tessellation: out of memory (edges)");
        goto done;
    }
    if (rep) {
        rep->ntris = out->nfaces;
        rep->nverts = out->nverts;
        rep->chord_m = chord_m;
        rep->max_err_m = max_err + moved;
        rep->faces = md->nfaces;
        rep->degenerate_pts = degenerate;
    }
    st = GS_OK;
done:
    if (st != GS_OK)
        gs_mesh_release(out);
    if (fps)
        for (fi = 0; fi < md->nfaces; fi++)
            face_pre_free(&fps[fi]);
    for (fi = 0; fi < nb; fi++) {
        free(bc[fi].t);
        free(bc[fi].p);
    }
    free(bc);
    free(fps);
    buf_free(&buf);
    free(wrep);
    free(map);
    free(matmap);
    return st;
}
