/*
 * Surface/surface intersection with a guaranteed tolerance (include/grecosim/ssi.h,
 * docs/intersection.md).  Method: Olivencia and Quiroz, "Control del error de interpolacion
 * cubica de la interseccion de superficies parametricas de forma libre" (REFERENCES section 7).
 *
 *  seeds      a grid on each surface; grid points near the other surface's grid start a
 *             minimum-norm Newton-Raphson on S_a(u1, v1) = S_b(u2, v2) (3 equations, 4 unknowns);
 *             sorted by the sine of the normals' angle, best conditioned first.
 *  stage 1    K1 = (kmax_a + kmax_b) / c, L = min(sqrt((8/3) eps_c / K1), pi / (2 K1)); each next
 *             point on the sphere of radius rho = (2/K1) sin(K1 L / 2) about the current one
 *             (Newton on S_a = S_b and |S_a - p|^2 = rho^2).  c starts at 0.9 of the smallest sine
 *             a pilot march (steps from the local sine) meets, and the component is re-marched
 *             with 0.9 of any smaller sine met; points under
 *             GS_SSI_SIN_TANGENT end the branch (tangency located by shrinking steps toward the
 *             sine's minimum).  Loops close when the seed is within rho ahead; open branches end
 *             at the domain boundary (the point on it solved with the parameter fixed).
 *  geometry   at each stage-1 point: t = N1 x N2 / |N1 x N2|, c'' from c''.N_i = k_n^i (normal
 *             curvatures), c''' from c'''.N_i (third derivatives) and c'''.t = -k^2; then k, n, b,
 *             k' = c'''.n, tau = c'''.b / k; k'' and tau' by central differences along the polygon;
 *             |c''''| = sqrt((3 k k')^2 + (k'' - k tau^2 - k^3)^2 + (2 k' tau + k tau')^2).
 *  stage 2    from point i an arc step ds = ((384/3)(eps - eps_c)/|c''''|_i)^(1/4) (cubic:
 *             b1 = b0 + ds t0/3, b2 = b3 - ds t3/3) or sqrt(8 (eps - eps_c)/k_i) (adaptive
 *             linear) to the stage-1 point nearest in arc; the segment's distance to the dense
 *             polygon (de Casteljau subdivision to flat leaves, both ways) must be within
 *             eps - eps_c, else the step shrinks (to one stage-1 step at least, where the
 *             segment is the chord, within eps_c).
 *  measure    every output segment is sampled (at least one sample per stage-1 step) and each
 *             sample projected onto the true intersection by Newton on both surfaces
 *             (S_a = S_b, (S_a - q) . t = 0); the largest distance is the component's measured
 *             error.  Over eps: rebuilt with both tolerances scaled by 0.7 eps / measured (at
 *             least halved; GS_SSI_REFINEMENTS times), then flagged within_eps = 0.
 */
#include "grecosim/ssi.h"

#include <math.h>
#include <stdlib.h>
#include <string.h>

#define NEWTON_ITERS 40
#define STEP_HALVINGS 30
#define TANGENT_ITERS 300
#define SEED_CANDIDATES_MAX 40000
#define HASH_BITS 18

/* One point of the intersection: position, the parameters on both surfaces, tangent, sine. */
typedef struct ipt {
    gs_vec3 p;
    double q[4]; /* u1 v1 u2 v2 */
    gs_vec3 t;   /* unit tangent N1 x N2 / |N1 x N2| (oriented along the march when in a branch) */
    double sn;   /* |N1 x N2| */
} ipt;

typedef struct ipt_vec {
    ipt *v;
    size_t n, cap;
} ipt_vec;

typedef struct ssi_ctx {
    gs_surface sa, sb;
    double scale; /* size of the problem, m */
    double tol;   /* Newton tolerance, m */
    double kmax_a, kmax_b;
    gs_err *err;
    /* spatial hash of the accepted components' stage-1 points */
    double cell;
    size_t *head; /* 1 << HASH_BITS buckets, SIZE_MAX = empty */
    size_t *next;
    gs_vec3 *hp;
    size_t hn, hcap;
    /* tangential points */
    gs_vec3 *tan_p;
    double *tan_s;
    size_t ntan, tancap;
} ssi_ctx;

static gs_status vec_push(ipt_vec *a, const ipt *x, gs_err *err)
{
    if (a->n == a->cap) {
        size_t nc = a->cap ? 2 * a->cap : 256;
        ipt *nv = realloc(a->v, nc * sizeof *nv);
        if (!nv)
            return gs_err_set(err, GS_ERR_NOMEM, "ssi: out of memory (%zu points)", nc);
        a->v = nv;
        a->cap = nc;
    }
    a->v[a->n++] = *x;
    return GS_OK;
}

static void vec_free(ipt_vec *a)
{
    free(a->v);
    memset(a, 0, sizeof *a);
}

/* ---- small linear algebra -------------------------------------------------------------- */

/* Solve the n x n system A x = b (A row-major, destroyed) by Gaussian elimination with partial
 * pivoting; -1 if singular. */
static int solve_n(int n, double *A, double *b, double *x)
{
    int i, j, k;
    for (k = 0; k < n; k++) {
        int piv = k;
        double best = fabs(A[k * n + k]);
        for (i = k + 1; i < n; i++)
            if (fabs(A[i * n + k]) > best) {
                best = fabs(A[i * n + k]);
                piv = i;
            }
        if (!(best > 1e-300))
            return -1;
        if (piv != k) {
            for (j = 0; j < n; j++) {
                double t = A[k * n + j];
                A[k * n + j] = A[piv * n + j];
                A[piv * n + j] = t;
            }
            {
                double t = b[k];
                b[k] = b[piv];
                b[piv] = t;
            }
        }
        for (i = k + 1; i < n; i++) {
            double f = A[i * n + k] / A[k * n + k];
            for (j = k; j < n; j++)
                A[i * n + j] -= f * A[k * n + j];
            b[i] -= f * b[k];
        }
    }
    for (i = n - 1; i >= 0; i--) {
        double s = b[i];
        for (j = i + 1; j < n; j++)
            s -= A[i * n + j] * x[j];
        x[i] = s / A[i * n + i];
        if (!isfinite(x[i]))
            return -1;
    }
    return 0;
}

/* Least-squares (du, dv) with Su du + Sv dv closest to w. */
static void tangent_params(gs_vec3 su, gs_vec3 sv, gs_vec3 w, double *du, double *dv)
{
    double E = gs_v3_dot(su, su), F = gs_v3_dot(su, sv), G = gs_v3_dot(sv, sv);
    double a = gs_v3_dot(su, w), b = gs_v3_dot(sv, w), det = E * G - F * F;
    if (!(fabs(det) > 0)) {
        *du = *dv = 0;
        return;
    }
    *du = (a * G - b * F) / det;
    *dv = (b * E - a * F) / det;
}

/* x with rows . x = rhs for three rows; -1 if singular. */
static int solve3_rows(gs_vec3 r0, gs_vec3 r1, gs_vec3 r2, const double rhs[3], gs_vec3 *x)
{
    double A[9] = {r0.x, r0.y, r0.z, r1.x, r1.y, r1.z, r2.x, r2.y, r2.z}, b[3] = {rhs[0], rhs[1], rhs[2]}, s[3];
    if (solve_n(3, A, b, s))
        return -1;
    *x = gs_v3(s[0], s[1], s[2]);
    return 0;
}

/* ---- evaluation of a parameter quadruple ----------------------------------------------- */

typedef struct eval2 {
    gs_vec3 pa, pau, pav, pb, pbu, pbv;
} eval2;

static void eval_both(const ssi_ctx *x, const double q[4], eval2 *e)
{
    gs_vec3 skl[GS_NURBS_SDIM][GS_NURBS_SDIM];
    gs_surface_derivs(&x->sa, q[0], q[1], 1, skl);
    e->pa = skl[0][0];
    e->pau = skl[1][0];
    e->pav = skl[0][1];
    gs_surface_derivs(&x->sb, q[2], q[3], 1, skl);
    e->pb = skl[0][0];
    e->pbu = skl[1][0];
    e->pbv = skl[0][1];
}

/* Fill p, t, sn of a point from its parameters; -1 at a degenerate point. */
static int finish_point(const ssi_ctx *x, ipt *pt)
{
    eval2 e;
    gs_vec3 na, nb, c;
    eval_both(x, pt->q, &e);
    na = gs_v3_unit(gs_v3_cross(e.pau, e.pav));
    nb = gs_v3_unit(gs_v3_cross(e.pbu, e.pbv));
    if (gs_v3_norm(na) == 0 || gs_v3_norm(nb) == 0)
        return -1;
    c = gs_v3_cross(na, nb);
    pt->p = gs_v3_scale(gs_v3_add(e.pa, e.pb), 0.5);
    pt->sn = gs_v3_norm(c);
    pt->t = pt->sn > 0 ? gs_v3_scale(c, 1.0 / pt->sn) : gs_v3(0, 0, 0);
    return 0;
}

static int inside_domain(const gs_surface *s, double u, double v, double slack)
{
    double su = slack * (isfinite(s->u_max - s->u_min) ? s->u_max - s->u_min : 1.0);
    double sv = slack * (isfinite(s->v_max - s->v_min) ? s->v_max - s->v_min : 1.0);
    if (!s->periodic_u && (u < s->u_min - su || u > s->u_max + su))
        return 0;
    if (!s->periodic_v && (v < s->v_min - sv || v > s->v_max + sv))
        return 0;
    return 1;
}

static int inside_both(const ssi_ctx *x, const double q[4], double slack)
{
    return inside_domain(&x->sa, q[0], q[1], slack) && inside_domain(&x->sb, q[2], q[3], slack);
}

static void wrap_q(const ssi_ctx *x, double q[4])
{
    gs_surface_wrap(&x->sa, &q[0], &q[1]);
    gs_surface_wrap(&x->sb, &q[2], &q[3]);
}

/* The fourth equation of a Newton solve. */
typedef enum eq4_kind {
    EQ4_SPHERE, /* |S_a - centre|^2 = rho^2 */
    EQ4_PARAM,  /* q[index] = value */
    EQ4_FOOT,   /* (S_a - centre) . t = 0, t the current tangent (projection of centre) */
    EQ4_MINNORM /* none: minimum-norm step of the 3 x 4 system */
} eq4_kind;

typedef struct eq4 {
    eq4_kind kind;
    gs_vec3 centre;
    double rho;
    int index;
    double value;
} eq4;

/* Newton-Raphson on S_a(q0, q1) = S_b(q2, q3) and the fourth equation, from q (updated).
 * 0 on convergence (residual within tol), -1 otherwise. */
static int newton(const ssi_ctx *x, double q[4], const eq4 *c4)
{
    int it;
    double prev = INFINITY;
    int grow = 0;
    for (it = 0; it < NEWTON_ITERS; it++) {
        eval2 e;
        double J[16], F[4], d[4], res;
        gs_vec3 diff, cols[4];
        int i;
        eval_both(x, q, &e);
        diff = gs_v3_sub(e.pa, e.pb);
        cols[0] = e.pau;
        cols[1] = e.pav;
        cols[2] = gs_v3_scale(e.pbu, -1);
        cols[3] = gs_v3_scale(e.pbv, -1);
        F[0] = diff.x;
        F[1] = diff.y;
        F[2] = diff.z;
        F[3] = 0;
        J[12] = J[13] = J[14] = J[15] = 0;
        for (i = 0; i < 4; i++) {
            J[0 * 4 + i] = cols[i].x;
            J[1 * 4 + i] = cols[i].y;
            J[2 * 4 + i] = cols[i].z;
        }
        res = gs_v3_norm(diff);
        if (c4->kind == EQ4_SPHERE) {
            gs_vec3 r = gs_v3_sub(e.pa, c4->centre);
            F[3] = (gs_v3_dot(r, r) - c4->rho * c4->rho) / (2 * c4->rho);
            J[12] = gs_v3_dot(r, e.pau) / c4->rho;
            J[13] = gs_v3_dot(r, e.pav) / c4->rho;
            J[14] = J[15] = 0;
            res = fmax(res, fabs(F[3]));
        } else if (c4->kind == EQ4_PARAM) {
            F[3] = q[c4->index] - c4->value;
            J[12] = J[13] = J[14] = J[15] = 0;
            J[12 + c4->index] = 1;
            /* in metres: the parameter residual times the partial's length */
            {
                gs_vec3 col = cols[c4->index];
                res = fmax(res, fabs(F[3]) * gs_v3_norm(col));
            }
        } else if (c4->kind == EQ4_FOOT) {
            gs_vec3 na = gs_v3_cross(e.pau, e.pav), nb = gs_v3_cross(e.pbu, e.pbv);
            gs_vec3 t = gs_v3_unit(gs_v3_cross(na, nb));
            gs_vec3 r = gs_v3_sub(e.pa, c4->centre);
            F[3] = gs_v3_dot(r, t);
            J[12] = gs_v3_dot(e.pau, t);
            J[13] = gs_v3_dot(e.pav, t);
            J[14] = J[15] = 0;
            res = fmax(res, fabs(F[3]));
        }
        if (!isfinite(res))
            return -1;
        if (res <= x->tol && it > 0)
            return 0;
        if (res > prev * 1.5) {
            if (++grow > 4)
                return -1;
        }
        prev = res;
        if (c4->kind == EQ4_MINNORM) {
            /* d = -J^T (J J^T)^-1 F */
            double JJ[9], y[3], f3[3] = {F[0], F[1], F[2]};
            int r, s;
            for (r = 0; r < 3; r++)
                for (s = 0; s < 3; s++) {
                    double acc = 0;
                    for (i = 0; i < 4; i++)
                        acc += J[r * 4 + i] * J[s * 4 + i];
                    JJ[r * 3 + s] = acc;
                }
            if (solve_n(3, JJ, f3, y))
                return -1;
            for (i = 0; i < 4; i++)
                d[i] = -(J[0 * 4 + i] * y[0] + J[1 * 4 + i] * y[1] + J[2 * 4 + i] * y[2]);
        } else {
            double Fn[4] = {-F[0], -F[1], -F[2], -F[3]};
            if (solve_n(4, J, Fn, d))
                return -1;
        }
        for (i = 0; i < 4; i++)
            q[i] += d[i];
        if (!inside_both(x, q, 0.5))
            return -1;
    }
    return -1;
}

/* ---- spatial hash of accepted stage-1 points ------------------------------------------- */

static size_t hash_cell(const ssi_ctx *x, long ix, long iy, long iz)
{
    uint64_t h = (uint64_t)ix * 73856093u ^ (uint64_t)iy * 19349663u ^ (uint64_t)iz * 83492791u;
    (void)x;
    return (size_t)(h & ((1u << HASH_BITS) - 1));
}

static long cell_index(double c)
{
    /* clamped so that the conversion is defined (far points share the last cells) */
    return (long)fmax(-1e15, fmin(1e15, floor(c)));
}

static void cell_of(const ssi_ctx *x, gs_vec3 p, long *ix, long *iy, long *iz)
{
    *ix = cell_index(p.x / x->cell);
    *iy = cell_index(p.y / x->cell);
    *iz = cell_index(p.z / x->cell);
}

static gs_status hash_add(ssi_ctx *x, gs_vec3 p, gs_err *err)
{
    long ix, iy, iz;
    size_t h;
    if (x->hn == x->hcap) {
        size_t nc = x->hcap ? 2 * x->hcap : 4096;
        gs_vec3 *np = realloc(x->hp, nc * sizeof *np);
        size_t *nn;
        if (!np)
            return gs_err_set(err, GS_ERR_NOMEM, "ssi: out of memory");
        x->hp = np;
        nn = realloc(x->next, nc * sizeof *nn);
        if (!nn)
            return gs_err_set(err, GS_ERR_NOMEM, "ssi: out of memory");
        x->next = nn;
        x->hcap = nc;
    }
    cell_of(x, p, &ix, &iy, &iz);
    h = hash_cell(x, ix, iy, iz);
    x->hp[x->hn] = p;
    x->next[x->hn] = x->head[h];
    x->head[h] = x->hn;
    x->hn++;
    return GS_OK;
}

/* 1 if an accepted stage-1 point lies within r (r <= cell) of p. */
static int hash_near(const ssi_ctx *x, gs_vec3 p, double r)
{
    long ix, iy, iz, a, b, c;
    cell_of(x, p, &ix, &iy, &iz);
    for (a = -1; a <= 1; a++)
        for (b = -1; b <= 1; b++)
            for (c = -1; c <= 1; c++) {
                size_t k = x->head[hash_cell(x, ix + a, iy + b, iz + c)];
                while (k != SIZE_MAX) {
                    gs_vec3 d = gs_v3_sub(x->hp[k], p);
                    if (gs_v3_dot(d, d) <= r * r)
                        return 1;
                    k = x->next[k];
                }
            }
    return 0;
}

/* ---- stage 1: marching ----------------------------------------------------------------- */

/* STEP_AT_BOUNDARY: the current point is itself on the boundary the step crosses (no new point). */
typedef enum step_result { STEP_OK, STEP_BOUNDARY, STEP_AT_BOUNDARY, STEP_TANGENT, STEP_FAIL } step_result;

/* Predict from cur along dir (unit) by the arc h, parameters by the tangent planes. */
static void predict(const ssi_ctx *x, const ipt *cur, gs_vec3 dir, double h, double q[4])
{
    eval2 e;
    double du, dv;
    gs_vec3 w = gs_v3_scale(dir, h);
    eval_both(x, cur->q, &e);
    memcpy(q, cur->q, sizeof cur->q);
    tangent_params(e.pau, e.pav, w, &du, &dv);
    q[0] += du;
    q[1] += dv;
    tangent_params(e.pbu, e.pbv, w, &du, &dv);
    q[2] += du;
    q[3] += dv;
}

/* Which non-periodic parameter is out of its domain by more than slack (relative to the
 * domain's side): index and bound, or -1. */
static int out_param(const ssi_ctx *x, const double q[4], double slack, double *bound)
{
    const gs_surface *s[2] = {&x->sa, &x->sb};
    int i, best = -1;
    double worst = 0;
    for (i = 0; i < 4; i++) {
        const gs_surface *f = s[i / 2];
        int isv = i & 1;
        double lo = isv ? f->v_min : f->u_min, hi = isv ? f->v_max : f->u_max, over = 0;
        if (isv ? f->periodic_v : f->periodic_u)
            continue;
        if (q[i] < lo)
            over = (lo - q[i]) / (hi - lo);
        else if (q[i] > hi)
            over = (q[i] - hi) / (hi - lo);
        if (over > slack && over > worst) {
            worst = over;
            best = i;
            *bound = q[i] < lo ? lo : hi;
        }
    }
    return best;
}

/* One marching step of chord rho from cur along dir (the current orientation).  On STEP_OK or
 * STEP_BOUNDARY *nx is the next point (tangent oriented along the march). */
static step_result march_step(const ssi_ctx *x, const ipt *cur, gs_vec3 dir, double rho, double k1, ipt *nx)
{
    double h = rho, q[4], qs[4];
    int tries;
    for (tries = 0; tries < STEP_HALVINGS; tries++, h *= 0.5) {
        eq4 c4 = {EQ4_SPHERE, cur->p, h, 0, 0};
        gs_vec3 chord;
        double cl, cosang, maxang;
        int oi;
        double bound = 0;
        predict(x, cur, dir, h, q);
        memcpy(qs, q, sizeof q);
        if (newton(x, q, &c4) != 0) {
            /* no point on the sphere: if the prediction left the domain, look on the boundary */
            if (out_param(x, qs, 0, &bound) < 0)
                continue;
            memcpy(q, qs, sizeof q);
        }
        oi = out_param(x, q, 0, &bound);
        if (oi >= 0) {
            /* crossed a boundary: the point on it, within this chord */
            eq4 cb = {EQ4_PARAM, cur->p, 0, oi, bound};
            double qb[4];
            int k;
            for (k = 0; k < 4; k++)
                qb[k] = 0.5 * (cur->q[k] + q[k]);
            /* the point on this boundary; another parameter may meet its own boundary there too
             * (both surfaces clipped at the same place): allowed to rounding */
            if (newton(x, qb, &cb) != 0 || out_param(x, qb, 1e-9, &bound) >= 0)
                continue;
            wrap_q(x, qb);
            memcpy(nx->q, qb, sizeof qb);
            if (finish_point(x, nx) != 0)
                continue;
            chord = gs_v3_sub(nx->p, cur->p);
            if (gs_v3_norm(chord) <= 1e-9 * x->scale)
                return STEP_AT_BOUNDARY;
            if (gs_v3_norm(chord) <= h * (1 + 1e-9) && gs_v3_dot(chord, dir) > 0) {
                if (gs_v3_dot(nx->t, dir) < 0)
                    nx->t = gs_v3_scale(nx->t, -1);
                return STEP_BOUNDARY;
            }
            continue;
        }
        wrap_q(x, q);
        memcpy(nx->q, q, sizeof q);
        if (finish_point(x, nx) != 0)
            continue;
        chord = gs_v3_sub(nx->p, cur->p);
        cl = gs_v3_norm(chord);
        if (!(cl > 0))
            continue;
        cosang = gs_v3_dot(chord, dir) / cl;
        /* chord within K1 s / 2 of the tangent (with margin): the same branch, forward */
        maxang = fmin(0.5 * GS_PI, 0.75 * k1 * h + 0.05);
        if (cosang < cos(maxang))
            continue;
        if (gs_v3_dot(nx->t, dir) < 0)
            nx->t = gs_v3_scale(nx->t, -1);
        if (nx->sn < GS_SSI_SIN_TANGENT)
            return STEP_TANGENT;
        return STEP_OK;
    }
    return STEP_FAIL;
}

static gs_status add_tangent(ssi_ctx *x, gs_vec3 p, double sn, gs_err *err)
{
    size_t i;
    for (i = 0; i < x->ntan; i++)
        if (gs_v3_norm(gs_v3_sub(x->tan_p[i], p)) <= 1e-3 * x->scale) {
            if (sn < x->tan_s[i]) {
                x->tan_s[i] = sn;
                x->tan_p[i] = p;
            }
            return GS_OK;
        }
    if (x->ntan == x->tancap) {
        size_t nc = x->tancap ? 2 * x->tancap : 8;
        gs_vec3 *np = realloc(x->tan_p, nc * sizeof *np);
        double *ns;
        if (!np)
            return gs_err_set(err, GS_ERR_NOMEM, "ssi: out of memory");
        x->tan_p = np;
        ns = realloc(x->tan_s, nc * sizeof *ns);
        if (!ns)
            return gs_err_set(err, GS_ERR_NOMEM, "ssi: out of memory");
        x->tan_s = ns;
        x->tancap = nc;
    }
    x->tan_p[x->ntan] = p;
    x->tan_s[x->ntan] = sn;
    x->ntan++;
    return GS_OK;
}

/* From the last regular point, walk toward the sine's minimum: steps of 0.7 of the distance
 * the sine's slope predicts, halved when a step fails or the sine grows again. */
static void locate_tangent(const ssi_ctx *x, const ipt *last, double rho, double k1, ipt *tp)
{
    ipt cur = *last;
    double h = 0.5 * rho;
    int it;
    for (it = 0; it < TANGENT_ITERS && h > 1e-11 * x->scale && cur.sn > 1e-9; it++) {
        ipt nx;
        step_result r = march_step(x, &cur, cur.t, h, k1, &nx);
        if ((r == STEP_OK || r == STEP_TANGENT) && nx.sn < cur.sn) {
            double chord = gs_v3_norm(gs_v3_sub(nx.p, cur.p)), slope = (cur.sn - nx.sn) / chord;
            cur = nx;
            h = fmin(4 * h, 0.7 * cur.sn / slope);
        } else {
            h *= 0.5;
        }
    }
    *tp = cur;
}

typedef struct branch_out {
    ipt_vec pts;
    gs_ssi_end end;
    int closed;
    int restart; /* a sine below c was met: c_new */
    double c_new;
    int have_tangent;
    ipt tangent;
} branch_out;

/* March from seed along dir until closed (forward only), a boundary, tangency or failure. */
static gs_status march_branch(const ssi_ctx *x, const ipt *seed, gs_vec3 dir, double c, double rho, double k1,
                              int allow_close, branch_out *o, gs_err *err)
{
    ipt cur = *seed, nx;
    double travelled = 0;
    gs_status st;
    if (gs_v3_dot(cur.t, dir) < 0)
        cur.t = gs_v3_scale(cur.t, -1);
    if ((st = vec_push(&o->pts, &cur, err)) != GS_OK)
        return st;
    for (;;) {
        step_result r;
        gs_vec3 to_seed;
        if (o->pts.n > GS_SSI_MAX_POINTS)
            return gs_err_set(err, GS_ERR_RANGE,
                              "ssi: a component needs more than %d points at this tolerance (step %.3g m)",
                              GS_SSI_MAX_POINTS, rho);
        to_seed = gs_v3_sub(seed->p, cur.p);
        if (allow_close && travelled > 2.5 * rho && gs_v3_norm(to_seed) <= rho && gs_v3_dot(to_seed, cur.t) > 0) {
            o->closed = 1;
            o->end = GS_SSI_END_CLOSED;
            nx = *seed;
            nx.t = gs_v3_dot(seed->t, cur.t) >= 0 ? seed->t : gs_v3_scale(seed->t, -1);
            return vec_push(&o->pts, &nx, err);
        }
        r = march_step(x, &cur, cur.t, rho, k1, &nx);
        if (r == STEP_FAIL) {
            o->end = GS_SSI_END_FAIL;
            return GS_OK;
        }
        if (r == STEP_AT_BOUNDARY) {
            o->end = GS_SSI_END_BOUNDARY;
            return GS_OK;
        }
        if (r == STEP_TANGENT) {
            o->end = GS_SSI_END_TANGENT;
            locate_tangent(x, &cur, rho, k1, &o->tangent);
            o->have_tangent = 1;
            return GS_OK;
        }
        if (nx.sn < c) {
            o->restart = 1;
            o->c_new = nx.sn;
            return GS_OK;
        }
        travelled += gs_v3_norm(gs_v3_sub(nx.p, cur.p));
        if ((st = vec_push(&o->pts, &nx, err)) != GS_OK)
            return st;
        if (r == STEP_BOUNDARY) {
            o->end = GS_SSI_END_BOUNDARY;
            return GS_OK;
        }
        cur = nx;
    }
}

static void step_from_k1(double k1, double tol, double scale, double *L, double *rho)
{
    if (!(k1 > 0)) {
        *L = *rho = scale / 16;
        return;
    }
    *L = fmin(sqrt((8.0 / 3.0) * tol / k1), 0.5 * GS_PI / k1);
    *L = fmin(*L, scale / 16);
    *rho = (2.0 / k1) * sin(0.5 * k1 * *L);
}

/* A component: the stage-1 polygon, ends, c, K1 and L. */
typedef struct dense_comp {
    ipt_vec pts; /* closed: last == first */
    int closed;
    gs_ssi_end end0, end1;
    double c, k1, L, rho, min_sn;
    int ntan;
    ipt tan[2];
} dense_comp;

/* A pilot march to estimate c: steps from the local sine (K1 with 0.5 of the current point's sine,
 * tolerance 16 tol), both ways from the seed to the same ends as the real march; the smallest
 * sine met at its points.  It spares the constant-step march most of its restarts. */
static double pilot_min_sine(const ssi_ctx *x, const ipt *seed, double tol)
{
    double smin = seed->sn;
    int dir;
    for (dir = 0; dir < 2; dir++) {
        ipt cur = *seed, nx;
        double travelled = 0;
        size_t n = 0;
        if (dir)
            cur.t = gs_v3_scale(cur.t, -1);
        for (n = 0; n < GS_SSI_MAX_POINTS; n++) {
            double k1 = (x->kmax_a + x->kmax_b) / fmax(GS_SSI_SIN_TANGENT, 0.5 * cur.sn), L, rho;
            gs_vec3 to_seed = gs_v3_sub(seed->p, cur.p);
            step_result r;
            step_from_k1(k1, 16 * tol, x->scale, &L, &rho);
            if (dir == 0 && travelled > 2.5 * rho && gs_v3_norm(to_seed) <= rho && gs_v3_dot(to_seed, cur.t) > 0)
                return smin; /* closed: no backward half */
            r = march_step(x, &cur, cur.t, rho, k1, &nx);
            if (r != STEP_OK && r != STEP_BOUNDARY)
                break;
            smin = fmin(smin, nx.sn);
            travelled += gs_v3_norm(gs_v3_sub(nx.p, cur.p));
            if (r == STEP_BOUNDARY)
                break;
            cur = nx;
        }
    }
    return smin;
}

/* GS_ERR_RANGE when steps of rho on surfaces x->scale across would need more than
 * GS_SSI_MAX_POINTS points for a curve as long as pi x the scale (docs/limits.md). */
static gs_status check_steps(const ssi_ctx *x, double rho, gs_err *err)
{
    if (!(GS_PI * x->scale / rho <= GS_SSI_MAX_POINTS))
        return gs_err_set(err, GS_ERR_RANGE,
                          "ssi: steps of %.3g m on surfaces %.3g m across would need about %.3g points per component "
                          "(limit %d): raise --eps",
                          rho, x->scale, GS_PI * x->scale / rho, GS_SSI_MAX_POINTS);
    return GS_OK;
}

static gs_status march_component(const ssi_ctx *x, const ipt *seed, double tol_c, dense_comp *dc, gs_err *err)
{
    double c, L0, rho0;
    gs_status st = GS_OK;
    memset(dc, 0, sizeof *dc);
    /* the largest step any sine allows, before the pilot march */
    step_from_k1(x->kmax_a + x->kmax_b, tol_c, x->scale, &L0, &rho0);
    if ((st = check_steps(x, rho0, err)) != GS_OK)
        return st;
    c = fmin(1.0, 0.9 * pilot_min_sine(x, seed, tol_c));
    if (c < GS_SSI_SIN_TANGENT)
        c = GS_SSI_SIN_TANGENT;
    for (;;) {
        branch_out fw, bw;
        double k1 = (x->kmax_a + x->kmax_b) / c, L, rho;
        size_t i;
        memset(&fw, 0, sizeof fw);
        memset(&bw, 0, sizeof bw);
        step_from_k1(k1, tol_c, x->scale, &L, &rho);
        /* a priori: a curve about as long as the smaller surface's box is round, pi x its
         * diagonal, in steps of rho; counted again as the points are made */
        if ((st = check_steps(x, rho, err)) != GS_OK)
            return st;
        if ((st = march_branch(x, seed, seed->t, c, rho, k1, 1, &fw, err)) != GS_OK) {
            vec_free(&fw.pts);
            return st;
        }
        if (!fw.restart && !fw.closed) {
            if ((st = march_branch(x, seed, gs_v3_scale(seed->t, -1), c, rho, k1, 0, &bw, err)) != GS_OK) {
                vec_free(&fw.pts);
                vec_free(&bw.pts);
                return st;
            }
        }
        if (fw.restart || bw.restart) {
            double cn = fw.restart ? fw.c_new : bw.c_new;
            vec_free(&fw.pts);
            vec_free(&bw.pts);
            c = fmax(GS_SSI_SIN_TANGENT, 0.9 * cn);
            continue;
        }
        dc->c = c;
        dc->k1 = k1;
        dc->L = L;
        dc->rho = rho;
        dc->closed = fw.closed;
        if (fw.closed) {
            dc->pts = fw.pts;
            dc->end0 = dc->end1 = GS_SSI_END_CLOSED;
        } else {
            /* reverse(bw) + fw[1..] with the backward tangents turned forward */
            ipt_vec all = {NULL, 0, 0};
            for (i = bw.pts.n; i-- > 0;) {
                ipt p = bw.pts.v[i];
                p.t = gs_v3_scale(p.t, -1);
                if ((st = vec_push(&all, &p, err)) != GS_OK)
                    break;
            }
            for (i = 1; st == GS_OK && i < fw.pts.n; i++)
                st = vec_push(&all, &fw.pts.v[i], err);
            vec_free(&fw.pts);
            vec_free(&bw.pts);
            if (st != GS_OK) {
                vec_free(&all);
                return st;
            }
            dc->pts = all;
            dc->end0 = bw.end;
            dc->end1 = fw.end;
            if (bw.have_tangent)
                dc->tan[dc->ntan++] = bw.tangent;
            if (fw.have_tangent)
                dc->tan[dc->ntan++] = fw.tangent;
        }
        dc->min_sn = INFINITY;
        for (i = 0; i < dc->pts.n; i++)
            dc->min_sn = fmin(dc->min_sn, dc->pts.v[i].sn);
        return GS_OK;
    }
}

/* ---- differential geometry of the intersection curve ----------------------------------- */

typedef struct curve_geom {
    double k, kp, tau; /* curvature, dk/ds, torsion */
    double c4;         /* |c''''| */
} curve_geom;

/* k, k', tau at a point from the surfaces' derivatives up to third order. */
static int point_geometry(const ssi_ctx *x, const ipt *pt, curve_geom *g)
{
    gs_vec3 skl[2][GS_NURBS_SDIM][GS_NURBS_SDIM], N[2], A[2], B[2], c2, c3, n, b;
    double up[2], vp[2], upp[2], vpp[2], rhs[3];
    int i;
    const gs_surface *s[2] = {&x->sa, &x->sb};
    gs_vec3 t = pt->t;
    for (i = 0; i < 2; i++) {
        gs_surface_derivs(s[i], pt->q[2 * i], pt->q[2 * i + 1], 3, skl[i]);
        N[i] = gs_v3_unit(gs_v3_cross(skl[i][1][0], skl[i][0][1]));
        tangent_params(skl[i][1][0], skl[i][0][1], t, &up[i], &vp[i]);
        A[i] =
            gs_v3_add(gs_v3_add(gs_v3_scale(skl[i][2][0], up[i] * up[i]), gs_v3_scale(skl[i][1][1], 2 * up[i] * vp[i])),
                      gs_v3_scale(skl[i][0][2], vp[i] * vp[i]));
    }
    rhs[0] = gs_v3_dot(N[0], A[0]);
    rhs[1] = gs_v3_dot(N[1], A[1]);
    rhs[2] = 0;
    if (solve3_rows(N[0], N[1], t, rhs, &c2))
        return -1;
    for (i = 0; i < 2; i++) {
        gs_vec3(*d)[GS_NURBS_SDIM] = skl[i];
        double u1 = up[i], v1 = vp[i], u2, v2;
        tangent_params(d[1][0], d[0][1], gs_v3_sub(c2, A[i]), &upp[i], &vpp[i]);
        u2 = upp[i];
        v2 = vpp[i];
        B[i] = gs_v3_scale(d[3][0], u1 * u1 * u1);
        B[i] = gs_v3_add(B[i], gs_v3_scale(d[2][1], 3 * u1 * u1 * v1));
        B[i] = gs_v3_add(B[i], gs_v3_scale(d[1][2], 3 * u1 * v1 * v1));
        B[i] = gs_v3_add(B[i], gs_v3_scale(d[0][3], v1 * v1 * v1));
        B[i] = gs_v3_add(B[i], gs_v3_scale(d[2][0], 3 * u1 * u2));
        B[i] = gs_v3_add(B[i], gs_v3_scale(d[1][1], 3 * (u2 * v1 + u1 * v2)));
        B[i] = gs_v3_add(B[i], gs_v3_scale(d[0][2], 3 * v1 * v2));
    }
    g->k = gs_v3_norm(c2);
    rhs[0] = gs_v3_dot(N[0], B[0]);
    rhs[1] = gs_v3_dot(N[1], B[1]);
    rhs[2] = -g->k * g->k;
    if (solve3_rows(N[0], N[1], t, rhs, &c3))
        return -1;
    if (g->k > 1e-12 / x->scale) {
        n = gs_v3_scale(c2, 1.0 / g->k);
        b = gs_v3_cross(t, n);
        g->kp = gs_v3_dot(c3, n);
        g->tau = gs_v3_dot(c3, b) / g->k;
    } else {
        g->kp = gs_v3_norm(c3);
        g->tau = 0;
    }
    (void)upp;
    (void)vpp;
    return 0;
}

/* Arc length of a stage-1 segment of chord cl with curvature about k: (2/k) asin(k cl / 2). */
static double arc_of_chord(double cl, double k)
{
    double z = 0.5 * k * cl;
    if (z < 1e-4)
        return cl * (1 + z * z / 6);
    if (z >= 1)
        return cl * GS_PI / 2;
    return 2 * asin(z) / k;
}

/* Geometry at every point of the polygon and the arc abscissa s. */
static int polygon_geometry(const ssi_ctx *x, const dense_comp *dc, curve_geom *g, double *s)
{
    size_t n = dc->pts.n, i, m;
    double *kpp, *taup;
    for (i = 0; i < n; i++)
        if (point_geometry(x, &dc->pts.v[i], &g[i]))
            return -1;
    s[0] = 0;
    for (i = 1; i < n; i++) {
        double cl = gs_v3_norm(gs_v3_sub(dc->pts.v[i].p, dc->pts.v[i - 1].p));
        s[i] = s[i - 1] + arc_of_chord(cl, 0.5 * (g[i].k + g[i - 1].k));
    }
    kpp = malloc(2 * n * sizeof *kpp);
    if (!kpp)
        return -2;
    taup = kpp + n;
    m = dc->closed ? n - 1 : n; /* distinct points */
    for (i = 0; i < n; i++) {
        size_t a, b;
        double ds;
        if (n < 2) {
            kpp[i] = taup[i] = 0;
            continue;
        }
        if (dc->closed) {
            size_t j = i % m;
            a = (j + m - 1) % m;
            b = (j + 1) % m;
            ds = (j == 0 ? s[n - 1] - s[n - 2] : s[j] - s[j - 1]) + (s[j + 1] - s[j]);
        } else {
            a = i > 0 ? i - 1 : 0;
            b = i + 1 < n ? i + 1 : n - 1;
            ds = s[b] - s[a];
        }
        kpp[i] = ds > 0 ? (g[b].kp - g[a].kp) / ds : 0;
        taup[i] = ds > 0 ? (g[b].tau - g[a].tau) / ds : 0;
    }
    for (i = 0; i < n; i++) {
        double k = g[i].k, kp = g[i].kp, tau = g[i].tau;
        double a = 3 * k * kp, b = kpp[i] - k * tau * tau - k * k * k, c = 2 * kp * tau + k * taup[i];
        g[i].c4 = sqrt(a * a + b * b + c * c);
    }
    free(kpp);
    return 0;
}

/* ---- distances: point to polyline, Bezier to polyline ---------------------------------- */

static double point_seg(gs_vec3 p, gs_vec3 a, gs_vec3 b)
{
    gs_vec3 ab = gs_v3_sub(b, a), ap = gs_v3_sub(p, a);
    double l2 = gs_v3_dot(ab, ab), t = l2 > 0 ? gs_v3_dot(ap, ab) / l2 : 0;
    if (t < 0)
        t = 0;
    if (t > 1)
        t = 1;
    return gs_v3_norm(gs_v3_sub(ap, gs_v3_scale(ab, t)));
}

/* Distance from p to the polyline v[i0..i1], searching a window from *hint (monotone along the
 * curve); a window that misses the true nearest segment only overestimates. */
static double point_polyline(gs_vec3 p, const ipt *v, size_t i0, size_t i1, size_t *hint)
{
    size_t lo = *hint > i0 + 8 ? *hint - 8 : i0, hi = *hint + 64 < i1 ? *hint + 64 : i1, k, best = *hint;
    double d = INFINITY;
    if (i1 == i0)
        return gs_v3_norm(gs_v3_sub(p, v[i0].p));
    if (hi <= lo)
        hi = lo + 1 <= i1 ? lo + 1 : i1;
    for (k = lo; k < hi; k++) {
        double e = point_seg(p, v[k].p, v[k + 1].p);
        if (e < d) {
            d = e;
            best = k;
        }
    }
    *hint = best;
    return d;
}

typedef struct bez {
    gs_vec3 b[4];
} bez;

static void bez_split(const bez *in, bez *l, bez *r)
{
    gs_vec3 p01 = gs_v3_scale(gs_v3_add(in->b[0], in->b[1]), 0.5),
            p12 = gs_v3_scale(gs_v3_add(in->b[1], in->b[2]), 0.5),
            p23 = gs_v3_scale(gs_v3_add(in->b[2], in->b[3]), 0.5);
    gs_vec3 p012 = gs_v3_scale(gs_v3_add(p01, p12), 0.5), p123 = gs_v3_scale(gs_v3_add(p12, p23), 0.5);
    gs_vec3 m = gs_v3_scale(gs_v3_add(p012, p123), 0.5);
    l->b[0] = in->b[0];
    l->b[1] = p01;
    l->b[2] = p012;
    l->b[3] = m;
    r->b[0] = m;
    r->b[1] = p123;
    r->b[2] = p23;
    r->b[3] = in->b[3];
}

static double bez_flatness(const bez *z)
{
    return fmax(point_seg(z->b[1], z->b[0], z->b[3]), point_seg(z->b[2], z->b[0], z->b[3]));
}

/* Leaves of the de Casteljau subdivision: end points into pts (n of them, first included),
 * each leaf flat within flat_tol and no longer than max_len; returns the largest flatness. */
static double bez_leaves(const bez *z, double flat_tol, double max_len, gs_vec3 *pts, size_t *n, size_t cap, int depth)
{
    double f = bez_flatness(z), len = gs_v3_norm(gs_v3_sub(z->b[3], z->b[0]));
    if ((f <= flat_tol && len <= max_len) || depth >= 24 || *n + 2 >= cap) {
        if (*n == 0)
            pts[(*n)++] = z->b[0];
        pts[(*n)++] = z->b[3];
        return f;
    } else {
        bez l, r;
        double a, b;
        bez_split(z, &l, &r);
        a = bez_leaves(&l, flat_tol, max_len, pts, n, cap, depth + 1);
        b = bez_leaves(&r, flat_tol, max_len, pts, n, cap, depth + 1);
        return fmax(a, b);
    }
}

/* Two-way distance between the segment z (a cubic, or a chord when linear) and the stage-1
 * polygon v[i0..i1].  work holds cap points. */
static double seg_polygon_dist(const bez *z, const ipt *v, size_t i0, size_t i1, double flat_tol, double max_len,
                               gs_vec3 *work, size_t cap)
{
    size_t n = 0, k, hint = i0, h2 = 0;
    double flat = bez_leaves(z, flat_tol, max_len, work, &n, cap, 0), d = 0;
    for (k = 0; k < n; k++)
        d = fmax(d, point_polyline(work[k], v, i0, i1, &hint));
    /* polygon vertices to the leaves' polyline */
    for (k = i0; k <= i1; k++) {
        size_t lo = h2 > 8 ? h2 - 8 : 0, hi = h2 + 64 < n - 1 ? h2 + 64 : n - 1, j, best = h2;
        double e = INFINITY;
        if (n < 2) {
            e = gs_v3_norm(gs_v3_sub(v[k].p, work[0]));
        } else {
            for (j = lo; j < hi; j++) {
                double f = point_seg(v[k].p, work[j], work[j + 1]);
                if (f < e) {
                    e = f;
                    best = j;
                }
            }
        }
        h2 = best;
        d = fmax(d, e);
    }
    return d + flat;
}

/* ---- stage 2 ---------------------------------------------------------------------------- */

static bez make_seg(const dense_comp *dc, const double *s, size_t i, size_t j, int cubic)
{
    bez z;
    gs_vec3 a = dc->pts.v[i].p, b = dc->pts.v[j].p;
    z.b[0] = a;
    z.b[3] = b;
    if (cubic && j > i + 1) {
        double ds = s[j] - s[i];
        z.b[1] = gs_v3_add(a, gs_v3_scale(dc->pts.v[i].t, ds / 3));
        z.b[2] = gs_v3_sub(b, gs_v3_scale(dc->pts.v[j].t, ds / 3));
    } else {
        /* a straight segment as a cubic: control points at the thirds */
        z.b[1] = gs_v3_add(a, gs_v3_scale(gs_v3_sub(b, a), 1.0 / 3));
        z.b[2] = gs_v3_add(a, gs_v3_scale(gs_v3_sub(b, a), 2.0 / 3));
    }
    return z;
}

/* Choose the interpolation points (indices into dc->pts) and their segments.  idx gets the
 * indices (first 0, last n - 1), segs the segments; counts in *nidx. */
static gs_status stage2(const ssi_ctx *x, const dense_comp *dc, gs_ssi_method method, double budget, size_t **idx_out,
                        bez **seg_out, size_t *nidx, gs_err *err)
{
    size_t n = dc->pts.n, i = 0, cnt = 0, cap = 64, wcap;
    size_t *idx = NULL;
    bez *segs = NULL;
    curve_geom *g = NULL;
    double *s = NULL;
    gs_vec3 *work = NULL;
    gs_status st = GS_OK;
    int cubic = method == GS_SSI_CUBIC;
    g = malloc(n * sizeof *g);
    s = malloc(n * sizeof *s);
    idx = malloc(cap * sizeof *idx);
    segs = malloc(cap * sizeof *segs);
    wcap = 4 * n + 1024;
    work = malloc(wcap * sizeof *work);
    if (!g || !s || !idx || !segs || !work) {
        st = gs_err_set(err, GS_ERR_NOMEM, "ssi: out of memory");
        goto done;
    }
    {
        int r = polygon_geometry(x, dc, g, s);
        if (r == -2) {
            st = gs_err_set(err, GS_ERR_NOMEM, "ssi: out of memory");
            goto done;
        }
        if (r) {
            st = gs_err_set(err, GS_ERR_INTERNAL, "ssi: degenerate point in the curve's differential geometry");
            goto done;
        }
    }
    idx[cnt++] = 0;
    while (i < n - 1) {
        double ds, target;
        size_t j, lo, hi;
        if (cubic) {
            double c4 = fmax(g[i].c4, 1e-30);
            ds = pow((384.0 / 3.0) * budget / c4, 0.25);
        } else {
            ds = sqrt(8 * budget / fmax(g[i].k, 1e-30));
        }
        target = s[i] + ds;
        /* the stage-1 point nearest in arc, at least one step on */
        lo = i + 1;
        hi = n - 1;
        while (lo < hi) {
            size_t mid = (lo + hi) / 2;
            if (s[mid] < target)
                lo = mid + 1;
            else
                hi = mid;
        }
        j = lo;
        if (j > i + 1 && j < n && fabs(s[j - 1] - target) < fabs(s[j] - target))
            j--;
        if (j > n - 1)
            j = n - 1;
        /* a closed loop's last segment must not be degenerate into the start: fine, j <= n-1 */
        for (;;) {
            bez z = make_seg(dc, s, i, j, cubic);
            double d;
            if (j == i + 1) {
                /* one stage-1 step: the chord itself (within eps_c of the curve) */
                segs[cnt - 1] = make_seg(dc, s, i, j, 0);
                break;
            }
            d = seg_polygon_dist(&z, dc->pts.v, i, j, 0.02 * budget, dc->L, work, wcap);
            if (d <= budget) {
                segs[cnt - 1] = z;
                break;
            }
            j -= (size_t)fmax(1.0, floor((double)(j - i) * 0.1));
        }
        if (cnt + 1 >= cap) {
            size_t nc = 2 * cap;
            size_t *ni = realloc(idx, nc * sizeof *ni);
            bez *ns;
            if (!ni) {
                st = gs_err_set(err, GS_ERR_NOMEM, "ssi: out of memory");
                goto done;
            }
            idx = ni;
            ns = realloc(segs, nc * sizeof *ns);
            if (!ns) {
                st = gs_err_set(err, GS_ERR_NOMEM, "ssi: out of memory");
                goto done;
            }
            segs = ns;
            cap = nc;
        }
        idx[cnt++] = j;
        i = j;
    }
done:
    free(g);
    free(s);
    free(work);
    if (st != GS_OK) {
        free(idx);
        free(segs);
        return st;
    }
    *idx_out = idx;
    *seg_out = segs;
    *nidx = cnt;
    return GS_OK;
}

/* ---- measurement against the true curve ------------------------------------------------ */

static gs_vec3 bez_eval(const bez *z, double t)
{
    double a = 1 - t;
    gs_vec3 r = gs_v3_scale(z->b[0], a * a * a);
    r = gs_v3_add(r, gs_v3_scale(z->b[1], 3 * a * a * t));
    r = gs_v3_add(r, gs_v3_scale(z->b[2], 3 * a * t * t));
    return gs_v3_add(r, gs_v3_scale(z->b[3], t * t * t));
}

static double bez_length(const bez *z)
{
    int k;
    const int m = 64;
    double len = 0;
    gs_vec3 prev = z->b[0];
    for (k = 1; k <= m; k++) {
        /* Simpson-free: fine chords plus the chord-to-arc correction is below 1e-8 relative here */
        gs_vec3 p = bez_eval(z, (double)k / m);
        len += gs_v3_norm(gs_v3_sub(p, prev));
        prev = p;
    }
    return len;
}

/* Distance from q to the intersection curve near the stage-1 point guess (Newton on both
 * surfaces for the foot of the normal from q); INFINITY if it does not converge. */
static double curve_distance(const ssi_ctx *x, gs_vec3 q, const ipt *guess)
{
    double qq[4];
    eq4 c4 = {EQ4_FOOT, q, 0, 0, 0};
    ipt pt;
    memcpy(qq, guess->q, sizeof qq);
    if (newton(x, qq, &c4) != 0)
        return INFINITY;
    memcpy(pt.q, qq, sizeof qq);
    if (finish_point(x, &pt))
        return INFINITY;
    return gs_v3_norm(gs_v3_sub(pt.p, q));
}

/* Largest distance of the segments (between stage-1 indices idx[k], idx[k+1]) from the curve. */
static double measure(const ssi_ctx *x, const dense_comp *dc, const size_t *idx, const bez *segs, size_t nidx)
{
    size_t k;
    double worst = 0;
    for (k = 0; k + 1 < nidx; k++) {
        size_t i = idx[k], j = idx[k + 1], m = j - i, ns, a;
        /* a chord of one stage-1 step deviates most near its middle: 4 samples; longer
         * segments at least 4 per stage-1 step */
        ns = m == 1 ? 4 : m * 4 + 4;
        if (m > 1 && ns < 16)
            ns = 16;
        if (ns > 4000)
            ns = 4000;
        for (a = 1; a < ns; a++) {
            double t = (double)a / ns;
            gs_vec3 q = bez_eval(&segs[k], t);
            size_t g = i + (size_t)floor(t * m + 0.5);
            double d;
            if (g > j)
                g = j;
            d = curve_distance(x, q, &dc->pts.v[g]);
            if (d > worst)
                worst = d;
        }
    }
    return worst;
}

/* ---- seeds ------------------------------------------------------------------------------ */

typedef struct grid_pt {
    gs_vec3 p;
    double u, v;
} grid_pt;

static gs_status make_grid(const gs_surface *s, int n, grid_pt **out, double *cell)
{
    grid_pt *g = malloc((size_t)(n + 1) * (size_t)(n + 1) * sizeof *g);
    int i, j;
    double h = 0;
    if (!g)
        return GS_ERR_NOMEM;
    for (j = 0; j <= n; j++)
        for (i = 0; i <= n; i++) {
            grid_pt *p = &g[j * (n + 1) + i];
            p->u = s->u_min + (s->u_max - s->u_min) * (s->periodic_u ? (i + 0.5) / (n + 1) : (double)i / n);
            p->v = s->v_min + (s->v_max - s->v_min) * (s->periodic_v ? (j + 0.5) / (n + 1) : (double)j / n);
            p->p = gs_surface_point(s, p->u, p->v);
        }
    for (j = 0; j < n; j++)
        for (i = 0; i < n; i++) {
            gs_vec3 a = g[j * (n + 1) + i].p, b = g[j * (n + 1) + i + 1].p, c = g[(j + 1) * (n + 1) + i].p;
            h = fmax(h, fmax(gs_v3_norm(gs_v3_sub(a, b)), gs_v3_norm(gs_v3_sub(a, c))));
        }
    *out = g;
    *cell = h;
    return GS_OK;
}

static int cmp_seed(const void *a, const void *b)
{
    const ipt *x = a, *y = b;
    return (x->sn < y->sn) - (x->sn > y->sn);
}

static gs_status find_seeds(ssi_ctx *x, int n, ipt_vec *seeds, gs_err *err)
{
    grid_pt *ga = NULL, *gb = NULL;
    double ha, hb;
    size_t na = (size_t)(n + 1) * (size_t)(n + 1), i, k, tried = 0;
    gs_status st = GS_OK;
    int pass;
    if (make_grid(&x->sa, n, &ga, &ha) != GS_OK || make_grid(&x->sb, n, &gb, &hb) != GS_OK) {
        free(ga);
        return gs_err_set(err, GS_ERR_NOMEM, "ssi: out of memory");
    }
    for (pass = 0; pass < 2 && st == GS_OK; pass++) {
        const grid_pt *g1 = pass ? gb : ga, *g2 = pass ? ga : gb;
        for (i = 0; i < na && tried < SEED_CANDIDATES_MAX; i++) {
            double best = INFINITY, q[4];
            size_t bk = 0;
            ipt pt;
            for (k = 0; k < na; k++) {
                gs_vec3 d = gs_v3_sub(g1[i].p, g2[k].p);
                double e = gs_v3_dot(d, d);
                if (e < best) {
                    best = e;
                    bk = k;
                }
            }
            if (sqrt(best) > ha + hb)
                continue;
            tried++;
            if (pass == 0) {
                q[0] = g1[i].u, q[1] = g1[i].v, q[2] = g2[bk].u, q[3] = g2[bk].v;
            } else {
                q[0] = g2[bk].u, q[1] = g2[bk].v, q[2] = g1[i].u, q[3] = g1[i].v;
            }
            {
                eq4 c4 = {EQ4_MINNORM, {0, 0, 0}, 0, 0, 0};
                if (newton(x, q, &c4) != 0 || !inside_both(x, q, 0))
                    continue;
            }
            wrap_q(x, q);
            memcpy(pt.q, q, sizeof q);
            if (finish_point(x, &pt))
                continue;
            if ((st = vec_push(seeds, &pt, err)) != GS_OK)
                break;
        }
    }
    free(ga);
    free(gb);
    if (st == GS_OK && seeds->n > 1)
        qsort(seeds->v, seeds->n, sizeof *seeds->v, cmp_seed);
    return st;
}

/* ---- setup ------------------------------------------------------------------------------ */

static double box_diag(gs_vec3 lo, gs_vec3 hi)
{
    return gs_v3_norm(gs_v3_sub(hi, lo));
}

/* Clip an unbounded surface to the box [lo, hi]. */
static void clip_to_box(gs_surface *s, gs_vec3 lo, gs_vec3 hi)
{
    int i;
    double a0 = INFINITY, a1 = -INFINITY, b0 = INFINITY, b1 = -INFINITY;
    for (i = 0; i < 8; i++) {
        gs_vec3 c = gs_v3(i & 1 ? hi.x : lo.x, i & 2 ? hi.y : lo.y, i & 4 ? hi.z : lo.z);
        gs_vec3 r = gs_v3_sub(c, s->centre);
        if (s->kind == GS_SURF_CYLINDER) {
            double t = gs_v3_dot(r, s->ez);
            b0 = fmin(b0, t);
            b1 = fmax(b1, t);
        } else {
            double u = gs_v3_dot(r, s->ex), v = gs_v3_dot(r, s->ey);
            a0 = fmin(a0, u);
            a1 = fmax(a1, u);
            b0 = fmin(b0, v);
            b1 = fmax(b1, v);
        }
    }
    if (s->kind == GS_SURF_CYLINDER)
        gs_surface_set_domain(s, s->u_min, s->u_max, b0, b1);
    else
        gs_surface_set_domain(s, a0, a1, b0, b1);
}

static void grow_box(gs_vec3 *lo, gs_vec3 *hi, double f)
{
    gs_vec3 c = gs_v3_scale(gs_v3_add(*lo, *hi), 0.5), h = gs_v3_scale(gs_v3_sub(*hi, *lo), 0.5 * f);
    double m = 1e-3 * gs_v3_norm(h);
    h = gs_v3_add(h, gs_v3(m, m, m));
    *lo = gs_v3_sub(c, h);
    *hi = gs_v3_add(c, h);
}

/* Pole axis of an ellipsoid: among its three axes, the one whose poles are farthest from the
 * other surface (sampled), so that the intersection avoids the parametrisation's poles. */
static void choose_pole(gs_surface *s, const gs_surface *other)
{
    gs_vec3 axes[3] = {s->ex, s->ey, s->ez};
    double r[3] = {s->ra, s->rb, s->rc}, best = -1;
    int a, bi = 2, i, j;
    const int n = 40;
    grid_pt *g;
    double cell;
    if (s->kind != GS_SURF_ELLIPSOID || make_grid(other, n, &g, &cell) != GS_OK)
        return;
    for (a = 0; a < 3; a++) {
        double dmin = INFINITY;
        for (j = -1; j <= 1; j += 2) {
            gs_vec3 pole = gs_v3_add(s->centre, gs_v3_scale(axes[a], j * r[a]));
            for (i = 0; i < (n + 1) * (n + 1); i++)
                dmin = fmin(dmin, gs_v3_norm(gs_v3_sub(pole, g[i].p)));
        }
        if (dmin > best * 1.000001) {
            best = dmin;
            bi = a;
        }
    }
    free(g);
    gs_surface_set_pole_axis(s, axes[bi]);
}

static gs_status setup(ssi_ctx *x, const gs_surface *a, const gs_surface *b, gs_err *err)
{
    gs_vec3 la, ha, lb, hb;
    x->sa = *a;
    x->sb = *b;
    gs_surface_bbox(&x->sa, &la, &ha);
    gs_surface_bbox(&x->sb, &lb, &hb);
    if (!gs_surface_bounded(&x->sa) || !gs_surface_bounded(&x->sb)) {
        gs_vec3 lo, hi;
        if (gs_surface_bounded(&x->sa)) {
            lo = la;
            hi = ha;
        } else if (gs_surface_bounded(&x->sb)) {
            lo = lb;
            hi = hb;
        } else {
            /* both unbounded: a box around both centres and their radii */
            double h = 2 * (gs_v3_norm(gs_v3_sub(x->sa.centre, x->sb.centre)) + x->sa.ra + x->sb.ra) + 1e-3;
            gs_vec3 c = gs_v3_scale(gs_v3_add(x->sa.centre, x->sb.centre), 0.5);
            lo = gs_v3_sub(c, gs_v3(h, h, h));
            hi = gs_v3_add(c, gs_v3(h, h, h));
        }
        grow_box(&lo, &hi, 1.05);
        if (!gs_surface_bounded(&x->sa))
            clip_to_box(&x->sa, lo, hi);
        if (!gs_surface_bounded(&x->sb))
            clip_to_box(&x->sb, lo, hi);
        gs_surface_bbox(&x->sa, &la, &ha);
        gs_surface_bbox(&x->sb, &lb, &hb);
    }
    choose_pole(&x->sa, &x->sb);
    choose_pole(&x->sb, &x->sa);
    x->scale = fmin(box_diag(la, ha), box_diag(lb, hb));
    if (!(x->scale > 0) || !isfinite(x->scale))
        return gs_err_set(err, GS_ERR_ARG, "ssi: a surface has an empty or infinite extent");
    x->tol = 1e-12 * fmax(x->scale, fmax(fmax(fabs(la.x), fabs(ha.x)),
                                         fmax(fmax(fabs(la.y), fabs(ha.y)), fmax(fabs(la.z), fabs(ha.z)))));
    x->kmax_a = x->sa.kmax;
    x->kmax_b = x->sb.kmax;
    return GS_OK;
}

/* ---- result ----------------------------------------------------------------------------- */

void gs_ssi_result_init(gs_ssi_result *r)
{
    memset(r, 0, sizeof *r);
}

void gs_ssi_result_release(gs_ssi_result *r)
{
    size_t i;
    for (i = 0; i < r->ncomp; i++) {
        free(r->comp[i].pts);
        free(r->comp[i].ctrl);
    }
    free(r->comp);
    free(r->tangent);
    free(r->tangent_sin);
    gs_ssi_result_init(r);
}

size_t gs_ssi_component_points(const gs_ssi_component *c)
{
    return c->closed && c->npts > 0 ? c->npts - 1 : c->npts;
}

int gs_ssi_method_parse(const char *name, gs_ssi_method *m)
{
    if (strcmp(name, "linear") == 0)
        *m = GS_SSI_LINEAR;
    else if (strcmp(name, "adaptive-linear") == 0)
        *m = GS_SSI_ADAPTIVE_LINEAR;
    else if (strcmp(name, "cubic") == 0)
        *m = GS_SSI_CUBIC;
    else
        return -1;
    return 0;
}

const char *gs_ssi_method_name(gs_ssi_method m)
{
    return m == GS_SSI_LINEAR ? "linear" : m == GS_SSI_ADAPTIVE_LINEAR ? "adaptive-linear" : "cubic";
}

const char *gs_ssi_end_name(gs_ssi_end e)
{
    switch (e) {
    case GS_SSI_END_CLOSED:
        return "closed";
    case GS_SSI_END_BOUNDARY:
        return "boundary";
    case GS_SSI_END_TANGENT:
        return "tangent";
    case GS_SSI_END_FAIL:
        return "failed";
    }
    return "?";
}

/* Build one component's output from a seed; *skip = 1 when it duplicates accepted ones. */
static gs_status build_component(ssi_ctx *x, const ipt *seed, const gs_ssi_opts *o, double eps, double eps_c,
                                 gs_ssi_component *out, dense_comp *dense_keep, int *skip, gs_err *err)
{
    int level;
    gs_status st;
    double f = 1;
    memset(out, 0, sizeof *out);
    *skip = 0;
    for (level = 0; level <= GS_SSI_REFINEMENTS; level++) {
        dense_comp dc;
        size_t *idx = NULL, nidx = 0, k, covered = 0;
        bez *segs = NULL;
        double tol1 = (o->method == GS_SSI_LINEAR ? eps : eps_c) * f, err_i, err_d, len = 0;
        if ((st = march_component(x, seed, tol1, &dc, err)) != GS_OK)
            return st;
        if (level == 0) {
            if (dc.pts.n < 2) {
                vec_free(&dc.pts);
                *skip = 1;
                return GS_OK;
            }
            for (k = 0; x->hn > 0 && k < dc.pts.n; k++)
                covered += (size_t)hash_near(x, dc.pts.v[k].p, x->cell);
            if (x->hn > 0 && 2 * covered > dc.pts.n) {
                vec_free(&dc.pts);
                *skip = 1;
                return GS_OK;
            }
        }
        if (o->method == GS_SSI_LINEAR) {
            nidx = dc.pts.n;
            idx = malloc(nidx * sizeof *idx);
            segs = malloc(nidx * sizeof *segs);
            if (!idx || !segs) {
                free(idx);
                free(segs);
                vec_free(&dc.pts);
                return gs_err_set(err, GS_ERR_NOMEM, "ssi: out of memory");
            }
            for (k = 0; k < nidx; k++)
                idx[k] = k;
            for (k = 0; k + 1 < nidx; k++)
                segs[k] = make_seg(&dc, NULL, k, k + 1, 0);
        } else if ((st = stage2(x, &dc, o->method, (eps - eps_c) * f, &idx, &segs, &nidx, err)) != GS_OK) {
            vec_free(&dc.pts);
            return st;
        }
        err_i = measure(x, &dc, idx, segs, nidx);
        if (o->method == GS_SSI_LINEAR) {
            err_d = err_i;
        } else {
            size_t *id2 = malloc(dc.pts.n * sizeof *id2);
            bez *s2 = malloc(dc.pts.n * sizeof *s2);
            if (!id2 || !s2) {
                free(id2);
                free(s2);
                free(idx);
                free(segs);
                vec_free(&dc.pts);
                return gs_err_set(err, GS_ERR_NOMEM, "ssi: out of memory");
            }
            for (k = 0; k < dc.pts.n; k++)
                id2[k] = k;
            for (k = 0; k + 1 < dc.pts.n; k++)
                s2[k] = make_seg(&dc, NULL, k, k + 1, 0);
            err_d = measure(x, &dc, id2, s2, dc.pts.n);
            free(id2);
            free(s2);
        }
        if (err_i > eps && level < GS_SSI_REFINEMENTS) {
            /* both tolerances scaled by 0.7 eps / measured (the polygon's error goes as the
             * tolerance), at least halved, at most divided by 1000 */
            f *= fmax(1e-3, fmin(0.5, 0.7 * eps / err_i));
            free(idx);
            free(segs);
            vec_free(&dc.pts);
            continue;
        }
        /* accept (within eps, or flagged after the last refinement) */
        for (k = 0; k + 1 < nidx; k++)
            len += o->method == GS_SSI_CUBIC ? bez_length(&segs[k]) : gs_v3_norm(gs_v3_sub(segs[k].b[3], segs[k].b[0]));
        out->closed = dc.closed;
        out->end0 = dc.end0;
        out->end1 = dc.end1;
        out->npts = nidx;
        out->pts = malloc(nidx * sizeof *out->pts);
        out->ctrl = o->method == GS_SSI_CUBIC && nidx > 1 ? malloc(2 * (nidx - 1) * sizeof *out->ctrl) : NULL;
        if (!out->pts || (o->method == GS_SSI_CUBIC && nidx > 1 && !out->ctrl)) {
            free(out->pts);
            free(out->ctrl);
            out->pts = out->ctrl = NULL;
            free(idx);
            free(segs);
            vec_free(&dc.pts);
            return gs_err_set(err, GS_ERR_NOMEM, "ssi: out of memory");
        }
        for (k = 0; k < nidx; k++)
            out->pts[k] = dc.pts.v[idx[k]].p;
        if (out->ctrl)
            for (k = 0; k + 1 < nidx; k++) {
                out->ctrl[2 * k] = segs[k].b[1];
                out->ctrl[2 * k + 1] = segs[k].b[2];
            }
        out->ndense = dc.closed ? dc.pts.n - 1 : dc.pts.n;
        out->c_min = dc.c;
        out->k1_bound = dc.k1;
        out->step_m = dc.L;
        out->length_m = len;
        out->max_err_m = err_i;
        out->dense_err_m = err_d;
        out->min_sin = dc.min_sn;
        out->within_eps = err_i <= eps;
        out->refinements = level;
        for (k = 0; k < (size_t)dc.ntan; k++)
            if ((st = add_tangent(x, dc.tan[k].p, dc.tan[k].sn, err)) != GS_OK)
                break;
        free(idx);
        free(segs);
        *dense_keep = dc;
        return st;
    }
    return gs_err_set(err, GS_ERR_INTERNAL, "ssi: refinement loop");
}

gs_status gs_ssi(const gs_surface *a, const gs_surface *b, const gs_ssi_opts *opts, gs_ssi_result *res, gs_err *err)
{
    ssi_ctx x;
    ipt_vec seeds = {NULL, 0, 0};
    gs_status st;
    double eps = opts->eps_m, eps_c = opts->eps_c_m > 0 ? opts->eps_c_m : opts->eps_m / 10;
    size_t i, cap = 0;
    int grid = opts->seed_grid > 0 ? opts->seed_grid : GS_SSI_DEFAULT_GRID;
    gs_ssi_result_init(res);
    memset(&x, 0, sizeof x);
    if (!(eps > 0) || !isfinite(eps))
        return gs_err_set(err, GS_ERR_ARG, "ssi: eps must be positive (%g)", eps);
    if (opts->method != GS_SSI_LINEAR && !(eps_c < eps))
        return gs_err_set(err, GS_ERR_ARG, "ssi: eps_c (%g) must be below eps (%g)", eps_c, eps);
    if ((st = setup(&x, a, b, err)) != GS_OK)
        return st;
    x.head = malloc(((size_t)1 << HASH_BITS) * sizeof *x.head);
    if (!x.head)
        return gs_err_set(err, GS_ERR_NOMEM, "ssi: out of memory");
    for (i = 0; i < ((size_t)1 << HASH_BITS); i++)
        x.head[i] = SIZE_MAX;
    x.cell = 0;
    res->eps_m = eps;
    res->eps_c_m = opts->method == GS_SSI_LINEAR ? eps : eps_c;
    res->method = opts->method;
    res->kmax_a = x.kmax_a;
    res->kmax_b = x.kmax_b;
    if ((st = find_seeds(&x, grid, &seeds, err)) != GS_OK)
        goto fail;
    res->nseeds = seeds.n;
    for (i = 0; i < seeds.n; i++) {
        gs_ssi_component comp;
        dense_comp dc;
        int skip = 0;
        size_t k;
        if (seeds.v[i].sn < GS_SSI_SIN_TANGENT)
            continue;
        if (x.cell > 0 && hash_near(&x, seeds.v[i].p, x.cell))
            continue;
        memset(&dc, 0, sizeof dc);
        if ((st = build_component(&x, &seeds.v[i], opts, eps, eps_c, &comp, &dc, &skip, err)) != GS_OK) {
            /* what the failed build still holds (add_tangent failing after the component was made) */
            free(comp.pts);
            free(comp.ctrl);
            vec_free(&dc.pts);
            goto fail;
        }
        if (skip)
            continue;
        if (res->ncomp == cap) {
            size_t nc = cap ? 2 * cap : 8;
            gs_ssi_component *nv = realloc(res->comp, nc * sizeof *nv);
            if (!nv) {
                free(comp.pts);
                free(comp.ctrl);
                vec_free(&dc.pts);
                st = gs_err_set(err, GS_ERR_NOMEM, "ssi: out of memory");
                goto fail;
            }
            res->comp = nv;
            cap = nc;
        }
        res->comp[res->ncomp++] = comp;
        /* cover: the hash cell is the largest stage-1 chord doubled (first component fixes it,
         * later ones only query at their own chord or less) */
        if (x.cell == 0)
            x.cell = 2 * fmax(dc.rho, 1e-9 * x.scale);
        for (k = 0; k < dc.pts.n && st == GS_OK; k++)
            st = hash_add(&x, dc.pts.v[k].p, err);
        vec_free(&dc.pts);
        if (st != GS_OK)
            goto fail;
    }
    /* seeds at tangential contact away from every traced component: an isolated point of contact
     * (no curve to march) or the stretch of a curve next to a tangential point; walk toward the
     * sine's minimum both ways (a contact point has no curve: the seed itself is the estimate) */
    for (i = 0; i < seeds.n; i++) {
        const ipt *sd = &seeds.v[i];
        size_t k;
        int near = 0;
        double k1 = (x.kmax_a + x.kmax_b) / GS_SSI_SIN_TANGENT, L, rho;
        ipt best = *sd;
        int dir;
        if (sd->sn >= GS_SSI_SIN_TANGENT || (x.cell > 0 && hash_near(&x, sd->p, x.cell)))
            continue;
        for (k = 0; k < x.ntan && !near; k++)
            near = gs_v3_norm(gs_v3_sub(x.tan_p[k], sd->p)) <= 1e-3 * x.scale;
        if (near)
            continue;
        step_from_k1(k1, res->eps_c_m, x.scale, &L, &rho);
        for (dir = 0; dir < 2 && sd->sn > 0; dir++) {
            ipt s2 = *sd, tp;
            if (dir)
                s2.t = gs_v3_scale(s2.t, -1);
            locate_tangent(&x, &s2, rho, k1, &tp);
            if (tp.sn < best.sn)
                best = tp;
        }
        if ((st = add_tangent(&x, best.p, best.sn, err)) != GS_OK)
            goto fail;
    }
    vec_free(&seeds);
    if (x.ntan) {
        res->tangent = x.tan_p;
        res->tangent_sin = x.tan_s;
        res->ntangent = x.ntan;
        x.tan_p = NULL;
        x.tan_s = NULL;
    }
    free(x.head);
    free(x.next);
    free(x.hp);
    return GS_OK;
fail:
    vec_free(&seeds);
    free(x.head);
    free(x.next);
    free(x.hp);
    free(x.tan_p);
    free(x.tan_s);
    gs_ssi_result_release(res);
    return st;
}
