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
 *     chosen so that this bound is TESS_AIM of the chord.
 *  2. Verification.  Every triangle is sampled at the points of a barycentric grid of order
 *     TESS_VERIFY_ORDER (edge midpoints and the centroid among them); each sample's distance to
 *     the surface is found by point inversion (Newton on |S(u,v) - P|^2 from the sample's
 *     parameter point, The NURBS Book section 6.1), taking the smaller of that and the distance
 *     to S at the start point (both are distances to surface points, so both bound the true
 *     distance from above).  A triangle whose largest sample distance exceeds TESS_ACCEPT of the
 *     chord (the margin covers the error between samples: for a quadratic error the samples miss
 *     at most about 1/36 of its peak) is refined, and the check repeats until every triangle
 *     passes.  Neighbouring vertex normals must also turn by at most TESS_MAX_TURN_RAD, so that
 *     gs_mesh_find_edges (crease 30 deg) sees no false creases on smooth surfaces.
 *  3. Vertex normals from unit(S_u x S_v) (flipped for reversed faces).  At a degenerate point
 *     (pole, collapsed side) the normal is the limit from inside the domain: the normal at a
 *     point moved towards the domain's centre by TESS_DEGEN_STEP of the domain (then 1e3 and 1e6
 *     times more if still degenerate).
 * Across faces: vertices on face boundaries are welded by position within TESS_WELD_REL of the
 * model's size; triangles that collapse (two equal vertices, as at a pole) are dropped.
 */
#include "grecosim/nurbs_model.h"

#include <float.h>
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#define TESS_HESS_SAFETY 1.25  /* factor on sampled second-derivative maxima */
#define TESS_AIM 0.7           /* a priori bound aimed at, fraction of the chord */
#define TESS_ACCEPT 0.9        /* verified sample distance accepted, fraction of the chord */
#define TESS_VERIFY_ORDER 6    /* barycentric grid order of the verification samples */
#define TESS_MAX_TURN_RAD (15.0 * GS_PI / 180.0) /* normal turn along a triangle's edges */
#define TESS_CREASE_RAD (30.0 * GS_PI / 180.0)   /* as TGT_CREASE_RAD in targets.c */
#define TESS_DEGEN_STEP 1e-7   /* offset into the domain for limit normals, fraction of it */
#define TESS_WELD_REL 1e-9     /* weld distance, fraction of the model size */
#define TESS_MAX_PASSES 24     /* verification/refinement passes per face */
#define TESS_NEWTON_ITERS 8    /* point inversion iterations at most */
#define TESS_NEWTON_TOL 1e-4   /* point inversion stops when a step moves < this x chord */
#define TESS_HESS_SAMPLES 5    /* samples per Bezier patch side for the a priori bounds */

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
    int degen;     /* 1: normal from the limit at a degenerate point */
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

/* Largest sampled distance from triangle (a, b, c) (parameters uv, positions p) to the surface. */
static double triangle_error(const face_ctx *fc, double uv[3][2], const gs_vec3 p[3])
{
    const int n = TESS_VERIFY_ORDER;
    double worst = 0.0;
    int i, j;
    for (i = 0; i <= n; i++)
        for (j = 0; i + j <= n; j++) {
            int k = n - i - j;
            double la = (double)i / n, lb = (double)j / n, lc = (double)k / n, e;
            gs_vec3 P;
            if (i == n || j == n || k == n)
                continue; /* vertices are on the surface */
            P = gs_v3_add(gs_v3_add(gs_v3_scale(p[0], la), gs_v3_scale(p[1], lb)),
                          gs_v3_scale(p[2], lc));
            e = surface_distance(fc, P, la * uv[0][0] + lb * uv[1][0] + lc * uv[2][0],
                                 la * uv[0][1] + lb * uv[1][1] + lc * uv[2][1]);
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
        *degen = 1;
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

/* ---- untrimmed faces: a verified tensor grid ------------------------------------------- */

/* Angle between unit vectors. */
static double angle_between(gs_vec3 a, gs_vec3 b)
{
    return atan2(gs_v3_norm(gs_v3_cross(a, b)), gs_v3_dot(a, b));
}

/*
 * PURPOSE: tessellate an untrimmed face on a tensor grid refined until verified.
 * OUTPUT:  vertices and triangles appended to out (material mat).
 * METHOD:  a priori grid; then passes: evaluate the grid (points and normals), split each cell
 *          along its shorter 3D diagonal, verify both triangles; a cell that fails marks its
 *          u interval, its v interval, or both (the direction whose 3D side is longer, both when
 *          they are within a factor 2) for bisection; repeat until no cell fails.
 */
static gs_status grid_face(face_ctx *fc, uint16_t mat, tess_buf *out, int face_index,
                           gs_err *err)
{
    dvec bu = {NULL, 0, 0}, bv = {NULL, 0, 0}, us = {NULL, 0, 0}, vs = {NULL, 0, 0};
    tess_vert *g = NULL;
    unsigned char *mu = NULL, *mv = NULL;
    double est, face_err = 0.0;
    size_t nu, nv, i, j;
    int pass, failed = 1;
    gs_status st;
    const gs_nurbs_surface *s = fc->s;
    if ((st = span_breaks(s->knots_u, s->nknots_u, fc->u0, fc->u1, &bu)) != GS_OK ||
        (st = span_breaks(s->knots_v, s->nknots_v, fc->v0, fc->v1, &bv)) != GS_OK ||
        (st = apriori_grid(fc, &bu, &bv, &us, &vs, &est)) != GS_OK)
        goto fail;
    if (est > GS_TESS_MAX_TRIS) {
        st = gs_err_set(err, GS_ERR_RANGE,
                        "nurbs tessellation: face %d needs about %.3g triangles at chord %g m "
                        "(limit %d)", face_index, est, fc->chord, GS_TESS_MAX_TRIS);
        goto done;
    }
    for (pass = 0; pass < TESS_MAX_PASSES && failed; pass++) {
        nu = us.n;
        nv = vs.n;
        if (2.0 * (double)(nu - 1) * (double)(nv - 1) > GS_TESS_MAX_TRIS) {
            st = gs_err_set(err, GS_ERR_RANGE,
                            "nurbs tessellation: face %d needs more than %.3g triangles at "
                            "chord %g m (limit %d)", face_index,
                            2.0 * (double)(nu - 1) * (double)(nv - 1), fc->chord,
                            GS_TESS_MAX_TRIS);
            goto done;
        }
        free(g);
        free(mu);
        free(mv);
        g = malloc(nu * nv * sizeof *g);
        mu = calloc(nu, 1);
        mv = calloc(nv, 1);
        if (!g || !mu || !mv) {
            st = GS_ERR_NOMEM;
            goto fail;
        }
        for (j = 0; j < nv; j++)
            for (i = 0; i < nu; i++) {
                tess_vert *t = &g[i + j * nu];
                t->u = us.v[i];
                t->v = vs.v[j];
                t->p = gs_nurbs_surface_point(s, t->u, t->v);
                t->n = vertex_normal(fc, t->u, t->v, &t->degen);
                t->boundary = i == 0 || j == 0 || i == nu - 1 || j == nv - 1;
            }
        failed = 0;
        face_err = 0.0;
        for (j = 0; j + 1 < nv; j++)
            for (i = 0; i + 1 < nu; i++) {
                const tess_vert *c[4] = {&g[i + j * nu], &g[i + 1 + j * nu],
                                         &g[i + 1 + (j + 1) * nu], &g[i + (j + 1) * nu]};
                int diag = gs_v3_norm(gs_v3_sub(c[0]->p, c[2]->p)) <=
                           gs_v3_norm(gs_v3_sub(c[1]->p, c[3]->p));
                static const int tri_a[2][3] = {{0, 1, 2}, {0, 2, 3}};
                static const int tri_b[2][3] = {{0, 1, 3}, {1, 2, 3}};
                const int(*tt)[3] = diag ? tri_a : tri_b;
                double e = 0.0, turn = 0.0, lu, lv;
                int t, k;
                for (t = 0; t < 2; t++) {
                    double uv[3][2];
                    gs_vec3 p[3];
                    for (k = 0; k < 3; k++) {
                        uv[k][0] = c[tt[t][k]]->u;
                        uv[k][1] = c[tt[t][k]]->v;
                        p[k] = c[tt[t][k]]->p;
                    }
                    e = fmax(e, triangle_error(fc, uv, p));
                }
                for (k = 0; k < 4; k++)
                    if (!c[k]->degen && !c[(k + 1) % 4]->degen)
                        turn = fmax(turn, angle_between(c[k]->n, c[(k + 1) % 4]->n));
                face_err = fmax(face_err, e);
                if (e <= TESS_ACCEPT * fc->chord && turn <= TESS_MAX_TURN_RAD)
                    continue;
                failed = 1;
                lu = fmax(gs_v3_norm(gs_v3_sub(c[1]->p, c[0]->p)),
                          gs_v3_norm(gs_v3_sub(c[2]->p, c[3]->p)));
                lv = fmax(gs_v3_norm(gs_v3_sub(c[3]->p, c[0]->p)),
                          gs_v3_norm(gs_v3_sub(c[2]->p, c[1]->p)));
                if (lu >= 0.5 * lv)
                    mu[i] = 1;
                if (lv >= 0.5 * lu)
                    mv[j] = 1;
            }
        if (failed && ((st = split_marked(&us, mu)) != GS_OK ||
                       (st = split_marked(&vs, mv)) != GS_OK))
            goto fail;
    }
    if (failed) {
        st = gs_err_set(err, GS_ERR_INTERNAL,
                        "nurbs tessellation: face %d not verified to chord %g m after %d "
                        "refinements", face_index, fc->chord, TESS_MAX_PASSES);
        goto done;
    }
    /* emit: the last pass's grid verified */
    {
        size_t base = out->nvert;
        uint32_t idx;
        for (j = 0; j < nv; j++)
            for (i = 0; i < nu; i++) {
                tess_vert *t = &g[i + j * nu];
                if (!(gs_v3_norm(t->n) > 0.5)) {
                    st = gs_err_set(err, GS_ERR_RANGE,
                                    "nurbs tessellation: face %d: no normal at (u, v) = (%g, %g)",
                                    face_index, t->u, t->v);
                    goto done;
                }
                fc->degenerate += t->degen;
                if ((st = buf_vert(out, t, &idx)) != GS_OK)
                    goto fail;
            }
        for (j = 0; j + 1 < nv; j++)
            for (i = 0; i + 1 < nu; i++) {
                uint32_t c[4] = {(uint32_t)(base + i + j * nu), (uint32_t)(base + i + 1 + j * nu),
                                 (uint32_t)(base + i + 1 + (j + 1) * nu),
                                 (uint32_t)(base + i + (j + 1) * nu)};
                const tess_vert *q[4] = {&g[i + j * nu], &g[i + 1 + j * nu],
                                         &g[i + 1 + (j + 1) * nu], &g[i + (j + 1) * nu]};
                int diag = gs_v3_norm(gs_v3_sub(q[0]->p, q[2]->p)) <=
                           gs_v3_norm(gs_v3_sub(q[1]->p, q[3]->p));
                uint32_t t1[3], t2[3];
                if (diag) {
                    t1[0] = c[0], t1[1] = c[1], t1[2] = c[2];
                    t2[0] = c[0], t2[1] = c[2], t2[2] = c[3];
                } else {
                    t1[0] = c[0], t1[1] = c[1], t1[2] = c[3];
                    t2[0] = c[1], t2[1] = c[2], t2[2] = c[3];
                }
                if (fc->reversed) {
                    uint32_t x = t1[1];
                    t1[1] = t1[2], t1[2] = x;
                    x = t2[1];
                    t2[1] = t2[2], t2[2] = x;
                }
                if ((st = buf_tri(out, t1[0], t1[1], t1[2], mat)) != GS_OK ||
                    (st = buf_tri(out, t2[0], t2[1], t2[2], mat)) != GS_OK)
                    goto fail;
            }
    }
    if (face_err > fc->max_err)
        fc->max_err = face_err;
    st = GS_OK;
    goto done;
fail:
    if (st == GS_ERR_NOMEM)
        gs_err_set(err, st, "nurbs tessellation: out of memory on face %d", face_index);
    else if (st == GS_ERR_RANGE)
        gs_err_set(err, st, "nurbs tessellation: face %d: too many vertices", face_index);
done:
    free(bu.v);
    free(bv.v);
    free(us.v);
    free(vs.v);
    free(g);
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

/*
 * PURPOSE: rep[i] = representative of boundary vertex i (lowest index within tol), else i.
 * OUTPUT:  rep (nvert entries), *moved: the largest distance a vertex moves to its
 *          representative.
 * METHOD:  boundary vertices sorted by x; each one is compared with the following ones whose
 *          x is within tol; union-find by the lower representative.
 */
static gs_status weld_boundary(const tess_buf *b, double tol, uint32_t *rep, double *moved)
{
    weld_key *keys;
    size_t i, j, nk = 0;
    for (i = 0; i < b->nvert; i++)
        rep[i] = (uint32_t)i;
    *moved = 0.0;
    keys = malloc((b->nvert + 1) * sizeof *keys);
    if (!keys)
        return GS_ERR_NOMEM;
    for (i = 0; i < b->nvert; i++)
        if (b->vert[i].boundary) {
            keys[nk].x = b->vert[i].p.x;
            keys[nk].idx = (uint32_t)i;
            nk++;
        }
    qsort(keys, nk, sizeof *keys, cmp_weld_key);
    for (i = 0; i < nk; i++)
        for (j = i + 1; j < nk && keys[j].x - keys[i].x <= tol; j++) {
            uint32_t a = keys[i].idx, c = keys[j].idx, ra, rc;
            if (gs_v3_norm(gs_v3_sub(b->vert[a].p, b->vert[c].p)) > tol)
                continue;
            ra = a;
            while (rep[ra] != ra)
                ra = rep[ra];
            rc = c;
            while (rep[rc] != rc)
                rc = rep[rc];
            if (ra < rc)
                rep[rc] = ra;
            else if (rc < ra)
                rep[ra] = rc;
        }
    for (i = 0; i < b->nvert; i++) {
        uint32_t r = rep[i];
        while (rep[r] != r)
            r = rep[r];
        rep[i] = r;
        *moved = fmax(*moved, gs_v3_norm(gs_v3_sub(b->vert[i].p, b->vert[r].p)));
    }
    free(keys);
    return GS_OK;
}

/* ---- the model ------------------------------------------------------------------------- */

gs_status gs_nurbs_model_tessellate(const gs_nurbs_model *md, double chord_m, gs_mesh *out,
                                    gs_tess_report *rep, gs_err *err)
{
    tess_buf buf;
    uint32_t *wrep = NULL, *map = NULL;
    uint16_t *matmap = NULL;
    double size, moved = 0.0, max_err = 0.0;
    int fi, degenerate = 0;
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
    matmap = calloc((size_t)(md->nmats > 0 ? md->nmats : 1), sizeof *matmap);
    if (!matmap) {
        st = gs_err_set(err, GS_ERR_NOMEM, "nurbs tessellation: out of memory");
        goto done;
    }
    gs_mesh_release(out);
    for (fi = 0; fi < md->nmats; fi++)
        if (gs_mesh_material(out, md->mat_names[fi], &matmap[fi]) != GS_OK) {
            st = gs_err_set(err, GS_ERR_NOMEM, "nurbs tessellation: out of memory (materials)");
            goto done;
        }
    for (fi = 0; fi < md->nfaces; fi++) {
        const gs_nurbs_face *f = &md->faces[fi];
        face_ctx fc;
        memset(&fc, 0, sizeof fc);
        fc.s = &f->surf;
        gs_nurbs_surface_domain(fc.s, &fc.u0, &fc.u1, &fc.v0, &fc.v1);
        fc.reversed = f->reversed;
        fc.chord = chord_m;
        if (f->nloops > 0) {
            st = gs_err_set(err, GS_ERR_ARG, "nurbs tessellation: face %d: trimmed faces are "
                            "not supported yet", fi);
            goto done;
        }
        st = grid_face(&fc, md->nmats > 0 ? matmap[f->material] : 0, &buf, fi, err);
        if (st != GS_OK)
            goto done;
        max_err = fmax(max_err, fc.max_err);
        degenerate += fc.degenerate;
    }
    wrep = malloc((buf.nvert + 1) * sizeof *wrep);
    map = malloc((buf.nvert + 1) * sizeof *map);
    if (!wrep || !map) {
        st = gs_err_set(err, GS_ERR_NOMEM, "nurbs tessellation: out of memory");
        goto done;
    }
    if ((st = weld_boundary(&buf, TESS_WELD_REL * (size > 0 ? size : 1.0), wrep, &moved)) !=
        GS_OK) {
        st = gs_err_set(err, st, "nurbs tessellation: out of memory (weld)");
        goto done;
    }
    for (i = 0; i < buf.nvert; i++)
        map[i] = UINT32_MAX;
    if ((st = gs_mesh_reserve(out, buf.nvert, buf.ntri, 1)) != GS_OK) {
        st = gs_err_set(err, st, "nurbs tessellation: out of memory for %zu triangles", buf.ntri);
        goto done;
    }
    degenerate = 0;
    for (i = 0; i < buf.ntri; i++) {
        uint32_t v[3];
        int k;
        for (k = 0; k < 3; k++)
            v[k] = wrep[buf.tri[i][k]];
        if (v[0] == v[1] || v[1] == v[2] || v[0] == v[2])
            continue; /* collapsed at a pole or a collapsed side */
        for (k = 0; k < 3; k++) {
            if (map[v[k]] == UINT32_MAX) {
                const tess_vert *t = &buf.vert[v[k]];
                if ((st = gs_mesh_add_vertex(out, t->p, t->n, &map[v[k]])) != GS_OK) {
                    st = gs_err_set(err, st, "nurbs tessellation: out of memory");
                    goto done;
                }
                degenerate += t->degen;
            }
            v[k] = map[v[k]];
        }
        if ((st = gs_mesh_add_face(out, v[0], v[1], v[2], buf.mat[i])) != GS_OK) {
            st = gs_err_set(err, st, "nurbs tessellation: out of memory");
            goto done;
        }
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
    buf_free(&buf);
    free(wrep);
    free(map);
    free(matmap);
    return st;
}
