/*
 * The optimisation methods (include/grecosim/optim.h; docs/optimisation.md): projected steepest
 * descent, Powell's conjugate directions and Fletcher-Reeves conjugate gradients on the penalised
 * merit, each with the same parallel line search; NLopt's BOBYQA, COBYLA and SLSQP.
 *
 * Everything runs in the scaled variables t in [0, 1]^n.  Evaluations go through batch(): it
 * serves repeated points from the history (and from a resumed one), appends a row per new point
 * in request order and hands the new points to the problem's callback in one call, which may run
 * them on threads; so the history depends on nothing but the problem.
 */
#include "grecosim/optim.h"

#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#ifdef GS_HAVE_NLOPT
#include <nlopt.h>
#endif

#define LS_GRID 4     /* first stage of a line search: points on the bracket */
#define MAX_ITER 60   /* iterations of a method per penalty weight */
#define BATCH_MAX (2 * GS_OPT_MAX_VARS + 8)

typedef struct opt_state {
    const gs_opt_problem *p;
    int n;
    gs_opt_row *rows;
    int nrows, cap;
    double mu;
    char step[16];
    int iter;
    int budget_hit;
    gs_status st;
    gs_err *err;
} opt_state;

static double scale_of(const gs_opt_con *c) { return c->target != 0 ? fabs(c->target) : 1.0; }

static double penalty(const opt_state *S, const gs_opt_point *pt)
{
    double s = 0;
    int i;
    for (i = 0; i < S->p->ncons; i++) {
        double v = gs_opt_con_violation(&S->p->cons[i], pt->cons[i]) / scale_of(&S->p->cons[i]);
        s += v * v;
    }
    return s;
}

static int feasible(const opt_state *S, const gs_opt_point *pt)
{
    int i;
    if (pt->failed || !isfinite(pt->obj))
        return 0;
    for (i = 0; i < S->p->ncons; i++)
        if (gs_opt_con_violation(&S->p->cons[i], pt->cons[i]) > 0)
            return 0;
    return 1;
}

static double merit_at(const opt_state *S, const gs_opt_point *pt, double mu)
{
    if (pt->failed || !isfinite(pt->obj))
        return INFINITY;
    return pt->obj + mu * penalty(S, pt);
}

static void t_to_x(const opt_state *S, const double *t, double *x)
{
    int i;
    for (i = 0; i < S->n; i++) {
        const gs_opt_var *v = &S->p->vars[i];
        double ti = t[i] < 0 ? 0 : t[i] > 1 ? 1 : t[i];
        x[i] = ti >= 1 ? v->hi : v->lo + ti * (v->hi - v->lo);
    }
}

static int find_row(const gs_opt_row *rows, int nrows, int n, const double *x)
{
    int r;
    for (r = 0; r < nrows; r++)
        if (memcmp(rows[r].p.x, x, (size_t)n * sizeof *x) == 0)
            return r;
    return -1;
}

static int append_row(opt_state *S, const gs_opt_point *pt)
{
    gs_opt_row *row;
    if (S->nrows == S->cap) {
        int cap = S->cap ? 2 * S->cap : 64;
        gs_opt_row *nr = realloc(S->rows, (size_t)cap * sizeof *nr);
        if (!nr) {
            S->st = gs_err_set(S->err, GS_ERR_NOMEM, "optimise: out of memory for the history");
            return -1;
        }
        S->rows = nr;
        S->cap = cap;
    }
    row = &S->rows[S->nrows];
    memset(row, 0, sizeof *row);
    row->p = *pt;
    row->mu = S->mu;
    row->merit = merit_at(S, pt, S->mu);
    row->feasible = feasible(S, pt);
    snprintf(row->step, sizeof row->step, "%s", S->step);
    row->iter = S->iter;
    S->nrows++;
    if (S->p->on_row)
        S->p->on_row(row, S->nrows, S->p->on_row_ud);
    return S->nrows - 1;
}

/* Evaluate the n scaled points t[k] (each S->n values): merit[k] at the current mu (INFINITY
 * past the budget or on failure); idx[k] (may be NULL) the history row.  Returns S->st. */
static gs_status batch(opt_state *S, int n, double (*t)[GS_OPT_MAX_VARS], double *merit, int *idx)
{
    gs_opt_point todo[BATCH_MAX];
    int where[BATCH_MAX], ntodo = 0, k, j;
    if (S->st)
        return S->st;
    for (k = 0; k < n; k++) {
        double x[GS_OPT_MAX_VARS];
        int r;
        t_to_x(S, t[k], x);
        where[k] = -1;
        r = find_row(S->rows, S->nrows, S->n, x);
        if (r >= 0) {
            where[k] = r;
            continue;
        }
        for (j = 0; j < ntodo; j++)
            if (memcmp(todo[j].x, x, (size_t)S->n * sizeof *x) == 0)
                break;
        if (j < ntodo) {
            where[k] = -2 - j;
            continue;
        }
        r = S->p->resume ? find_row(S->p->resume, S->p->nresume, S->n, x) : -1;
        if (S->nrows + ntodo >= S->p->max_evals) {
            S->budget_hit = 1;
            continue;
        }
        memset(&todo[ntodo], 0, sizeof todo[ntodo]);
        if (r >= 0) {
            todo[ntodo] = S->p->resume[r].p;
            todo[ntodo].failed = -1; /* marks "from the resumed history" */
        } else {
            memcpy(todo[ntodo].x, x, (size_t)S->n * sizeof *x);
        }
        where[k] = -2 - ntodo;
        ntodo++;
    }
    if (ntodo) {
        gs_opt_point fresh[BATCH_MAX];
        int nf = 0, map[BATCH_MAX];
        for (j = 0; j < ntodo; j++)
            if (todo[j].failed != -1) {
                map[nf] = j;
                fresh[nf++] = todo[j];
            }
        if (nf && (S->st = S->p->eval(S->p->eval_ud, nf, fresh, S->err)))
            return S->st;
        for (j = 0; j < nf; j++)
            todo[map[j]] = fresh[j];
        for (j = 0; j < ntodo; j++) {
            int r;
            if (todo[j].failed == -1)
                todo[j].failed = 0;
            if ((r = append_row(S, &todo[j])) < 0)
                return S->st;
            for (k = 0; k < n; k++)
                if (where[k] == -2 - j)
                    where[k] = r;
        }
    }
    for (k = 0; k < n; k++) {
        if (merit)
            merit[k] = where[k] >= 0 ? merit_at(S, &S->rows[where[k]].p, S->mu) : INFINITY;
        if (idx)
            idx[k] = where[k];
    }
    return GS_OK;
}

static double eval1(opt_state *S, const double *t)
{
    double tt[1][GS_OPT_MAX_VARS], m;
    memcpy(tt[0], t, (size_t)S->n * sizeof *t);
    if (batch(S, 1, tt, &m, NULL))
        return INFINITY;
    return m;
}

static int stop(const opt_state *S) { return S->st || S->budget_hit || S->nrows >= S->p->max_evals; }

/* ---- finite-difference gradient ---------------------------------------------------------- */

/* g = d merit / d t by central differences of step h = GS_OPT_FD_STEP (one-sided at a bound),
 * all 2n points in one batch.  The step is checked: a component whose two points give the same
 * merit as t itself (a flat, quantised objective) is evaluated again with the step raised 4 times,
 * up to GS_OPT_FD_STEP_MAX. */
static void fd_gradient(opt_state *S, const double *t, double f0, double *g)
{
    double pts[BATCH_MAX][GS_OPT_MAX_VARS], m[BATCH_MAX], h[GS_OPT_MAX_VARS], tp[GS_OPT_MAX_VARS],
        tm[GS_OPT_MAX_VARS];
    int i, todo[GS_OPT_MAX_VARS], ntodo = S->n, round;
    char save[16];
    snprintf(save, sizeof save, "%s", S->step);
    snprintf(S->step, sizeof S->step, "grad");
    for (i = 0; i < S->n; i++) {
        h[i] = GS_OPT_FD_STEP;
        todo[i] = i;
        g[i] = 0;
    }
    for (round = 0; ntodo > 0 && round < 3 && !stop(S); round++) {
        int k, nnext = 0;
        for (k = 0; k < ntodo; k++) {
            i = todo[k];
            tp[i] = t[i] + h[i] > 1 ? 1 : t[i] + h[i];
            tm[i] = t[i] - h[i] < 0 ? 0 : t[i] - h[i];
            memcpy(pts[2 * k], t, (size_t)S->n * sizeof *t);
            memcpy(pts[2 * k + 1], t, (size_t)S->n * sizeof *t);
            pts[2 * k][i] = tp[i];
            pts[2 * k + 1][i] = tm[i];
        }
        if (batch(S, 2 * ntodo, pts, m, NULL))
            break;
        for (k = 0; k < ntodo; k++) {
            double fp = m[2 * k], fm = m[2 * k + 1];
            i = todo[k];
            if (!isfinite(fp) || !isfinite(fm)) {
                g[i] = 0;
                continue;
            }
            g[i] = (fp - fm) / (tp[i] - tm[i]);
            if (fp == f0 && fm == f0 && h[i] * 4 <= GS_OPT_FD_STEP_MAX) {
                h[i] *= 4;
                todo[nnext++] = i;
            }
        }
        ntodo = nnext;
    }
    snprintf(S->step, sizeof S->step, "%s", save);
}

/* ---- line search -------------------------------------------------------------------------- */

/* Largest alpha >= 0 with t + alpha d inside the box. */
static double alpha_max(const opt_state *S, const double *t, const double *d)
{
    double a = INFINITY;
    int i;
    for (i = 0; i < S->n; i++) {
        if (d[i] > 0 && (1 - t[i]) / d[i] < a)
            a = (1 - t[i]) / d[i];
        if (d[i] < 0 && -t[i] / d[i] < a)
            a = -t[i] / d[i];
    }
    return a;
}

/* Minimise the merit along t + alpha d, alpha in [-amax(-d), amax(d)] (two-sided) or
 * [0, amax(d)]:
 *  1. LS_GRID points on each side of the bracket, in one batch;
 *  2. while the best point is alpha = 0 with no sampled point between it and its neighbour on
 *     some side, or the best's neighbours are more than a bracket apart, zoom: LS_GRID points
 *     between the best and each neighbour (one batch);
 *  3. then parabolic steps through the best and its neighbours, a bisection of the wider side
 *     when the parabola's vertex is unusable;
 * until the best's neighbours are within GS_OPT_XTOL (in t) or LS_STAGES stages are spent.
 * On return t and *f hold the best point.  Returns the step |alpha| |d| taken. */
#define LS_NMAX 96
#define LS_STAGES 10
static void ls_sort(double *al, double *fv, int na)
{
    int a2, b2;
    for (a2 = 1; a2 < na; a2++)
        for (b2 = a2; b2 > 0 && al[b2 - 1] > al[b2]; b2--) {
            double ta = al[b2], tf = fv[b2];
            al[b2] = al[b2 - 1];
            fv[b2] = fv[b2 - 1];
            al[b2 - 1] = ta;
            fv[b2 - 1] = tf;
        }
}

static double line_search(opt_state *S, double *t, double *f, const double *d, int two_sided)
{
    double al[LS_NMAX], fv[LS_NMAX], pts[2 * LS_GRID][GS_OPT_MAX_VARS], m[2 * LS_GRID], dn = 0, hi, lo, best_a = 0,
                                                                                         fb;
    double want[2 * LS_GRID];
    int na = 0, k, i, stage, zoom = 1;
    char save[16];
    for (i = 0; i < S->n; i++)
        dn += d[i] * d[i];
    dn = sqrt(dn);
    if (!(dn > 0))
        return 0;
    hi = alpha_max(S, t, d);
    {
        double nd[GS_OPT_MAX_VARS];
        for (i = 0; i < S->n; i++)
            nd[i] = -d[i];
        lo = two_sided ? -alpha_max(S, t, nd) : 0;
    }
    if (hi > 1 / dn)
        hi = 1 / dn; /* at most the whole range per search */
    if (lo < -1 / dn)
        lo = -1 / dn;
    if (hi - lo <= 0)
        return 0;
    snprintf(save, sizeof save, "%s", S->step);
    snprintf(S->step, sizeof S->step, "line");
    al[na] = 0;
    fv[na++] = *f;
    for (stage = 0; stage < LS_STAGES && !stop(S); stage++) {
        int nw = 0, ib = 0;
        if (stage == 0) {
            for (k = 1; k <= LS_GRID; k++) {
                if (hi > 0)
                    want[nw++] = hi * k / LS_GRID;
                if (lo < 0)
                    want[nw++] = lo * k / LS_GRID;
            }
        } else {
            double left, right;
            ls_sort(al, fv, na);
            for (k = 1; k < na; k++)
                if (fv[k] < fv[ib])
                    ib = k;
            left = ib > 0 ? al[ib - 1] : al[ib];
            right = ib < na - 1 ? al[ib + 1] : al[ib];
            if ((right - al[ib]) * dn < GS_OPT_XTOL && (al[ib] - left) * dn < GS_OPT_XTOL)
                break;
            if (zoom && al[ib] != 0)
                zoom = 0; /* zoom while the best is still alpha = 0 */
            if (ib == 0 || ib == na - 1) {
                /* the best at a bound of the bracket: halve toward its neighbour */
                double nb = ib == 0 ? right : left;
                if (fabs(nb - al[ib]) * dn < GS_OPT_XTOL)
                    break;
                want[nw++] = 0.5 * (al[ib] + nb);
            } else if (zoom) {
                for (k = 1; k <= LS_GRID / 2; k++) {
                    if (right > al[ib] && (right - al[ib]) * dn >= GS_OPT_XTOL)
                        want[nw++] = al[ib] + (right - al[ib]) * k / (LS_GRID / 2 + 1);
                    if (left < al[ib] && (al[ib] - left) * dn >= GS_OPT_XTOL)
                        want[nw++] = al[ib] - (al[ib] - left) * k / (LS_GRID / 2 + 1);
                }
            } else {
                double x1 = left, x2 = al[ib], x3 = right, f1 = fv[ib - 1], f2 = fv[ib], f3 = fv[ib + 1], xn;
                double num = (x2 - x1) * (x2 - x1) * (f2 - f3) - (x2 - x3) * (x2 - x3) * (f2 - f1);
                double den = (x2 - x1) * (f2 - f3) - (x2 - x3) * (f2 - f1);
                xn = isfinite(f1) && isfinite(f3) && den != 0 ? x2 - 0.5 * num / den : NAN;
                if (!(xn > x1 && xn < x3) || fabs(xn - x2) * dn < 0.5 * GS_OPT_XTOL)
                    xn = x3 - x2 > x2 - x1 ? 0.5 * (x2 + x3) : 0.5 * (x1 + x2); /* bisect the wider side */
                want[nw++] = xn;
            }
        }
        if (nw == 0 || na + nw > LS_NMAX)
            break;
        for (k = 0; k < nw; k++)
            for (i = 0; i < S->n; i++)
                pts[k][i] = t[i] + want[k] * d[i];
        if (batch(S, nw, pts, m, NULL))
            break;
        for (k = 0; k < nw; k++) {
            al[na] = want[k];
            fv[na++] = m[k];
        }
        if (!zoom && nw == 1) {
            /* a parabolic step that barely moved the merit ends the search */
            double fbest = INFINITY;
            for (k = 0; k < na - 1; k++)
                fbest = fv[k] < fbest ? fv[k] : fbest;
            if (fabs(m[0] - fbest) < GS_OPT_FTOL)
                break;
        }
    }
    snprintf(S->step, sizeof S->step, "%s", save);
    fb = fv[0];
    best_a = al[0];
    for (k = 1; k < na; k++)
        if (fv[k] < fb) {
            fb = fv[k];
            best_a = al[k];
        }
    if (!(fb < *f))
        return 0;
    for (i = 0; i < S->n; i++) {
        t[i] += best_a * d[i];
        t[i] = t[i] < 0 ? 0 : t[i] > 1 ? 1 : t[i];
    }
    *f = fb;
    return fabs(best_a) * dn;
}

/* Zero the components of d that push out through a bound t is on. */
static void project_dir(const opt_state *S, const double *t, double *d)
{
    int i;
    for (i = 0; i < S->n; i++)
        if ((t[i] >= 1 && d[i] > 0) || (t[i] <= 0 && d[i] < 0))
            d[i] = 0;
}

/* ---- the thesis's methods ------------------------------------------------------------------ */

static void steepest(opt_state *S, double *t, double *f)
{
    double g[GS_OPT_MAX_VARS], d[GS_OPT_MAX_VARS];
    int i;
    for (S->iter = 1; S->iter <= MAX_ITER && !stop(S); S->iter++) {
        double f_prev = *f, step;
        fd_gradient(S, t, *f, g);
        for (i = 0; i < S->n; i++)
            d[i] = -g[i];
        project_dir(S, t, d);
        step = line_search(S, t, f, d, 0);
        if (f_prev - *f < GS_OPT_FTOL || step < GS_OPT_XTOL)
            break;
    }
}

static void fletcher_reeves(opt_state *S, double *t, double *f)
{
    double g[GS_OPT_MAX_VARS], d[GS_OPT_MAX_VARS], gg_prev = 0;
    int i, since = 0;
    for (S->iter = 1; S->iter <= MAX_ITER && !stop(S); S->iter++) {
        double f_prev = *f, gg = 0, gd = 0, step;
        fd_gradient(S, t, *f, g);
        for (i = 0; i < S->n; i++)
            gg += g[i] * g[i];
        if (since == 0 || since >= S->n || gg_prev == 0) {
            for (i = 0; i < S->n; i++)
                d[i] = -g[i];
            since = 0;
        } else {
            double beta = gg / gg_prev;
            for (i = 0; i < S->n; i++)
                d[i] = -g[i] + beta * d[i];
        }
        project_dir(S, t, d);
        for (i = 0; i < S->n; i++)
            gd += g[i] * d[i];
        if (!(gd < 0)) { /* not a descent direction: restart along -g */
            for (i = 0; i < S->n; i++)
                d[i] = -g[i];
            project_dir(S, t, d);
            since = 0;
        }
        gg_prev = gg;
        since++;
        step = line_search(S, t, f, d, 0);
        if (f_prev - *f < GS_OPT_FTOL || step < GS_OPT_XTOL) {
            if (since == 1)
                break;
            since = 0; /* one more try along the steepest descent */
        }
    }
}

static void powell(opt_state *S, double *t, double *f)
{
    double dirs[GS_OPT_MAX_VARS][GS_OPT_MAX_VARS];
    int i, j;
    for (i = 0; i < S->n; i++)
        for (j = 0; j < S->n; j++)
            dirs[i][j] = i == j;
    for (S->iter = 1; S->iter <= MAX_ITER && !stop(S); S->iter++) {
        double t0[GS_OPT_MAX_VARS], f0 = *f, big = 0, dnew[GS_OPT_MAX_VARS], fe, te[GS_OPT_MAX_VARS];
        int ibig = 0;
        memcpy(t0, t, (size_t)S->n * sizeof *t);
        for (i = 0; i < S->n && !stop(S); i++) {
            double fb = *f;
            line_search(S, t, f, dirs[i], 1);
            if (fb - *f > big) {
                big = fb - *f;
                ibig = i;
            }
        }
        if (f0 - *f < GS_OPT_FTOL || stop(S))
            break;
        /* Powell's new direction t - t0, kept (replacing the direction of the largest decrease)
         * unless the extrapolated point 2t - t0 says it would not help (Press et al., 10.7) */
        for (i = 0; i < S->n; i++) {
            dnew[i] = t[i] - t0[i];
            te[i] = 2 * t[i] - t0[i];
        }
        snprintf(S->step, sizeof S->step, "powell");
        fe = eval1(S, te);
        if (fe < f0) {
            double tt = 2 * (f0 - 2 * *f + fe) * (f0 - *f - big) * (f0 - *f - big) - big * (f0 - fe) * (f0 - fe);
            if (tt < 0) {
                line_search(S, t, f, dnew, 1);
                memcpy(dirs[ibig], dirs[S->n - 1], sizeof dirs[0]);
                memcpy(dirs[S->n - 1], dnew, sizeof dirs[0]);
            }
        }
    }
}

/* ---- NLopt ----------------------------------------------------------------------------------- */

#ifdef GS_HAVE_NLOPT
typedef struct nl_ctx {
    opt_state *S;
    int ci;      /* constraint index */
    int sign;    /* equality: +1 value - target - tol <= 0, -1 target - value - tol <= 0 */
    nlopt_opt o;
} nl_ctx;

/* The row of t (evaluated if new), and the gradients of objective and constraints by central
 * differences in one batch when grad is asked for. */
static const gs_opt_row *nl_row(opt_state *S, const double *t, double *gobj, int ci, int sign, double *gcon)
{
    double tt[1][GS_OPT_MAX_VARS];
    int idx;
    memcpy(tt[0], t, (size_t)S->n * sizeof *t);
    snprintf(S->step, sizeof S->step, "nlopt");
    if (batch(S, 1, tt, NULL, &idx) || idx < 0)
        return NULL;
    if (gobj || gcon) {
        double pts[BATCH_MAX][GS_OPT_MAX_VARS], tp[GS_OPT_MAX_VARS], tm[GS_OPT_MAX_VARS];
        int id[BATCH_MAX], i;
        for (i = 0; i < S->n; i++) {
            tp[i] = t[i] + GS_OPT_FD_STEP > 1 ? 1 : t[i] + GS_OPT_FD_STEP;
            tm[i] = t[i] - GS_OPT_FD_STEP < 0 ? 0 : t[i] - GS_OPT_FD_STEP;
            memcpy(pts[2 * i], t, (size_t)S->n * sizeof *t);
            memcpy(pts[2 * i + 1], t, (size_t)S->n * sizeof *t);
            pts[2 * i][i] = tp[i];
            pts[2 * i + 1][i] = tm[i];
        }
        snprintf(S->step, sizeof S->step, "grad");
        if (batch(S, 2 * S->n, pts, NULL, id))
            return NULL;
        for (i = 0; i < S->n; i++) {
            const gs_opt_row *p = id[2 * i] >= 0 ? &S->rows[id[2 * i]] : NULL;
            const gs_opt_row *m = id[2 * i + 1] >= 0 ? &S->rows[id[2 * i + 1]] : NULL;
            double dt = tp[i] - tm[i];
            if (gobj)
                gobj[i] = p && m ? (p->p.obj - m->p.obj) / dt : 0;
            if (gcon)
                gcon[i] = p && m ? sign * (p->p.cons[ci] - m->p.cons[ci]) / dt / scale_of(&S->p->cons[ci]) : 0;
        }
    }
    return &S->rows[idx];
}

static int finite_t(const opt_state *S, const double *t)
{
    int i;
    for (i = 0; i < S->n; i++)
        if (!isfinite(t[i]))
            return 0;
    return 1;
}

static double nl_obj(unsigned n, const double *t, double *grad, void *ud)
{
    nl_ctx *c = ud;
    const gs_opt_row *r;
    (void)n;
    if (!finite_t(c->S, t))
        return HUGE_VAL;
    r = nl_row(c->S, t, grad, 0, 0, NULL);
    if (!r || stop(c->S)) {
        nlopt_force_stop(c->o);
        return HUGE_VAL;
    }
    if (r->p.failed)
        return HUGE_VAL;
    return c->S->mu > 0 ? merit_at(c->S, &r->p, c->S->mu) : r->p.obj;
}

static double nl_con(unsigned n, const double *t, double *grad, void *ud)
{
    nl_ctx *c = ud;
    const gs_opt_con *con = &c->S->p->cons[c->ci];
    const gs_opt_row *r;
    double v, s = scale_of(con);
    (void)n;
    if (!finite_t(c->S, t))
        return HUGE_VAL;
    r = nl_row(c->S, t, NULL, c->ci, c->sign, grad);
    if (!r || stop(c->S)) {
        nlopt_force_stop(c->o);
        return HUGE_VAL;
    }
    if (r->p.failed)
        return HUGE_VAL;
    v = r->p.cons[c->ci];
    if (con->rel == GS_OPT_GE)
        return (con->target - v) / s;
    if (con->rel == GS_OPT_LE)
        return (v - con->target) / s;
    return (c->sign * (v - con->target) - con->tol) / s;
}

static void run_nlopt(opt_state *S, double *t, double *f)
{
    nlopt_algorithm alg = S->p->method == GS_OPT_NLOPT_BOBYQA   ? NLOPT_LN_BOBYQA
                          : S->p->method == GS_OPT_NLOPT_COBYLA ? NLOPT_LN_COBYLA
                                                                 : NLOPT_LD_SLSQP;
    nlopt_opt o = nlopt_create(alg, (unsigned)S->n);
    nl_ctx cobj, ccon[2 * GS_OPT_MAX_CONS];
    double lb[GS_OPT_MAX_VARS], ub[GS_OPT_MAX_VARS], x[GS_OPT_MAX_VARS], fx;
    int i, nc = 0;
    if (!o) {
        S->st = gs_err_set(S->err, GS_ERR_NOMEM, "optimise: nlopt_create failed");
        return;
    }
    for (i = 0; i < S->n; i++) {
        lb[i] = 0;
        ub[i] = 1;
        x[i] = t[i];
    }
    nlopt_set_lower_bounds(o, lb);
    nlopt_set_upper_bounds(o, ub);
    cobj.S = S;
    cobj.o = o;
    cobj.ci = 0;
    cobj.sign = 0;
    nlopt_set_min_objective(o, nl_obj, &cobj);
    if (alg != NLOPT_LN_BOBYQA) {
        for (i = 0; i < S->p->ncons; i++) {
            int s;
            for (s = 0; s < (S->p->cons[i].rel == GS_OPT_EQ ? 2 : 1); s++) {
                ccon[nc].S = S;
                ccon[nc].o = o;
                ccon[nc].ci = i;
                ccon[nc].sign = s == 0 ? 1 : -1;
                nlopt_add_inequality_constraint(o, nl_con, &ccon[nc], 0);
                nc++;
            }
        }
    }
    nlopt_set_xtol_abs1(o, GS_OPT_XTOL);
    nlopt_set_ftol_abs(o, GS_OPT_FTOL);
    nlopt_set_initial_step1(o, 0.1);
    nlopt_set_maxeval(o, S->p->max_evals);
    S->iter = 1;
    nlopt_optimize(o, x, &fx);
    nlopt_destroy(o);
    (void)f;
}
#endif

/* ---- driver ------------------------------------------------------------------------------------ */

/* The best row: feasible with the least objective, else the least penalty. */
static int best_row(const opt_state *S)
{
    int r, b = -1;
    for (r = 0; r < S->nrows; r++) {
        const gs_opt_row *a = &S->rows[r];
        if (b < 0) {
            b = r;
            continue;
        }
        if (a->feasible && (!S->rows[b].feasible || a->p.obj < S->rows[b].p.obj))
            b = r;
        else if (!a->feasible && !S->rows[b].feasible && penalty(S, &a->p) < penalty(S, &S->rows[b].p))
            b = r;
    }
    return b;
}

/* The row with the least merit at the current mu. */
static int best_merit_row(const opt_state *S)
{
    int r, b = 0;
    for (r = 1; r < S->nrows; r++)
        if (merit_at(S, &S->rows[r].p, S->mu) < merit_at(S, &S->rows[b].p, S->mu))
            b = r;
    return b;
}

static void x_to_t(const opt_state *S, const double *x, double *t)
{
    int i;
    for (i = 0; i < S->n; i++) {
        const gs_opt_var *v = &S->p->vars[i];
        t[i] = (x[i] - v->lo) / (v->hi - v->lo);
    }
}

gs_status gs_opt_run(const gs_opt_problem *p, gs_opt_result *res, gs_err *err)
{
    opt_state S;
    double t[GS_OPT_MAX_VARS], f;
    int i, b;
    memset(res, 0, sizeof *res);
    memset(&S, 0, sizeof S);
    S.p = p;
    S.n = p->nvars;
    S.err = err;
    if (p->nvars < 1 || p->nvars > GS_OPT_MAX_VARS)
        return gs_err_set(err, GS_ERR_ARG, "optimise: %d variables (1 to %d)", p->nvars, GS_OPT_MAX_VARS);
    if (p->ncons > GS_OPT_MAX_CONS)
        return gs_err_set(err, GS_ERR_ARG, "optimise: %d constraints (at most %d)", p->ncons, GS_OPT_MAX_CONS);
    if (p->max_evals < 1)
        return gs_err_set(err, GS_ERR_ARG, "optimise: max-evals must be at least 1");
#ifndef GS_HAVE_NLOPT
    if (p->method >= GS_OPT_NLOPT_BOBYQA)
        return gs_err_set(err, GS_ERR_ARG, "optimise: %s needs NLopt, which this build lacks",
                          gs_opt_method_name(p->method));
#endif
    S.mu = p->method == GS_OPT_NLOPT_COBYLA || p->method == GS_OPT_NLOPT_SLSQP ? 0 : GS_OPT_MU0;
    for (i = 0; i < S.n; i++) {
        const gs_opt_var *v = &p->vars[i];
        t[i] = (v->start - v->lo) / (v->hi - v->lo);
    }
    snprintf(S.step, sizeof S.step, "start");
    f = eval1(&S, t);
    if (!S.st && S.nrows > 0 && !S.rows[0].feasible) {
        const gs_opt_row *r0 = &S.rows[0];
        if (r0->p.failed || !isfinite(r0->p.obj)) {
            S.st = gs_err_set(err, GS_ERR_ARG, "optimise: the start point could not be evaluated%s%s",
                              p->fail_msg && *p->fail_msg ? ": " : "", p->fail_msg ? p->fail_msg : "");
        } else {
            for (i = 0; i < p->ncons; i++)
                if (gs_opt_con_violation(&p->cons[i], r0->p.cons[i]) > 0)
                    break;
            S.st = gs_err_set(err, GS_ERR_ARG, "optimise: infeasible start: %s is %.6g at the start (constraint %s)",
                              p->cons[i].measure, r0->p.cons[i], p->cons[i].text);
        }
    }
    while (!S.st && !stop(&S)) {
        int before = S.nrows;
        switch (p->method) {
        case GS_OPT_STEEPEST:
            steepest(&S, t, &f);
            break;
        case GS_OPT_POWELL:
            powell(&S, t, &f);
            break;
        case GS_OPT_FLETCHER_REEVES:
            fletcher_reeves(&S, t, &f);
            break;
        default:
#ifdef GS_HAVE_NLOPT
            run_nlopt(&S, t, &f);
#endif
            break;
        }
        if (S.st || stop(&S) || S.mu == 0)
            break;
        /* penalty methods: go on with a heavier penalty while the best merit is infeasible */
        b = best_merit_row(&S);
        if (p->ncons == 0 || S.rows[b].feasible || S.mu * GS_OPT_MU_STEP > GS_OPT_MU_MAX || S.nrows == before)
            break;
        /* continue from the previous stage's best (at its own weight) */
        x_to_t(&S, S.rows[b].p.x, t);
        S.mu *= GS_OPT_MU_STEP;
        f = merit_at(&S, &S.rows[b].p, S.mu);
    }
    res->rows = S.rows;
    res->evaluations = S.nrows;
    res->stop = S.budget_hit || S.nrows >= p->max_evals ? "max-evals" : "converged";
    b = best_row(&S);
    if (b >= 0) {
        res->best = S.rows[b];
        res->feasible = S.rows[b].feasible;
    }
    return S.st;
}
